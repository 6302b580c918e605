#pragma once

#include <vector>

#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/algorithm/rnea.hpp"

namespace cimpc {

/// Articulated body algorithm (Featherstone, RBDA ch. 7, world-frame form): forward dynamics
///   a = M(q)^{-1} (tau - C(q, v) v - g(q) + sum_b J_b^T f_ext_b).
/// @param q configuration, size model.nq, unit base quaternion
/// @param v generalized velocity, size model.nv
/// @param tau generalized force, size model.nv
/// @return data.ddq (size model.nv, public layout)
template <typename Scalar>
const VectorX<Scalar>& aba(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                           ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                           ConstRefVectorX<Scalar> tau);

/// ABA with external forces, one per body, in world about the world origin (as in rnea).
template <typename Scalar>
const VectorX<Scalar>& aba(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                           ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                           ConstRefVectorX<Scalar> tau,
                           const std::vector<Vector6<Scalar>>& f_ext_W);

}  // namespace cimpc

#include "cimpc/algorithm/aba.hxx"
