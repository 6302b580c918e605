#pragma once

// What a walking controller needs to know about a biped, by name: per side the leg joints (in
// the order hip yaw, hip roll, hip pitch, knee, ankle pitch), the foot frame and the arm
// joints; the role of every contact sphere (heel, toe, hand). Written next to the robot in a
// YAML file (io/biped_yaml.hpp, docs/walker.md#robot-description) and resolved against the
// Model: every name must exist and have the right kind, so a URDF that does not match its
// description is a named error, not a robot that falls at t = 0.

#include <array>
#include <string>
#include <vector>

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
  /// hip yaw, hip roll, hip pitch, knee, ankle pitch: the topology of the closed-form leg IK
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

/// A biped: a floating base, two sides, the roles of its contact spheres.
struct BipedDescription {
  std::string name;
  std::string urdf;  ///< the robot file it describes (a path; empty when the file names none)
  std::array<BipedSideDescription, 2> sides;  ///< [left, right]
  std::vector<SphereRoleEntry> spheres;       ///< every contact sphere of the model, once

  const BipedSideDescription& side(Side s) const { return sides[static_cast<std::size_t>(s)]; }
};

/// The number of leg joints the description names (the closed-form IK's topology).
inline constexpr int kBipedLegJoints = 5;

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
    if (static_cast<int>(d.leg_joints.size()) != kBipedLegJoints)
      fail(side + " leg: " + std::to_string(d.leg_joints.size()) + " joints, expected " +
           std::to_string(kBipedLegJoints) + " (hip yaw, hip roll, hip pitch, knee, ankle pitch)");
    d.leg_q.clear();
    d.leg_v.clear();
    d.arm_q.clear();
    d.arm_v.clear();
    for (const std::string& j : d.leg_joints) resolve_joint(j, side + " leg", d.leg_q, d.leg_v);
    for (const std::string& j : d.arm_joints) resolve_joint(j, side + " arm", d.arm_q, d.arm_v);
    d.foot_frame_id = model.find_frame(d.foot_frame);
    if (d.foot_frame_id < 0) fail(side + " foot: the model has no frame '" + d.foot_frame + "'");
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
