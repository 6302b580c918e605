#pragma once

#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Core>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/finite.hpp"
#include "cimpc/core/types.hpp"

/// Small shared pieces of the HLIP module: the foot enum, command limits
/// and the few rotation helpers the reference generator needs.
/// Quaternions here are 4-vectors stored (w, x, y, z), as in cimpc's q (base quaternion first).
namespace cimpc::hlip {


/// A foot (or leg side). Used for stance/swing roles and to pick the hip centre.
enum class Foot { kLeft, kRight };

/// The other foot.
constexpr Foot other_foot(Foot foot) { return foot == Foot::kLeft ? Foot::kRight : Foot::kLeft; }

/// "left" or "right", for messages.
inline const char* foot_name(Foot foot) { return foot == Foot::kLeft ? "left" : "right"; }

/// Command bounds (paper Table II; walker.yaml hlip). Commands outside are clipped
/// and reported (clip_command); the blend normalizes its command terms by the same bounds.
template <typename Scalar>
struct CommandLimitsTpl {
  Scalar vx_max = Scalar(0.7);                 ///< [m/s] |v_x,d| (hlip.vx_max)
  Scalar vy_max = Scalar(0.3);                 ///< [m/s] |v_y,d| (hlip.vy_max)
  Scalar wz_max = Scalar(35.0 * std::numbers::pi / 180.0); ///< [rad/s] |omega_z,d|, 35 deg/s (hlip.wz_max_deg)
  Scalar z0_min = Scalar(0.45);                ///< [m] hlip.z_com_lower
  /// [m] hlip.z_com_upper. The paper's scripted runs command 0.63, which its code did not clip:
  /// raise this bound to reproduce them.
  Scalar z0_max = Scalar(0.62);
};
using CommandLimits = CommandLimitsTpl<double>;

namespace internal {

/// Rotation about z by yaw [rad].
template <typename Scalar>
Matrix3<Scalar> rot_z(const Scalar& yaw) {
  using std::cos;
  using std::sin;
  Matrix3<Scalar> R;
  R << cos(yaw), -sin(yaw), Scalar(0), sin(yaw), cos(yaw), Scalar(0), Scalar(0), Scalar(0),
      Scalar(1);
  return R;
}

/// Rotation about x by angle [rad].
template <typename Scalar>
Matrix3<Scalar> rot_x(const Scalar& angle) {
  using std::cos;
  using std::sin;
  Matrix3<Scalar> R;
  R << Scalar(1), Scalar(0), Scalar(0), Scalar(0), cos(angle), -sin(angle), Scalar(0),
      sin(angle), cos(angle);
  return R;
}

/// Rotation about y by angle [rad].
template <typename Scalar>
Matrix3<Scalar> rot_y(const Scalar& angle) {
  using std::cos;
  using std::sin;
  Matrix3<Scalar> R;
  R << cos(angle), Scalar(0), sin(angle), Scalar(0), Scalar(1), Scalar(0), -sin(angle), Scalar(0),
      cos(angle);
  return R;
}

/// 2D rotation by yaw: the horizontal block of rot_z.
template <typename Scalar>
Matrix2<Scalar> rot_2d(const Scalar& yaw) {
  using std::cos;
  using std::sin;
  Matrix2<Scalar> R;
  R << cos(yaw), -sin(yaw), sin(yaw), cos(yaw);
  return R;
}

/// Yaw-only unit quaternion (w, x, y, z) = (cos(yaw/2), 0, 0, sin(yaw/2)).
template <typename Scalar>
Quaternion4<Scalar> yaw_quaternion(const Scalar& yaw) {
  using std::cos;
  using std::sin;
  return Quaternion4<Scalar>(cos(yaw / Scalar(2)), Scalar(0), Scalar(0), sin(yaw / Scalar(2)));
}

/// Hamilton product a ⊗ b of (w, x, y, z) quaternions.
template <typename Scalar>
Quaternion4<Scalar> quaternion_multiply(const Quaternion4<Scalar>& a,
                                        const Quaternion4<Scalar>& b) {
  return Quaternion4<Scalar>(a(0) * b(0) - a(1) * b(1) - a(2) * b(2) - a(3) * b(3),
                             a(0) * b(1) + a(1) * b(0) + a(2) * b(3) - a(3) * b(2),
                             a(0) * b(2) - a(1) * b(3) + a(2) * b(0) + a(3) * b(1),
                             a(0) * b(3) + a(1) * b(2) - a(2) * b(1) + a(3) * b(0));
}

/// Conjugate (inverse for a unit quaternion).
template <typename Scalar>
Quaternion4<Scalar> quaternion_conjugate(const Quaternion4<Scalar>& q) {
  return Quaternion4<Scalar>(q(0), -q(1), -q(2), -q(3));
}

/// Rotation matrix of a unit (w, x, y, z) quaternion.
template <typename Scalar>
Matrix3<Scalar> quaternion_to_rotation(const Quaternion4<Scalar>& q) {
  const Scalar w = q(0), x = q(1), y = q(2), z = q(3);
  Matrix3<Scalar> R;
  R << Scalar(1) - Scalar(2) * (y * y + z * z), Scalar(2) * (x * y - w * z),
      Scalar(2) * (x * z + w * y), Scalar(2) * (x * y + w * z),
      Scalar(1) - Scalar(2) * (x * x + z * z), Scalar(2) * (y * z - w * x),
      Scalar(2) * (x * z - w * y), Scalar(2) * (y * z + w * x),
      Scalar(1) - Scalar(2) * (x * x + y * y);
  return R;
}

/// Rotation vector (angle * axis) of a unit quaternion, angle = 2 atan2(|vec|, w); zero when
/// |vec| < 1e-6 (docs/method/hlip.md#assembling-the-configuration-and-velocities).
template <typename Scalar>
Vector3<Scalar> quaternion_log(const Quaternion4<Scalar>& q) {
  using std::atan2;
  const Vector3<Scalar> vec = q.template tail<3>();
  const Scalar norm = vec.norm();
  if (norm < Scalar(1e-6)) return Vector3<Scalar>::Zero();
  return (Scalar(2) * atan2(norm, q(0)) / norm) * vec;
}

/// Roll-pitch-yaw yaw angle of a rotation matrix.
template <typename Scalar>
Scalar yaw_of_rotation(const Matrix3<Scalar>& R) {
  using std::atan2;
  return atan2(R(1, 0), R(0, 0));
}

/// Wraps an angle to (-pi, pi].
template <typename Scalar>
Scalar wrap_to_pi(const Scalar& angle) {
  using std::atan2;
  using std::cos;
  using std::sin;
  return atan2(sin(angle), cos(angle));
}

}  // namespace internal
}  // namespace cimpc::hlip
