#pragma once

#include "cimpc/algorithm/rnea.hpp"

namespace cimpc {
namespace internal {

// backward pass shared by every RNEA variant: F_B = I A + V x* I V - f_ext; tau = S^T F
template <typename Scalar>
void rnea_body_forces_and_backward(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                   const std::vector<Vector6<Scalar>>* f_ext_W) {
  for (int b = 1; b < model.nbodies; ++b) {
    // the compact world inertia (m, c, I_c) applied directly: cheaper than the 6x6 matrix
    const InertiaTpl<Scalar> I_W = model.inertia[b].transformed(data.X_WB[b]);
    data.h[b] = I_W * data.V[b];
    data.F[b] = I_W * data.A[b];
    data.F[b] += force_cross<Scalar>(data.V[b], data.h[b]);
    if (f_ext_W != nullptr) data.F[b] -= (*f_ext_W)[b];
  }
  for (int b = model.nbodies - 1; b > 0; --b) {
    const int iv = model.idx_v[b];
    if (model.nv_joint[b] == 6)
      data.tau_int.template segment<6>(iv).noalias() =
          data.J.template middleCols<6>(iv).transpose() * data.F[b];
    else
      data.tau_int[iv] = data.J.col(iv).dot(data.F[b]);
    if (model.parent[b] > 0) data.F[model.parent[b]] += data.F[b];
  }
}

template <typename Scalar>
const VectorX<Scalar>& rnea_impl(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                 ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                                 ConstRefVectorX<Scalar> a,
                                 const std::vector<Vector6<Scalar>>* f_ext_W, VectorX<Scalar>& out) {
  check_data(model, data);
  check_configuration(model, q);
  check_vector<Scalar>(v, model.nv, "v");
  check_vector<Scalar>(a, model.nv, "a");
  const Matrix3<Scalar> R = base_rotation(model, q);
  velocity_to_internal<Scalar>(model, R, v, data.v_int);
  acceleration_to_internal<Scalar>(model, R, data.v_int, a, data.a_int);
  forward_pass<Scalar>(model, data, q, &data.v_int, &data.a_int, gravity_offset(model));
  rnea_body_forces_and_backward(model, data, f_ext_W);
  out = data.tau_int;
  force_from_internal<Scalar>(model, R, out);
  return out;
}

}  // namespace internal

template <typename Scalar>
const VectorX<Scalar>& rnea(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                            ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                            ConstRefVectorX<Scalar> a) {
  return internal::rnea_impl<Scalar>(model, data, q, v, a, nullptr, data.tau);
}

template <typename Scalar>
const VectorX<Scalar>& rnea(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                            ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                            ConstRefVectorX<Scalar> a,
                            const std::vector<Vector6<Scalar>>& f_ext_W) {
  CIMPC_CHECK_SIZE(f_ext_W.size(), model.nbodies, "f_ext_W");
  for (const auto& f : f_ext_W)
    if (!cimpc::all_finite(f)) throw NumericalError("'f_ext_W' contains NaN or infinite entries");
  return internal::rnea_impl<Scalar>(model, data, q, v, a, &f_ext_W, data.tau);
}

template <typename Scalar>
const VectorX<Scalar>& generalized_gravity(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                           ConstRefVectorX<Scalar> q) {
  data.u.setZero();  // zero velocity and acceleration, without allocating
  return internal::rnea_impl<Scalar>(model, data, q, data.u, data.u, nullptr, data.g);
}

template <typename Scalar>
const VectorX<Scalar>& nonlinear_effects(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                         ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v) {
  data.u.setZero();
  return internal::rnea_impl<Scalar>(model, data, q, v, data.u, nullptr, data.nle);
}

}  // namespace cimpc
