#pragma once

#include <cmath>

#include <Eigen/Core>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/hlip/common.hpp"

/// Planar Hybrid Linear Inverted Pendulum (Xiong & Ames; paper Sec. II-B;
/// docs/method/hlip.md#the-hlip-model).
///
/// State x = (p, v): horizontal COM position relative to the stance foot and its velocity.
/// Single support: p' = v, v' = lambda^2 p with lambda = sqrt(g / z0), so
///   e^{A tau} = [[cosh(lambda tau), sinh(lambda tau) / lambda], [lambda sinh, cosh]].
/// Step-to-step (S2S) map between pre-impact states, with step length u:
///   x-_{k+1} = e^{A T_SSP} ([[1, T_DSP], [0, 1]] x-_k - [u_k, 0]^T).
namespace cimpc::hlip {

/// Timing and gravity of the planar HLIP. Defaults: the paper's values (paper Table I).
template <typename Scalar>
struct HlipParametersTpl {
  Scalar t_ssp = Scalar(0.35);    ///< [s] single-support duration T_SSP (walker.yaml hlip.t_ssp)
  Scalar t_dsp = Scalar(0);       ///< [s] double-support duration T_DSP; 0 as coded
  Scalar gravity = Scalar(9.81);  ///< [m/s^2] magnitude of gravity
};
using HlipParameters = HlipParametersTpl<double>;

/// Everything that depends on the commanded height z0; recompute it whenever z0 changes
/// (docs/method/hlip.md#single-support).
template <typename Scalar>
struct HlipConstantsTpl {
  Scalar z0 = Scalar(0);      ///< [m] pendulum height
  Scalar lambda = Scalar(0);  ///< [1/s] sqrt(g / z0)
  Scalar t_ssp = Scalar(0);   ///< [s] single-support duration
  Scalar t_dsp = Scalar(0);   ///< [s] double-support duration
  Scalar period = Scalar(0);  ///< [s] step period T = T_SSP + T_DSP
  Scalar sigma1 = Scalar(0);  ///< [1/s] P1 orbital slope lambda coth(lambda T_SSP / 2)
  Scalar sigma2 = Scalar(0);  ///< [1/s] P2 orbital slope lambda tanh(lambda T_SSP / 2)
  Scalar kp = Scalar(0);      ///< [-] deadbeat position gain, 1
  Scalar kd = Scalar(0);      ///< [s] deadbeat velocity gain T_DSP + coth(lambda T_SSP) / lambda
};
using HlipConstants = HlipConstantsTpl<double>;

/// lambda, the orbital slopes and the deadbeat gains for height z0 (docs/method/hlip.md#the-hlip-model).
/// @param z0 pendulum height [m], > 0
/// @throws NumericalError if z0 is not finite, ConfigError if z0 <= 0 or the timing is invalid
template <typename Scalar>
HlipConstantsTpl<Scalar> compute_hlip_constants(const Scalar& z0,
                                                const HlipParametersTpl<Scalar>& params) {
  using std::sqrt;
  using std::tanh;
  check_finite(z0, "hlip: input 'z0'");
  check_finite(params.t_ssp, "hlip: input 'params.t_ssp'");
  check_finite(params.t_dsp, "hlip: input 'params.t_dsp'");
  check_finite(params.gravity, "hlip: input 'params.gravity'");
  if (!(z0 > Scalar(0))) throw ConfigError("hlip: z0 must be positive");
  if (!(params.t_ssp > Scalar(0))) throw ConfigError("hlip: params.t_ssp must be positive");
  if (!(params.t_dsp >= Scalar(0))) throw ConfigError("hlip: params.t_dsp must be >= 0");
  if (!(params.gravity > Scalar(0))) throw ConfigError("hlip: params.gravity must be positive");

  HlipConstantsTpl<Scalar> c;
  c.z0 = z0;
  c.lambda = sqrt(params.gravity / z0);
  c.t_ssp = params.t_ssp;
  c.t_dsp = params.t_dsp;
  c.period = params.t_ssp + params.t_dsp;
  const Scalar half = c.lambda * params.t_ssp / Scalar(2);
  c.sigma1 = c.lambda / tanh(half);
  c.sigma2 = c.lambda * tanh(half);
  // deadbeat gains make the S2S error map nilpotent (docs/method/hlip.md#foot-placement-feedback)
  c.kp = Scalar(1);
  c.kd = params.t_dsp + Scalar(1) / (c.lambda * tanh(c.lambda * params.t_ssp));
  return c;
}

/// Closed-form single-support flow matrix e^{A tau}. tau may be negative.
template <typename Scalar>
Matrix2<Scalar> ssp_flow_matrix(const Scalar& lambda, const Scalar& tau) {
  using std::cosh;
  using std::sinh;
  const Scalar ch = cosh(lambda * tau);
  const Scalar sh = sinh(lambda * tau);
  Matrix2<Scalar> E;
  E << ch, sh / lambda, lambda * sh, ch;
  return E;
}

/// Single-support flow: x(tau) = e^{A tau} x0.
/// @param x0 (p, v) relative to the stance foot
template <typename Scalar>
Vector2<Scalar> ssp_flow(const Vector2<Scalar>& x0, const Scalar& lambda, const Scalar& tau) {
  return ssp_flow_matrix(lambda, tau) * x0;
}

/// Step-to-step map between consecutive pre-impact states (docs/method/hlip.md#step-to-step-map):
///   x-_{k+1} = e^{A T_SSP} ([[1, T_DSP], [0, 1]] x-_k - [u, 0]^T).
/// @param x_pre pre-impact state (p, v) relative to the current stance foot
/// @param u step length: new stance foot minus old stance foot [m]
template <typename Scalar>
Vector2<Scalar> step_to_step(const Vector2<Scalar>& x_pre, const Scalar& u,
                             const HlipConstantsTpl<Scalar>& c) {
  Vector2<Scalar> x_post(x_pre(0) + c.t_dsp * x_pre(1) - u, x_pre(1));
  return ssp_flow(x_post, c.lambda, c.t_ssp);
}

/// Sagittal period-1 orbit: desired pre-impact state for speed vx_d
/// (docs/method/hlip.md#sagittal-period-1-orbit):
///   p- = vx_d T / (2 + T_DSP sigma1), v- = sigma1 p-.
template <typename Scalar>
Vector2<Scalar> p1_orbit_pre_impact(const Scalar& vx_d, const HlipConstantsTpl<Scalar>& c) {
  const Scalar p = vx_d * c.period / (Scalar(2) + c.t_dsp * c.sigma1);
  return Vector2<Scalar>(p, c.sigma1 * p);
}

/// Nominal P1 step length u_nom = vx_d T.
template <typename Scalar>
Scalar p1_nominal_step(const Scalar& vx_d, const HlipConstantsTpl<Scalar>& c) {
  return vx_d * c.period;
}

/// Lateral P2 velocity offset d2 = lambda^2 sech^2(lambda T_SSP / 2) T vy_d /
/// (lambda^2 T_DSP + 2 sigma2) (docs/method/hlip.md#lateral-period-2-orbit-and-step-width).
template <typename Scalar>
Scalar p2_velocity_offset(const Scalar& vy_d, const HlipConstantsTpl<Scalar>& c) {
  using std::cosh;
  const Scalar ch = cosh(c.lambda * c.t_ssp / Scalar(2));
  const Scalar l2 = c.lambda * c.lambda;
  return l2 / (ch * ch) * c.period * vy_d / (l2 * c.t_dsp + Scalar(2) * c.sigma2);
}

/// Lateral P2 step u* of the foot that swings: +b + vy_d T for the left foot, -b + vy_d T for
/// the right one, b = hip bias. u_L + u_R = 2 vy_d T gives the mean speed vy_d.
template <typename Scalar>
Scalar p2_nominal_step(Foot swing_foot, const Scalar& vy_d, const Scalar& hip_bias,
                       const HlipConstantsTpl<Scalar>& c) {
  const Scalar sign = swing_foot == Foot::kLeft ? Scalar(1) : Scalar(-1);
  return sign * hip_bias + vy_d * c.period;
}

/// Lateral P2 orbit: desired pre-impact state before the step u*:
///   p- = (u* - T_DSP d2) / (2 + T_DSP sigma2), v- = sigma2 p- + d2.
template <typename Scalar>
Vector2<Scalar> p2_orbit_pre_impact(const Scalar& u_star, const Scalar& vy_d,
                                    const HlipConstantsTpl<Scalar>& c) {
  const Scalar d2 = p2_velocity_offset(vy_d, c);
  const Scalar p = (u_star - c.t_dsp * d2) / (Scalar(2) + c.t_dsp * c.sigma2);
  return Vector2<Scalar>(p, c.sigma2 * p + d2);
}

/// Orbital energy E = v^2 - lambda^2 p^2, constant along the single-support flow.
template <typename Scalar>
Scalar orbital_energy(const Vector2<Scalar>& x, const Scalar& lambda) {
  return x(1) * x(1) - lambda * lambda * x(0) * x(0);
}

}  // namespace cimpc::hlip
