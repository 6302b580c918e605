#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cimpc/algorithm/center_of_mass.hpp"
#include "cimpc/algorithm/jacobian.hpp"
#include "cimpc/hlip/reference_generator.hpp"
#include "cimpc/idto/trajectory_optimizer.hpp"
#include "cimpc/sim/scenario.hpp"
#include "cimpc/sim/make_simulator.hpp"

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
  throw ConfigError("unknown controller '" + excerpt(name) + "' (expected hlip, proposed or mpc)");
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

  /// cimpc's defaults, the values of examples/achilles/walker.yaml: the paper's with the
  /// changes of docs/walker.md#changelog, chosen on the tuning draws of the experiment runner
  /// (docs/experiments.md#tuning). examples/achilles/paper.yaml restores the paper's values.
  static WalkerParameters defaults() {
    WalkerParameters p = paper_defaults();
    MpcParameters& m = p.mpc;
    // knots 0.02 s apart (0.5 s horizon): a recovery step's contact timing is resolved
    m.time_step = 0.02;
    m.Qq.head<3>().setConstant(2.5);  // base orientation (rotation vector): an upright torso
    m.Qv.head<3>().setConstant(1.0);  // base angular velocity
    for (const int leg : {6, 15}) {   // hip yaw and ankle pitch of each leg
      m.Qq[leg] = 0.2;
      m.Qq[leg + 4] = 0.3;
      m.Qv[leg + 4] = 0.05;
      m.R[leg + 4] = 0.003;
    }
    m.Qf_q = m.terminal_q_scaling * m.Qq;
    m.Qf_v = m.terminal_v_scaling * m.Qv;
    m.solver.contact.smoothing = 0.005;
    p.reference.hlip.swing.apex_height = 0.06;  // [m]
    // alpha = 1/2 tanh(rho1 (phi - rho2)) + 1/2: the HLIP reference from a smaller command
    // (walking backward at 0.3 m/s starts), still alpha(0) < 0.01 at rest
    p.reference.blend.rho1 = 10.0;
    p.reference.blend.rho2 = 0.3;
    return p;
  }
};

/// One row of the log.
struct LogRow {
  double t = 0;
  Eigen::VectorXd q, v, tau;
  hlip::HlipCommand command;
  double heading = 0;                             ///< integral of the commanded yaw rate [rad]
  std::vector<Eigen::Vector3d> contact_force_W;  ///< per model contact sphere
  std::vector<double> contact_normal_force;      ///< per sphere, along the contact normal [N]
  double controller_ms = 0;                       ///< time of the last replan
};

/// One replan of the controller: when, how long (reference + solve) and how many
/// Gauss-Newton iterations (0 for the HLIP-only controller, which solves nothing).
struct ReplanRecord {
  double t = 0;
  double ms = 0;
  int iterations = 0;
};

/// What summary.json reports.
struct RunSummary {
  std::string simulator = "builtin";  ///< the engine that ran it (simulator_engine_name)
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
  /// replans whose reference or solve failed or was not finite: the last good plan was kept
  int solver_failures = 0;
  /// controller ticks whose state estimate was not finite or older than 50 ms (same handling)
  int state_faults = 0;
};

struct RunResult {
  std::vector<LogRow> log;
  std::vector<ReplanRecord> replans;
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

/// The HLIP side both controllers share: feet and COM from the measured state, the gait clock,
/// the heading hold and the whole-body reference (hlip-reference.md §1 steps 4-6). The clock and
/// the previous leg angles carry over between calls, so call it once per controller tick.
class HlipReferencePlanner {
 public:
  HlipReferencePlanner(const Model& model, const WalkerParameters& params,
                       const hlip::ReferenceGeneratorParameters& reference)
      : model_(model),
        data_(model_),
        left_foot_(model_.frame_id("left_foot")),
        right_foot_(model_.frame_id("right_foot")),
        reference_params_(reference),
        gait_(params.gait),
        q_standing_(params.q_standing),
        heading_gain_(params.heading_gain) {}

  /// The reference at time t from the measured q, v. The yaw-rate command is steered toward
  /// heading, the integral of the commanded yaw rate (WalkerParameters::heading_gain).
  /// Allocates the reference; valid until the next call.
  const hlip::WholeBodyReference& plan(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                       const hlip::HlipCommand& command, double heading) {
    forward_kinematics(model_, data_, q, v);
    update_frame_placements(model_, data_);
    center_of_mass(model_, data_, true);
    const hlip::FootPose left{data_.X_WF[left_foot_].p, internal::yaw_of(data_.X_WF[left_foot_].R)};
    const hlip::FootPose right{data_.X_WF[right_foot_].p, internal::yaw_of(data_.X_WF[right_foot_].R)};
    clock_ = hlip::tick_gait_clock(clock_, t, left, right, gait_);
    const hlip::MeasuredState measured{q, v, data_.com, data_.v_com};
    hlip::HlipCommand steered = command;
    steered.wz += heading_gain_ * std::remainder(heading - internal::yaw_of(data_.X_WB[1].R), 2 * M_PI);
    reference_ = hlip::make_whole_body_reference(clock_, measured, steered, q_standing_,
                                                 reference_params_, previous_legs_);
    previous_legs_ = reference_.last_legs;
    return reference_;
  }

  const Model& model() const { return model_; }

 private:
  Model model_;
  Data data_;
  int left_foot_, right_foot_;
  hlip::ReferenceGeneratorParameters reference_params_;
  hlip::GaitParameters gait_;
  Eigen::VectorXd q_standing_;
  double heading_gain_;
  hlip::GaitClock clock_;
  std::optional<hlip::LegAnglesPair> previous_legs_;
  hlip::WholeBodyReference reference_;
};

/// What run_closed_loop asks of a controller at every simulator step: read the measured state
/// and the command, replan when due, and set the step's joint PD target and feed-forward (the
/// simulator's implicit PD does the tracking, hlip-reference.md §11.1).
class WalkingController {
 public:
  virtual ~WalkingController() = default;

  /// @param t time of the step
  /// @param q, v the measured state the reference generator reads (with the scenario's noise)
  /// @param q_initial, v_initial the state the MPC starts from: the same, or the clean state
  ///        when the noise reaches the reference only (StateNoiseReach::kReferenceOnly)
  /// @param heading the integral of the commanded yaw rate
  /// @param target arrives holding the current pose; the controller sets the joints' q_ref, v_ref
  /// @param tau arrives holding the disturbances; the controller adds its joint feed-forward
  /// @return whether it replanned: the steps whose time solve_ms_* report
  virtual bool update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                      const Eigen::VectorXd& q_initial, const Eigen::VectorXd& v_initial,
                      const hlip::HlipCommand& command, double heading, PdTarget& target,
                      Eigen::Ref<Eigen::VectorXd> tau) = 0;

  /// update() with one measured state for the reference and the MPC.
  bool update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const hlip::HlipCommand& command,
              double heading, PdTarget& target, Eigen::Ref<Eigen::VectorXd> tau) {
    return update(t, q, v, q, v, command, heading, target, tau);
  }

  /// Gauss-Newton iterations of the last replan (0 when the controller solves nothing).
  virtual int last_iterations() const { return 0; }

  /// The time the next update()'s state estimate was taken [s]; an estimate older than
  /// kMaxStateAge at update() is stale. Without a call the estimate is taken as current.
  void set_measurement_time(double t) { measured_at_ = t; }
  static constexpr double kMaxStateAge = 0.05;  ///< [s]

  /// Replans whose reference or solve failed (a cimpc::Error) or gave non-finite values; the
  /// controller went on with its last good plan (docs/reliability.md).
  int solver_failures() const { return solver_failures_; }
  /// Ticks whose state estimate was non-finite or stale, handled the same way.
  int state_faults() const { return state_faults_; }
  /// Every k-th replan fails on purpose (fault injection for tests; 0: never).
  void inject_solve_failures(int every) { solve_failure_every_ = every; }

 protected:
  // a usable estimate: finite, and not older than kMaxStateAge
  bool state_usable(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& q_initial,
                    const Eigen::VectorXd& v_initial) const {
    if (measured_at_ && t - *measured_at_ > kMaxStateAge + 1e-9) return false;
    return q.allFinite() && v.allFinite() && q_initial.allFinite() && v_initial.allFinite();
  }
  // counts a replan; true when fault injection makes this one fail
  bool injected_failure() {
    ++replans_;
    return solve_failure_every_ > 0 && replans_ % solve_failure_every_ == 0;
  }

  int solver_failures_ = 0, state_faults_ = 0;

 private:
  std::optional<double> measured_at_;
  int solve_failure_every_ = 0, replans_ = 0;
};

/// HLIP-only baseline (§12): the reference at every step (WalkerParameters::reference, 3 knots
/// 5 ms apart); knot 0 and its forward difference to knot 1 are the leg targets, arms at zero,
/// no feed-forward.
class HlipController final : public WalkingController {
 public:
  HlipController(const Model& model, const WalkerParameters& params)
      : planner_(model, params, params.reference),
        ref_dt_(params.reference.options.dt),
        last_q_ref_(model.nq),
        last_v_ref_(model.nv) {}

  using WalkingController::update;
  /// The joint PD acts on the simulator's clean state; q_initial, v_initial are not used. A
  /// failed reference or an unusable estimate keeps the last good joint targets.
  bool update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& q_initial,
              const Eigen::VectorXd& v_initial, const hlip::HlipCommand& command, double heading,
              PdTarget& target, Eigen::Ref<Eigen::VectorXd> /*tau*/) override {
    bool planned = false;
    if (!state_usable(t, q, v, q_initial, v_initial)) {
      ++state_faults_;
    } else if (injected_failure()) {
      ++solver_failures_;
    } else {
      try {
        const hlip::ReferenceTrajectory& ref = planner_.plan(t, q, v, command, heading).reference;
        const Eigen::VectorXd &q0 = ref.q[0], &q1 = ref.q[1];
        planned = q0.allFinite() && q1.allFinite();
        if (planned) {
          for (int leg_q : {7, 16}) {
            target.q_ref.segment<5>(leg_q) = q0.segment<5>(leg_q);
            target.v_ref.segment<5>(leg_q - 1) = (q1.segment<5>(leg_q) - q0.segment<5>(leg_q)) / ref_dt_;
          }
          for (int arm_q : {12, 21}) target.q_ref.segment<4>(arm_q).setZero();
        } else {
          ++solver_failures_;
        }
      } catch (const Error&) {
        ++solver_failures_;
      }
    }
    if (planned) {
      last_q_ref_ = target.q_ref;
      last_v_ref_ = target.v_ref;
      has_target_ = true;
    } else if (has_target_) {
      target.q_ref.tail(last_q_ref_.size() - 7) = last_q_ref_.tail(last_q_ref_.size() - 7);
      target.v_ref.tail(last_v_ref_.size() - 6) = last_v_ref_.tail(last_v_ref_.size() - 6);
    }
    return true;
  }

 private:
  HlipReferencePlanner planner_;
  double ref_dt_;
  Eigen::VectorXd last_q_ref_, last_v_ref_;  ///< the last good joint targets
  bool has_target_ = false;
};

/// CI-MPC (§10): every replan period IDTO tracks the reference from the measured state,
/// warm-started from the previous plan; at every step the plan at that time gives the joints'
/// PD target and tau* as feed-forward (§11.1). ControllerKind::kProposed and kMpc differ only
/// in the reference: blended by alpha(phi), or the standing one (alpha = 0).
class MpcController final : public WalkingController {
 public:
  /// @param environment what the MPC's contact model knows (Scenario::controller_environment)
  /// @param standing_only the reference's alpha fixed at 0 (ControllerKind::kMpc)
  MpcController(const Model& model, const Environment& environment, const WalkerParameters& params,
                bool standing_only)
      : planner_(model, params, reference_parameters(params, standing_only)),
        environment_(environment),
        mpc_(params.mpc),
        plan_q_(model.nq),
        plan_v_(model.nv),
        plan_tau_(model.nv) {}

  /// The reference generator's settings for the MPC: N + 1 knots mpc.time_step apart, turns
  /// planned when WalkerParameters::plan_turns.
  static hlip::ReferenceGeneratorParameters reference_parameters(const WalkerParameters& params,
                                                                 bool standing_only) {
    hlip::ReferenceGeneratorParameters r = params.reference;
    r.options = hlip::ReferenceOptions();
    r.hlip.plan_turns = params.plan_turns;
    if (params.plan_turns) {
      r.options.base_mode = hlip::BaseReferenceMode::kTurning;
      r.options.base_angular_velocity = hlip::BaseAngularVelocity::kFromBaseReference;
    }
    r.options.num_intervals = params.mpc.num_steps;
    r.options.dt = params.mpc.time_step;
    if (standing_only) r.options.alpha_override = 0.0;
    return r;
  }

  using WalkingController::update;
  bool update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& q_initial,
              const Eigen::VectorXd& v_initial, const hlip::HlipCommand& command, double heading,
              PdTarget& target, Eigen::Ref<Eigen::VectorXd> tau) override {
    bool replan = t + 1e-9 >= next_replan_;
    if (replan) {
      next_replan_ += mpc_.replan_period;
      if (!state_usable(t, q, v, q_initial, v_initial)) {
        ++state_faults_;
        replan = false;
      } else if (injected_failure() || !try_replan(t, q, v, q_initial, v_initial, command, heading)) {
        ++solver_failures_;
      }
    }
    // no good plan yet: the targets hold the current pose, with no feed-forward
    if (!has_plan_) return replan;
    const Model& model = planner_.model();
    idto::interpolate_solution(model, solution_, mpc_.time_step, t - t_solve_, plan_q_, plan_v_,
                               plan_tau_);
    target.q_ref.tail(model.nq - 7) = plan_q_.tail(model.nq - 7);
    target.v_ref.tail(model.nv - 6) = plan_v_.tail(model.nv - 6);
    tau.tail(model.nv - 6) += plan_tau_.tail(model.nv - 6);
    return replan;
  }

  int last_iterations() const override { return stats_.num_iterations; }

 private:
  // One replan: the reference, then the solve into candidate_, kept only when it succeeded and
  // is finite; otherwise the last good plan stays (shifted in time: it is read at t - t_solve_).
  bool try_replan(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& q_initial,
                  const Eigen::VectorXd& v_initial, const hlip::HlipCommand& command, double heading) {
    try {
      const hlip::WholeBodyReference& ref = planner_.plan(t, q, v, command, heading);
      solve(q_initial, v_initial, ref.reference.q, ref.reference.v, t);
    } catch (const Error&) {
      return false;
    }
    const auto finite = [](const std::vector<Eigen::VectorXd>& xs) {
      for (const Eigen::VectorXd& x : xs)
        if (!x.allFinite()) return false;
      return true;
    };
    if (!finite(candidate_.q) || !finite(candidate_.v) || !finite(candidate_.tau)) return false;
    std::swap(solution_, candidate_);
    t_solve_ = t;
    has_plan_ = true;
    return true;
  }

  /// The first solve builds the optimizer; it starts from the reference until a plan exists,
  /// then from the last good plan at (now - its solve time) + k dt.
  void solve(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
             const std::vector<Eigen::VectorXd>& q_nom, const std::vector<Eigen::VectorXd>& v_nom,
             double now) {
    const Model& model = planner_.model();
    const int N = mpc_.num_steps;
    std::vector<Eigen::VectorXd> guess(N + 1);
    if (!optimizer_) {
      idto::ProblemDefinition problem;
      problem.num_steps = N;
      problem.time_step = mpc_.time_step;
      problem.q_init = q;
      problem.v_init = v;
      problem.q_nom = q_nom;
      problem.v_nom = v_nom;
      problem.Qq = mpc_.Qq;
      problem.Qv = mpc_.Qv;
      problem.R = mpc_.R;
      problem.Qf_q = mpc_.Qf_q;
      problem.Qf_v = mpc_.Qf_v;
      idto::SolverParameters solver = mpc_.solver;
      solver.max_iterations = mpc_.iterations;
      optimizer_ = std::make_unique<idto::TrajectoryOptimizer>(model, environment_, problem, solver);
    } else {
      optimizer_->set_initial_state(q, v);
      optimizer_->set_nominal(q_nom, v_nom);
    }
    if (!has_plan_) {
      for (int k = 0; k <= N; ++k) guess[k] = q_nom[k];
    } else {
      Eigen::VectorXd v_tmp(model.nv), tau_tmp(model.nv);
      for (int k = 0; k <= N; ++k) {
        guess[k].resize(model.nq);
        idto::interpolate_solution(model, solution_, mpc_.time_step,
                                   now - t_solve_ + k * mpc_.time_step, guess[k], v_tmp, tau_tmp);
      }
    }
    guess[0] = q;
    optimizer_->set_initial_guess(guess);
    optimizer_->solve(candidate_, stats_);
  }

  HlipReferencePlanner planner_;
  Environment environment_;
  MpcParameters mpc_;
  std::unique_ptr<idto::TrajectoryOptimizer> optimizer_;  ///< built at the first solve
  idto::Solution solution_;   ///< the last good plan, solved at t_solve_
  idto::Solution candidate_;  ///< the solve in progress
  bool has_plan_ = false;
  idto::SolverStats stats_;
  double next_replan_ = 0.0, t_solve_ = 0.0;
  Eigen::VectorXd plan_q_, plan_v_, plan_tau_;  ///< the plan at the current step
};

/// The controller of a kind. The MPC's model is `model` as given: it never sees the
/// simulator's mass errors or terrain.
inline std::unique_ptr<WalkingController> make_controller(ControllerKind kind, const Model& model,
                                                          const Scenario& scenario,
                                                          const WalkerParameters& params) {
  if (kind == ControllerKind::kHlip) return std::make_unique<HlipController>(model, params);
  return std::make_unique<MpcController>(model, scenario.controller_environment, params,
                                         kind == ControllerKind::kMpc);
}

/// The scores of a run (§13), accumulated after each simulator step: touchdowns heel or toe
/// first, base v_x error in the hold window, hand contact, and the controller's replan times.
///
/// Touchdowns are debounced so that they mean the same in every engine (MuJoCo's soft contact
/// lets a landing foot bounce for a few steps): a foot is airborne after none of its spheres
/// touched for `min_flight` seconds, and it lands when, airborne, it then keeps some sphere in
/// contact for `min_contact` seconds; the spheres touching at the first step of that contact
/// say heel-first, toe-first or flat, under the command of that step.
class RunMetrics {
 public:
  /// @param sphere_names the model's contact spheres: "left*" / "right*" named "*heel*" or
  ///        "*toe*" are the feet, the others hands
  /// @param hold_start, hold_end the window in which v_x tracking is scored [s]
  /// @param expected_replans room reserved for the replan times
  /// @param min_flight, min_contact the debouncing of touchdowns [s]
  RunMetrics(const std::vector<std::string>& sphere_names, double hold_start, double hold_end,
             std::size_t expected_replans = 0, double min_flight = 0.005, double min_contact = 0.005)
      : num_spheres_(sphere_names.size()),
        hold_start_(hold_start),
        hold_end_(hold_end),
        min_flight_(min_flight),
        min_contact_(min_contact) {
    for (int s = 0; s < static_cast<int>(sphere_names.size()); ++s) {
      const std::string& n = sphere_names[s];
      const int side = n.rfind("left", 0) == 0 ? 0 : 1;
      if (n.find("heel") != std::string::npos) feet_[side].heel = s;
      else if (n.find("toe") != std::string::npos) feet_[side].toe = s;
      else hand_index_.push_back(s);
    }
    controller_ms_.reserve(expected_replans);
  }

  void add_controller_time(double ms) { controller_ms_.push_back(ms); }
  /// time of the last replan [ms], 0 before the first
  double last_controller_ms() const { return controller_ms_.empty() ? 0.0 : controller_ms_.back(); }

  /// After the step that started at t under command; heading is the commanded yaw integral,
  /// v and contacts the state after the step. Does not allocate.
  void add_step(double t, const hlip::HlipCommand& command, double heading, const Eigen::VectorXd& v,
                const std::vector<SphereContact>& contacts) {
    CIMPC_CHECK_SIZE(contacts.size(), num_spheres_, "contacts");
    for (Foot& foot : feet_) {
      if (foot.heel < 0 || foot.toe < 0) continue;
      const bool heel = contacts[foot.heel].active, toe = contacts[foot.toe].active;
      if (heel || toe) {
        if (!foot.touching) {  // the first step of a contact
          foot.touching = true;
          foot.contact_start = t;
          foot.heel_first = heel && !toe;
          foot.toe_first = toe && !heel;
          foot.vx_at_contact = command.vx;
        }
        if (foot.airborne && t - foot.contact_start >= min_contact_) {
          foot.airborne = false;
          count_touchdown(foot);
        }
        foot.last_touch = t;
      } else {
        foot.touching = false;
        if (!foot.airborne && t - foot.last_touch >= min_flight_) foot.airborne = true;
      }
    }
    for (int s : hand_index_)
      if (contacts[s].active) hand_contact_ = true;
    // velocity tracking in the hold phase: base vx in the commanded heading frame
    if (t >= hold_start_ && t < hold_end_) {
      const double vx_heading = std::cos(heading) * v[3] + std::sin(heading) * v[4];
      const double err = vx_heading - command.vx;
      vx_abs_error_sum_ += std::abs(err);
      vx_sq_error_sum_ += err * err;
      ++hold_samples_;
    }
  }

  /// Writes the touchdown, hold-window, hand-contact and controller-time fields of s.
  void summarize(RunSummary& s) const {
    s.forward_touchdowns = forward_touchdowns_;
    s.backward_touchdowns = backward_touchdowns_;
    s.hand_contact = hand_contact_;
    if (hold_samples_ > 0) {
      s.mean_abs_vx_error_hold = vx_abs_error_sum_ / hold_samples_;
      s.rms_vx_error_hold = std::sqrt(vx_sq_error_sum_ / hold_samples_);
    }
    if (forward_touchdowns_ > 0) s.heel_first_fraction = double(heel_first_) / forward_touchdowns_;
    if (backward_touchdowns_ > 0) s.toe_first_fraction = double(toe_first_) / backward_touchdowns_;
    s.controller_ms_p50 = internal::percentile(controller_ms_, 0.50);
    s.controller_ms_p99 = internal::percentile(controller_ms_, 0.99);
    s.controller_ms_max =
        controller_ms_.empty() ? 0.0 : *std::max_element(controller_ms_.begin(), controller_ms_.end());
  }

 private:
  struct Foot {
    int heel = -1, toe = -1;
    bool airborne = false;  ///< debounced; a run starts standing
    bool touching = false;  ///< some sphere in contact at the last step
    double last_touch = -std::numeric_limits<double>::infinity();
    double contact_start = 0, vx_at_contact = 0;
    bool heel_first = false, toe_first = false;
  };

  // a landing: heel or toe first (a flat landing is neither), forward or backward by the command
  void count_touchdown(const Foot& foot) {
    if (!foot.heel_first && !foot.toe_first) return;
    if (foot.vx_at_contact > 0.05) {
      ++forward_touchdowns_;
      if (foot.heel_first) ++heel_first_;
    } else if (foot.vx_at_contact < -0.05) {
      ++backward_touchdowns_;
      if (foot.toe_first) ++toe_first_;
    }
  }

  std::size_t num_spheres_;
  Foot feet_[2];
  std::vector<int> hand_index_;
  double hold_start_, hold_end_, min_flight_, min_contact_;
  int forward_touchdowns_ = 0, backward_touchdowns_ = 0, heel_first_ = 0, toe_first_ = 0;
  bool hand_contact_ = false;
  double vx_abs_error_sum_ = 0, vx_sq_error_sum_ = 0;
  int hold_samples_ = 0;
  std::vector<double> controller_ms_;
};

namespace internal {

/// The controller's copy of the state: the simulator's, with i.i.d. Gaussian estimation noise
/// when the scenario asks: on every entry of q (the quaternion too when
/// Scenario::state_noise_on_quaternion; otherwise all but the quaternion) and of v, drawn in
/// that order each tick. A noised quaternion is then normalized: the controller's kinematics
/// reject a non-unit one, and the paper's (Drake's) kinematics normalize it implicitly, so this
/// is the rotation those runs used. Who reads the copy is Scenario::state_noise_reach. Does not
/// allocate.
class StateMeasurement {
 public:
  StateMeasurement(double noise_std, bool on_quaternion, unsigned seed)
      : noise_std_(noise_std), first_q_(on_quaternion ? 0 : 4), rng_(seed) {}

  void read(const SimulatorInterface& simulator, Eigen::VectorXd& q, Eigen::VectorXd& v) {
    q = simulator.q();
    v = simulator.v();
    if (noise_std_ > 0) {
      for (int k = first_q_; k < q.size(); ++k) q[k] += noise_std_ * noise_(rng_);
      for (int k = 0; k < v.size(); ++k) v[k] += noise_std_ * noise_(rng_);
      if (first_q_ == 0) q.head<4>().normalize();
    }
  }

 private:
  double noise_std_;
  int first_q_;  ///< 0: the quaternion is noised too; 4: it is not
  std::mt19937 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
};

/// A log row of the simulator's state after a step.
inline LogRow log_row(const SimulatorInterface& simulator, const hlip::HlipCommand& command, double heading,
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

/// Runs a scenario in closed loop: controller -> implicit joint PD in the simulator.
/// A fall is the torso going below fall_height or the simulator's numerical failure
/// (SimulationError), with its cause. The controller's own failures (a failed or non-finite
/// solve, an unusable state estimate) are counted in the summary and survived with the last
/// good plan; any other exception is a bug and propagates.
inline RunResult run_closed_loop(const Model& model, const Scenario& scenario,
                                 ControllerKind controller, const WalkerParameters& params,
                                 const std::function<void(double)>& progress = nullptr) {
  scenario.validate();
  CIMPC_CHECK(model.nq == 25 && model.nv == 24, "run_closed_loop: expects the 24-dof Achilles model");
  CIMPC_CHECK_SIZE(params.kp.size(), model.nv, "kp");
  CIMPC_CHECK_SIZE(params.kd.size(), model.nv, "kd");
  const std::unique_ptr<SimulatorInterface> engine =
      make_simulator(perturb_link_masses(scale_link_masses(model, scenario.link_mass_scale),
                                         scenario.link_mass_factors),
                     scenario.environment, params.simulator);
  SimulatorInterface& simulator = *engine;
  simulator.set_state(params.q_standing, Eigen::VectorXd::Zero(model.nv));
  const std::unique_ptr<WalkingController> ctrl = make_controller(controller, model, scenario, params);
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
  RunMetrics metrics(result.sphere_names, scenario.hold_start, scenario.hold_end,
                     static_cast<std::size_t>(steps));
  const double log_rows = params.log_period > 0 ? scenario.duration / params.log_period : steps;
  result.log.reserve(static_cast<std::size_t>(std::min<double>(log_rows, steps)) + 2);
  result.replans.reserve(static_cast<std::size_t>(steps));
  internal::StateMeasurement measurement(scenario.state_noise_std, scenario.state_noise_on_quaternion,
                                         scenario.seed);
  const bool noise_reaches_mpc = scenario.state_noise_reach == StateNoiseReach::kWholeController;
  const Eigen::VectorXd q_start = simulator.q();
  const auto wall_start = std::chrono::steady_clock::now();
  double heading = 0.0;  // integrated commanded yaw
  double next_log = 0;

  PdTarget target{params.q_standing, Eigen::VectorXd::Zero(model.nv), params.kp, params.kd};
  // per-step buffers, reused: the loop allocates only when it replans or logs
  Eigen::VectorXd q_meas(model.nq), v_meas(model.nv), tau_applied(model.nv);
  const ControllerFaults& faults = scenario.faults;
  ctrl->inject_solve_failures(faults.solve_failure_every);
  double measured_at = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double t = simulator.time();
    const hlip::HlipCommand command = scenario.command_at(t);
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
    const auto tic = std::chrono::steady_clock::now();
    // PD targets hold the current pose unless the controller sets them (buffers reused)
    target.q_ref = simulator.q();
    target.v_ref.setZero();
    scenario.push_force_at(t, tau_applied);
    // time of each replan: reference (+ MPC solve), what solve_ms_* in the summary report.
    // The controllers handle their own failures (they keep their last good plan); whatever
    // else escapes update() is a bug and leaves this function, it is not a fall.
    const Eigen::VectorXd& q_initial = noise_reaches_mpc ? q_meas : simulator.q();
    const Eigen::VectorXd& v_initial = noise_reaches_mpc ? v_meas : simulator.v();
    if (ctrl->update(t, q_meas, v_meas, q_initial, v_initial, command, heading, target, tau_applied)) {
      const double ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - tic).count();
      metrics.add_controller_time(ms);
      result.replans.push_back(ReplanRecord{t, ms, ctrl->last_iterations()});
    }
    try {
      simulator.step(tau_applied, &target);
    } catch (const NumericalError& e) {  // SimulationError: the simulator's numerical failure
      result.summary.fell = true;
      result.summary.failure = e.what();
      break;
    }
    if (simulator.q()[6] < params.fall_height) {
      result.summary.fell = true;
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
  s.simulator = simulator_engine_name(params.simulator.engine);
  s.solver_failures = ctrl->solver_failures();
  s.state_faults = ctrl->state_faults();
  metrics.summarize(s);
  s.duration_s = simulator.time();
  s.distance_m = (simulator.q().segment<2>(4) - q_start.segment<2>(4)).norm();
  s.real_time_factor = wall_s > 0 ? s.duration_s / wall_s : 0.0;
  Data data(model);
  forward_kinematics(model, data, simulator.q());
  const double yaw = internal::yaw_of(data.X_WB[1].R);
  s.final_heading_error_deg = std::abs(std::remainder(yaw - heading, 2 * M_PI)) * 180.0 / M_PI;
  return result;
}

}  // namespace cimpc::sim
