#pragma once

#include "cimpc/algorithm/kinematics.hpp"

namespace cimpc {
namespace internal {

template <typename Scalar>
void forward_pass(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data, ConstRefVectorX<Scalar> q,
                  const VectorX<Scalar>* v_int, const VectorX<Scalar>* a_int,
                  const Vector6<Scalar>& a0) {
  data.X_WB[0] = TransformTpl<Scalar>();
  data.V[0].setZero();
  data.A[0] = a0;
  for (int b = 1; b < model.nbodies; ++b) {
    const int p = model.parent[b], iq = model.idx_q[b], iv = model.idx_v[b];
    const JointType type = model.joint_type[b];
    // placement: parent * tree offset * joint motion
    const TransformTpl<Scalar> X_PB =
        model.X_PJ[b] * joint_transform<Scalar>(type, model.axis[b], q.segment(iq, model.nq_joint[b]));
    data.X_WB[b] = data.X_WB[p] * X_PB;
    const Matrix3<Scalar>& R = data.X_WB[b].R;
    const Vector3<Scalar>& pos = data.X_WB[b].p;
    // world motion subspace S_W = Ad(X_WB) S (the axis is fixed in the body frame)
    switch (type) {
      case JointType::kRevolute: {
        const Vector3<Scalar> w = R * model.axis[b];
        data.J.template block<3, 1>(0, iv) = w;
        data.J.template block<3, 1>(3, iv) = pos.cross(w);
        break;
      }
      case JointType::kPrismatic:
        data.J.template block<3, 1>(0, iv).setZero();
        data.J.template block<3, 1>(3, iv) = R * model.axis[b];
        break;
      case JointType::kFree:
        data.J.template block<6, 6>(0, iv) = data.X_WB[b].motion_matrix();
        break;
      case JointType::kFixed:
        break;
    }
    if (v_int == nullptr) continue;
    // fixed-size products: one column for 1-dof joints, six for the free joint
    const bool free_joint = type == JointType::kFree;
    const Vector6<Scalar> Sv = free_joint
                                   ? Vector6<Scalar>(data.J.template middleCols<6>(iv) *
                                                     v_int->template segment<6>(iv))
                                   : Vector6<Scalar>(data.J.col(iv) * (*v_int)[iv]);
    data.V[b] = data.V[p] + Sv;
    if (a_int == nullptr) continue;
    data.A[b] = data.A[p] + motion_cross<Scalar>(data.V[b], Sv);
    if (free_joint)
      data.A[b].noalias() += data.J.template middleCols<6>(iv) * a_int->template segment<6>(iv);
    else
      data.A[b] += data.J.col(iv) * (*a_int)[iv];
  }
}

}  // namespace internal

template <typename Scalar>
void forward_kinematics(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                        ConstRefVectorX<Scalar> q) {
  internal::check_data(model, data);
  check_configuration(model, q);
  internal::forward_pass<Scalar>(model, data, q, nullptr, nullptr, Vector6<Scalar>::Zero());
}

template <typename Scalar>
void forward_kinematics(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                        ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v) {
  internal::check_data(model, data);
  check_configuration(model, q);
  check_vector<Scalar>(v, model.nv, "v");
  const Matrix3<Scalar> R = internal::base_rotation(model, q);
  internal::velocity_to_internal<Scalar>(model, R, v, data.v_int);
  internal::forward_pass<Scalar>(model, data, q, &data.v_int, nullptr, Vector6<Scalar>::Zero());
}

template <typename Scalar>
void forward_kinematics(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                        ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                        ConstRefVectorX<Scalar> a) {
  internal::check_data(model, data);
  check_configuration(model, q);
  check_vector<Scalar>(v, model.nv, "v");
  check_vector<Scalar>(a, model.nv, "a");
  const Matrix3<Scalar> R = internal::base_rotation(model, q);
  internal::velocity_to_internal<Scalar>(model, R, v, data.v_int);
  internal::acceleration_to_internal<Scalar>(model, R, data.v_int, a, data.a_int);
  internal::forward_pass<Scalar>(model, data, q, &data.v_int, &data.a_int,
                                 Vector6<Scalar>::Zero());
}

namespace internal {

// X_WF = X_WB X_BF of frame f, unchecked
template <typename Scalar>
TransformTpl<Scalar> frame_placement_unchecked(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data,
                                               std::size_t f) {
  return data.X_WB[static_cast<std::size_t>(model.frames[f].body)] * model.frames[f].X_BF;
}

}  // namespace internal

template <typename Scalar>
TransformTpl<Scalar> frame_placement(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int frame_id) {
  internal::check_data(model, data);
  CIMPC_CHECK_AS(DimensionError, frame_id >= 0 && frame_id < static_cast<int>(model.frames.size()),
                 "frame_placement: frame index " << frame_id << " out of range [0, " << model.frames.size() << ")");
  return internal::frame_placement_unchecked(model, data, static_cast<std::size_t>(frame_id));
}

template <typename Scalar>
void update_frame_placements(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data) {
  internal::check_data(model, data);
  for (std::size_t f = 0; f < model.frames.size(); ++f) data.X_WF[f] = internal::frame_placement_unchecked(model, data, f);
}

}  // namespace cimpc
