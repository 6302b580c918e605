#pragma once

// The leg IK for legs without a closed form (BipedDescription::leg_ik = numeric): damped Newton
// on the foot frame's pose (algorithm/inverse_kinematics.hpp) over the leg's joints, with the
// base fixed at the origin so that the world is the torso frame.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "cimpc/algorithm/inverse_kinematics.hpp"
#include "cimpc/control/biped.hpp"
#include "cimpc/hlip/reference_generator.hpp"
#include "cimpc/multibody/configuration.hpp"

namespace cimpc::control {

/// A hlip::LegIkSolver for a biped's legs: the foot frame at the target position, flat, with the
/// target's heading (six constraints: a six-joint leg reaches them exactly). Warm-started from
/// the angles it is given (the previous knot's); converged within 1e-9 (m, rad) or, unconverged,
/// kFailed (the generator reuses the previous knot) or kClamped (the best angles found) by the
/// policy. Holds its own model and data: one per planner, not shared between threads.
class NumericLegIk {
 public:
  explicit NumericLegIk(const Biped& biped) : model_(biped.model), data_(model_), q_(neutral(model_)) {
    for (int side = 0; side < 2; ++side) {
      const BipedSideDescription& d = biped.description.sides[static_cast<std::size_t>(side)];
      leg_q_[side] = d.leg_q;
      leg_v_[side] = d.leg_v;
      foot_[side] = d.foot_frame_id;
    }
    options_.tolerance = 1e-9;
    options_.max_iterations = 50;
  }

  hlip::IkStatus operator()(hlip::Foot side, const hlip::FootTarget& target, hlip::IkFailurePolicy policy,
                            Eigen::VectorXd& angles) {
    const int s = side == hlip::Foot::kLeft ? 0 : 1;
    const std::vector<int>& leg_q = leg_q_[s];
    CIMPC_CHECK_SIZE(angles.size(), static_cast<Eigen::Index>(leg_q.size()), "angles");
    for (std::size_t j = 0; j < leg_q.size(); ++j) q_[leg_q[j]] = angles[static_cast<Eigen::Index>(j)];
    Transform X_target;
    X_target.R = Eigen::AngleAxisd(target.relative_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    X_target.p = target.p_T;
    const InverseKinematicsResult r = frame_inverse_kinematics(model_, data_, q_, foot_[s], X_target, leg_v_[s], options_);
    const bool finite = r.q.allFinite();
    if (finite)
      for (std::size_t j = 0; j < leg_q.size(); ++j) angles[static_cast<Eigen::Index>(j)] = r.q[leg_q[j]];
    if (r.converged && finite) return hlip::IkStatus::kSolved;
    if (policy == hlip::IkFailurePolicy::kThrow)
      throw NumericalError("numeric leg IK: no solution within " + std::to_string(options_.tolerance) + " (error " +
                  std::to_string(r.error) + ")");
    return policy == hlip::IkFailurePolicy::kClamp && finite ? hlip::IkStatus::kClamped : hlip::IkStatus::kFailed;
  }

 private:
  Model model_;
  Data data_;
  Eigen::VectorXd q_;  ///< base at the origin; the other leg and the arms at zero
  std::vector<int> leg_q_[2], leg_v_[2];
  int foot_[2] = {-1, -1};
  InverseKinematicsOptions options_;
};

}  // namespace cimpc::control
