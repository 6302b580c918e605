#pragma once

#include "cimpc/algorithm/aba.hpp"

namespace cimpc {
namespace internal {

template <typename Scalar>
const VectorX<Scalar>& aba_impl(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                                ConstRefVectorX<Scalar> tau,
                                const std::vector<Vector6<Scalar>>* f_ext_W) {
  check_data(model, data);
  check_configuration(model, q);
  check_vector<Scalar>(v, model.nv, "v");
  check_vector<Scalar>(tau, model.nv, "tau");
  const Matrix3<Scalar> R = base_rotation(model, q);
  velocity_to_internal<Scalar>(model, R, v, data.v_int);
  data.tau_int = tau;
  force_to_internal<Scalar>(model, R, data.tau_int);
  forward_pass<Scalar>(model, data, q, &data.v_int, nullptr, Vector6<Scalar>::Zero());

  // pass 1: velocity-product accelerations c_B = V_B x (S v_B) (kept in data.A), bias forces
  for (int b = 1; b < model.nbodies; ++b) {
    const int iv = model.idx_v[b], nvj = model.nv_joint[b];
    const Vector6<Scalar> Sv = data.J.middleCols(iv, nvj) * data.v_int.segment(iv, nvj);
    data.A[b] = motion_cross<Scalar>(data.V[b], Sv);
    data.I_W[b] = world_inertia(model, data, b);
    data.Ia[b] = data.I_W[b];
    data.h[b].noalias() = data.I_W[b] * data.V[b];
    data.pA[b] = force_cross<Scalar>(data.V[b], data.h[b]);
    if (f_ext_W != nullptr) data.pA[b] -= (*f_ext_W)[b];
  }
  // pass 2: articulated inertias, all in world so no transforms between bodies
  //   U = Ia S, D = S^T U, u = tau - S^T pA,
  //   Ia_P += Ia - U D^-1 U^T,  pA_P += pA + Ia^a c + U D^-1 u
  for (int b = model.nbodies - 1; b > 0; --b) {
    const int iv = model.idx_v[b], nvj = model.nv_joint[b], p = model.parent[b];
    auto S = data.J.middleCols(iv, nvj);
    auto U = data.U.middleCols(iv, nvj);
    U.noalias() = data.Ia[b] * S;
    data.u.segment(iv, nvj) = data.tau_int.segment(iv, nvj);
    data.u.segment(iv, nvj).noalias() -= S.transpose() * data.pA[b];
    if (nvj == 6) {
      // free joint, always a child of the world: nothing to propagate
      const Matrix6<Scalar> D =
          data.J.template middleCols<6>(iv).transpose() * data.U.template middleCols<6>(iv);
      data.D_inv[b] = D.llt().solve(Matrix6<Scalar>::Identity());
      continue;
    }
    // one-dof joint: the updates are rank one
    const Vector6<Scalar> U_b = U.col(0);
    const Scalar D_inv = Scalar(1) / S.col(0).dot(U_b);
    data.D_inv[b](0, 0) = D_inv;
    if (p == 0) continue;
    Matrix6<Scalar> Ia_a = data.Ia[b];
    Ia_a.noalias() -= (D_inv * U_b) * U_b.transpose();
    Vector6<Scalar> pa = data.pA[b];
    pa.noalias() += Ia_a * data.A[b];
    pa += (D_inv * data.u[iv]) * U_b;
    data.Ia[p] += Ia_a;
    data.pA[p] += pa;
  }
  // pass 3: accelerations from the root, a_world = -g
  data.A[0] = gravity_offset(model);
  for (int b = 1; b < model.nbodies; ++b) {
    const int iv = model.idx_v[b], nvj = model.nv_joint[b], p = model.parent[b];
    const Vector6<Scalar> a_prime = data.A[p] + data.A[b];
    if (nvj == 6) {
      const Vector6<Scalar> rhs =
          data.u.template segment<6>(iv) - data.U.template middleCols<6>(iv).transpose() * a_prime;
      data.a_int.template segment<6>(iv).noalias() = data.D_inv[b] * rhs;
      data.A[b] = a_prime;
      data.A[b].noalias() += data.J.template middleCols<6>(iv) * data.a_int.template segment<6>(iv);
    } else {
      data.a_int[iv] = data.D_inv[b](0, 0) * (data.u[iv] - data.U.col(iv).dot(a_prime));
      data.A[b] = a_prime + data.J.col(iv) * data.a_int[iv];
    }
  }
  acceleration_from_internal<Scalar>(model, R, data.v_int, data.a_int, data.ddq);
  return data.ddq;
}

}  // namespace internal

template <typename Scalar>
const VectorX<Scalar>& aba(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                           ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                           ConstRefVectorX<Scalar> tau) {
  return internal::aba_impl<Scalar>(model, data, q, v, tau, nullptr);
}

template <typename Scalar>
const VectorX<Scalar>& aba(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                           ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                           ConstRefVectorX<Scalar> tau,
                           const std::vector<Vector6<Scalar>>& f_ext_W) {
  CIMPC_CHECK_SIZE(f_ext_W.size(), model.nbodies, "f_ext_W");
  return internal::aba_impl<Scalar>(model, data, q, v, tau, &f_ext_W);
}

}  // namespace cimpc
