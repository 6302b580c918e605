#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "cimpc/algorithm/jacobian.hpp"
#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/spatial/quaternion.hpp"

namespace cimpc {

/// Settings of the damped-Newton (Levenberg-Marquardt) frame inverse kinematics.
struct InverseKinematicsOptions {
  int max_iterations = 100;
  double tolerance = 1e-10;        ///< stop when the weighted pose error norm is below [m, rad]
  double damping = 1e-8;           ///< lambda in (J^T J + lambda I) dq = J^T e
  double max_step = 0.5;           ///< cap on |dq| per iteration [rad or m]
  double rotation_weight = 1.0;    ///< weight of the orientation error (0: position only)
  bool clamp_to_limits = true;     ///< keep joints inside the model's position limits
};

/// Result of frame_inverse_kinematics: converged is false when the target is unreachable
/// (or the iteration budget ran out); q is then the best configuration found.
template <typename Scalar>
struct InverseKinematicsResultTpl {
  VectorX<Scalar> q;
  bool converged = false;
  int iterations = 0;
  Scalar error = Scalar(0);  ///< weighted pose error norm at q
};
using InverseKinematicsResult = InverseKinematicsResultTpl<double>;

/// Generic inverse kinematics of one frame by damped Newton steps on the pose error
///   e = [w_rot log(R_target R(q)^T); p_target - p(q)]   (world axes),
///   (J^T J + lambda I) dq = J^T e,   q <- q ⊕ dq,
/// moving only the velocity coordinates listed in `free_dofs`. The fallback for legs without a
/// closed form (a hip yaw-roll-pitch, knee, ankle-pitch leg has one: hlip/leg_inverse_kinematics.hpp).
/// @param q_init start, size model.nq; the non-free coordinates keep their values
/// @param X_W_target target pose of the frame in the world
template <typename Scalar>
InverseKinematicsResultTpl<Scalar> frame_inverse_kinematics(
    const ModelTpl<Scalar>& model, DataTpl<Scalar>& data, ConstRefVectorX<Scalar> q_init,
    int frame_id, const TransformTpl<Scalar>& X_W_target, const std::vector<int>& free_dofs,
    const InverseKinematicsOptions& options = InverseKinematicsOptions()) {
  using std::sqrt;
  check_configuration(model, q_init, "q_init");
  CIMPC_CHECK_AS(DimensionError, frame_id >= 0 && frame_id < static_cast<int>(model.frames.size()),
              "frame_inverse_kinematics: frame index " << frame_id << " out of range");
  CIMPC_CHECK_AS(ConfigError, !free_dofs.empty(), "frame_inverse_kinematics: no free coordinates given");
  for (int i : free_dofs)
    CIMPC_CHECK_AS(DimensionError, i >= 0 && i < model.nv, "frame_inverse_kinematics: free dof " << i << " out of range");
  CIMPC_CHECK_AS(ConfigError, options.max_iterations > 0 && options.damping >= 0 && options.max_step > 0,
              "frame_inverse_kinematics: invalid options");
  const int nf = static_cast<int>(free_dofs.size());
  InverseKinematicsResultTpl<Scalar> result;
  result.q = q_init;
  Matrix6X<Scalar> J(6, model.nv);
  MatrixX<Scalar> J_free(6, nf);
  VectorX<Scalar> dv = VectorX<Scalar>::Zero(model.nv);
  auto pose_error = [&](const VectorX<Scalar>& q) {
    forward_kinematics(model, data, q);
    const TransformTpl<Scalar> X_WF = data.X_WB[model.frames[frame_id].body] * model.frames[frame_id].X_BF;
    Vector6<Scalar> e;
    e.template head<3>() = Scalar(options.rotation_weight) *
                           quaternion_log<Scalar>(wxyz_from_rotation<Scalar>(Matrix3<Scalar>(X_W_target.R * X_WF.R.transpose())));
    e.template tail<3>() = X_W_target.p - X_WF.p;
    return e;
  };
  Vector6<Scalar> e = pose_error(result.q);
  result.error = sqrt(e.squaredNorm());
  for (int it = 0; it < options.max_iterations; ++it) {
    if (result.error < Scalar(options.tolerance)) {
      result.converged = true;
      break;
    }
    result.iterations = it + 1;
    frame_jacobian(model, data, frame_id, ReferenceFrame::kLocalWorldAligned, J);
    for (int k = 0; k < nf; ++k) J_free.col(k) = J.col(free_dofs[k]);
    J_free.topRows(3) *= Scalar(options.rotation_weight);
    MatrixX<Scalar> H = J_free.transpose() * J_free;
    H.diagonal().array() += Scalar(options.damping);
    VectorX<Scalar> step = H.ldlt().solve(J_free.transpose() * e);
    const Scalar step_norm = sqrt(step.squaredNorm());
    if (step_norm > Scalar(options.max_step)) step *= Scalar(options.max_step) / step_norm;
    dv.setZero();
    for (int k = 0; k < nf; ++k) dv[free_dofs[k]] = step[k];
    VectorX<Scalar> q_next = integrate(model, result.q, dv);
    if (options.clamp_to_limits) {
      for (int b = 1; b < model.nbodies; ++b) {
        if (model.joint_type[b] == JointType::kFree) continue;
        const int iq = model.idx_q[b];
        q_next[iq] = std::clamp(q_next[iq], model.lower_position_limit[iq], model.upper_position_limit[iq]);
      }
    }
    const Vector6<Scalar> e_next = pose_error(q_next);
    const Scalar error_next = sqrt(e_next.squaredNorm());
    if (!(error_next < result.error)) break;  // no progress: unreachable or at a limit
    result.q = q_next;
    e = e_next;
    result.error = error_next;
  }
  if (result.error < Scalar(options.tolerance)) result.converged = true;
  return result;
}

}  // namespace cimpc
