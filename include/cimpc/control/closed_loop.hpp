#pragma once

// A walking run in closed loop: scenario -> controller -> simulator, with its metrics.

#include <numbers>
#include <optional>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/control/hlip_controller.hpp"
#include "cimpc/control/mpc_controller.hpp"
#include "cimpc/control/run_metrics.hpp"
#include "cimpc/control/scenario.hpp"
#include "cimpc/control/similarity.hpp"
#include "cimpc/control/state_estimate.hpp"
#include "cimpc/control/state_estimator.hpp"
#include "cimpc/control/walker_parameters.hpp"
#include "cimpc/control/walking_controller.hpp"
#include "cimpc/sim/make_simulator.hpp"

namespace cimpc::control {

/// The controller of a kind. The MPC's model is `model` as given: it never sees the
/// simulator's mass errors or terrain.
inline std::unique_ptr<WalkingController> make_controller(ControllerKind kind, const Biped& biped,
                                                          const Scenario& scenario,
                                                          const WalkerParameters& params) {
  if (kind == ControllerKind::kHlip) return std::make_unique<HlipController>(biped, params);
  return std::make_unique<MpcController>(biped, scenario.controller_environment, params,
                                         kind == ControllerKind::kMpc);
}

namespace internal {

/// A log row of the simulator's state after a step.
inline LogRow log_row(const sim::SimulatorInterface& simulator, const hlip::HlipCommand& command, double heading,
                      double controller_ms) {
  LogRow row;
  row.t = simulator.time();
  row.q = simulator.q();
  row.v = simulator.v();
  row.tau = simulator.applied_force();
  row.command = command;
  row.heading = heading;
  row.contact_force_W.reserve(simulator.contacts().size());
  row.contact_normal_force.reserve(simulator.contacts().size());
  for (const auto& c : simulator.contacts()) {
    row.contact_force_W.push_back(c.force_W);
    row.contact_normal_force.push_back(c.normal_force);
  }
  row.controller_ms = controller_ms;
  return row;
}

}  // namespace internal

/// Runs a scenario in closed loop on a biped: controller -> implicit joint PD in the simulator,
/// starting from the biped's standing configuration. The settings (and the scenario's commanded
/// COM heights) are scaled from settings.reference_robot to the biped by dynamic similarity
/// (control/similarity.hpp); the commanded speeds are the scenario's.
/// A fall is the torso going below fall_height or the simulator's numerical failure
/// (SimulationError), with its cause. The controller's own failures (a failed or non-finite
/// solve, an unusable state estimate) are counted in the summary and survived with the last
/// good plan; any other exception is a bug and propagates.
inline RunResult run_closed_loop(const Biped& biped, const Scenario& scenario,
                                 ControllerKind controller, const WalkerParameters& settings,
                                 const std::function<void(double)>& progress = nullptr) {
  scenario.validate();
  settings.validate();
  const Model& model = biped.model;
  const SizeRatio size = size_ratio(settings.reference_robot, biped);
  const WalkerParameters params = scaled_settings(settings, size);
  const Eigen::VectorXd kp = params.kp.resolve(model, biped.description, "pd.kp");
  const Eigen::VectorXd kd = params.kd.resolve(model, biped.description, "pd.kd");
  const std::unique_ptr<sim::SimulatorInterface> engine =
      sim::make_simulator(perturb_link_masses(scale_link_masses(model, scenario.link_mass_scale),
                                         scenario.link_mass_factors),
                     scenario.environment, params.simulator);
  sim::SimulatorInterface& simulator = *engine;
  simulator.set_state(biped.q_standing(), Eigen::VectorXd::Zero(model.nv));
  const std::unique_ptr<WalkingController> ctrl = make_controller(controller, biped, scenario, params);
  const double dt = params.simulator.time_step;
  // bounded so that the step count fits and the per-step records stay below a few GB
  constexpr double kMaxSteps = 3.6e7;  // one hour at 0.1 ms
  const double step_count = std::round(scenario.duration / dt);
  if (!(step_count >= 1 && step_count <= kMaxSteps)) {
    std::ostringstream msg;
    msg << "run_closed_loop: " << scenario.duration << " s at time_step " << dt << " s is " << step_count
        << " steps; a run needs 1 to " << kMaxSteps << " steps";
    throw ConfigError(msg.str());
  }
  const int steps = static_cast<int>(step_count);
  RunResult result;
  for (const auto& s : model.contact_spheres) result.sphere_names.push_back(s.name);
  RunMetrics metrics(RunMetrics::sphere_uses(model, biped.description), scenario.hold_start, scenario.hold_end,
                     static_cast<std::size_t>(steps));
  const double log_rows = params.log_period > 0 ? scenario.duration / params.log_period : steps;
  result.log.reserve(static_cast<std::size_t>(std::min<double>(log_rows, steps)) + 2);
  result.replans.reserve(static_cast<std::size_t>(steps));
  internal::StateMeasurement measurement(scenario.state_noise_std, scenario.state_noise_on_quaternion,
                                         scenario.seed);
  const bool noise_reaches_mpc = scenario.state_noise_reach == StateNoiseReach::kWholeController;
  std::optional<StateEstimator> estimator;
  if (params.estimator.enabled) estimator.emplace(model, params.estimator, params.simulator.time_step);
  const Eigen::VectorXd q_start = simulator.q();
  const auto wall_start = std::chrono::steady_clock::now();
  double heading = 0.0;  // integrated commanded yaw
  double next_log = 0;

  sim::PdTarget target{biped.q_standing(), Eigen::VectorXd::Zero(model.nv), kp, kd};
  // per-step buffers, reused: the loop allocates only when it replans or logs
  Eigen::VectorXd q_meas(model.nq), v_meas(model.nv), tau_applied(model.nv);
  // the last measurement before t = 0 is the resting start state (read without noise, so the
  // noise stream is the same): what a stale-state fault from t = 0 freezes
  q_meas = simulator.q();
  v_meas = simulator.v();
  if (estimator) {
    // the robot rests in its start pose while the estimator settles (the simulator does not
    // step; the scenario's state faults start at t = 0). Bounded like the run itself.
    const double settle_steps = std::round(params.estimator.settle_time / dt);
    if (!(settle_steps <= kMaxSteps)) {
      std::ostringstream msg;
      msg << "run_closed_loop: estimator.settle_time " << params.estimator.settle_time << " s at time_step " << dt
          << " s is " << settle_steps << " steps; the limit is " << kMaxSteps;
      throw ConfigError(msg.str());
    }
    for (int k = 0; k < static_cast<int>(settle_steps); ++k) {
      measurement.read(simulator, q_meas, v_meas);
      estimator->update(q_meas, v_meas);
    }
  }
  // the state before the last step: where a numerical failure of the simulator leaves the robot
  Eigen::VectorXd q_before(model.nq);
  bool simulator_failed = false;
  // faster than this, the simulated state has left physics (a blow-up, e.g. a mass matrix
  // going singular over the next steps): the simulator's numerical failure
  constexpr double kDivergedSpeed = 1e3;  // [m/s, rad/s]
  const ControllerFaults& faults = scenario.faults;
  ctrl->inject_solve_failures(faults.solve_failure_every);
  double measured_at = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double t = simulator.time();
    hlip::HlipCommand command = scenario.command_at(t);
    command.z0 *= size.length;
    heading += command.wz * dt;
    // the controller's estimate, with the scenario's injected faults: frozen (stale) or NaN
    if (!(t >= faults.stale_state_start && t < faults.stale_state_end)) {
      measurement.read(simulator, q_meas, v_meas);
      measured_at = t;
    }
    if (t >= faults.nan_state_start && t < faults.nan_state_end) {
      q_meas.setConstant(std::numeric_limits<double>::quiet_NaN());
      v_meas.setConstant(std::numeric_limits<double>::quiet_NaN());
    }
    ctrl->set_measurement_time(measured_at);
    // what the controller reads: the measurement, or the estimator's filtered state
    if (estimator) estimator->update(q_meas, v_meas);
    const bool estimated = estimator && estimator->initialized();
    const Eigen::VectorXd& q_state = estimated ? estimator->q() : q_meas;
    const Eigen::VectorXd& v_state = estimated ? estimator->v() : v_meas;
    const auto tic = std::chrono::steady_clock::now();
    // PD targets hold the current pose unless the controller sets them (buffers reused)
    target.q_ref = simulator.q();
    target.v_ref.setZero();
    scenario.push_force_at(t, tau_applied);
    // time of each replan: reference (+ MPC solve), what solve_ms_* in the summary report.
    // The controllers handle their own failures (they keep their last good plan); whatever
    // else escapes update() is a bug and leaves this function, it is not a fall.
    const Eigen::VectorXd& q_initial = noise_reaches_mpc ? q_state : simulator.q();
    const Eigen::VectorXd& v_initial = noise_reaches_mpc ? v_state : simulator.v();
    if (ctrl->update(t, q_state, v_state, q_initial, v_initial, command, heading, target, tau_applied)) {
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tic).count();
      metrics.add_controller_time(ms);
      result.replans.push_back(ReplanRecord{t, ms, ctrl->last_iterations()});
    }
    q_before = simulator.q();
    try {
      simulator.step(tau_applied, &target);
    } catch (const NumericalError& e) {  // SimulationError: the simulator's numerical failure
      result.summary.fell = true;
      result.summary.fall_cause = FallCause::kSimulator;
      result.summary.failure = e.what();
      simulator_failed = true;
      break;
    }
    if (const double speed = simulator.v().cwiseAbs().maxCoeff(); !(speed <= kDivergedSpeed)) {
      std::ostringstream msg;
      msg << "simulator: the state diverged at t = " << simulator.time() << " s (a velocity of " << speed
          << ", the limit is " << kDivergedSpeed << " m/s or rad/s)";
      result.summary.fell = true;
      result.summary.fall_cause = FallCause::kSimulator;
      result.summary.failure = msg.str();
      simulator_failed = true;
      break;
    }
    if (simulator.q()[hlip::BodyLayout::kBasePositionQ + 2] < params.fall_height) {
      result.summary.fell = true;
      result.summary.fall_cause = FallCause::kHeight;
      result.summary.failure = "torso origin below " + std::to_string(params.fall_height) + " m";
      break;
    }
    metrics.add_step(t, command, heading, simulator.v(), simulator.contacts());
    if (t + 1e-12 >= next_log) {
      result.log.push_back(internal::log_row(simulator, command, heading, metrics.last_controller_ms()));
      next_log += params.log_period;
      if (progress) progress(simulator.time());
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  RunSummary& s = result.summary;
  s.simulator = sim::simulator_engine_name(params.simulator.engine);
  s.solver_failures = ctrl->solver_failures();
  s.state_faults = ctrl->state_faults();
  metrics.summarize(s);
  s.duration_s = simulator.time();
  // after a numerical failure the simulator's state is not the robot's: the last good one is
  const Eigen::VectorXd& q_end = simulator_failed ? q_before : simulator.q();
  s.distance_m = (q_end.segment<2>(4) - q_start.segment<2>(4)).norm();
  s.real_time_factor = wall_s > 0 ? s.duration_s / wall_s : 0.0;
  Data data(model);
  forward_kinematics(model, data, q_end);
  const double yaw = internal::yaw_of(data.X_WB[1].R);
  s.final_heading_error_deg = std::abs(std::remainder(yaw - heading, 2 * std::numbers::pi)) * 180.0 / std::numbers::pi;
  return result;
}

}  // namespace cimpc::control
