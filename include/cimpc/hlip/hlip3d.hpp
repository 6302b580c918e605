#pragma once

#include <cmath>
#include <type_traits>
#include <numbers>
#include <vector>

#include <Eigen/Core>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/hlip/common.hpp"
#include "cimpc/hlip/foot_placement.hpp"
#include "cimpc/hlip/gait.hpp"
#include "cimpc/hlip/hlip.hpp"
#include "cimpc/hlip/swing_trajectory.hpp"

/// 3D HLIP as two orthogonal planar HLIPs (docs/method/hlip.md#3d-composition-and-frames): a
/// sagittal P1 orbit in x and a lateral P2 orbit in y, both with the same z0 and T_SSP, in the
/// stance-yaw frame (origin at the stance foot, axes the world's rotated by psi_st). As coded the
/// HLIP does not use the yaw-rate command; the base reference turns instead.
///
/// plan_horizon() returns the hybrid solution chi(x0) = (Lambda, I, C) of the paper over the MPC
/// horizon as data: per step its knots and phases (I), stance and swing feet, the chosen step and
/// the continuous LIP states at its knots (C).
namespace cimpc::hlip {

/// User command c_d = (v_x,d, v_y,d, omega_z,d, z_0,d) (paper Eq. (10)).
template <typename Scalar>
struct HlipCommandTpl {
  Scalar vx = Scalar(0);     ///< [m/s] forward velocity (stance-yaw frame)
  Scalar vy = Scalar(0);     ///< [m/s] lateral velocity (stance-yaw frame)
  Scalar wz = Scalar(0);     ///< [rad/s] yaw rate (base reference only)
  Scalar z0 = Scalar(0.62);  ///< [m] COM-point height above the stance ankle (hlip.z_com_upper)
};
using HlipCommand = HlipCommandTpl<double>;

/// A command after clipping, with what was asked for and which components were clipped.
template <typename Scalar>
struct CommandReportTpl {
  HlipCommandTpl<Scalar> command;    ///< clipped command, the one used
  HlipCommandTpl<Scalar> requested;  ///< command as given
  bool vx_clipped = false;
  bool vy_clipped = false;
  bool wz_clipped = false;
  bool z0_clipped = false;
  bool any_clipped() const { return vx_clipped || vy_clipped || wz_clipped || z0_clipped; }
};
using CommandReport = CommandReportTpl<double>;

/// Clips each command component to its limits and reports which ones were clipped.
/// @throws NumericalError naming the component if one is not finite
template <typename Scalar>
CommandReportTpl<Scalar> clip_command(const HlipCommandTpl<Scalar>& command,
                                      const CommandLimitsTpl<Scalar>& limits) {
  check_finite(command.vx, "hlip: input 'command.vx'");
  check_finite(command.vy, "hlip: input 'command.vy'");
  check_finite(command.wz, "hlip: input 'command.wz'");
  check_finite(command.z0, "hlip: input 'command.z0'");
  if (!(limits.z0_min > Scalar(0) && limits.z0_min <= limits.z0_max)) {
    throw ConfigError("hlip: command limits need 0 < z0_min <= z0_max");
  }
  CommandReportTpl<Scalar> report;
  report.requested = command;
  const auto vx = clip_symmetric(command.vx, limits.vx_max);
  const auto vy = clip_symmetric(command.vy, limits.vy_max);
  const auto wz = clip_symmetric(command.wz, limits.wz_max);
  report.command.vx = vx.value;
  report.command.vy = vy.value;
  report.command.wz = wz.value;
  report.vx_clipped = vx.clipped;
  report.vy_clipped = vy.clipped;
  report.wz_clipped = wz.clipped;
  report.command.z0 = command.z0 < limits.z0_min
                          ? limits.z0_min
                          : (command.z0 > limits.z0_max ? limits.z0_max : command.z0);
  report.z0_clipped = report.command.z0 != command.z0;
  return report;
}

/// Settings of the 3D HLIP planner. Defaults: the paper's values (paper Table I).
template <typename Scalar>
struct Hlip3dParametersTpl {
  HlipParametersTpl<Scalar> hlip;        ///< T_SSP = 0.35 s, T_DSP = 0, g
  StepLimitsTpl<Scalar> step_limits;     ///< ux_max 0.6 m, uy_max 0.4 m
  CommandLimitsTpl<Scalar> command_limits;
  SwingParametersTpl<Scalar> swing;      ///< z_apex 0.08 m, z_foot_offset 0, order 7
  Scalar hip_bias = Scalar(0.3);         ///< [m] b, nominal foot-to-foot lateral distance
  FootPlacementGain gain = FootPlacementGain::kDeadbeat;  ///< as coded
  LqrWeightsTpl<Scalar> lqr;             ///< used only with gain == kLqr
  /// Extension (off = as coded: the HLIP never plans a turn,
  /// docs/method/hlip.md#3d-composition-and-frames): plan the yaw-rate command into the footholds. Step j of the horizon lives in a frame of yaw
  /// psi_j = psi_st + w_z j T_SSP, the LIP state is rotated into it at each reset, and the
  /// knots carry the heading psi(t) = psi_st + w_z (phase + t) for the torso and feet.
  bool plan_turns = false;
};
using Hlip3dParameters = Hlip3dParametersTpl<double>;

/// 3D HLIP state: sagittal and lateral (p, v) of the COM relative to the stance foot, in the
/// stance-yaw frame.
template <typename Scalar>
struct Hlip3dStateTpl {
  Vector2<Scalar> sagittal = Vector2<Scalar>::Zero();  ///< (p_x, v_x)
  Vector2<Scalar> lateral = Vector2<Scalar>::Zero();   ///< (p_y, v_y)
};
using Hlip3dState = Hlip3dStateTpl<double>;

/// Both planes flowed by tau with the same lambda.
template <typename Scalar>
Hlip3dStateTpl<Scalar> ssp_flow(const Hlip3dStateTpl<Scalar>& x, const Scalar& lambda,
                                const Scalar& tau) {
  const Matrix2<Scalar> E = ssp_flow_matrix(lambda, tau);
  return Hlip3dStateTpl<Scalar>{E * x.sagittal, E * x.lateral};
}

/// The step taken at the end of one SSP: prediction, target, law and clip.
template <typename Scalar>
struct StepDecisionTpl {
  Hlip3dStateTpl<Scalar> predicted_pre_impact;  ///< x-_R = e^{A (T_SSP - tau_first)} x_first
  Hlip3dStateTpl<Scalar> desired_pre_impact;    ///< x-_H: P1 in x, P2 in y
  Vector2<Scalar> u_nominal = Vector2<Scalar>::Zero();  ///< (v_x,d T, u*) [m]
  ClippedTpl<Scalar> ux;  ///< sagittal step after the law, clipped to ux_max
  ClippedTpl<Scalar> uy;  ///< lateral step after the law, clipped to uy_max
  /// Clipped step in the stance-yaw frame [m].
  Vector2<Scalar> u_local() const { return Vector2<Scalar>(ux.value, uy.value); }
};
using StepDecision = StepDecisionTpl<double>;

/// Step decision for the SSP whose first knot has state x_first at phase tau_first
/// (docs/method/hlip.md#lip-propagation-across-the-horizon).
/// @param swing foot that swings in this SSP (picks u_L or u_R of the P2 orbit)
/// @param command clipped command; c and gains for its z0
template <typename Scalar>
StepDecisionTpl<Scalar> decide_step(const Hlip3dStateTpl<Scalar>& x_first, const Scalar& tau_first,
                                    Foot swing, const HlipCommandTpl<Scalar>& command,
                                    const HlipConstantsTpl<Scalar>& c,
                                    const FeedbackGainsTpl<Scalar>& gains,
                                    const Hlip3dParametersTpl<Scalar>& params) {
  StepDecisionTpl<Scalar> out;
  // prediction to the end of the SSP; a short backward flow when tau_first > T_SSP (lag)
  out.predicted_pre_impact = ssp_flow(x_first, c.lambda, c.t_ssp - tau_first);
  // orbit targets: P1 sagittal, P2 lateral with u* of the swinging foot
  const Scalar u_star = p2_nominal_step(swing, command.vy, params.hip_bias, c);
  out.desired_pre_impact.sagittal = p1_orbit_pre_impact(command.vx, c);
  out.desired_pre_impact.lateral = p2_orbit_pre_impact(u_star, command.vy, c);
  out.u_nominal = Vector2<Scalar>(p1_nominal_step(command.vx, c), u_star);
  // feedback law, then the symmetric clip
  const Scalar ux = foot_placement(out.u_nominal(0), out.predicted_pre_impact.sagittal,
                                   out.desired_pre_impact.sagittal, gains);
  const Scalar uy = foot_placement(out.u_nominal(1), out.predicted_pre_impact.lateral,
                                   out.desired_pre_impact.lateral, gains);
  out.ux = clip_symmetric(ux, params.step_limits.ux_max);
  out.uy = clip_symmetric(uy, params.step_limits.uy_max);
  return out;
}

/// One element of Lambda: a single-support phase of the planned horizon.
template <typename Scalar>
struct PlannedStepTpl {
  int step = 0;                ///< global step counter n of this SSP
  Foot stance = Foot::kRight;  ///< stance foot
  Foot swing = Foot::kLeft;    ///< swing foot
  int first_knot = 0;          ///< first horizon knot of this SSP
  std::vector<Scalar> phases;  ///< [s] I: phase of each knot of this SSP
  std::vector<Hlip3dStateTpl<Scalar>> states;  ///< C: LIP state at each knot (local frame)
  Vector3<Scalar> p_stance_W = Vector3<Scalar>::Zero();        ///< [m] stance foot point
  Vector3<Scalar> p_swing_start_W = Vector3<Scalar>::Zero();   ///< [m] swing lift-off point
  Vector3<Scalar> p_swing_target_W = Vector3<Scalar>::Zero();  ///< [m] swing touchdown point
  StepDecisionTpl<Scalar> decision;                    ///< prediction, targets, step, clip
  Vector2<Scalar> u_W = Vector2<Scalar>::Zero();       ///< [m] clipped step in the world
  Scalar yaw = Scalar(0);  ///< [rad] psi_j of this step's frame (psi_st unless plan_turns)
  int num_knots() const { return static_cast<int>(phases.size()); }
};
using PlannedStep = PlannedStepTpl<double>;

/// The plan at one horizon knot, flattened for consumers (reference generator, plots).
template <typename Scalar>
struct KnotPlanTpl {
  int step_index = 0;          ///< index into HybridSolution::steps
  Scalar phase = Scalar(0);    ///< [s] phase within the SSP
  Foot stance = Foot::kRight;  ///< stance foot at this knot
  Hlip3dStateTpl<Scalar> state;  ///< LIP state relative to the stance foot (local frame)
  Vector3<Scalar> p_stance_W = Vector3<Scalar>::Zero();  ///< [m] stance foot point
  Vector3<Scalar> p_swing_W = Vector3<Scalar>::Zero();   ///< [m] swing foot on its Bezier curve
  Vector3<Scalar> v_swing_W = Vector3<Scalar>::Zero();   ///< [m/s] swing foot velocity
  /// [m] COM point: stance + R_z(psi)(p_x, p_y, 0) + (0, 0, z0) (docs/method/hlip.md#task-space-targets)
  Vector3<Scalar> p_com_W = Vector3<Scalar>::Zero();
  Vector3<Scalar> v_com_W = Vector3<Scalar>::Zero();    ///< [m/s] R_z(psi)(v_x, v_y, 0)
  /// [rad] headings at this knot: torso psi(t), stance foot psi_j, swing foot moving from
  /// psi_{j-1} to psi_{j+1}; all psi_st unless plan_turns
  Scalar yaw = Scalar(0);
  Scalar stance_yaw = Scalar(0);
  Scalar swing_yaw = Scalar(0);
};
using KnotPlan = KnotPlanTpl<double>;

/// chi(x0) = (Lambda, I, C) over the horizon, plus everything it was computed from.
template <typename Scalar>
struct HybridSolutionTpl {
  HlipConstantsTpl<Scalar> constants;  ///< lambda, orbits and gains for the clipped z0
  FeedbackGainsTpl<Scalar> gains;      ///< gains used by the law
  CommandReportTpl<Scalar> command;    ///< clipped command and what was clipped
  Scalar yaw = Scalar(0);              ///< [rad] psi_st of the stance-yaw frame
  Scalar dt = Scalar(0);               ///< [s] knot spacing
  Hlip3dStateTpl<Scalar> initial_state;          ///< x0 in the stance-yaw frame
  std::vector<PlannedStepTpl<Scalar>> steps;     ///< Lambda
  std::vector<KnotPlanTpl<Scalar>> knots;        ///< N + 1 knots
  /// true if some planned step was clipped by the step limits
  bool any_step_clipped() const {
    for (const auto& s : steps) {
      if (s.decision.ux.clipped || s.decision.uy.clipped) return true;
    }
    return false;
  }
};
using HybridSolution = HybridSolutionTpl<double>;

/// Closed-loop LIP prediction across the horizon
/// (docs/method/hlip.md#lip-propagation-across-the-horizon).
/// 1. x0: COM minus the stance foot, rotated by R_z(psi_st)^T, at phase t_ph;
/// 2. per step: flow to every knot; predict the pre-impact state; orbit targets; law; clip;
///    foot bookkeeping (step 0 swings from the measured lift-off point, later steps from the
///    previous stance; every stance and target point has z = z_off); reset p+ = p-_R - u,
///    v+ = v-_R and flow to the next step's first phase.
/// @param clock started gait clock (its phase, stance foot, p_st, p_sw0 and psi_st are used)
/// @param p_com_W, v_com_W measured whole-body COM position and velocity in W (the prediction uses the
///        true COM, not static_com)
/// @param num_intervals N (N + 1 knots), dt knot spacing [s]
/// @throws NumericalError on non-finite input, ConfigError for T_DSP != 0 or bad settings,
///         Error if the clock has not started
template <typename Scalar>
HybridSolutionTpl<Scalar> plan_horizon(const GaitClockTpl<Scalar>& clock,
                                       const Vector3<std::type_identity_t<Scalar>>& p_com_W,
                                       const Vector3<std::type_identity_t<Scalar>>& v_com_W,
                                       const HlipCommandTpl<Scalar>& command, int num_intervals,
                                       const Scalar& dt,
                                       const Hlip3dParametersTpl<Scalar>& params) {
  if (!clock.started()) throw LogicError("hlip: plan_horizon needs a started gait clock");
  check_all_finite(p_com_W, "hlip: input 'p_com_W'");
  check_all_finite(v_com_W, "hlip: input 'v_com_W'");
  check_all_finite(clock.p_stance_W, "hlip: input 'clock.p_stance_W'");
  check_all_finite(clock.p_swing_start_W, "hlip: input 'clock.p_swing_start_W'");
  check_finite(clock.yaw_stance, "hlip: input 'clock.yaw_stance'");
  check_finite(clock.phase, "hlip: input 'clock.phase'");
  if (params.hlip.t_dsp != Scalar(0)) {
    throw ConfigError("hlip: plan_horizon supports T_DSP = 0 only (the knots live in [0, T_SSP))");
  }

  HybridSolutionTpl<Scalar> out;
  out.command = clip_command(command, params.command_limits);
  const HlipCommandTpl<Scalar>& cmd = out.command.command;
  // lambda, orbits and gains are recomputed from the commanded height every tick
  out.constants = compute_hlip_constants(cmd.z0, params.hlip);
  const HlipConstantsTpl<Scalar>& c = out.constants;
  out.gains = feedback_gains(params.gain, c, params.lqr);
  out.yaw = clock.yaw_stance;
  out.dt = dt;
  const Scalar z_off = params.swing.ground_offset;
  // heading change per step: w_z T_SSP when turns are planned (T_DSP = 0)
  const Scalar yaw_per_step = params.plan_turns ? cmd.wz * c.t_ssp : Scalar(0);
  const Scalar yaw_rate = params.plan_turns ? cmd.wz : Scalar(0);
  const Matrix2<Scalar> R = internal::rot_2d(out.yaw);

  // 1. initial state in the stance-yaw frame
  const Vector2<Scalar> p_rel = R.transpose() * (p_com_W - clock.p_stance_W).template head<2>();
  const Vector2<Scalar> v_rel = R.transpose() * v_com_W.template head<2>();
  out.initial_state.sagittal = Vector2<Scalar>(p_rel(0), v_rel(0));
  out.initial_state.lateral = Vector2<Scalar>(p_rel(1), v_rel(1));

  const auto partition = partition_horizon(clock.phase, dt, num_intervals, c.t_ssp);
  Hlip3dStateTpl<Scalar> x_first = out.initial_state;
  out.steps.resize(partition.size());
  out.knots.reserve(static_cast<std::size_t>(num_intervals) + 1);
  for (std::size_t j = 0; j < partition.size(); ++j) {
    PlannedStepTpl<Scalar>& step = out.steps[j];
    step.step = clock.step + static_cast<int>(j);
    step.stance = j % 2 == 0 ? clock.stance : other_foot(clock.stance);
    step.swing = other_foot(step.stance);
    step.first_knot = partition[j].first_knot;
    step.phases = partition[j].phases;
    const Scalar tau_first = step.phases.front();
    step.yaw = out.yaw + Scalar(static_cast<int>(j)) * yaw_per_step;
    const Matrix2<Scalar> R_j = internal::rot_2d(step.yaw);

    // 2.1 continuous solution at the knots of this step
    for (const Scalar& tau : step.phases) {
      step.states.push_back(ssp_flow(x_first, c.lambda, tau - tau_first));
    }
    // 2.2-2.4 prediction, targets, law and clip
    step.decision = decide_step(x_first, tau_first, step.swing, cmd, c, out.gains, params);
    step.u_W = R_j * step.decision.u_local();

    // 2.5 foot bookkeeping
    if (j == 0) {
      step.p_stance_W = Vector3<Scalar>(clock.p_stance_W.x(), clock.p_stance_W.y(), z_off);
      step.p_swing_start_W = clock.p_swing_start_W;
    } else {
      step.p_stance_W = out.steps[j - 1].p_swing_target_W;
      step.p_swing_start_W = out.steps[j - 1].p_stance_W;
    }
    step.p_swing_target_W = step.p_stance_W;
    step.p_swing_target_W.template head<2>() += step.u_W;

    // per-knot flattening: swing curve and COM point
    for (int i = 0; i < step.num_knots(); ++i) {
      KnotPlanTpl<Scalar> knot;
      knot.step_index = static_cast<int>(j);
      knot.phase = step.phases[static_cast<std::size_t>(i)];
      knot.stance = step.stance;
      knot.state = step.states[static_cast<std::size_t>(i)];
      knot.p_stance_W = step.p_stance_W;
      const SwingSampleTpl<Scalar> swing = swing_foot_trajectory(
          step.p_swing_start_W, step.p_swing_target_W, knot.phase, c.t_ssp, params.swing);
      knot.p_swing_W = swing.position;
      knot.v_swing_W = swing.velocity;
      const Vector2<Scalar> offset =
          R_j * Vector2<Scalar>(knot.state.sagittal(0), knot.state.lateral(0));
      const Vector2<Scalar> velocity =
          R_j * Vector2<Scalar>(knot.state.sagittal(1), knot.state.lateral(1));
      knot.yaw = step.yaw + yaw_rate * knot.phase;
      knot.stance_yaw = step.yaw;
      knot.swing_yaw = step.yaw + yaw_per_step * (Scalar(2) * knot.phase / c.t_ssp - Scalar(1));
      knot.p_com_W = step.p_stance_W + Vector3<Scalar>(offset(0), offset(1), c.z0);
      knot.v_com_W = Vector3<Scalar>(velocity(0), velocity(1), Scalar(0));
      out.knots.push_back(knot);
    }

    // 2.6 reset with the clipped step, then flow to the next step's first phase
    if (j + 1 < partition.size()) {
      Hlip3dStateTpl<Scalar> x_plus = step.decision.predicted_pre_impact;
      x_plus.sagittal(0) -= step.decision.ux.value;
      x_plus.lateral(0) -= step.decision.uy.value;
      if (params.plan_turns) {
        // express the state in the next step's frame, turned by yaw_per_step
        const Matrix2<Scalar> R_back = internal::rot_2d(Scalar(-yaw_per_step));
        const Vector2<Scalar> p = R_back * Vector2<Scalar>(x_plus.sagittal(0), x_plus.lateral(0));
        const Vector2<Scalar> v = R_back * Vector2<Scalar>(x_plus.sagittal(1), x_plus.lateral(1));
        x_plus.sagittal = Vector2<Scalar>(p(0), v(0));
        x_plus.lateral = Vector2<Scalar>(p(1), v(1));
      }
      x_first = ssp_flow(x_plus, c.lambda, partition[j + 1].phases.front());
    }
  }
  return out;
}

}  // namespace cimpc::hlip
