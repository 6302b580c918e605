#pragma once

#include <cmath>
#include <type_traits>
#include <string>

#include <Eigen/Core>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/hlip/common.hpp"

/// Closed-form kinematics of a leg with a spherical hip (yaw z, roll x, pitch y meeting at the
/// hip centre H_s), a planar two-link chain (thigh L1, shank L2, knee parallel to hip pitch) and
/// an ankle pitch (docs/method/hlip.md#closed-form-leg-ik; paper Sec. III-B).
/// Angles are (q_y, q_r, q_p, q_k, q_a) = (hip yaw, hip roll, hip pitch, knee, ankle), the order
/// of a leg in BipedDescription. In the torso frame T:
///   d = p_ankle - H_s = R_z(q_y) R_x(q_r) r,
///   r = (-L1 sin q_p - L2 sin(q_p + q_k), 0, -L1 cos q_p - L2 cos(q_p + q_k)),
///   R_TF = R_z(q_y) R_x(q_r) R_y(q_p + q_k + q_a).
/// The two legs share the chain; the right hip centre mirrors the left one's y.
namespace cimpc::hlip {

/// Five leg angles (hip yaw, hip roll, hip pitch, knee, ankle) [rad].
template <typename Scalar>
using LegAnglesTpl = Eigen::Matrix<Scalar, 5, 1>;
using LegAngles = LegAnglesTpl<double>;

/// A robot's leg geometry and limits, measured from its model (control::make_biped reads the
/// joint origins, the foot's contact spheres and the URDF limits); nothing here has a default
/// but the clamp policy, so an unmeasured geometry is an error, not another robot's legs.
template <typename Scalar>
struct LegGeometryTpl {
  Scalar thigh_length = Scalar(0);  ///< [m] L1, hip centre to knee axis
  Scalar shank_length = Scalar(0);  ///< [m] L2, knee axis to ankle axis
  /// [m] left hip centre in the torso frame; the right one mirrors y
  Vector3<Scalar> hip_center_left_T = Vector3<Scalar>::Zero();
  /// [m] the torso-fixed point the HLIP's COM stands for, in the torso frame (the HLIP target)
  Vector3<Scalar> static_com_T = Vector3<Scalar>::Zero();
  /// [m] height of the foot frame (ankle axis) above the ground with the foot flat
  Scalar ankle_height = Scalar(0);
  /// [rad] lower joint limits: yaw, roll, pitch, knee, ankle
  LegAnglesTpl<Scalar> lower_limits = LegAnglesTpl<Scalar>::Zero();
  /// [rad] upper joint limits: yaw, roll, pitch, knee, ankle
  LegAnglesTpl<Scalar> upper_limits = LegAnglesTpl<Scalar>::Zero();
  /// [-] clamp policy: the leg length is clamped to this fraction of L1 + L2
  Scalar max_reach_fraction = Scalar(0.999);

  /// @throws ConfigError when a length is not positive and finite, a limit interval is empty or
  ///         the knee's does not include a bent knee (the IK's branch is q_k >= 0)
  void validate() const {
    using std::isfinite;
    const auto positive = [](const Scalar& x) { return isfinite(static_cast<double>(x)) && x > Scalar(0); };
    if (!positive(thigh_length) || !positive(shank_length))
      throw ConfigError("hlip: leg geometry: thigh and shank lengths must be positive (measure them from the "
                        "model: control::make_biped)");
    if (!(ankle_height >= Scalar(0)) || !hip_center_left_T.allFinite() || !static_com_T.allFinite())
      throw ConfigError("hlip: leg geometry: hip centre, COM point and ankle height must be finite (ankle >= 0)");
    for (int i = 0; i < 5; ++i)
      if (!(lower_limits(i) <= upper_limits(i)))
        throw ConfigError("hlip: leg geometry: joint limit " + std::to_string(i) + " is empty");
    if (!(upper_limits(3) > Scalar(0)))
      throw ConfigError("hlip: leg geometry: the knee's upper limit must allow a bent knee (> 0)");
    if (!(max_reach_fraction > Scalar(0) && max_reach_fraction <= Scalar(1)))
      throw ConfigError("hlip: leg geometry: max_reach_fraction must be in (0, 1]");
  }

  /// Hip centre of one leg in the torso frame.
  Vector3<Scalar> hip_center_T(Foot side) const {
    Vector3<Scalar> p = hip_center_left_T;
    if (side == Foot::kRight) p.y() = -p.y();
    return p;
  }
  /// Shortest hip-to-ankle distance, set by the knee's upper limit.
  Scalar min_reach() const {
    using std::cos;
    using std::sqrt;
    const Scalar L1 = thigh_length, L2 = shank_length;
    return sqrt(L1 * L1 + L2 * L2 + Scalar(2) * L1 * L2 * cos(upper_limits(3)));
  }
  /// Longest hip-to-ankle distance the clamp policy allows, max_reach_fraction (L1 + L2).
  Scalar max_reach() const { return max_reach_fraction * (thigh_length + shank_length); }
};
using LegGeometry = LegGeometryTpl<double>;

/// Ankle position relative to the hip centre and foot orientation, both in the torso frame.
template <typename Scalar>
struct LegPoseTpl {
  Vector3<Scalar> d_T = Vector3<Scalar>::Zero();      ///< [m] p_ankle - H_s
  Matrix3<Scalar> R_TF = Matrix3<Scalar>::Identity();  ///< foot frame orientation
  Vector3<Scalar> foot_x_T() const { return R_TF.col(0); }
};
using LegPose = LegPoseTpl<double>;

/// Closed-form forward kinematics of the leg chain (the forward model of
/// docs/method/hlip.md#closed-form-leg-ik).
template <typename Scalar>
LegPoseTpl<Scalar> leg_forward_kinematics(const LegAnglesTpl<Scalar>& q,
                                          const LegGeometryTpl<Scalar>& geometry) {
  using std::cos;
  using std::sin;
  check_all_finite(q, "hlip: input 'q_leg'");
  const Scalar L1 = geometry.thigh_length, L2 = geometry.shank_length;
  const Vector3<Scalar> r(-L1 * sin(q(2)) - L2 * sin(q(2) + q(3)), Scalar(0),
                          -L1 * cos(q(2)) - L2 * cos(q(2) + q(3)));
  const Matrix3<Scalar> R_yaw_roll = internal::rot_z(q(0)) * internal::rot_x(q(1));
  LegPoseTpl<Scalar> pose;
  pose.d_T = R_yaw_roll * r;
  pose.R_TF = R_yaw_roll * internal::rot_y(q(2) + q(3) + q(4));
  return pose;
}

/// What the IK does with a target it cannot reach exactly.
enum class IkFailurePolicy {
  /// Clamp the leg length to [min_reach, max_reach] and the angles to the joint limits; report
  /// it in status kClamped (smooth).
  kClamp,
  /// Return status kFailed and all-zero angles, like the original solver; the caller decides
  /// (the reference generator then reuses the previous knot, as coded).
  kReportFailure,
  /// Throw cimpc::Error naming the target and the reach.
  kThrow,
};

/// Outcome of one IK call.
enum class IkStatus {
  kSolved,   ///< exact: FK(q) equals the target (see outside_limits for the joint limits)
  kClamped,  ///< policy kClamp changed the target or the angles (see the flags)
  kFailed,   ///< policy kReportFailure: target out of reach or degenerate; q is zero
};

/// Result of leg_inverse_kinematics.
template <typename Scalar>
struct LegIkResultTpl {
  LegAnglesTpl<Scalar> q = LegAnglesTpl<Scalar>::Zero();  ///< [rad] leg angles
  IkStatus status = IkStatus::kSolved;
  bool reach_clamped = false;    ///< leg length was outside [min_reach, max_reach]
  bool outside_limits = false;   ///< an angle left its limit (clamped under kClamp only)
  bool degenerate = false;       ///< foot x axis (nearly) parallel to the leg
  Scalar leg_length = Scalar(0); ///< [m] requested |d|
};
using LegIkResult = LegIkResultTpl<double>;

/// Closed-form leg inverse kinematics (docs/method/hlip.md#closed-form-leg-ik).
/// Given d = p_ankle - H_s and the desired foot x axis x_hat (torso frame):
///  1. a = normalize(x_hat x d), flipped if a_y < 0 (the common pitch axis);
///  2. q_r = asin(a_z), q_y = atan2(-a_x, a_y);
///  3. r = (R_z R_x)^T d, xi = (R_z R_x)^T x_hat, both in the pitch plane;
///  4. A = -r_x, B = -r_z, c = (A^2 + B^2 - L1^2 - L2^2) / (2 L1 L2), q_k = acos(c) >= 0;
///  5. q_p = atan2(A, B) - atan2(L2 sin q_k, L1 + L2 cos q_k);
///  6. q_a = wrap(atan2(-xi_z, xi_x) - q_p - q_k).
/// Unreachable targets (|d| outside [min_reach, max_reach], or x_hat along d) follow the policy;
/// the flat-foot case of the reference generator is x_hat = e_x.
/// @param d_T ankle minus hip centre, torso frame [m]
/// @param foot_x_T desired foot x axis, torso frame (normalized here; must be nonzero)
/// @throws NumericalError on non-finite input; Error under kThrow for unreachable targets
template <typename Scalar>
LegIkResultTpl<Scalar> leg_inverse_kinematics(const Vector3<std::type_identity_t<Scalar>>& d_T,
                                              const Vector3<std::type_identity_t<Scalar>>& foot_x_T,
                                              const LegGeometryTpl<Scalar>& geometry,
                                              IkFailurePolicy policy = IkFailurePolicy::kClamp) {
  using std::acos;
  using std::asin;
  using std::atan2;
  using std::cos;
  using std::sin;
  check_all_finite(d_T, "hlip: input 'd_T'");
  check_all_finite(foot_x_T, "hlip: input 'foot_x_T'");
  geometry.validate();
  const Scalar x_norm = foot_x_T.norm();
  if (!(x_norm > Scalar(0))) throw ConfigError("hlip: leg IK foot_x_T must be nonzero");
  const Vector3<Scalar> x_hat = foot_x_T / x_norm;
  const Scalar L1 = geometry.thigh_length, L2 = geometry.shank_length;

  LegIkResultTpl<Scalar> out;
  out.leg_length = d_T.norm();
  const auto fail = [&](const std::string& why) {
    if (policy == IkFailurePolicy::kThrow) throw NumericalError("hlip: leg IK failed: " + why);
    out.status = IkStatus::kFailed;
    out.q.setZero();
    return out;
  };

  // reach test: |d| between the knee-limit bound and the clamp bound
  Vector3<Scalar> d = d_T;
  const Scalar l_min = geometry.min_reach(), l_max = geometry.max_reach();
  if (out.leg_length < l_min || out.leg_length > l_max) {
    out.reach_clamped = true;
    if (policy != IkFailurePolicy::kClamp) {
      return fail("leg length " + std::to_string(static_cast<double>(out.leg_length)) +
                  " m outside [" + std::to_string(static_cast<double>(l_min)) + ", " +
                  std::to_string(static_cast<double>(l_max)) + "]");
    }
    if (out.leg_length < Scalar(1e-9)) {
      d = Vector3<Scalar>(Scalar(0), Scalar(0), -l_min);  // straight down as the fallback
    } else {
      d *= (out.leg_length < l_min ? l_min : l_max) / out.leg_length;
    }
  }

  // 1-2. pitch axis a, hip roll and yaw
  Vector3<Scalar> a = x_hat.cross(d);
  const Scalar a_norm = a.norm();
  if (a_norm <= Scalar(1e-9) * d.norm()) {
    out.degenerate = true;
    if (policy != IkFailurePolicy::kClamp) return fail("foot x axis parallel to the leg");
    a = Vector3<Scalar>::UnitY();
  } else {
    a /= a_norm;
  }
  if (a.y() < Scalar(0)) a = -a;
  const Scalar a_z = a.z() > Scalar(1) ? Scalar(1) : (a.z() < Scalar(-1) ? Scalar(-1) : a.z());
  out.q(1) = asin(a_z);
  out.q(0) = atan2(-a.x(), a.y());

  // 3. pitch-plane coordinates
  const Matrix3<Scalar> R_yaw_roll = internal::rot_z(out.q(0)) * internal::rot_x(out.q(1));
  const Vector3<Scalar> r = R_yaw_roll.transpose() * d;
  const Vector3<Scalar> xi = R_yaw_roll.transpose() * x_hat;

  // 4-5. planar two-link: knee on the bent-forward branch, then hip pitch
  const Scalar A = -r.x(), B = -r.z();
  Scalar c = (A * A + B * B - L1 * L1 - L2 * L2) / (Scalar(2) * L1 * L2);
  c = c > Scalar(1) ? Scalar(1) : (c < Scalar(-1) ? Scalar(-1) : c);
  out.q(3) = acos(c);
  out.q(2) = atan2(A, B) - atan2(L2 * sin(out.q(3)), L1 + L2 * cos(out.q(3)));

  // 6. ankle from the foot pitch in the pitch plane
  const Scalar foot_pitch = atan2(-xi.z(), xi.x());
  out.q(4) = internal::wrap_to_pi(foot_pitch - out.q(2) - out.q(3));

  // joint limits: clamp under kClamp, otherwise report only
  for (int i = 0; i < 5; ++i) {
    if (out.q(i) < geometry.lower_limits(i) || out.q(i) > geometry.upper_limits(i)) {
      out.outside_limits = true;
      if (policy == IkFailurePolicy::kClamp) {
        out.q(i) = out.q(i) < geometry.lower_limits(i) ? geometry.lower_limits(i)
                                                        : geometry.upper_limits(i);
      }
    }
  }
  if (policy == IkFailurePolicy::kClamp &&
      (out.reach_clamped || out.outside_limits || out.degenerate)) {
    out.status = IkStatus::kClamped;
  }
  return out;
}

}  // namespace cimpc::hlip
