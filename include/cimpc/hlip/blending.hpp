#pragma once

#include <cmath>
#include <numbers>

#include <Eigen/Core>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/hlip/conventions.hpp"
#include "cimpc/hlip/common.hpp"

/// Blending of the HLIP and standing references (paper Sec. III-C, Eqs. (14)-(17);
/// docs/method/hlip.md#reference-blending): x_ref = alpha x_H + (1 - alpha) x_S with
///   alpha(phi) = 1/2 tanh(rho1 (phi - rho2)) + 1/2,   phi = c^T P c.
/// Two definitions of phi:
///  - paper: c = (v_x,d, v_y,d, omega_z,d, z_0,d, v_b,x, v_b,y),
///    P = diag(vx_max^-2, vy_max^-2, wz_max^-2, z0_min^-2, vbx_max^-2, vby_max^-2), no clip;
///    taken literally its z0 term alone is >= 1, so alpha stays above 0.99;
///  - as coded (what produced the results): c = (v_x,d, v_y,d, omega_z,d, v_b,x, v_b,y, omega_b,z),
///    P = diag(1/0.7^2, 1/0.3^2, 1/(35 deg/s)^2, 1/0.5^2, 1/0.4^2, 1/(20 deg/s)^2), phi clipped to
///    [0, 2]. Measured base velocities are world-frame, commands stance-yaw frame, as coded.
namespace cimpc::hlip {

/// Blend settings. Defaults: the paper's values (paper Table II). The
/// command terms of P are normalized by the HLIP's CommandLimits (vx_max, vy_max, wz_max, and
/// z0_min in paper mode), passed to blend_phi: one source for both.
template <typename Scalar>
struct BlendParametersTpl {
  Scalar rho1 = Scalar(5.0);  ///< [-] steepness (hlip.blend_rho1)
  Scalar rho2 = Scalar(0.5);  ///< [-] transition point (hlip.blend_rho2)
  Scalar vx_base_threshold = Scalar(0.5);               ///< [m/s] hlip.vx_base_threshold
  Scalar vy_base_threshold = Scalar(0.4);               ///< [m/s] hlip.vy_base_threshold
  Scalar wz_base_threshold = Scalar(20.0 * std::numbers::pi / 180.0);  ///< [rad/s] as coded only
  Scalar phi_max = Scalar(2.0);                         ///< [-] clip of phi, as coded only
};
using BlendParameters = BlendParametersTpl<double>;

/// alpha(phi) = 1/2 tanh(rho1 (phi - rho2)) + 1/2, in (0, 1) (paper Eq. (15)).
template <typename Scalar>
Scalar blend_alpha(const Scalar& phi, const Scalar& rho1, const Scalar& rho2) {
  using std::tanh;
  check_finite(phi, "hlip: input 'phi'");
  check_finite(rho1, "hlip: input 'rho1'");
  check_finite(rho2, "hlip: input 'rho2'");
  return Scalar(0.5) * tanh(rho1 * (phi - rho2)) + Scalar(0.5);
}

/// phi = c^T P c for the chosen mode (see the namespace comment).
/// @param vx_d, vy_d, wz_d, z0_d command (clipped)
/// @param base_vx, base_vy measured base linear velocity, world frame (v indices 3, 4)
/// @param base_wz measured base yaw rate, world frame (v index 2); as-coded mode only
/// @param limits  the HLIP's command limits, the normalization of the command terms
/// @param mode    Conventions::blend_phi: the code's phi (default) or the paper's
template <typename Scalar>
Scalar blend_phi(const Scalar& vx_d, const Scalar& vy_d, const Scalar& wz_d, const Scalar& z0_d,
                 const Scalar& base_vx, const Scalar& base_vy, const Scalar& base_wz,
                 const CommandLimitsTpl<Scalar>& limits, const BlendParametersTpl<Scalar>& params,
                 BlendPhiMode mode = BlendPhiMode::kAsCoded) {
  check_finite(vx_d, "hlip: input 'vx_d'");
  check_finite(vy_d, "hlip: input 'vy_d'");
  check_finite(wz_d, "hlip: input 'wz_d'");
  check_finite(z0_d, "hlip: input 'z0_d'");
  check_finite(base_vx, "hlip: input 'base_vx'");
  check_finite(base_vy, "hlip: input 'base_vy'");
  check_finite(base_wz, "hlip: input 'base_wz'");
  const auto term = [](const Scalar& x, const Scalar& threshold) {
    if (!(threshold > Scalar(0))) throw ConfigError("hlip: blend thresholds must be positive");
    return (x * x) / (threshold * threshold);
  };
  Scalar phi = term(vx_d, limits.vx_max) + term(vy_d, limits.vy_max) +
               term(wz_d, limits.wz_max) + term(base_vx, params.vx_base_threshold) +
               term(base_vy, params.vy_base_threshold);
  if (mode == BlendPhiMode::kPaper) return phi + term(z0_d, limits.z0_min);
  phi += term(base_wz, params.wz_base_threshold);
  return phi > params.phi_max ? params.phi_max : phi;
}

}  // namespace cimpc::hlip
