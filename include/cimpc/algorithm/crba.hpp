#pragma once

#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/algorithm/rnea.hpp"

namespace cimpc {

/// Composite rigid body algorithm (Featherstone, RBDA ch. 6, world-frame form):
///   M_ij = S_i^T Ic_j S_j for i an ancestor of j, Ic_j the composite inertia of subtree j.
/// @param q configuration, size model.nq, unit base quaternion
/// @return data.M (nv x nv, symmetric, both triangles filled, public layout); also fills
///         data.M_int, data.Ycrb, data.X_WB, data.J
template <typename Scalar>
const MatrixX<Scalar>& crba(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                            ConstRefVectorX<Scalar> q);

}  // namespace cimpc

#include "cimpc/algorithm/crba.hxx"
