#pragma once

// What a walking controller needs to know about a biped, by name: per side the leg joints (in
// the order hip yaw, hip roll, hip pitch, knee, ankle pitch), the foot frame and the arm
// joints; the role of every contact sphere (heel, toe, hand); the standing configuration (a
// named reference configuration, like an SRDF group state); optionally the torso-fixed frame
// the reduced-order model's COM stands for. Written next to the robot in a
// YAML file (io/biped_yaml.hpp, docs/walker.md#robot-description) and resolved against the
// Model: every name must exist and have the right kind, so a URDF that does not match its
// description is a named error, not a robot that falls at t = 0.

#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/multibody/joint.hpp"
#include "cimpc/multibody/model.hpp"

namespace cimpc {

/// What a contact sphere is for: the metrics count heel- and toe-first touchdowns and hand
/// contact by role.
enum class SphereRole { kHeel, kToe, kHand };

inline const char* sphere_role_name(SphereRole role) {
  switch (role) {
    case SphereRole::kHeel: return "heel";
    case SphereRole::kToe: return "toe";
    case SphereRole::kHand: return "hand";
  }
  return "unknown";
}

/// The two sides, in the order of BipedDescription::sides.
enum class Side { kLeft = 0, kRight = 1 };

inline const char* side_name(Side side) { return side == Side::kLeft ? "left" : "right"; }

/// One side of the robot, by name (what the description file says) and resolved (indices into
/// the model, filled by resolve_biped).
struct BipedSideDescription {
  /// hip yaw, hip roll, hip pitch, knee, ankle pitch (the topology of the closed-form leg IK),
  /// then ankle roll for a six-joint leg (LegIk::kNumeric)
  std::vector<std::string> leg_joints;
  std::string foot_frame;
  std::vector<std::string> arm_joints;  ///< may be empty (a robot without arms)

  // resolved
  std::vector<int> leg_q, leg_v;  ///< coordinate indices of leg_joints
  std::vector<int> arm_q, arm_v;  ///< coordinate indices of arm_joints
  int foot_frame_id = -1;
};

struct SphereRoleEntry {
  std::string sphere;  ///< a name of Model::contact_spheres
  Side side = Side::kLeft;
  SphereRole role = SphereRole::kHeel;
};

/// A configuration by name: the base pose and joint angles, every joint not named at 0.
struct ReferenceConfiguration {
  Eigen::Vector3d base_position = Eigen::Vector3d::Zero();  ///< [m]
  /// w, x, y, z; unit within 1e-3 (values rounded to 1e-4 are accepted), normalized on resolving
  Eigen::Vector4d base_quaternion = Eigen::Vector4d(1, 0, 0, 0);
  std::vector<std::pair<std::string, double>> joints;  ///< [rad] (or [m] for a prismatic joint)
};

/// How the reference generator finds a knot's leg angles.
enum class LegIk {
  kClosedForm,  ///< five joints: hip yaw (z), roll (x), pitch (y) meeting, knee and ankle pitch below
  kNumeric,     ///< six joints (... ankle pitch, ankle roll): damped Newton on the foot's pose
};

/// A biped: a floating base, two sides, the roles of its contact spheres, its standing pose.
struct BipedDescription {
  std::string name;
  std::string urdf;  ///< the robot file it describes (a path; empty when the file names none)
  std::array<BipedSideDescription, 2> sides;  ///< [left, right]
  LegIk leg_ik = LegIk::kClosedForm;
  std::vector<SphereRoleEntry> spheres;       ///< every contact sphere of the model, once
  ReferenceConfiguration standing;            ///< where every walk starts and the MPC returns to
  /// a frame fixed to the base body whose origin the HLIP's COM stands for; empty: the
  /// whole-body COM of the standing configuration, expressed in the base frame
  std::string com_frame;

  // resolved
  Eigen::VectorXd q_standing;  ///< the standing configuration, size nq
  int com_frame_id = -1;       ///< -1 when com_frame is empty

  const BipedSideDescription& side(Side s) const { return sides[static_cast<std::size_t>(s)]; }
};

/// The number of leg joints of the closed-form IK's topology, and of a six-joint leg.
inline constexpr int kBipedLegJoints = 5;
inline constexpr int kMaxBipedLegJoints = 6;

/// The leg joints a description of this IK names.
inline int biped_leg_joints(LegIk ik) { return ik == LegIk::kClosedForm ? kBipedLegJoints : kMaxBipedLegJoints; }
inline const char* biped_leg_order(LegIk ik) {
  return ik == LegIk::kClosedForm ? "hip yaw, hip roll, hip pitch, knee, ankle pitch"
                                  : "hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll";
}

/// Resolves every name of `description` against `model`, in place.
/// @throws ConfigError naming the item: a missing joint, frame or sphere; a leg or arm joint
///         that is not revolute; a joint named twice; a sphere without a role; a model without a
///         floating base.
inline void resolve_biped(const Model& model, BipedDescription& description) {
  const std::string where = "robot description" + (description.name.empty() ? "" : " '" + description.name + "'");
  const auto fail = [&](const std::string& what) { throw ConfigError(where + ": " + what); };
  if (!model.has_floating_base()) fail("the model has no floating base (body 1 on a free joint)");
  std::vector<int> used(static_cast<std::size_t>(model.nbodies), 0);
  const auto resolve_joint = [&](const std::string& joint, const std::string& what, std::vector<int>& q,
                                 std::vector<int>& v) {
    const int b = model.find_joint(joint);
    if (b < 0) fail(what + ": the model has no joint '" + joint + "'");
    if (model.joint_type[b] != JointType::kRevolute)
      fail(what + ": joint '" + joint + "' is " + joint_type_name(model.joint_type[b]) + ", expected revolute");
    if (used[static_cast<std::size_t>(b)]++) fail(what + ": joint '" + joint + "' is named twice");
    q.push_back(model.idx_q[b]);
    v.push_back(model.idx_v[b]);
  };
  for (const Side s : {Side::kLeft, Side::kRight}) {
    BipedSideDescription& d = description.sides[static_cast<std::size_t>(s)];
    const std::string side = side_name(s);
    const int expected = biped_leg_joints(description.leg_ik);
    if (static_cast<int>(d.leg_joints.size()) != expected)
      fail(side + " leg: " + std::to_string(d.leg_joints.size()) + " joints, expected " + std::to_string(expected) +
           " (" + biped_leg_order(description.leg_ik) + ")");
    d.leg_q.clear();
    d.leg_v.clear();
    d.arm_q.clear();
    d.arm_v.clear();
    for (const std::string& j : d.leg_joints) resolve_joint(j, side + " leg", d.leg_q, d.leg_v);
    for (const std::string& j : d.arm_joints) resolve_joint(j, side + " arm", d.arm_q, d.arm_v);
    d.foot_frame_id = model.find_frame(d.foot_frame);
    if (d.foot_frame_id < 0) fail(side + " foot: the model has no frame '" + d.foot_frame + "'");
  }
  // the standing configuration: base pose, then the named joints
  const ReferenceConfiguration& standing = description.standing;
  if (!standing.base_position.allFinite() || !standing.base_quaternion.allFinite())
    fail("standing: the base pose must be finite");
  const double norm = standing.base_quaternion.norm();
  if (!(std::abs(norm - 1.0) < 1e-3))
    fail("standing: the base quaternion is not unit (norm " + std::to_string(norm) + ")");
  Eigen::VectorXd& q = description.q_standing;
  q = Eigen::VectorXd::Zero(model.nq);
  const int base_q = model.idx_q[1];
  q.segment<4>(base_q) = standing.base_quaternion;
  q.segment<4>(base_q) /= norm;
  q.segment<3>(base_q + 4) = standing.base_position;
  std::vector<int> set(static_cast<std::size_t>(model.nbodies), 0);
  for (const auto& [joint, value] : standing.joints) {
    const int b = model.find_joint(joint);
    if (b < 0) fail("standing: the model has no joint '" + joint + "'");
    if (model.nq_joint[b] != 1) fail("standing: joint '" + joint + "' has " + std::to_string(model.nq_joint[b]) +
                                     " coordinates, a value sets one");
    if (set[static_cast<std::size_t>(b)]++) fail("standing: joint '" + joint + "' is named twice");
    if (!std::isfinite(value)) fail("standing: joint '" + joint + "' is not finite");
    const int i = model.idx_q[b];
    if (value < model.lower_position_limit[i] || value > model.upper_position_limit[i])
      fail("standing: joint '" + joint + "' = " + std::to_string(value) + " is outside its limits [" +
           std::to_string(model.lower_position_limit[i]) + ", " + std::to_string(model.upper_position_limit[i]) + "]");
    q[i] = value;
  }
  description.com_frame_id = -1;
  if (!description.com_frame.empty()) {
    description.com_frame_id = model.find_frame(description.com_frame);
    if (description.com_frame_id < 0) fail("com_frame: the model has no frame '" + description.com_frame + "'");
    if (model.frames[static_cast<std::size_t>(description.com_frame_id)].body != 1)
      fail("com_frame: frame '" + description.com_frame + "' is not fixed to the base body");
  }
  std::vector<int> roles(model.contact_spheres.size(), 0);
  for (const SphereRoleEntry& e : description.spheres) {
    int found = -1;
    for (std::size_t k = 0; k < model.contact_spheres.size(); ++k)
      if (model.contact_spheres[k].name == e.sphere) found = static_cast<int>(k);
    if (found < 0) fail("contact sphere '" + e.sphere + "': the model has no such sphere");
    if (roles[static_cast<std::size_t>(found)]++) fail("contact sphere '" + e.sphere + "' is named twice");
  }
  for (std::size_t k = 0; k < model.contact_spheres.size(); ++k)
    if (!roles[k]) fail("contact sphere '" + model.contact_spheres[k].name + "' has no role (heel, toe or hand)");
}

}  // namespace cimpc
