#pragma once

// The contact-implicit MPC controller (proposed and CI-MPC only).

#include <memory>
#include <optional>
#include <vector>
#include <Eigen/Core>

#include "cimpc/contact/environment.hpp"
#include "cimpc/control/foothold_patches.hpp"
#include "cimpc/control/walking_controller.hpp"
#include "cimpc/idto/trajectory_optimizer.hpp"

namespace cimpc::control {

/// CI-MPC (docs/method/hlip.md#mpc-set-up): every replan period IDTO tracks the reference from
/// the measured state, warm-started from the previous plan; at every step the plan at that time
/// gives the joints' PD target and tau* as feed-forward (docs/method/hlip.md#low-level-tracking).
/// ControllerKind::kProposed and kMpc differ only in the reference: blended by alpha(phi), or
/// the standing one (alpha = 0).
class MpcController final : public WalkingController {
 public:
  /// @param environment what the MPC's contact model knows (Scenario::controller_environment)
  /// @param standing_only the reference's alpha fixed at 0 (ControllerKind::kMpc)
  MpcController(const Biped& biped, const Environment& environment, const WalkerParameters& params,
                bool standing_only)
      : planner_(biped, params, reference_parameters(params, standing_only)),
        environment_(environment),
        mpc_(params.mpc),
        weights_(params.mpc.weights(biped.model, biped.description)),
        knot_times_(params.mpc.knot_times()),
        plan_q_(biped.model.nq),
        plan_v_(biped.model.nv),
        plan_tau_(biped.model.nv) {
    if (mpc_.foothold_patches.enabled) patches_.emplace(biped, environment, mpc_.foothold_patches);
  }

  /// The reference generator's settings for the MPC: its knots mpc.time_step apart over the
  /// horizon (the MPC's knots when they are evenly spaced, a superset otherwise), turns planned
  /// when WalkerParameters::plan_turns.
  static hlip::ReferenceGeneratorParameters reference_parameters(const WalkerParameters& params,
                                                                 bool standing_only) {
    params.mpc.validate();
    hlip::ReferenceGeneratorParameters r = params.reference;
    r.options = hlip::ReferenceOptions();
    r.hlip.plan_turns = params.plan_turns;
    if (params.plan_turns) {
      r.options.base_mode = hlip::BaseReferenceMode::kTurning;
    }
    r.options.num_intervals = params.mpc.grid_intervals();
    r.options.dt = params.mpc.time_step;
    if (standing_only) r.options.alpha_override = 0.0;
    return r;
  }

  using WalkingController::update;
  bool update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& q_initial,
              const Eigen::VectorXd& v_initial, const hlip::HlipCommand& command, double heading,
              sim::PdTarget& target, Eigen::Ref<Eigen::VectorXd> tau) override {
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
    interpolate_plan(solution_, t - t_solve_, plan_q_, plan_v_, plan_tau_);
    target.q_ref.tail(model.nq - 7) = plan_q_.tail(model.nq - 7);
    target.v_ref.tail(model.nv - 6) = plan_v_.tail(model.nv - 6);
    tau.tail(model.nv - 6) += plan_tau_.tail(model.nv - 6);
    return replan;
  }

  int last_iterations() const override { return stats_.num_iterations; }
  /// Replans whose MPC environment had a foothold patch (MpcParameters::foothold_patches).
  int patched_replans() const { return patched_replans_; }

 private:
  // One replan: the reference, then the solve into candidate_, kept only when it succeeded and
  // is finite; otherwise the last good plan stays (shifted in time: it is read at t - t_solve_).
  bool try_replan(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& q_initial,
                  const Eigen::VectorXd& v_initial, const hlip::HlipCommand& command, double heading) {
    try {
      const hlip::WholeBodyReference& ref = planner_.plan(t, q, v, command, heading);
      solve(q_initial, v_initial, ref.reference.q, ref.reference.v, t);
    } catch (const NumericalError&) {  // a numerical failure of the reference or the solve;
      return false;                     // any other Error is a bug and propagates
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

  /// The plan at `time` after its solve: on the knots' grid (the even formula when even).
  void interpolate_plan(const idto::Solution& plan, double time, Eigen::Ref<Eigen::VectorXd> q,
                        Eigen::Ref<Eigen::VectorXd> v, Eigen::Ref<Eigen::VectorXd> tau) const {
    const Model& model = planner_.model();
    if (mpc_.uneven()) {
      idto::interpolate_solution(model, plan, knot_times_, time, q, v, tau);
    } else {
      idto::interpolate_solution(model, plan, mpc_.time_step, time, q, v, tau);
    }
  }

  /// The first solve builds the optimizer; it starts from the reference until a plan exists,
  /// then from the last good plan at (now - its solve time) + t_k. The reference comes on the
  /// time_step grid; knot k is its entry MpcParameters::grid_index(k).
  void solve(const Eigen::VectorXd& q, const Eigen::VectorXd& v,
             const std::vector<Eigen::VectorXd>& q_grid, const std::vector<Eigen::VectorXd>& v_grid,
             double now) {
    const Model& model = planner_.model();
    const int N = mpc_.num_steps;
    std::vector<Eigen::VectorXd> guess(N + 1);
    const std::vector<Eigen::VectorXd>* q_nom = &q_grid;
    const std::vector<Eigen::VectorXd>* v_nom = &v_grid;
    if (mpc_.uneven()) {
      mpc_.sample_at_knots(q_grid, q_knots_);
      mpc_.sample_at_knots(v_grid, v_knots_);
      q_nom = &q_knots_;
      v_nom = &v_knots_;
    }
    if (patches_) {  // the ground under a resting foot, from the state the MPC starts at
      patches_->update(q, v, planner_.clock().stance == hlip::Foot::kLeft ? Side::kLeft : Side::kRight);
      if (patches_->active() > 0) ++patched_replans_;
      if (optimizer_) optimizer_->set_environment(patches_->environment());
    }
    if (!optimizer_) {
      idto::ProblemDefinition problem;
      problem.num_steps = N;
      problem.time_step = mpc_.time_step;
      problem.time_steps = mpc_.intervals();
      problem.running_weights = mpc_.running_weights();
      problem.q_init = q;
      problem.v_init = v;
      problem.q_nom = *q_nom;
      problem.v_nom = *v_nom;
      problem.Qq = weights_.Qq;
      problem.Qv = weights_.Qv;
      problem.R = weights_.R;
      problem.Qf_q = weights_.Qf_q;
      problem.Qf_v = weights_.Qf_v;
      optimizer_ = std::make_unique<idto::TrajectoryOptimizer>(
          model, patches_ ? patches_->environment() : environment_, problem, mpc_.solver);
      state_ = std::make_unique<idto::TrajectoryOptimizerState>(optimizer_->make_state());
    } else {
      optimizer_->set_initial_state(q, v);
      optimizer_->set_nominal(*q_nom, *v_nom);
    }
    if (!has_plan_) {
      for (int k = 0; k <= N; ++k) guess[k] = (*q_nom)[k];
    } else {
      Eigen::VectorXd v_tmp(model.nv), tau_tmp(model.nv);
      for (int k = 0; k <= N; ++k) {
        guess[k].resize(model.nq);
        interpolate_plan(solution_, now - t_solve_ + knot_times_[k], guess[k], v_tmp, tau_tmp);
      }
    }
    guess[0] = q;
    optimizer_->set_initial_guess(*state_, guess);
    optimizer_->solve(*state_, candidate_, stats_);
  }

  HlipReferencePlanner planner_;
  Environment environment_;
  MpcParameters mpc_;
  std::optional<FootholdPatches> patches_;  ///< when mpc.foothold_patches.enabled
  int patched_replans_ = 0;
  MpcParameters::Weights weights_;  ///< mpc_'s weights for this robot
  std::unique_ptr<idto::TrajectoryOptimizer> optimizer_;  ///< built at the first solve
  std::unique_ptr<idto::TrajectoryOptimizerState> state_;  ///< its warm start and workspace
  idto::Solution solution_;   ///< the last good plan, solved at t_solve_
  idto::Solution candidate_;  ///< the solve in progress
  bool has_plan_ = false;
  idto::SolverStats stats_;
  double next_replan_ = 0.0, t_solve_ = 0.0;
  std::vector<double> knot_times_;  ///< t_k of the MPC's knots (MpcParameters::knot_times)
  std::vector<Eigen::VectorXd> q_knots_, v_knots_;  ///< the reference at the knots (uneven grid)
  Eigen::VectorXd plan_q_, plan_v_, plan_tau_;  ///< the plan at the current step
};

}  // namespace cimpc::control
