#pragma once

#include "cimpc/algorithm/rnea_derivatives.hpp"
#include "cimpc/spatial/skew.hpp"

namespace cimpc {

template <typename Scalar>
void compute_rnea_derivatives(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                              ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                              ConstRefVectorX<Scalar> a) {
  using internal::world_inertia;
  internal::check_data(model, data);
  check_configuration(model, q);
  check_vector<Scalar>(v, model.nv, "v");
  check_vector<Scalar>(a, model.nv, "a");
  const Matrix3<Scalar> R = internal::base_rotation(model, q);
  internal::velocity_to_internal<Scalar>(model, R, v, data.v_int);
  internal::acceleration_to_internal<Scalar>(model, R, data.v_int, a, data.a_int);
  internal::forward_pass<Scalar>(model, data, q, &data.v_int, &data.a_int,
                                 internal::gravity_offset(model));
  // entries of bodies on different branches stay zero
  data.dtau_dq.setZero();
  data.dtau_dv.setZero();
  data.M_int.setZero();

  // forward: per column k of joint b (S = S_W col, P = parent body)
  //   dV/dq = V_P x S,  dA/dq = A_P x S + V_P x (V_P x S),  dA/dv = V_B x S + V_P x S;
  // per body: F = I A + V x* I V and the variation doY = V x* I - I V x + (I V) x*-matrix
  for (int b = 1; b < model.nbodies; ++b) {
    const int p = model.parent[b], iv = model.idx_v[b], nvj = model.nv_joint[b];
    for (int k = iv; k < iv + nvj; ++k) {
      const Vector6<Scalar> S = data.J.col(k);
      data.dVdq.col(k) = motion_cross<Scalar>(data.V[p], S);
      data.dAdq.col(k) = motion_cross<Scalar>(data.A[p], S) +
                         motion_cross<Scalar>(data.V[p], Vector6<Scalar>(data.dVdq.col(k)));
      data.dAdv.col(k) = motion_cross<Scalar>(data.V[b], S) + data.dVdq.col(k);
    }
    data.I_W[b] = world_inertia(model, data, b);
    data.h[b].noalias() = data.I_W[b] * data.V[b];
    data.F[b].noalias() = data.I_W[b] * data.A[b];
    data.F[b] += force_cross<Scalar>(data.V[b], data.h[b]);
    data.Ycrb[b] = data.I_W[b];
    const Matrix6<Scalar> crm_V = motion_cross_matrix<Scalar>(data.V[b]);
    data.doYcrb[b].noalias() = -crm_V.transpose() * data.I_W[b];
    data.doYcrb[b].noalias() -= data.I_W[b] * crm_V;
    data.doYcrb[b] += force_cross_matrix_of_force<Scalar>(data.h[b]);
  }

  // backward, with subtree composites complete at b:
  //   rows b, cols j ancestor-or-self:  S_b^T (Yc_b dA/dq_j + dYc_b dV/dq_j)
  //                                     S_b^T (Yc_b dA/dv_j + dYc_b S_j),   M: S_b^T Yc_b S_j
  //   rows i strict ancestor, cols b:   S_i^T (Yc_b dA/dq_b + dYc_b dV/dq_b + S_b x* F_b)
  //                                     S_i^T (Yc_b dA/dv_b + dYc_b S_b),   M: S_i^T Yc_b S_b
  for (int b = model.nbodies - 1; b > 0; --b) {
    const int iv = model.idx_v[b], nvb = model.nv_joint[b], p = model.parent[b];
    data.tau_int.segment(iv, nvb).noalias() = data.J.middleCols(iv, nvb).transpose() * data.F[b];
    for (int k = iv; k < iv + nvb; ++k) {
      const Vector6<Scalar> S = data.J.col(k);
      const Vector6<Scalar> YS = data.Ycrb[b] * S;                    // Yc_b S_k
      const Vector6<Scalar> dYtS = data.doYcrb[b].transpose() * S;    // dYc_b^T S_k
      for (int j = b; j > 0; j = model.parent[j]) {
        const int jv = model.idx_v[j], nvj = model.nv_joint[j];
        for (int c = jv; c < jv + nvj; ++c) {
          data.dtau_dq(k, c) = YS.dot(data.dAdq.col(c)) + dYtS.dot(data.dVdq.col(c));
          data.dtau_dv(k, c) = YS.dot(data.dAdv.col(c)) + dYtS.dot(data.J.col(c));
          data.M_int(k, c) = YS.dot(data.J.col(c));
        }
      }
      if (p == 0) continue;
      Vector6<Scalar> G = data.Ycrb[b] * data.dAdq.col(k);
      G.noalias() += data.doYcrb[b] * data.dVdq.col(k);
      G += force_cross<Scalar>(S, data.F[b]);
      Vector6<Scalar> Hv = data.Ycrb[b] * data.dAdv.col(k);
      Hv.noalias() += data.doYcrb[b] * S;
      for (int i = p; i > 0; i = model.parent[i]) {
        const int ivi = model.idx_v[i], nvi = model.nv_joint[i];
        for (int r = ivi; r < ivi + nvi; ++r) {
          data.dtau_dq(r, k) = data.J.col(r).dot(G);
          data.dtau_dv(r, k) = data.J.col(r).dot(Hv);
          data.M_int(r, k) = data.J.col(r).dot(YS);
        }
      }
    }
    if (p > 0) {
      data.Ycrb[p] += data.Ycrb[b];
      data.doYcrb[p] += data.doYcrb[b];
      data.F[p] += data.F[b];
    }
  }
  data.tau = data.tau_int;
  internal::force_from_internal<Scalar>(model, R, data.tau);
  data.M = data.M_int;
  if (model.has_floating_base()) {
    // chain rule to the public layout (docs/dynamics.md): tau = T tau_int(q, T^T v,
    // T^T a + c(T^T v)) with T = blkdiag(R, R, 1) and a base rotation R' = R exp(phi):
    //   d tau/d phi gets  dtau/dv_int [v_int]x + M_int [a_int]x - [tau_int]x  (3 columns),
    //   d tau/dv gets  M_int dc/dv_int with c_lin = -w_B x v_B.
    const Vector3<Scalar> w_B = data.v_int.template head<3>();
    const Vector3<Scalar> v_B = data.v_int.template segment<3>(3);
    const Matrix3<Scalar> Wx = skew<Scalar>(w_B), Vx = skew<Scalar>(v_B);
    const Matrix3<Scalar> Alpha_x = skew<Scalar>(Vector3<Scalar>(data.a_int.template head<3>()));
    const Matrix3<Scalar> Alin_x = skew<Scalar>(Vector3<Scalar>(data.a_int.template segment<3>(3)));
    for (int r = 0; r < model.nv; ++r) {
      const Eigen::Matrix<Scalar, 1, 3> dv_w = data.dtau_dv.template block<1, 3>(r, 0);
      const Eigen::Matrix<Scalar, 1, 3> dv_v = data.dtau_dv.template block<1, 3>(r, 3);
      const Eigen::Matrix<Scalar, 1, 3> M_w = data.M_int.template block<1, 3>(r, 0);
      const Eigen::Matrix<Scalar, 1, 3> M_v = data.M_int.template block<1, 3>(r, 3);
      data.dtau_dq.template block<1, 3>(r, 0) += dv_w * Wx + dv_v * Vx + M_w * Alpha_x + M_v * Alin_x;
      data.dtau_dv.template block<1, 3>(r, 0) += M_v * Vx;
      data.dtau_dv.template block<1, 3>(r, 3) -= M_v * Wx;
    }
    data.dtau_dq.template block<3, 3>(0, 0) -=
        skew<Scalar>(Vector3<Scalar>(data.tau_int.template head<3>()));
    data.dtau_dq.template block<3, 3>(3, 0) -=
        skew<Scalar>(Vector3<Scalar>(data.tau_int.template segment<3>(3)));
    internal::rotate_base_rows(model, R, data.dtau_dq);
    internal::rotate_base_cols(model, R, data.dtau_dq);
    internal::rotate_base_rows(model, R, data.dtau_dv);
    internal::rotate_base_cols(model, R, data.dtau_dv);
    internal::rotate_base_rows(model, R, data.M);
    internal::rotate_base_cols(model, R, data.M);
  }
}

}  // namespace cimpc
