#pragma once

#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/algorithm/rnea.hpp"

namespace cimpc {

/// Analytical partial derivatives of inverse dynamics tau = ID(q, v, a) (no external forces),
/// after Carpentier & Mansard, "Analytical Derivatives of Rigid Body Dynamics Algorithms",
/// RSS 2018, in world-frame form; docs/dynamics.md derives the floating-base terms.
///   dtau/dq (nv x nv, q-derivative in the tangent space of integrate()),
///   dtau/dv (nv x nv), dtau/da = M (nv x nv).
/// @param q configuration, size model.nq, unit base quaternion
/// @param v generalized velocity, size model.nv
/// @param a generalized acceleration, size model.nv
/// Fills data.dtau_dq, data.dtau_dv, data.M (and data.tau = ID(q, v, a)).
template <typename Scalar>
void compute_rnea_derivatives(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                              ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                              ConstRefVectorX<Scalar> a);

}  // namespace cimpc

#include "cimpc/algorithm/rnea_derivatives.hxx"
