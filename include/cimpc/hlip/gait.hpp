#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/hlip/conventions.hpp"
#include "cimpc/hlip/common.hpp"

/// Clock-driven gait (docs/method/hlip.md#gait-clock): a step counter n, the stance foot of each
/// step, the phase inside the step, and the partition of the MPC horizon knots into steps.
/// The clock is kept apart from the reference generator, so the generator is a pure function
/// of (clock, measured state, command).
namespace cimpc::hlip {

/// Stance foot of step n: even n has the right foot on the ground and the left one swinging,
/// so the first step after start is a left step.
constexpr Foot stance_foot_of_step(int step) { return step % 2 == 0 ? Foot::kRight : Foot::kLeft; }

/// Swing foot of step n.
constexpr Foot swing_foot_of_step(int step) { return other_foot(stance_foot_of_step(step)); }

/// Settings of the gait clock.
template <typename Scalar>
struct GaitParametersTpl {
  Scalar t_ssp = Scalar(0.35);  ///< [s] step duration T_SSP (hlip.t_ssp); T_DSP = 0
  /// [s] slack of the switch test phase >= T_SSP, against float drift of the tick times.
  Scalar switch_tolerance = Scalar(1e-9);
};
using GaitParameters = GaitParametersTpl<double>;

/// World position and yaw of a foot frame, measured by forward kinematics.
template <typename Scalar>
struct FootPoseTpl {
  Vector3<Scalar> p_W = Vector3<Scalar>::Zero();  ///< [m] foot-frame origin (ankle axis) in W
  Scalar yaw = Scalar(0);                          ///< [rad] roll-pitch-yaw yaw of the foot frame
};
using FootPose = FootPoseTpl<double>;

/// State of the gait clock: n, stance foot, p_st, p_sw0, psi_st and t_ph.
template <typename Scalar>
struct GaitClockTpl {
  int step = -1;                                             ///< step counter n; -1 before start
  Foot stance = Foot::kRight;                                ///< stance foot of step n
  Vector3<Scalar> p_stance_W = Vector3<Scalar>::Zero();      ///< [m] stance foot at switch
  Vector3<Scalar> p_swing_start_W = Vector3<Scalar>::Zero(); ///< [m] swing foot at lift-off
  Scalar yaw_stance = Scalar(0);   ///< [rad] psi_st, stance-foot yaw at the switch
  Scalar phase = Scalar(0);        ///< [s] t_ph used by the generator this tick
  Scalar t_start = Scalar(0);      ///< [s] time of the first tick
  Scalar t_stored = Scalar(0);     ///< [s] time of the last tick (the lagged clock reads it)
  Scalar phase_stored = Scalar(0); ///< [s] phase of the last tick (the lagged switch test reads it)
  bool switched = false;           ///< true if this tick incremented n
  bool started() const { return step >= 0; }
};
using GaitClock = GaitClockTpl<double>;

/// Advances the gait clock to time t (one controller tick,
/// docs/method/hlip.md#step-counter-and-stance).
/// On the first tick and whenever the phase has reached T_SSP, n is incremented and the new
/// stance foot's position and yaw and the new swing foot's position are latched from the
/// measured feet. With lagged_phase (Conventions::lagged_phase, as coded) the switch test reads
/// the previous tick's phase and the phase is computed from the previous tick's time, so the
/// phase lags one controller period; otherwise both use t: t_ph = t - t0 - n T_SSP.
/// At most one switch per tick: tick periods must be shorter than T_SSP.
/// @param t current time [s], not earlier than the last tick
/// @param left, right measured foot poses at time t
/// @throws NumericalError on non-finite input, Error if time runs backwards
template <typename Scalar>
GaitClockTpl<Scalar> tick_gait_clock(const GaitClockTpl<Scalar>& clock, const Scalar& t,
                                     const FootPoseTpl<Scalar>& left,
                                     const FootPoseTpl<Scalar>& right,
                                     const GaitParametersTpl<Scalar>& params,
                                     bool lagged_phase = Conventions{}.lagged_phase) {
  check_finite(t, "hlip: input 't'");
  check_all_finite(left.p_W, "hlip: input 'left.p_W'");
  check_all_finite(right.p_W, "hlip: input 'right.p_W'");
  check_finite(left.yaw, "hlip: input 'left.yaw'");
  check_finite(right.yaw, "hlip: input 'right.yaw'");
  if (!(params.t_ssp > Scalar(0))) throw ConfigError("hlip: gait t_ssp must be positive");

  GaitClockTpl<Scalar> next = clock;
  next.switched = false;
  if (!clock.started()) {
    next.t_start = t;
    next.t_stored = t;
    next.phase_stored = Scalar(0);
  } else if (t < clock.t_stored) {
    throw LogicError("hlip: gait clock time runs backwards");
  }

  // switch test: first tick, or the phase has reached T_SSP
  const Scalar t_clock = lagged_phase ? next.t_stored : t;
  const Scalar phase_test =
      lagged_phase ? next.phase_stored
                          : t - next.t_start - Scalar(next.step) * params.t_ssp;
  const bool do_switch =
      !clock.started() || phase_test >= params.t_ssp - params.switch_tolerance;
  if (do_switch) {
    next.step += 1;
    next.switched = true;
    next.stance = stance_foot_of_step(next.step);
    const FootPoseTpl<Scalar>& stance = next.stance == Foot::kLeft ? left : right;
    const FootPoseTpl<Scalar>& swing = next.stance == Foot::kLeft ? right : left;
    next.p_stance_W = stance.p_W;
    next.p_swing_start_W = swing.p_W;
    next.yaw_stance = stance.yaw;
  }

  // phase t_ph = t - t0 - n T_SSP, with the previous tick's time when lagged. A switch
  // accepted within switch_tolerance of T_SSP would leave t_ph a rounding error below 0 (e.g.
  // 1.4 - 4 * 0.35 < 0 in doubles), which the horizon partition rejects: the step has just begun
  using std::max;
  next.phase = max(Scalar(0), Scalar(t_clock - next.t_start - Scalar(next.step) * params.t_ssp));
  next.t_stored = t;
  next.phase_stored = next.phase;
  return next;
}

/// One step of the horizon partition: the knots it holds and their phases (the set I).
template <typename Scalar>
struct HorizonStepTpl {
  int first_knot = 0;          ///< index of the first knot of this step
  std::vector<Scalar> phases;  ///< [s] phase of each knot, in order; knots are consecutive
  int num_knots() const { return static_cast<int>(phases.size()); }
};
using HorizonStep = HorizonStepTpl<double>;

/// Partition of knots k = 0..N at phase t_ph + k dt into steps
/// (docs/method/hlip.md#partition-of-the-horizon-into-steps). A running phase tau
/// starts at t_ph; after each knot, tau += dt if tau + dt < T_SSP (compared after rounding to
/// 1e-5 s), else a new step starts with tau += dt - T_SSP. T_SSP itself is never a knot phase.
/// @param phase0 phase of knot 0 [s] (may exceed T_SSP in the lagged case)
/// @param dt knot spacing [s], > 0
/// @param num_intervals N >= 0 (N + 1 knots)
template <typename Scalar>
std::vector<HorizonStepTpl<Scalar>> partition_horizon(const Scalar& phase0, const Scalar& dt,
                                                      int num_intervals, const Scalar& t_ssp) {
  using std::round;
  check_finite(phase0, "hlip: input 'phase0'");
  check_finite(dt, "hlip: input 'dt'");
  check_finite(t_ssp, "hlip: input 't_ssp'");
  if (!(dt > Scalar(0))) throw ConfigError("hlip: partition dt must be positive");
  if (!(t_ssp > Scalar(0))) throw ConfigError("hlip: partition t_ssp must be positive");
  if (num_intervals < 0) throw ConfigError("hlip: partition needs N >= 0");
  if (phase0 < Scalar(0)) throw ConfigError("hlip: partition phase0 must be >= 0");

  const auto rounded = [](const Scalar& x) { return round(x * Scalar(1e5)) / Scalar(1e5); };
  std::vector<HorizonStepTpl<Scalar>> steps(1);
  steps[0].first_knot = 0;
  Scalar tau = phase0;
  for (int k = 0; k <= num_intervals; ++k) {
    steps.back().phases.push_back(tau);
    if (k == num_intervals) break;
    if (rounded(tau + dt) < rounded(t_ssp)) {
      tau += dt;
    } else {
      tau = tau + dt - t_ssp;
      steps.emplace_back();
      steps.back().first_knot = k + 1;
    }
  }
  return steps;
}

}  // namespace cimpc::hlip
