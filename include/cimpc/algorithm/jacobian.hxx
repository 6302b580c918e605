#pragma once

#include "cimpc/algorithm/jacobian.hpp"

namespace cimpc {
namespace internal {

// world joint-Jacobian columns of the ancestors of `body`, in the public layout: the base
// columns become [1 0; [p]x 1] (= Ad(X_WB) blkdiag(R^T, R^T))
template <typename Scalar, typename Derived>
void world_body_jacobian(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int body,
                         Eigen::MatrixBase<Derived>& J_out) {
  J_out.setZero();
  for (int b = body; b > 0; b = model.parent[b]) {
    const int iv = model.idx_v[b], nvj = model.nv_joint[b];
    if (model.joint_type[b] == JointType::kFree) {
      const Vector3<Scalar>& p = data.X_WB[b].p;
      J_out.template block<3, 3>(0, iv).setIdentity();
      J_out.template block<3, 3>(3, iv) = skew<Scalar>(p);
      J_out.template block<3, 3>(0, iv + 3).setZero();
      J_out.template block<3, 3>(3, iv + 3).setIdentity();
    } else {
      J_out.middleCols(iv, nvj) = data.J.middleCols(iv, nvj);
    }
  }
}

}  // namespace internal

template <typename Scalar>
void frame_jacobian(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int frame_id,
                    ReferenceFrame reference, Eigen::Ref<Matrix6X<std::type_identity_t<Scalar>>> J_out) {
  internal::check_data(model, data);
  CIMPC_CHECK_AS(DimensionError, frame_id >= 0 && frame_id < static_cast<int>(model.frames.size()),
              "frame_jacobian: frame index " << frame_id << " out of range");
  CIMPC_CHECK_SIZE(J_out.cols(), model.nv, "J_out (columns)");
  const auto& frame = model.frames[frame_id];
  internal::world_body_jacobian(model, data, frame.body, J_out);
  if (reference == ReferenceFrame::kWorld) return;
  const TransformTpl<Scalar> X_WF = data.X_WB[frame.body] * frame.X_BF;
  // shift to the frame origin: v_F = v_O + w x p
  for (Eigen::Index c = 0; c < J_out.cols(); ++c) {
    const Vector3<Scalar> w = J_out.template block<3, 1>(0, c);
    J_out.template block<3, 1>(3, c) += w.cross(X_WF.p);
  }
  if (reference == ReferenceFrame::kLocal) {
    for (Eigen::Index c = 0; c < J_out.cols(); ++c) {
      J_out.template block<3, 1>(0, c) = (X_WF.R.transpose() * J_out.template block<3, 1>(0, c)).eval();
      J_out.template block<3, 1>(3, c) = (X_WF.R.transpose() * J_out.template block<3, 1>(3, c)).eval();
    }
  }
}

template <typename Scalar>
void point_jacobian(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int body,
                    const Vector3<Scalar>& p_W, Eigen::Ref<Matrix3X<std::type_identity_t<Scalar>>> J_out) {
  internal::check_data(model, data);
  CIMPC_CHECK_AS(DimensionError, body >= 0 && body < model.nbodies, "point_jacobian: body index " << body);
  CIMPC_CHECK_SIZE(J_out.cols(), model.nv, "J_out (columns)");
  J_out.setZero();
  for (int b = body; b > 0; b = model.parent[b]) {
    const int iv = model.idx_v[b], nvj = model.nv_joint[b];
    if (model.joint_type[b] == JointType::kFree) {
      // v_p = v_WB + w x (p - p_WB)
      J_out.template block<3, 3>(0, iv) = -skew<Scalar>(Vector3<Scalar>(p_W - data.X_WB[b].p));
      J_out.template block<3, 3>(0, iv + 3).setIdentity();
      continue;
    }
    for (int c = iv; c < iv + nvj; ++c) {
      const Vector3<Scalar> w = data.J.template block<3, 1>(0, c);
      J_out.col(c) = data.J.template block<3, 1>(3, c) + w.cross(p_W);
    }
  }
}

template <typename Scalar>
Vector6<Scalar> frame_velocity(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data,
                               int frame_id, ReferenceFrame reference) {
  internal::check_data(model, data);
  CIMPC_CHECK_AS(DimensionError, frame_id >= 0 && frame_id < static_cast<int>(model.frames.size()),
              "frame_velocity: frame index " << frame_id << " out of range");
  const auto& frame = model.frames[frame_id];
  Vector6<Scalar> V = data.V[frame.body];
  if (reference == ReferenceFrame::kWorld) return V;
  const TransformTpl<Scalar> X_WF = data.X_WB[frame.body] * frame.X_BF;
  V.template tail<3>() += V.template head<3>().cross(X_WF.p);
  if (reference == ReferenceFrame::kLocal) {
    V.template head<3>() = (X_WF.R.transpose() * V.template head<3>()).eval();
    V.template tail<3>() = (X_WF.R.transpose() * V.template tail<3>()).eval();
  }
  return V;
}

template <typename Scalar>
Vector6<Scalar> frame_classical_acceleration(const ModelTpl<Scalar>& model,
                                             const DataTpl<Scalar>& data, int frame_id,
                                             ReferenceFrame reference) {
  internal::check_data(model, data);
  CIMPC_CHECK_AS(DimensionError, frame_id >= 0 && frame_id < static_cast<int>(model.frames.size()),
              "frame_classical_acceleration: frame index " << frame_id << " out of range");
  CIMPC_CHECK_AS(ConfigError, reference != ReferenceFrame::kWorld,
              "frame_classical_acceleration: use kLocal or kLocalWorldAligned");
  const auto& frame = model.frames[frame_id];
  const Vector6<Scalar>& V = data.V[frame.body];
  const Vector6<Scalar>& A = data.A[frame.body];
  const TransformTpl<Scalar> X_WF = data.X_WB[frame.body] * frame.X_BF;
  const Vector3<Scalar> w = V.template head<3>();
  const Vector3<Scalar> v_F = V.template tail<3>() + w.cross(X_WF.p);
  // classical = spatial at the point + w x v_point
  Vector6<Scalar> out;
  out.template head<3>() = A.template head<3>();
  out.template tail<3>() =
      A.template tail<3>() + A.template head<3>().cross(X_WF.p) + w.cross(v_F);
  if (reference == ReferenceFrame::kLocal) {
    out.template head<3>() = (X_WF.R.transpose() * out.template head<3>()).eval();
    out.template tail<3>() = (X_WF.R.transpose() * out.template tail<3>()).eval();
  }
  return out;
}

}  // namespace cimpc
