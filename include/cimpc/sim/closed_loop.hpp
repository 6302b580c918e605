#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "cimpc/algorithm/center_of_mass.hpp"
#include "cimpc/algorithm/jacobian.hpp"
#include "cimpc/hlip/reference_generator.hpp"
#include "cimpc/idto/trajectory_optimizer.hpp"
#include "cimpc/sim/scenario.hpp"
#include "cimpc/sim/simulator.hpp"

namespace cimpc::sim {

/// Which controller closes the loop (hlip-reference.md §12).
enum class ControllerKind {
  kHlip,      ///< HLIP-only baseline: the reference of knot 0 tracked by joint PD, no feed-forward
  kProposed,  ///< HLIP reference blended with standing, tracked by the CI-MPC (IDTO) at 50 Hz
  kMpc,       ///< CI-MPC only: the standing reference with the base moving at the command
};

inline ControllerKind parse_controller(const std::string& name) {
  if (name == "hlip") return ControllerKind::kHlip;
  if (name == "proposed") return ControllerKind::kProposed;
  if (name == "mpc") return ControllerKind::kMpc;
  throw ConfigError("unknown controller '" + name + "' (expected hlip, proposed or mpc)");
}

/// The CI-MPC set-up of hlip-reference.md §10 (weights of the paper's Table III).
struct MpcParameters {
  int num_steps = 25;            ///< N (the issue's and the paper table's value; as coded 20)
  double time_step = 0.05;       ///< [s]
  int iterations = 3;            ///< per solve
  double replan_period = 0.02;   ///< [s] of simulated time (50 Hz)
  idto::SolverParameters solver;
  Eigen::VectorXd Qq, Qv, R, Qf_q, Qf_v;  ///< size nv each
  /// the paper's terminal weights are the running ones scaled: Qf_q = s_q Qq, Qf_v = s_v Qv
  double terminal_q_scaling = 10.0, terminal_v_scaling = 10.0;

  static MpcParameters paper_defaults() {
    MpcParameters m;
    m.solver.max_iterations = m.iterations;
    m.solver.trust_region_initial = 10.0;
    m.solver.trust_region_max = 1e5;
    m.solver.scaling = true;
    m.solver.equality_constraints = false;  // base forces are only penalized (R = 100)
    m.solver.contact.stiffness = 2000.0;
    m.solver.contact.smoothing = 0.008;
    m.solver.contact.dissipation_velocity = 0.1;
    m.solver.contact.friction_coefficient = 0.5;
    m.solver.contact.stiction_velocity = 0.5;
    m.Qq = Eigen::VectorXd::Zero(24);
    m.Qv = Eigen::VectorXd::Zero(24);
    m.R = Eigen::VectorXd::Zero(24);
    // base: the quaternion weight 4 acts on the rotation vector as 4 / 4 (|dQ|^2 = |theta|^2 / 4)
    m.Qq.head<3>().setConstant(1.0);
    m.Qv.head<3>().setConstant(0.4);
    m.Qq.segment<3>(3).setConstant(1.0);
    m.Qv.segment<3>(3).setConstant(0.1);
    m.R.head<6>().setConstant(100.0);
    const double leg_q[5] = {0.4, 0.4, 0.4, 0.3, 0.8}, leg_v[5] = {0.03, 0.03, 0.03, 0.03, 0.08};
    const double leg_r[5] = {0.001, 0.001, 0.001, 0.001, 0.0005};
    const double arm_q[4] = {0.1, 0.1, 0.01, 0.01}, arm_v[4] = {0.01, 0.01, 0.001, 0.003};
    for (int side = 0; side < 2; ++side) {
      const int leg = 6 + 9 * side;
      for (int j = 0; j < 5; ++j) {
        m.Qq[leg + j] = leg_q[j];
        m.Qv[leg + j] = leg_v[j];
        m.R[leg + j] = leg_r[j];
      }
      for (int j = 0; j < 4; ++j) {
        m.Qq[leg + 5 + j] = arm_q[j];
        m.Qv[leg + 5 + j] = arm_v[j];
        m.R[leg + 5 + j] = 0.005;
      }
    }
    m.Qf_q = m.terminal_q_scaling * m.Qq;
    m.Qf_v = m.terminal_v_scaling * m.Qv;
    return m;
  }
};

/// Settings of the closed loop on Achilles (defaults: paper-config.yaml, written here).
struct WalkerParameters {
  SimulatorParameters simulator;
  /// joint PD gains per velocity index (hlip-reference.md §11.1)
  Eigen::VectorXd kp, kd;
  Eigen::VectorXd q_standing;  ///< q0, size 25
  hlip::ReferenceGeneratorParameters reference;
  hlip::GaitParameters gait;
  MpcParameters mpc = MpcParameters::paper_defaults();
  /// Footholds, torso and base of the MPC's reference follow the yaw-rate command
  /// (hlip::Hlip3dParameters::plan_turns with BaseReferenceMode::kTurning). Off gives the
  /// paper's code: scripted base, turning left to the MPC alone (it then barely turns).
  bool plan_turns = true;
  /// [1/s] heading hold: the controller is given w_z + k (psi_cmd - psi), psi_cmd the integral
  /// of the commanded yaw rate, so that heading errors (a turn that lags) do not accumulate.
  /// 0 passes the yaw-rate command through unchanged.
  double heading_gain = 1.0;
  double fall_height = 0.1;       ///< [m] the run is a fall when the torso origin goes below
  double log_period = 0.01;       ///< [s] between log rows

  static WalkerParameters paper_defaults() {
    WalkerParameters p;
    p.kp = Eigen::VectorXd::Zero(24);
    p.kd = Eigen::VectorXd::Zero(24);
    const double leg_kp[5] = {800, 800, 800, 900, 150}, leg_kd[5] = {10, 10, 10, 10, 1};
    const double arm_kp = 100, arm_kd = 5;
    for (int side = 0; side < 2; ++side) {
      const int leg = 6 + 9 * side;
      for (int j = 0; j < 5; ++j) {
        p.kp[leg + j] = leg_kp[j];
        p.kd[leg + j] = leg_kd[j];
      }
      for (int j = 0; j < 4; ++j) {
        p.kp[leg + 5 + j] = arm_kp;
        p.kd[leg + 5 + j] = arm_kd;
      }
    }
    p.q_standing.resize(25);
    p.q_standing << 1.0, -0.0, 0.0031, -0.0, 0.0, 0.0, 0.9501, 0.0, -0.0002, -0.4752, 1.0012,
        -0.5245, 0.0001, 0.0, 0.0, 0.0, -0.0, 0.0002, -0.4752, 1.0012, -0.5245, 0.0001, 0.0, 0.0,
        0.0;
    p.q_standing.head<4>().normalize();
    // the HLIP-only baseline re-plans every simulator step over 3 knots 5 ms apart (§12)
    p.reference.options.num_intervals = 2;
    p.reference.options.dt = 0.005;
    p.reference.options.alpha_override = 1.0;
    return p;
  }
};

/// One row of the log.
struct LogRow {
  double t = 0;
  Eigen::VectorXd q, v, tau;
  hlip::HlipCommand command;
  std::vector<Eigen::Vector3d> contact_force_W;  ///< per model contact sphere
  double controller_ms = 0;                       ///< time of the last replan
};

/// What summary.json reports.
struct RunSummary {
  bool fell = false;
  std::string failure;  ///< why the run stopped early, empty otherwise
  double duration_s = 0;
  double distance_m = 0;
  double mean_abs_vx_error_hold = 0;
  double rms_vx_error_hold = 0;
  double heel_first_fraction = 0;
  double toe_first_fraction = 0;
  int forward_touchdowns = 0, backward_touchdowns = 0;
  double controller_ms_p50 = 0, controller_ms_p99 = 0, controller_ms_max = 0;
  double real_time_factor = 0;
  bool hand_contact = false;
  double final_heading_error_deg = 0;
};

struct RunResult {
  std::vector<LogRow> log;
  RunSummary summary;
  std::vector<std::string> sphere_names;
};

namespace internal {

inline double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

inline double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double idx = p * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(idx));
  const std::size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (idx - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace internal

/// Runs a scenario in closed loop: controller -> implicit joint PD in the simulator.
/// Every error of the simulator or the controller ends the run as a fall, with its message
/// (hlip-reference.md §13: any early stop counts as a fall).
inline RunResult run_closed_loop(const Model& model, const Scenario& scenario,
                                 ControllerKind controller, const WalkerParameters& params,
                                 const std::function<void(double)>& progress = nullptr) {
  scenario.validate();
  CIMPC_CHECK(model.nq == 25 && model.nv == 24, "run_closed_loop: expects the 24-dof Achilles model");
  CIMPC_CHECK_SIZE(params.kp.size(), model.nv, "kp");
  CIMPC_CHECK_SIZE(params.kd.size(), model.nv, "kd");
  const Model plant = scale_link_masses(model, scenario.link_mass_scale);
  Simulator simulator(plant, scenario.environment, params.simulator);
  simulator.set_state(params.q_standing, Eigen::VectorXd::Zero(model.nv));
  Data data(model);
  std::mt19937 rng(scenario.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int left_foot = model.frame_id("left_foot"), right_foot = model.frame_id("right_foot");
  const int ns = static_cast<int>(model.contact_spheres.size());

  RunResult result;
  for (const auto& s : model.contact_spheres) result.sphere_names.push_back(s.name);
  hlip::GaitClock clock;
  std::optional<hlip::LegAnglesPair> previous_legs;
  std::vector<double> controller_ms;
  std::vector<bool> was_active(ns, false);
  // touchdown bookkeeping per foot: which of heel/toe touched first after a flight phase
  std::vector<int> heel_index(2, -1), toe_index(2, -1), hand_index;
  for (int s = 0; s < ns; ++s) {
    const std::string& n = model.contact_spheres[s].name;
    const int side = n.rfind("left", 0) == 0 ? 0 : 1;
    if (n.find("heel") != std::string::npos) heel_index[side] = s;
    else if (n.find("toe") != std::string::npos) toe_index[side] = s;
    else hand_index.push_back(s);
  }
  int heel_first = 0, toe_first = 0;
  double vx_abs_error_sum = 0, vx_sq_error_sum = 0;
  int hold_samples = 0;
  double next_log = 0;
  const Eigen::VectorXd q_start = simulator.q();
  const auto wall_start = std::chrono::steady_clock::now();
  const double dt = params.simulator.time_step;
  const int steps = static_cast<int>(std::round(scenario.duration / dt));
  const double log_rows = params.log_period > 0 ? scenario.duration / params.log_period : steps;
  result.log.reserve(static_cast<std::size_t>(std::min<double>(log_rows, steps)) + 2);
  double heading = 0.0;  // integrated commanded yaw

  // CI-MPC state (controllers proposed and mpc)
  hlip::ReferenceGeneratorParameters mpc_reference = params.reference;
  mpc_reference.options = hlip::ReferenceOptions();
  mpc_reference.hlip.plan_turns = params.plan_turns;
  if (params.plan_turns) {
    mpc_reference.options.base_mode = hlip::BaseReferenceMode::kTurning;
    mpc_reference.options.base_angular_velocity = hlip::BaseAngularVelocity::kFromBaseReference;
  }
  mpc_reference.options.num_intervals = params.mpc.num_steps;
  mpc_reference.options.dt = params.mpc.time_step;
  if (controller == ControllerKind::kMpc) mpc_reference.options.alpha_override = 0.0;
  Eigen::VectorXd hlip_q0 = params.q_standing, hlip_q1 = params.q_standing;
  Eigen::VectorXd plan_q(model.nq), plan_v(model.nv), plan_tau(model.nv);
  double next_replan = 0.0, t_solve = 0.0;
  std::unique_ptr<idto::TrajectoryOptimizer> optimizer;
  idto::Solution mpc_solution;
  idto::SolverStats mpc_stats;
  const Model mpc_model = model;  // the MPC's model never sees mass errors or terrain
  auto solve_mpc = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                       const std::vector<Eigen::VectorXd>& q_nom,
                       const std::vector<Eigen::VectorXd>& v_nom, double now) {
    const int N = params.mpc.num_steps;
    std::vector<Eigen::VectorXd> guess(N + 1);
    if (!optimizer) {
      idto::ProblemDefinition problem;
      problem.num_steps = N;
      problem.time_step = params.mpc.time_step;
      problem.q_init = q;
      problem.v_init = v;
      problem.q_nom = q_nom;
      problem.v_nom = v_nom;
      problem.Qq = params.mpc.Qq;
      problem.Qv = params.mpc.Qv;
      problem.R = params.mpc.R;
      problem.Qf_q = params.mpc.Qf_q;
      problem.Qf_v = params.mpc.Qf_v;
      idto::SolverParameters solver = params.mpc.solver;
      solver.max_iterations = params.mpc.iterations;
      optimizer = std::make_unique<idto::TrajectoryOptimizer>(
          mpc_model, scenario.controller_environment, problem, solver);
      for (int k = 0; k <= N; ++k) guess[k] = q_nom[k];
    } else {
      optimizer->set_initial_state(q, v);
      optimizer->set_nominal(q_nom, v_nom);
      // warm start: the previous plan at (now - its solve time) + k dt
      Eigen::VectorXd v_tmp(model.nv), tau_tmp(model.nv);
      for (int k = 0; k <= N; ++k) {
        guess[k].resize(model.nq);
        idto::interpolate_solution(model, mpc_solution, params.mpc.time_step,
                                   now - t_solve + k * params.mpc.time_step, guess[k], v_tmp, tau_tmp);
      }
    }
    guess[0] = q;
    optimizer->set_initial_guess(guess);
    optimizer->solve(mpc_solution, mpc_stats);
    t_solve = now;
  };

  Simulator::PdTarget target{params.q_standing, Eigen::VectorXd::Zero(model.nv), params.kp, params.kd};
  // per-step buffers, reused: the loop allocates only when it replans or logs
  Eigen::VectorXd q_meas(model.nq), v_meas(model.nv), tau_applied(model.nv);
  for (int i = 0; i < steps; ++i) {
    const double t = simulator.time();
    const hlip::HlipCommand command = scenario.command_at(t);
    heading += command.wz * dt;
    try {
      // the controller's copy of the state, with estimation noise when asked (§13.6)
      q_meas = simulator.q();
      v_meas = simulator.v();
      if (scenario.state_noise_std > 0) {
        for (int k = 4; k < model.nq; ++k) q_meas[k] += scenario.state_noise_std * noise(rng);
        for (int k = 0; k < model.nv; ++k) v_meas[k] += scenario.state_noise_std * noise(rng);
      }
      const auto tic = std::chrono::steady_clock::now();
      // PD targets hold the current pose unless the controller sets them (buffers reused)
      target.q_ref = simulator.q();
      target.v_ref.setZero();
      scenario.push_force_at(t, tau_applied);
      const bool replan = controller == ControllerKind::kHlip || t + 1e-9 >= next_replan;
      if (replan) {
        forward_kinematics(model, data, q_meas, v_meas);
        update_frame_placements(model, data);
        center_of_mass(model, data, true);
        const hlip::FootPose left{data.X_WF[left_foot].p, internal::yaw_of(data.X_WF[left_foot].R)};
        const hlip::FootPose right{data.X_WF[right_foot].p, internal::yaw_of(data.X_WF[right_foot].R)};
        clock = hlip::tick_gait_clock(clock, t, left, right, params.gait);
        const hlip::MeasuredState measured{q_meas, v_meas, data.com, data.v_com};
        hlip::HlipCommand steered = command;
        steered.wz += params.heading_gain *
                      std::remainder(heading - internal::yaw_of(data.X_WB[1].R), 2 * M_PI);
        const hlip::WholeBodyReference ref = hlip::make_whole_body_reference(
            clock, measured, steered, params.q_standing,
            controller == ControllerKind::kHlip ? params.reference : mpc_reference, previous_legs);
        previous_legs = ref.last_legs;
        if (controller == ControllerKind::kHlip) {
          hlip_q0 = ref.reference.q[0];
          hlip_q1 = ref.reference.q[1];
        } else {
          solve_mpc(q_meas, v_meas, ref.reference.q, ref.reference.v, t);
          next_replan += params.mpc.replan_period;
        }
      }
      if (controller == ControllerKind::kHlip) {
        // knot 0 and its forward difference to knot 1 on the legs; arms at zero (§12)
        const double ref_dt = params.reference.options.dt;
        for (int leg_q : {7, 16}) {
          target.q_ref.segment<5>(leg_q) = hlip_q0.segment<5>(leg_q);
          target.v_ref.segment<5>(leg_q - 1) =
              (hlip_q1.segment<5>(leg_q) - hlip_q0.segment<5>(leg_q)) / ref_dt;
        }
        for (int arm_q : {12, 21}) target.q_ref.segment<4>(arm_q).setZero();
      } else {
        // the plan at this time: joints tracked by PD with tau* as feed-forward (§11.1)
        idto::interpolate_solution(model, mpc_solution, params.mpc.time_step, t - t_solve,
                                   plan_q, plan_v, plan_tau);
        target.q_ref.tail(model.nq - 7) = plan_q.tail(model.nq - 7);
        target.v_ref.tail(model.nv - 6) = plan_v.tail(model.nv - 6);
        tau_applied.tail(model.nv - 6) += plan_tau.tail(model.nv - 6);
      }
      // time of each replan: reference (+ MPC solve), what solve_ms_* in the summary report
      if (replan)
        controller_ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tic).count());
      simulator.step(tau_applied, &target);
    } catch (const std::exception& e) {
      result.summary.fell = true;
      result.summary.failure = e.what();
      break;
    }
    const Eigen::VectorXd& q = simulator.q();
    const Eigen::VectorXd& v = simulator.v();
    if (q[6] < params.fall_height) {
      result.summary.fell = true;
      result.summary.failure = "torso origin below " + std::to_string(params.fall_height) + " m";
      break;
    }
    // touchdowns: a foot with neither sphere in contact before, one or both now
    const auto& contacts = simulator.contacts();
    for (int side = 0; side < 2; ++side) {
      const int h = heel_index[side], k = toe_index[side];
      if (h < 0 || k < 0) continue;
      const bool was_airborne = !was_active[h] && !was_active[k];
      if (!was_airborne || !(contacts[h].active || contacts[k].active)) continue;
      if (contacts[h].active && contacts[k].active) continue;  // flat landing: neither
      const bool forward = command.vx > 0.05, backward = command.vx < -0.05;
      if (forward) {
        ++result.summary.forward_touchdowns;
        if (contacts[h].active) ++heel_first;
      } else if (backward) {
        ++result.summary.backward_touchdowns;
        if (contacts[k].active) ++toe_first;
      }
    }
    for (int s : hand_index)
      if (contacts[s].active) result.summary.hand_contact = true;
    for (int s = 0; s < ns; ++s) was_active[s] = contacts[s].active;
    // velocity tracking in the hold phase: base vx in the commanded heading frame
    if (t >= scenario.hold_start && t < scenario.hold_end) {
      const double vx_heading = std::cos(heading) * v[3] + std::sin(heading) * v[4];
      const double err = vx_heading - command.vx;
      vx_abs_error_sum += std::abs(err);
      vx_sq_error_sum += err * err;
      ++hold_samples;
    }
    if (t + 1e-12 >= next_log) {
      LogRow row;
      row.t = simulator.time();
      row.q = q;
      row.v = v;
      row.tau = simulator.applied_force();
      row.command = command;
      row.contact_force_W.reserve(contacts.size());
      for (const auto& c : contacts) row.contact_force_W.push_back(c.force_W);
      row.controller_ms = controller_ms.back();
      result.log.push_back(std::move(row));
      next_log += params.log_period;
      if (progress) progress(simulator.time());
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  RunSummary& s = result.summary;
  s.duration_s = simulator.time();
  s.distance_m = (simulator.q().segment<2>(4) - q_start.segment<2>(4)).norm();
  if (hold_samples > 0) {
    s.mean_abs_vx_error_hold = vx_abs_error_sum / hold_samples;
    s.rms_vx_error_hold = std::sqrt(vx_sq_error_sum / hold_samples);
  }
  if (s.forward_touchdowns > 0) s.heel_first_fraction = double(heel_first) / s.forward_touchdowns;
  if (s.backward_touchdowns > 0) s.toe_first_fraction = double(toe_first) / s.backward_touchdowns;
  s.controller_ms_p50 = internal::percentile(controller_ms, 0.50);
  s.controller_ms_p99 = internal::percentile(controller_ms, 0.99);
  s.controller_ms_max = controller_ms.empty() ? 0.0 : *std::max_element(controller_ms.begin(), controller_ms.end());
  s.real_time_factor = wall_s > 0 ? s.duration_s / wall_s : 0.0;
  forward_kinematics(model, data, simulator.q());
  const double yaw = internal::yaw_of(data.X_WB[1].R);
  s.final_heading_error_deg = std::abs(std::remainder(yaw - heading, 2 * M_PI)) * 180.0 / M_PI;
  return result;
}

}  // namespace cimpc::sim
