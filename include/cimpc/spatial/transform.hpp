#pragma once

#include "cimpc/core/types.hpp"
#include "cimpc/spatial/skew.hpp"

namespace cimpc {

/// Rigid transform X_AB = (R_AB, p_AoBo_A): the pose of frame B in frame A.
/// Acts on points as p_A = R p_B + p. Spatial vectors are stored angular first:
/// motions [w; v], forces [n; f], both at the frame origin.
template <typename Scalar>
struct TransformTpl {
  Matrix3<Scalar> R = Matrix3<Scalar>::Identity();
  Vector3<Scalar> p = Vector3<Scalar>::Zero();

  TransformTpl() = default;
  TransformTpl(const Matrix3<Scalar>& R_in, const Vector3<Scalar>& p_in) : R(R_in), p(p_in) {}

  static TransformTpl Identity() { return TransformTpl(); }

  /// X_AC = X_AB * X_BC.
  TransformTpl operator*(const TransformTpl& X_BC) const {
    return TransformTpl(R * X_BC.R, R * X_BC.p + p);
  }

  /// X_BA.
  TransformTpl inverse() const { return TransformTpl(R.transpose(), -(R.transpose() * p)); }

  /// Point of B expressed in A.
  Vector3<Scalar> act_point(const Vector3<Scalar>& p_B) const { return R * p_B + p; }

  /// Motion of B moved to A: w_A = R w, v_A = R v + p x (R w).
  Vector6<Scalar> act_motion(const Vector6<Scalar>& V_B) const {
    Vector6<Scalar> V_A;
    V_A.template head<3>().noalias() = R * V_B.template head<3>();
    V_A.template tail<3>().noalias() = R * V_B.template tail<3>();
    V_A.template tail<3>() += p.cross(V_A.template head<3>());
    return V_A;
  }

  /// Inverse motion map: w_B = R^T w, v_B = R^T (v - p x w).
  Vector6<Scalar> act_inv_motion(const Vector6<Scalar>& V_A) const {
    Vector6<Scalar> V_B;
    V_B.template head<3>().noalias() = R.transpose() * V_A.template head<3>();
    V_B.template tail<3>().noalias() =
        R.transpose() * (V_A.template tail<3>() - p.cross(V_A.template head<3>()));
    return V_B;
  }

  /// Force of B moved to A: f_A = R f, n_A = R n + p x (R f).
  Vector6<Scalar> act_force(const Vector6<Scalar>& F_B) const {
    Vector6<Scalar> F_A;
    F_A.template tail<3>().noalias() = R * F_B.template tail<3>();
    F_A.template head<3>().noalias() = R * F_B.template head<3>();
    F_A.template head<3>() += p.cross(F_A.template tail<3>());
    return F_A;
  }

  /// 6x6 motion transform Ad(X) = [R 0; [p]x R R].
  Matrix6<Scalar> motion_matrix() const {
    Matrix6<Scalar> X;
    X.template topLeftCorner<3, 3>() = R;
    X.template topRightCorner<3, 3>().setZero();
    X.template bottomLeftCorner<3, 3>() = skew<Scalar>(p) * R;
    X.template bottomRightCorner<3, 3>() = R;
    return X;
  }

  template <typename NewScalar>
  TransformTpl<NewScalar> cast() const {
    return TransformTpl<NewScalar>(R.template cast<NewScalar>(), p.template cast<NewScalar>());
  }
};

using Transform = TransformTpl<double>;

}  // namespace cimpc
