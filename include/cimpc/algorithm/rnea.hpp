#pragma once

#include <vector>

#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/core/types.hpp"
#include "cimpc/multibody/data.hpp"
#include "cimpc/multibody/model.hpp"

namespace cimpc {

/// Recursive Newton-Euler inverse dynamics (Featherstone, RBDA ch. 5, world-frame form):
///   tau = M(q) a + C(q, v) v + g(q) - sum_b J_b(q)^T f_ext_b.
/// Rigid-body terms only: joint damping and contact belong to the caller.
/// @param q configuration, size model.nq, unit base quaternion
/// @param v generalized velocity, size model.nv
/// @param a generalized acceleration, size model.nv
/// @return data.tau (size model.nv); also fills data.X_WB, data.V, data.A (offset by -g), data.F
template <typename Scalar>
const VectorX<Scalar>& rnea(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                            ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                            ConstRefVectorX<Scalar> a);

/// RNEA with external forces.
/// @param f_ext_W one spatial force per body (size model.nbodies, entry 0 ignored), expressed
///        in the world frame about the world origin: [p x f + n; f] (see point_force()).
template <typename Scalar>
const VectorX<Scalar>& rnea(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                            ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                            ConstRefVectorX<Scalar> a,
                            const std::vector<Vector6<Scalar>>& f_ext_W);

/// Generalized gravity g(q) = rnea(q, 0, 0).
/// @return data.g (size model.nv)
template <typename Scalar>
const VectorX<Scalar>& generalized_gravity(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                           ConstRefVectorX<Scalar> q);

/// Nonlinear effects C(q, v) v + g(q) = rnea(q, v, 0).
/// @return data.nle (size model.nv)
template <typename Scalar>
const VectorX<Scalar>& nonlinear_effects(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                                         ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v);

/// Spatial force about the world origin of a force f_W applied at the world point p_W.
template <typename Scalar>
Vector6<Scalar> point_force(const Vector3<Scalar>& p_W, const Vector3<Scalar>& f_W) {
  Vector6<Scalar> F;
  F << p_W.cross(f_W), f_W;
  return F;
}

namespace internal {
/// World spatial inertia of body b from its placement.
template <typename Scalar>
Matrix6<Scalar> world_inertia(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int b) {
  return model.inertia[b].transformed(data.X_WB[b]).matrix();
}

template <typename Scalar>
Vector6<Scalar> gravity_offset(const ModelTpl<Scalar>& model) {
  Vector6<Scalar> a0;
  a0 << Vector3<Scalar>::Zero(), -model.gravity;
  return a0;
}
}  // namespace internal

}  // namespace cimpc

#include "cimpc/algorithm/rnea.hxx"
