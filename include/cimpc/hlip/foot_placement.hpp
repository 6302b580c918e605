#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/hlip/common.hpp"
#include "cimpc/hlip/hlip.hpp"

/// HLIP foot-placement feedback (docs/method/hlip.md#foot-placement-feedback):
///   u = u_nom + K_p (p-_R - p-_H) + K_d (v-_R - v-_H),
/// then a symmetric clip |u| <= u_max. x-_R is the predicted pre-impact state of the robot,
/// x-_H the desired one on the orbit.
namespace cimpc::hlip {

/// Feedback gains (K_p, K_d) of the law above.
template <typename Scalar>
struct FeedbackGainsTpl {
  Scalar kp = Scalar(1);  ///< [-] position gain
  Scalar kd = Scalar(0);  ///< [s] velocity gain
};
using FeedbackGains = FeedbackGainsTpl<double>;

/// Which gain the planner uses.
enum class FootPlacementGain {
  kDeadbeat,  ///< K_p = 1, K_d = T_DSP + coth(lambda T_SSP)/lambda: errors vanish in 2 steps (as coded)
  kLqr,       ///< infinite-horizon discrete LQR on the S2S error map (extension; not in the code)
};

/// Weights of the S2S LQR: sum_k q_p e_p^2 + q_v e_v^2 + r du^2.
template <typename Scalar>
struct LqrWeightsTpl {
  Scalar q_position = Scalar(1);  ///< [1/m^2] weight of the pre-impact position error
  Scalar q_velocity = Scalar(1);  ///< [s^2/m^2] weight of the pre-impact velocity error
  Scalar r_step = Scalar(1);      ///< [1/m^2] weight of the step correction
};
using LqrWeights = LqrWeightsTpl<double>;

/// Symmetric step-length limits (walker.yaml hlip.ux_max, uy_max; docs/method/hlip.md#step-limits).
template <typename Scalar>
struct StepLimitsTpl {
  Scalar ux_max = Scalar(0.6);  ///< [m] |u_x| bound, sagittal
  Scalar uy_max = Scalar(0.4);  ///< [m] |u_y| bound, lateral (signed: crossing is not prevented)
};
using StepLimits = StepLimitsTpl<double>;

/// A value after a symmetric clip, with what was asked for and whether the clip acted.
template <typename Scalar>
struct ClippedTpl {
  Scalar value = Scalar(0);      ///< clipped value
  Scalar requested = Scalar(0);  ///< value before clipping
  bool clipped = false;          ///< true if |requested| exceeded the bound
};
using Clipped = ClippedTpl<double>;

/// Clips x to [-bound, bound] and reports it.
template <typename Scalar>
ClippedTpl<Scalar> clip_symmetric(const Scalar& x, const Scalar& bound) {
  ClippedTpl<Scalar> out;
  out.requested = x;
  out.value = x > bound ? bound : (x < -bound ? -bound : x);
  out.clipped = out.value != x;
  return out;
}

/// Deadbeat gains K_p = 1, K_d = T_DSP + coth(lambda T_SSP)/lambda. The closed-loop
/// error map e_{k+1} = e^{A T_SSP}([[1, T_DSP], [0, 1]] - [1, 0]^T K) e_k is nilpotent.
template <typename Scalar>
FeedbackGainsTpl<Scalar> deadbeat_gains(const HlipConstantsTpl<Scalar>& c) {
  return FeedbackGainsTpl<Scalar>{c.kp, c.kd};
}

/// Closed-loop S2S error map e_{k+1} = M e_k for gains K. Square zero for deadbeat.
template <typename Scalar>
Matrix2<Scalar> s2s_error_map(const HlipConstantsTpl<Scalar>& c,
                              const FeedbackGainsTpl<Scalar>& gains) {
  Matrix2<Scalar> dsp_minus_bk;
  dsp_minus_bk << Scalar(1) - gains.kp, c.t_dsp - gains.kd, Scalar(0), Scalar(1);
  return ssp_flow_matrix(c.lambda, c.t_ssp) * dsp_minus_bk;
}

/// LQR gains for the S2S error dynamics e_{k+1} = A e_k + B du with
/// A = e^{A T_SSP} [[1, T_DSP], [0, 1]], B = -e^{A T_SSP} [1, 0]^T; du = -K_lqr e, so the law's
/// (K_p, K_d) = -K_lqr. Solved by fixed-point iteration of the discrete Riccati equation.
/// @throws ConfigError on non-positive weights, NumericalError if the iteration does not converge
template <typename Scalar>
FeedbackGainsTpl<Scalar> lqr_gains(const HlipConstantsTpl<Scalar>& c,
                                   const LqrWeightsTpl<Scalar>& weights) {
  using std::abs;
  check_finite(weights.q_position, "hlip: input 'weights.q_position'");
  check_finite(weights.q_velocity, "hlip: input 'weights.q_velocity'");
  check_finite(weights.r_step, "hlip: input 'weights.r_step'");
  if (!(weights.q_position >= Scalar(0) && weights.q_velocity >= Scalar(0) &&
        weights.r_step > Scalar(0))) {
    throw ConfigError("hlip: LQR weights need q >= 0 and r > 0");
  }
  const Matrix2<Scalar> E = ssp_flow_matrix(c.lambda, c.t_ssp);
  Matrix2<Scalar> dsp;
  dsp << Scalar(1), c.t_dsp, Scalar(0), Scalar(1);
  const Matrix2<Scalar> A = E * dsp;
  const Vector2<Scalar> B = -E.col(0);
  Matrix2<Scalar> Q = Matrix2<Scalar>::Zero();
  Q(0, 0) = weights.q_position;
  Q(1, 1) = weights.q_velocity;

  // riccati fixed point S = Q + A'SA - A'SB (r + B'SB)^-1 B'SA
  Matrix2<Scalar> S = Q;
  for (int iteration = 0; iteration < 10000; ++iteration) {
    const Scalar denom = weights.r_step + B.dot(S * B);
    const Eigen::Matrix<Scalar, 1, 2> K = (B.transpose() * S * A) / denom;
    const Matrix2<Scalar> S_next = Q + A.transpose() * S * A - A.transpose() * S * B * K;
    const Scalar change = (S_next - S).cwiseAbs().maxCoeff();
    S = S_next;
    if (change <= Scalar(1e-12) * (Scalar(1) + S.cwiseAbs().maxCoeff())) {
      const Eigen::Matrix<Scalar, 1, 2> K_final =
          (B.transpose() * S * A) / (weights.r_step + B.dot(S * B));
      return FeedbackGainsTpl<Scalar>{-K_final(0), -K_final(1)};
    }
  }
  throw NumericalError("hlip: LQR Riccati iteration did not converge");
}

/// Feedback gains of the chosen kind.
template <typename Scalar>
FeedbackGainsTpl<Scalar> feedback_gains(FootPlacementGain kind, const HlipConstantsTpl<Scalar>& c,
                                        const LqrWeightsTpl<Scalar>& weights) {
  return kind == FootPlacementGain::kLqr ? lqr_gains(c, weights) : deadbeat_gains(c);
}

/// Foot-placement law u = u_nom + K_p (p-_R - p-_H) + K_d (v-_R - v-_H), before clipping.
/// @param x_pre_robot predicted pre-impact state of the robot (p, v)
/// @param x_pre_desired desired pre-impact state on the orbit (p, v)
template <typename Scalar>
Scalar foot_placement(const Scalar& u_nominal, const Vector2<Scalar>& x_pre_robot,
                      const Vector2<Scalar>& x_pre_desired, const FeedbackGainsTpl<Scalar>& gains) {
  return u_nominal + gains.kp * (x_pre_robot(0) - x_pre_desired(0)) +
         gains.kd * (x_pre_robot(1) - x_pre_desired(1));
}

}  // namespace cimpc::hlip
