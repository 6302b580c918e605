#pragma once

#include "cimpc/algorithm/kinematics.hpp"

namespace cimpc {

/// Frame in which a Jacobian or a frame velocity is expressed.
///  kWorld: spatial quantity about the world origin, world axes (Featherstone's spatial form);
///  kLocal: about the frame origin, frame axes;
///  kLocalWorldAligned: about the frame origin, world axes (the usual "point" Jacobian).
enum class ReferenceFrame { kWorld, kLocal, kLocalWorldAligned };

/// 6 x nv Jacobian of a frame, J v = [w; v] in the chosen reference frame, public layout.
/// Needs forward_kinematics(model, data, q) first (uses data.X_WB and data.J).
/// @param J_out 6 x nv output; columns of unrelated joints are zero
template <typename Scalar>
void frame_jacobian(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int frame_id,
                    ReferenceFrame reference, Eigen::Ref<Matrix6X<std::type_identity_t<Scalar>>> J_out);

/// 3 x nv translational Jacobian of a point fixed on a body, given its world position p_W:
///   v_p = J_out v (world axes). Needs forward_kinematics(model, data, q) first.
template <typename Scalar>
void point_jacobian(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data, int body,
                    const Vector3<Scalar>& p_W, Eigen::Ref<Matrix3X<std::type_identity_t<Scalar>>> J_out);

/// Spatial velocity of a frame [w; v] in the chosen reference (forward_kinematics(q, v) first).
template <typename Scalar>
Vector6<Scalar> frame_velocity(const ModelTpl<Scalar>& model, const DataTpl<Scalar>& data,
                               int frame_id, ReferenceFrame reference);

/// Classical acceleration of a frame [dw/dt; d^2 p/dt^2] in world axes (kLocalWorldAligned) or
/// frame axes (kLocal); after forward_kinematics(q, v, 0) this is Jdot v.
template <typename Scalar>
Vector6<Scalar> frame_classical_acceleration(const ModelTpl<Scalar>& model,
                                             const DataTpl<Scalar>& data, int frame_id,
                                             ReferenceFrame reference);

}  // namespace cimpc

#include "cimpc/algorithm/jacobian.hxx"
