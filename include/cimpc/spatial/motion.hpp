#pragma once

#include "cimpc/core/types.hpp"

namespace cimpc {

/// Spatial motion cross product V x M (Featherstone's crm): for V = [w; v], M = [wm; vm],
/// V x M = [w x wm; w x vm + v x wm]. Storage is angular first.
template <typename Scalar, typename DerivedV, typename DerivedM>
Vector6<Scalar> motion_cross(const Eigen::MatrixBase<DerivedV>& V,
                             const Eigen::MatrixBase<DerivedM>& M) {
  const Vector3<Scalar> w = V.template head<3>(), v = V.template tail<3>();
  const Vector3<Scalar> wm = M.template head<3>(), vm = M.template tail<3>();
  Vector6<Scalar> out;
  out.template head<3>() = w.cross(wm);
  out.template tail<3>() = w.cross(vm) + v.cross(wm);
  return out;
}

/// Spatial force cross product V x* F (Featherstone's crf): for V = [w; v], F = [n; f],
/// V x* F = [w x n + v x f; w x f].
template <typename Scalar, typename DerivedV, typename DerivedF>
Vector6<Scalar> force_cross(const Eigen::MatrixBase<DerivedV>& V,
                            const Eigen::MatrixBase<DerivedF>& F) {
  const Vector3<Scalar> w = V.template head<3>(), v = V.template tail<3>();
  const Vector3<Scalar> n = F.template head<3>(), f = F.template tail<3>();
  Vector6<Scalar> out;
  out.template head<3>() = w.cross(n) + v.cross(f);
  out.template tail<3>() = w.cross(f);
  return out;
}

/// Matrix of the map M -> V x M.
template <typename Scalar>
Matrix6<Scalar> motion_cross_matrix(const Vector6<Scalar>& V) {
  Matrix6<Scalar> X = Matrix6<Scalar>::Zero();
  const Vector3<Scalar> w = V.template head<3>(), v = V.template tail<3>();
  Matrix3<Scalar> W, Vx;
  W << Scalar(0), -w.z(), w.y(), w.z(), Scalar(0), -w.x(), -w.y(), w.x(), Scalar(0);
  Vx << Scalar(0), -v.z(), v.y(), v.z(), Scalar(0), -v.x(), -v.y(), v.x(), Scalar(0);
  X.template topLeftCorner<3, 3>() = W;
  X.template bottomLeftCorner<3, 3>() = Vx;
  X.template bottomRightCorner<3, 3>() = W;
  return X;
}

/// Matrix of the map V -> V x* F for a fixed force F (the "force cross matrix" of F):
/// V x* F = -[ [n]x [f]x ; [f]x 0 ] V.
template <typename Scalar>
Matrix6<Scalar> force_cross_matrix_of_force(const Vector6<Scalar>& F) {
  Matrix6<Scalar> X = Matrix6<Scalar>::Zero();
  const Vector3<Scalar> n = F.template head<3>(), f = F.template tail<3>();
  Matrix3<Scalar> Nx, Fx;
  Nx << Scalar(0), -n.z(), n.y(), n.z(), Scalar(0), -n.x(), -n.y(), n.x(), Scalar(0);
  Fx << Scalar(0), -f.z(), f.y(), f.z(), Scalar(0), -f.x(), -f.y(), f.x(), Scalar(0);
  X.template topLeftCorner<3, 3>() = -Nx;
  X.template topRightCorner<3, 3>() = -Fx;
  X.template bottomLeftCorner<3, 3>() = -Fx;
  return X;
}

}  // namespace cimpc
