#pragma once

// A biped as the walking controllers see it: the model, its description (resolved by name) and
// what the controllers derive from the two, the index layout and the leg geometry, measured
// from the model's joint origins (docs/walker.md#robot-description). Nothing here knows which
// robot it is.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "cimpc/algorithm/center_of_mass.hpp"
#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/hlip/reference_generator.hpp"
#include "cimpc/multibody/biped_description.hpp"
#include "cimpc/multibody/configuration.hpp"
#include "cimpc/multibody/data.hpp"
#include "cimpc/multibody/model.hpp"

namespace cimpc::control {

/// The robot a walking run drives.
struct Biped {
  Model model;
  BipedDescription description;  ///< resolved against model
  hlip::BodyLayout layout;       ///< where the legs and arms sit in q and v
  hlip::LegGeometry legs;        ///< measured from the model (measure_leg_geometry)

  const Eigen::VectorXd& q_standing() const { return description.q_standing; }
};

namespace internal {

// Lengths measured from the model are rounded to 1 nm: a URDF writes them in decimals, and the
// sum of a chain's offsets (0.09 + 0.0395 - 0.0395) should give the written value, not one a
// few ulps away that depends on the order of the chain. (+ 0.0 turns a -0 into +0.)
inline double round_to_nanometre(double x) { return std::round(x * 1e9) / 1e9 + 0.0; }
inline Eigen::Vector3d round_to_nanometre(const Eigen::Vector3d& x) {
  return {round_to_nanometre(x.x()), round_to_nanometre(x.y()), round_to_nanometre(x.z())};
}

}  // namespace internal

/// The index layout of a resolved description (hlip::BodyLayout).
/// @throws ConfigError when the model is not a floating base with one-coordinate joints
inline hlip::BodyLayout body_layout(const Model& model, const BipedDescription& description) {
  hlip::BodyLayout layout;
  layout.nq = model.nq;
  layout.nv = model.nv;
  if (!model.has_floating_base() || model.idx_q[1] != 0 || model.idx_v[1] != 0)
    throw ConfigError("biped: the model's body 1 must be the floating base at q 0, v 0");
  for (int b = 2; b < model.nbodies; ++b)
    if (model.nq_joint[b] != model.nv_joint[b] || model.nq_joint[b] > 1 ||
        (model.nq_joint[b] == 1 && model.idx_v[b] != model.idx_q[b] - 1))
      throw ConfigError("biped: joint '" + model.joint_names[b] +
                        "' is not a one-coordinate joint; the walking stack needs every joint but the base to be one");
  for (int side = 0; side < 2; ++side) {
    const BipedSideDescription& d = description.sides[static_cast<std::size_t>(side)];
    layout.leg_q[static_cast<std::size_t>(side)] = d.leg_q;
    layout.arm_q[static_cast<std::size_t>(side)] = d.arm_q;
  }
  layout.validate();
  return layout;
}

/// The leg geometry, measured at the model's zero configuration. For the closed-form IK: the hip
/// centre where the hip's yaw (z), roll (x) and pitch (y) axes meet, the thigh and shank as the
/// distances down to the knee and ankle axes, the foot frame on the ankle axis, the joint limits
/// from the model (URDF <limit>). For a numeric-IK leg (six joints, any offsets): thigh and shank
/// as the distances hip pitch to knee to ankle pitch, the hip centre at the hip pitch joint
/// (they set the robot's size, control/similarity.hpp). For both: the foot frame aligned with
/// the torso at zero angles, the ankle height as the foot frame's height above the lowest point
/// of that foot's heel and toe spheres, the COM point from description.com_frame (or the
/// standing configuration's COM in the base frame). Lengths are rounded to 1 nm.
/// @throws ConfigError naming what does not fit the topology (an axis, an offset, asymmetric legs)
inline hlip::LegGeometry measure_leg_geometry(const Model& model, const BipedDescription& description) {
  constexpr double kTol = 1e-6;  // [m], [-]: what "meet", "parallel" and "below" allow
  const std::string where = "biped '" + description.name + "': leg geometry: ";
  const auto fail = [&](const std::string& what) {
    throw ConfigError(where + what + " (the closed-form leg IK needs hip yaw z, roll x, pitch y meeting at one point, "
                      "knee and ankle pitch about y straight below it at the zero configuration)");
  };
  Data data(model);
  const Eigen::VectorXd q0 = neutral(model);
  forward_kinematics(model, data, q0);
  update_frame_placements(model, data);
  const Eigen::Matrix3d R_WT = data.X_WB[1].R;
  const Eigen::Vector3d p_WT = data.X_WB[1].p;
  const auto in_torso = [&](const Eigen::Vector3d& p_W) -> Eigen::Vector3d { return R_WT.transpose() * (p_W - p_WT); };

  hlip::LegGeometry g;
  hlip::LegGeometry right;
  for (const Side side : {Side::kLeft, Side::kRight}) {
    const BipedSideDescription& d = description.side(side);
    const std::string leg = std::string(side_name(side)) + " leg: ";
    const bool closed_form = description.leg_ik == LegIk::kClosedForm;
    Eigen::Vector3d p[kMaxBipedLegJoints], axis[kMaxBipedLegJoints];
    for (int j = 0; j < static_cast<int>(d.leg_joints.size()); ++j) {
      const int b = model.find_joint(d.leg_joints[static_cast<std::size_t>(j)]);
      p[j] = in_torso(data.X_WB[b].p);
      axis[j] = R_WT.transpose() * data.X_WB[b].R * model.axis[b].normalized();
    }
    const Eigen::Vector3d expected_axis[5] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                              Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY()};
    const char* joint_role[5] = {"hip yaw", "hip roll", "hip pitch", "knee", "ankle pitch"};
    for (int j = 0; j < 5 && closed_form; ++j)
      if ((axis[j] - expected_axis[j]).norm() > kTol)
        fail(leg + joint_role[j] + " joint '" + d.leg_joints[static_cast<std::size_t>(j)] + "' turns about (" +
             std::to_string(axis[j].x()) + ", " + std::to_string(axis[j].y()) + ", " + std::to_string(axis[j].z()) +
             ") in the torso frame");
    const auto& foot = data.X_WF[static_cast<std::size_t>(d.foot_frame_id)];
    Eigen::Vector3d center;
    double thigh = 0, shank = 0;
    if (closed_form) {
      // yaw axis (along z) fixes x, y of the centre; roll axis (along x) its z
      center = Eigen::Vector3d(p[0].x(), p[0].y(), p[1].z());
      if (std::abs(p[1].y() - center.y()) > kTol) fail(leg + "the hip roll axis misses the hip yaw axis");
      if (std::abs(p[2].x() - center.x()) > kTol || std::abs(p[2].z() - center.z()) > kTol)
        fail(leg + "the hip pitch axis misses the hip centre");
      if (std::abs(p[3].x() - center.x()) > kTol || std::abs(p[4].x() - center.x()) > kTol ||
          std::abs(p[4].y() - center.y()) > kTol)
        fail(leg + "knee and ankle are not straight below the hip centre");
      thigh = internal::round_to_nanometre(center.z() - p[3].z());
      shank = internal::round_to_nanometre(p[3].z() - p[4].z());
      if (!(thigh > kTol && shank > kTol)) fail(leg + "the knee must be below the hip and the ankle below the knee");
      if ((in_torso(foot.p) - p[4]).norm() > kTol || (R_WT.transpose() * foot.R - Eigen::Matrix3d::Identity()).norm() > kTol)
        fail(leg + "foot frame '" + d.foot_frame + "' must sit on the ankle axis, aligned with the torso at zero angles");
    } else {
      center = p[2];
      thigh = internal::round_to_nanometre((p[3] - p[2]).norm());
      shank = internal::round_to_nanometre((p[4] - p[3]).norm());
      if (!(thigh > kTol && shank > kTol))
        throw ConfigError(where + leg + "the hip pitch, knee and ankle pitch joints must be apart");
      if ((R_WT.transpose() * foot.R - Eigen::Matrix3d::Identity()).norm() > kTol)
        throw ConfigError(where + leg + "foot frame '" + d.foot_frame + "' must be aligned with the torso at zero angles");
    }
    // the foot's lowest point: its heel and toe spheres; every heel behind every toe
    double lowest = std::numeric_limits<double>::infinity();
    double front_heel = -std::numeric_limits<double>::infinity(), back_toe = std::numeric_limits<double>::infinity();
    std::string front_heel_name, back_toe_name;
    for (const SphereRoleEntry& e : description.spheres) {
      if (e.side != side || e.role == SphereRole::kHand) continue;
      for (const auto& s : model.contact_spheres) {
        if (s.name != e.sphere) continue;
        const Eigen::Vector3d c = in_torso(data.X_WB[static_cast<std::size_t>(s.body)].act_point(s.p_BC));
        lowest = std::min(lowest, c.z() - s.radius);
        if (e.role == SphereRole::kHeel && c.x() > front_heel) front_heel = c.x(), front_heel_name = s.name;
        if (e.role == SphereRole::kToe && c.x() < back_toe) back_toe = c.x(), back_toe_name = s.name;
      }
    }
    if (front_heel_name.empty() || back_toe_name.empty())
      throw ConfigError(where + leg + "the foot needs a heel and a toe sphere (the touchdown metrics and the ankle "
                        "height read them)");
    if (front_heel >= back_toe)
      throw ConfigError(where + leg + "heel sphere '" + front_heel_name + "' is not behind toe sphere '" +
                        back_toe_name + "' (are the roles swapped?)");
    hlip::LegGeometry& out = side == Side::kLeft ? g : right;
    out.thigh_length = thigh;
    out.shank_length = shank;
    out.hip_center_left_T = internal::round_to_nanometre(center);
    out.ankle_height = internal::round_to_nanometre((closed_form ? p[4].z() : in_torso(foot.p).z()) - lowest);
    for (int j = 0; j < 5; ++j) {
      const int i = d.leg_q[static_cast<std::size_t>(j)];
      out.lower_limits(j) = model.lower_position_limit[i];
      out.upper_limits(j) = model.upper_position_limit[i];
    }
  }
  // one chain for both legs, the right one mirrored
  const bool mirrored = g.thigh_length == right.thigh_length && g.shank_length == right.shank_length &&
                        g.ankle_height == right.ankle_height &&
                        g.hip_center_left_T.x() == right.hip_center_left_T.x() &&
                        g.hip_center_left_T.z() == right.hip_center_left_T.z() &&
                        g.hip_center_left_T.y() == -right.hip_center_left_T.y() && g.hip_center_left_T.y() > 0;
  if (!mirrored) fail("the right leg is not the left one mirrored in the torso's x-z plane (left hip at +y)");
  const bool same_limits = (g.lower_limits - right.lower_limits).cwiseAbs().maxCoeff() <= kTol &&
                           (g.upper_limits - right.upper_limits).cwiseAbs().maxCoeff() <= kTol;
  if (!same_limits) fail("the two legs have different joint limits");
  if (description.com_frame_id >= 0) {
    g.static_com_T = internal::round_to_nanometre(model.frames[static_cast<std::size_t>(description.com_frame_id)].X_BF.p);
  } else {
    Data standing(model);
    forward_kinematics(model, standing, description.q_standing);
    const Eigen::Vector3d com = center_of_mass(model, standing);
    g.static_com_T = internal::round_to_nanometre(
        Eigen::Vector3d(standing.X_WB[1].R.transpose() * (com - standing.X_WB[1].p)));
  }
  g.validate();
  return g;
}

/// The biped of a model and its description: resolves every name, then derives the layout and
/// measures the legs.
/// @throws ConfigError naming the first mismatch
inline Biped make_biped(Model model, BipedDescription description) {
  resolve_biped(model, description);
  Biped biped{std::move(model), std::move(description), {}, {}};
  biped.layout = body_layout(biped.model, biped.description);
  biped.legs = measure_leg_geometry(biped.model, biped.description);
  return biped;
}

}  // namespace cimpc::control
