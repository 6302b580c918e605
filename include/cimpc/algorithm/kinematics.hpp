#pragma once

#include "cimpc/core/types.hpp"
#include "cimpc/multibody/configuration.hpp"
#include "cimpc/multibody/data.hpp"
#include "cimpc/multibody/model.hpp"
#include "cimpc/spatial/motion.hpp"

namespace cimpc {

/// Forward kinematics: world placements X_WB of every body and the world joint motion
/// subspaces (data.J, internal coordinates).
/// @param q configuration, size model.nq, unit base quaternion
template <typename Scalar>
void forward_kinematics(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                        ConstRefVectorX<Scalar> q);

/// Also the spatial velocities V (world frame, at the world origin).
/// @param v velocity, size model.nv (public layout)
template <typename Scalar>
void forward_kinematics(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                        ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v);

/// Also the spatial accelerations A (world frame, at the world origin, no gravity offset).
/// @param a acceleration, size model.nv (public layout)
template <typename Scalar>
void forward_kinematics(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data,
                        ConstRefVectorX<Scalar> q, ConstRefVectorX<Scalar> v,
                        ConstRefVectorX<Scalar> a);

/// World placement X_WF of one frame, X_WB X_BF, from data.X_WB (call forward_kinematics first).
/// @throws DimensionError if frame_id is not a frame of model
template <typename Scalar>
TransformTpl<Scalar> frame_placement(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int frame_id);

/// World placements of every frame, data.X_WF, from data.X_WB (call forward_kinematics first).
template <typename Scalar>
void update_frame_placements(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data);

namespace internal {

template <typename Scalar>
void check_data(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data) {
  CIMPC_CHECK_AS(DimensionError, data.nq == model.nq && data.nv == model.nv && data.nbodies == model.nbodies,
              "Data was built for another model (nq " << data.nq << ", nv " << data.nv
                                                      << ", bodies " << data.nbodies << ")");
}

/// One forward tree pass in world coordinates (Featherstone RBDA ch. 5, spatial form):
///   X_WB = X_WP X_PJ X_J(q),  S_W = Ad(X_WB) S,
///   V_B = V_P + S_W v_B,  A_B = A_P + S_W a_B + V_B x (S_W v_B),  A_world = a0.
/// v_int and a_int are internal coordinates; either may be null.
template <typename Scalar>
void forward_pass(const ModelTpl<Scalar>& model, DataTpl<Scalar>& data, ConstRefVectorX<Scalar> q,
                  const VectorX<Scalar>* v_int, const VectorX<Scalar>* a_int,
                  const Vector6<Scalar>& a0);

}  // namespace internal

}  // namespace cimpc

#include "cimpc/algorithm/kinematics.hxx"
