#pragma once

#include <cmath>

#include "cimpc/core/assert.hpp"
#include "cimpc/core/types.hpp"
#include "cimpc/spatial/skew.hpp"

namespace cimpc {

/// Storage convention: a quaternion inside q is four consecutive entries (w, x, y, z), scalar
/// first (Drake's order). Eigen keeps (x, y, z, w) in memory, so never map an Eigen quaternion
/// onto a segment of q: use these helpers.

/// Rotation matrix of the quaternion stored as (w, x, y, z); it need not be exactly unit
/// (the matrix is that of the normalized quaternion).
template <typename Scalar, typename Derived>
Matrix3<Scalar> rotation_from_wxyz(const Eigen::MatrixBase<Derived>& wxyz) {
  const Scalar w = wxyz[0], x = wxyz[1], y = wxyz[2], z = wxyz[3];
  const Scalar s = Scalar(2) / (w * w + x * x + y * y + z * z);
  Matrix3<Scalar> R;
  R << Scalar(1) - s * (y * y + z * z), s * (x * y - w * z), s * (x * z + w * y),
      s * (x * y + w * z), Scalar(1) - s * (x * x + z * z), s * (y * z - w * x),
      s * (x * z - w * y), s * (y * z + w * x), Scalar(1) - s * (x * x + y * y);
  return R;
}

/// Quaternion (w, x, y, z) of a rotation matrix, with w >= 0.
template <typename Scalar>
Vector4<Scalar> wxyz_from_rotation(const Matrix3<Scalar>& R) {
  Eigen::Quaternion<Scalar> quat(R);
  Vector4<Scalar> out(quat.w(), quat.x(), quat.y(), quat.z());
  if (out[0] < Scalar(0)) out = -out;
  return out;
}

/// Hamilton product a * b of quaternions stored (w, x, y, z).
template <typename Scalar>
Vector4<Scalar> quaternion_multiply(const Vector4<Scalar>& a, const Vector4<Scalar>& b) {
  return Vector4<Scalar>(a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
                         a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
                         a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
                         a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]);
}

/// Quaternion (w, x, y, z) of the rotation exp([theta]x), the SO(3) exponential map.
/// Uses the Taylor series near zero so that derivatives stay exact for autodiff scalars.
template <typename Scalar>
Vector4<Scalar> quaternion_exp(const Vector3<Scalar>& theta) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const Scalar angle2 = theta.squaredNorm();
  Scalar w, k;  // k = sin(|theta|/2) / |theta|
  if (angle2 < Scalar(1e-12)) {
    w = Scalar(1) - angle2 / Scalar(8);
    k = Scalar(0.5) - angle2 / Scalar(48);
  } else {
    const Scalar angle = sqrt(angle2);
    w = cos(angle / Scalar(2));
    k = sin(angle / Scalar(2)) / angle;
  }
  return Vector4<Scalar>(w, k * theta.x(), k * theta.y(), k * theta.z());
}

/// Rotation vector theta = log(R) of a unit quaternion (w, x, y, z), with |theta| <= pi.
template <typename Scalar>
Vector3<Scalar> quaternion_log(Vector4<Scalar> wxyz) {
  using std::atan2;
  using std::sqrt;
  if (wxyz[0] < Scalar(0)) wxyz = -wxyz;
  const Vector3<Scalar> xyz = wxyz.template tail<3>();
  const Scalar s2 = xyz.squaredNorm();
  if (s2 < Scalar(1e-12)) {
    // theta ~ 2 xyz / w (1 + s^2 / (3 w^2))
    const Scalar w = wxyz[0];
    return (Scalar(2) / w) * (Scalar(1) - s2 / (Scalar(3) * w * w)) * xyz;
  }
  const Scalar s = sqrt(s2);
  return (Scalar(2) * atan2(s, wxyz[0]) / s) * xyz;
}

/// Rotation matrix exp([theta]x) (Rodrigues).
template <typename Scalar>
Matrix3<Scalar> rotation_exp(const Vector3<Scalar>& theta) {
  return rotation_from_wxyz<Scalar>(quaternion_exp<Scalar>(theta));
}

/// Rotation about a unit axis by an angle.
template <typename Scalar>
Matrix3<Scalar> rotation_about_axis(const Vector3<Scalar>& axis, const Scalar& angle) {
  using std::cos;
  using std::sin;
  const Scalar c = cos(angle), s = sin(angle);
  const Matrix3<Scalar> K = skew<Scalar>(axis);
  return Matrix3<Scalar>::Identity() + s * K + (Scalar(1) - c) * K * K;
}

/// Rotation matrix of roll-pitch-yaw angles as URDF defines them: R = Rz(yaw) Ry(pitch) Rx(roll).
template <typename Scalar>
Matrix3<Scalar> rotation_from_rpy(const Scalar& roll, const Scalar& pitch, const Scalar& yaw) {
  return rotation_about_axis<Scalar>(Vector3<Scalar>::UnitZ(), yaw) *
         rotation_about_axis<Scalar>(Vector3<Scalar>::UnitY(), pitch) *
         rotation_about_axis<Scalar>(Vector3<Scalar>::UnitX(), roll);
}

}  // namespace cimpc
