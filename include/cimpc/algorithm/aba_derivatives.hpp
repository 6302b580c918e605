#pragma once

#include "cimpc/algorithm/aba.hpp"
#include "cimpc/algorithm/rnea_derivatives.hpp"

namespace cimpc {

/// Partial derivatives of forward dynamics a = FD(q, v, tau) (no external forces), from the
/// identity ID(q, v, FD(q, v, tau)) = tau (Carpentier & Mansard, RSS 2018, §IV):
///   da/dq = -M^-1 dtau/dq,  da/dv = -M^-1 dtau/dv,  da/dtau = M^-1,
/// with the RNEA derivatives evaluated at a = FD(q, v, tau).
/// Fills data.ddq (= FD), data.ddq_dq, data.ddq_dv, data.ddq_dtau (= data.Minv).
template <typename Scalar>
void compute_aba_derivatives(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                             ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                             ConstRefVectorX<Scalar> tau) {
  aba(model, data, q, v, tau);
  compute_rnea_derivatives(model, data, q, v, data.ddq);  // reads ddq, never writes it
  data.M_llt.compute(data.M);
  CIMPC_CHECK_AS(NumericalError, data.M_llt.info() == Eigen::Success,
              "compute_aba_derivatives: mass matrix is not positive definite");
  data.Minv.setIdentity();
  data.M_llt.solveInPlace(data.Minv);
  data.ddq_dtau = data.Minv;
  data.ddq_dq.noalias() = -data.Minv * data.dtau_dq;
  data.ddq_dv.noalias() = -data.Minv * data.dtau_dv;
}

}  // namespace cimpc
