#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "cimpc/algorithm/jacobian.hpp"
#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/algorithm/rnea.hpp"
#include "cimpc/algorithm/rnea_derivatives.hpp"
#include "cimpc/contact/compliant_contact.hpp"
#include "cimpc/contact/environment.hpp"
#include "cimpc/contact/generalized_force.hpp"
#include "cimpc/contact/signed_distance.hpp"
#include "cimpc/core/finite.hpp"
#include "cimpc/core/types.hpp"
#include "cimpc/idto/constrained_step.hpp"
#include "cimpc/idto/penta_diagonal_matrix.hpp"
#include "cimpc/idto/penta_diagonal_solver.hpp"
#include "cimpc/idto/problem_definition.hpp"
#include "cimpc/idto/solver_parameters.hpp"
#include "cimpc/multibody/configuration.hpp"
#include "cimpc/multibody/data.hpp"
#include "cimpc/multibody/model.hpp"

namespace cimpc::idto {

/// Why solve() stopped.
enum class ExitStatus {
  kConverged,            ///< a convergence criterion was met (check_convergence on)
  kMaxIterations,        ///< the iteration budget ran out (the normal MPC outcome)
  kLinesearchFailed,     ///< Armijo found no sufficient decrease
  kFactorizationFailed,  ///< the (damped) Hessian / KKT factorization failed
  kNonFinite,            ///< cost, gradient or Hessian not finite at the current iterate
};

/// One row of the iteration history. Times are wall-clock milliseconds (std::chrono).
template <typename Scalar>
struct IterationStatsTpl {
  int iteration = 0;
  Scalar cost = Scalar(0);                  ///< L at the iterate the step started from
  Scalar gradient_norm = Scalar(0);         ///< |g| (unscaled, without multipliers)
  Scalar trust_ratio = Scalar(0);           ///< rho (1 for accepted line-search steps)
  Scalar trust_region_radius = Scalar(0);   ///< Delta used for this step
  Scalar step_norm = Scalar(0);             ///< |dq| (unscaled tangent step)
  Scalar constraint_violation = Scalar(0);  ///< max |tau_t[U]| at the starting iterate
  bool accepted = false;
  double time_derivatives_ms = 0;   ///< ID derivatives and the partials T, V
  double time_assembly_ms = 0;      ///< gradient, Hessian bands, scaling, constraint Jacobian
  double time_factorization_ms = 0; ///< banded Cholesky or banded KKT factorization
  double time_step_ms = 0;          ///< dogleg / search direction from the factorization
  double time_other_ms = 0;         ///< trial-point evaluation and bookkeeping
  double time_total_ms = 0;
};

/// Summary of one solve().
template <typename Scalar>
struct SolverStatsTpl {
  std::vector<IterationStatsTpl<Scalar>> iterations;
  ExitStatus status = ExitStatus::kMaxIterations;
  const char* reason = "";  ///< static text explaining status
  int num_iterations = 0;
  Scalar initial_cost = Scalar(0);
  Scalar final_cost = Scalar(0);
  Scalar max_constraint_violation = Scalar(0);  ///< at the returned iterate
  double solve_time_ms = 0;
};

/// The returned trajectory. tau[t] (t = 0..N-1) acts over [t, t+1].
template <typename Scalar>
struct SolutionTpl {
  std::vector<VectorX<Scalar>> q;    ///< N + 1 configurations
  std::vector<VectorX<Scalar>> v;    ///< N + 1 velocities (v[0] = v_init)
  std::vector<VectorX<Scalar>> tau;  ///< N generalized forces, unactuated rows included
  /// Net contact force on each robot sphere (model.contact_spheres order) in W at every knot,
  /// contact_forces[t][s], t = 0..N (knot 0 at q_init, v_init).
  std::vector<std::vector<Vector3<Scalar>>> contact_forces;
  Scalar cost = Scalar(0);
};

/// What one solve hands the next (IDTO's WarmStart): the iterate, the trust-region radius and
/// the adaptive scale factors. A value: copy it, store it, inspect it, give it back with
/// TrajectoryOptimizerTpl::set_warm_start.
template <typename Scalar>
struct WarmStartTpl {
  std::vector<VectorX<Scalar>> q;  ///< N + 1 configurations; solve() replaces knot 0 by q_init
  Scalar trust_region_radius = Scalar(0);  ///< Delta of the next iteration (scaled units)
  VectorX<Scalar> scaling;  ///< D, (N + 1) nv diagonal scale factors (docs/method/idto.md#scaling)

  /// MPC shift by one knot: q_t <- q_{t+1}, the last knot repeated. Keeps Delta and D.
  void shift() {
    const int N = static_cast<int>(q.size()) - 1;
    for (int t = 0; t < N; ++t) q[t].swap(q[t + 1]);
    if (N >= 1) q[N] = q[N - 1];
  }
};

template <typename Scalar>
class TrajectoryOptimizerTpl;

namespace internal {

/// v, a, tau and tracking errors at one trajectory, with the rotation Jacobians they need.
template <typename Scalar>
struct TrajectoryValuesTpl {
  std::vector<VectorX<Scalar>> v;       // N + 1
  std::vector<VectorX<Scalar>> a;       // N
  std::vector<VectorX<Scalar>> tau;     // N
  std::vector<VectorX<Scalar>> e_q;     // N + 1: difference(q_nom[t], q[t])
  std::vector<Matrix3<Scalar>> rot_q;   // (N+1) x nfree: J_l^{-1}(e_q rotation)
  std::vector<Matrix3<Scalar>> rot_v0;  // (N+1) x nfree: J_l^{-1}(phi_t), d v_t / d q_t
  std::vector<Matrix3<Scalar>> rot_vm;  // (N+1) x nfree: J_r^{-1}(phi_t), -d v_t / d q_{t-1}
  std::vector<Vector3<Scalar>> contact_force;  // (N+1) x nspheres, knot-major
  VectorX<Scalar> h;                    // N nu
  Scalar cost = Scalar(0);
  Scalar merit = Scalar(0);
};

/// Everything an evaluation or a solve writes besides the warm start: the values at the
/// iterate and at the trial point, the partials, the assembled and scaled quantities, the
/// factorizations and the scratch of the kernels. Sized once by the optimizer.
template <typename Scalar>
struct OptimizerWorkspaceTpl {
  using Trajectory = std::vector<VectorX<Scalar>>;
  OptimizerWorkspaceTpl(const ModelTpl<Scalar>& model, int num_shapes, int num_steps)
      : data(model),
        contact_data(model),
        contact(model, num_shapes),
        H(std::max(num_steps + 1, 1), std::max(model.nv, 1)),
        H_scaled(std::max(num_steps + 1, 1), std::max(model.nv, 1)),
        hessian_solver(std::max(num_steps + 1, 1), std::max(model.nv, 1)) {}

  DataTpl<Scalar> data;
  DataTpl<Scalar> contact_data;  // placements of a perturbed q (contact FD) and of knot 0
  ContactGeneralizedForceWorkspaceTpl<Scalar> contact;
  std::vector<SignedDistanceTpl<Scalar>> pairs;
  VectorX<Scalar> tau_c_p, tau_c_m, q_c_pert;
  std::vector<char> active_dofs;  // DoFs supporting a sphere in contact (derivative pass)

  Trajectory q_trial;
  TrajectoryValuesTpl<Scalar> values;        // at the iterate
  TrajectoryValuesTpl<Scalar> trial_values;  // at the trial point

  std::vector<MatrixX<Scalar>> T_plus, T_zero, T_minus;
  MatrixX<Scalar> Dq, Dv, P;
  MatrixX<Scalar> U;     // sqrt(W) [T- T0 T+] of one knot, nv x 3 nv (assembly)
  MatrixX<Scalar> gram;  // U^T U, lower triangle, 3 nv x 3 nv (assembly)
  VectorX<Scalar> sqrt_w;
  VectorX<Scalar> g;
  PentaDiagonalMatrixTpl<Scalar> H;
  PentaDiagonalMatrixTpl<Scalar> H_scaled;
  VectorX<Scalar> g_scaled;
  VectorX<Scalar> g_merit;  // scaled merit gradient g~ + J~^T lambda
  VectorX<Scalar> lambda;
  std::optional<BandedConstraintJacobianTpl<Scalar>> J;  // only with constraints
  PentaDiagonalSolverTpl<Scalar> hessian_solver;
  std::optional<ConstrainedStepTpl<Scalar>> constrained_step;  // only with constraints
  bool derivatives_valid = false;
  bool factorization_valid = false;

  // dogleg scratch (scaled space)
  VectorX<Scalar> p_gn, p_cauchy, p, Hp, dq;
  // per-knot scratch
  VectorX<Scalar> v_a, v_b, a_tmp, tau_p, tau_m, w_tmp, dv_tmp;
  VectorX<Scalar> q_a, q_b, q_c, q_pert;
};

}  // namespace internal

/// The mutable half of a solve (Drake's TrajectoryOptimizerState): the warm start, which
/// carries over from one solve to the next, and the workspace, which does not. Made by
/// TrajectoryOptimizerTpl::make_state for one optimizer; solve() refuses a state of another
/// size. Copyable and movable; one state per thread.
template <typename Scalar>
class TrajectoryOptimizerStateTpl {
 public:
  using WarmStart = WarmStartTpl<Scalar>;
  /// The iterate, Delta and D; read it, copy it, or replace it with set_warm_start.
  const WarmStart& warm_start() const { return warm_start_; }

 private:
  friend class TrajectoryOptimizerTpl<Scalar>;
  TrajectoryOptimizerStateTpl(const ModelTpl<Scalar>& model, int num_shapes, int num_steps)
      : workspace_(model, num_shapes, num_steps) {}
  WarmStart warm_start_;
  internal::OptimizerWorkspaceTpl<Scalar> workspace_;
  // the sizes of the optimizer that made it
  int num_steps_ = 0, nq_ = 0, nv_ = 0, num_constraints_ = 0, num_spheres_ = 0;
};

/// Inverse Dynamics Trajectory Optimization (docs/method/idto.md): the positions q_1..q_N are
/// the only unknowns; velocities, accelerations and generalized forces follow from them, and
/// the cost is minimized by Gauss-Newton with a dogleg trust region or an Armijo line search,
/// optionally with tau_t[U] = 0 on the unactuated DoFs.
///
/// Choices (docs/idto.md): tangent-space steps of size nv per knot, q_t <- q_t ⊕ dq_t,
/// v_t = (q_t ⊖ q_{t-1}) / dt with the exact log map and its exact derivative; block 0
/// (q_0 = q_init) stays in the linear algebra with H_00 = I and g_0 = 0. The partials of tau
/// come from one compute_rnea_derivatives per knot by the chain rule
/// (docs/method/idto.md#analytic-chain-rule).
///
/// The optimizer holds the model, the environment, the problem and the parameters; every
/// evaluation and solve is const and writes only the State it is given (docs/idto.md#state).
/// The problem's initial state and nominal trajectory are replaced with set_initial_state and
/// set_nominal between MPC solves. With a State made once, no solve allocates except the first
/// with a fresh Solution / SolverStats (their vectors are sized there).
///
/// The Scalar parameter: double for solving; AutoDiffScalar evaluates the cost and residuals
/// (tests check the analytic gradient and Gauss-Newton Hessian with it).
template <typename Scalar = double>
class TrajectoryOptimizerTpl {
 public:
  using Model = ModelTpl<Scalar>;
  using Problem = ProblemDefinitionTpl<Scalar>;
  using Parameters = SolverParametersTpl<Scalar>;
  using Solution = SolutionTpl<Scalar>;
  using Stats = SolverStatsTpl<Scalar>;
  using IterationStats = IterationStatsTpl<Scalar>;
  using Trajectory = std::vector<VectorX<Scalar>>;
  using Hessian = PentaDiagonalMatrixTpl<Scalar>;
  using State = TrajectoryOptimizerStateTpl<Scalar>;
  using WarmStart = WarmStartTpl<Scalar>;

  /// Validates the problem (ProblemDefinitionTpl::validate) and the parameters.
  TrajectoryOptimizerTpl(const Model& model, const Problem& problem,
                         const Parameters& parameters = {});
  /// With contact (docs/method/idto.md#contact-forces): every sphere of model.contact_spheres
  /// against every shape of the environment, with parameters.contact. tau includes
  /// -sum J_c^T f.
  TrajectoryOptimizerTpl(const Model& model, const EnvironmentTpl<Scalar>& environment,
                         const Problem& problem, const Parameters& parameters = {});

  const Model& model() const { return model_; }
  const Problem& problem() const { return problem_; }
  const Parameters& parameters() const { return parameters_; }
  const EnvironmentTpl<Scalar>& environment() const { return environment_; }
  /// True when the model has contact spheres and the environment has shapes.
  bool has_contact() const { return has_contact_; }
  int num_steps() const { return N_; }
  /// Unactuated velocity indices.
  const std::vector<int>& unactuated_dofs() const { return unactuated_; }
  /// True when solve() imposes tau_t[U] = 0.
  bool has_constraints() const { return nu_ > 0 && parameters_.equality_constraints; }

  // ---- the problem (what is solved) ----

  /// MPC: replaces q_init, v_init. Does not allocate.
  void set_initial_state(ConstRefVectorX<Scalar> q_init, ConstRefVectorX<Scalar> v_init);
  /// Replaces the nominal trajectories (N + 1 knots each). Does not allocate.
  void set_nominal(const Trajectory& q_nom, const Trajectory& v_nom);
  /// Replaces the environment's shapes (MPC: the ground measured under the feet). The number
  /// of shapes of each kind is fixed at construction, since States are sized by it. Does not
  /// allocate when the names are short.
  /// @throws ConfigError if a count differs or a shape is invalid
  void set_environment(const EnvironmentTpl<Scalar>& environment);

  // ---- the state (where a solve starts and what it writes) ----

  /// A state sized for this optimizer, on a cold start: q_t = q_init at every knot,
  /// Delta = trust_region_initial, D = 1. Allocates.
  State make_state() const;
  /// Warm start from a given trajectory (N + 1 knots); knot 0 becomes q_init. Keeps Delta, D.
  void set_initial_guess(State& state, const Trajectory& q_guess) const;
  /// Replaces the whole warm start (a copy of an earlier one, or one read from a file); its
  /// sizes, configurations, radius and scale factors are checked.
  void set_warm_start(State& state, const WarmStart& warm_start) const;
  /// MPC shift by one knot (WarmStart::shift), knot 0 set to q_init. Keeps Delta and D.
  /// @throws ConfigError on an uneven grid (ProblemDefinition::time_steps), where one knot is no
  ///         fixed time: interpolate the last plan at the new knot times instead
  ///         (interpolate_solution with knot times) and set_initial_guess.
  void shift_warm_start(State& state) const;
  /// Resets the trust-region radius and the adaptive scale factors (cold start, same iterate).
  void reset_solver_state(State& state) const;

  /// Runs at most max_iterations from the state's warm start and leaves the result there.
  /// Never returns NaN: on a failure the best iterate is returned with the reason in stats.
  /// Dispatches to the trust-region or the line-search strategy (parameters.method).
  ExitStatus solve(State& state, Solution& solution, Stats& stats) const;

  // ---- evaluation at arbitrary trajectories (tests, benchmarks, diagnostics) ----
  // Each call works in a workspace of its own (allocated per call): no solve is touched.

  /// Cost L(q) (docs/method/idto.md#cost); q has N + 1 knots with q[0] = q_init.
  Scalar calc_cost(const Trajectory& q) const;
  /// Gradient (size (N+1) nv, block 0 zero) and Gauss-Newton Hessian (block 0 identity).
  void calc_gradient_and_hessian(const Trajectory& q, VectorX<Scalar>& g, Hessian& H) const;
  /// Weighted residual r with L = r^T r / 2 (docs/method/idto.md#least-squares-view), size
  /// num_residuals().
  void calc_residuals(const Trajectory& q, VectorX<Scalar>& r) const;
  int num_residuals() const { return (2 * N_ + 2) * nv_ + N_ * nv_; }
  /// Partials dtau_t/dq_{t+1}, dtau_t/dq_t, dtau_t/dq_{t-1} (t = 0..N-1, tangent space; blocks
  /// that refer to q_0 or q_{-1} are zero), with the configured DerivativeMethod.
  void calc_tau_partials(const Trajectory& q, Trajectory& tau, std::vector<MatrixX<Scalar>>& T_plus,
                         std::vector<MatrixX<Scalar>>& T_zero,
                         std::vector<MatrixX<Scalar>>& T_minus) const;
  /// Constraint values h = [tau_t[U]]_t, size N nu.
  void calc_constraints(const Trajectory& q, VectorX<Scalar>& h) const;

 private:
  using Clock = std::chrono::steady_clock;
  using Values = internal::TrajectoryValuesTpl<Scalar>;
  using Workspace = internal::OptimizerWorkspaceTpl<Scalar>;

  void check_trajectory(const Trajectory& q, const char* name) const;
  void check_state(const State& state) const;
  // a scratch state with the values (and the partials) at q: what the diagnostics read
  State evaluate(const Trajectory& q, bool with_partials) const;
  void allocate(Workspace& ws) const;
  void allocate_values(Values& values) const;
  // v_t from q_{t-1}, q_t and h = h_t (t >= 1), and the rotation Jacobians
  void calc_velocity(const VectorX<Scalar>& q_prev, const VectorX<Scalar>& q, const Scalar& h, VectorX<Scalar>& v,
                     Matrix3<Scalar>* rot_v0, Matrix3<Scalar>* rot_vm) const;
  // tau = ID(q, v, a) + D v - sum J_c^T f; sphere_forces (nspheres) may be null
  void calc_inverse_dynamics(Workspace& ws, const VectorX<Scalar>& q, const VectorX<Scalar>& v,
                             const VectorX<Scalar>& a, VectorX<Scalar>& tau,
                             Vector3<Scalar>* sphere_forces = nullptr) const;
  // tau -= sum J_c^T f at the placements of `data` (FK at q done) and velocity v; the
  // partials are accumulated if given. Returns whether any pair lies within the cutoff.
  bool add_contact_forces(Workspace& ws, const DataTpl<Scalar>& data, const VectorX<Scalar>& v,
                          VectorX<Scalar>& tau, MatrixX<Scalar>* dtau_dq,
                          MatrixX<Scalar>* dtau_dv, Vector3<Scalar>* sphere_forces) const;
  // Dq, Dv += d(-sum J_c^T f)/dq, /dv at (q, v), ws.data at q: exact, or central differences
  // in q (parameters.contact_derivatives)
  void add_contact_derivatives(Workspace& ws, const VectorX<Scalar>& q, const VectorX<Scalar>& v,
                               MatrixX<Scalar>& Dq, MatrixX<Scalar>& Dv) const;
  void calc_values(Workspace& ws, const Trajectory& q, Values& values) const;
  // T+, T0, T- into ws.T_plus ... from the values
  void calc_partials(Workspace& ws, const Trajectory& q, const Values& values) const;
  void calc_partials_analytic(Workspace& ws, const Trajectory& q, const Values& values) const;
  void calc_partials_finite_differences(Workspace& ws, const Trajectory& q) const;
  // tau_t from q_{t-1}, q_t, q_{t+1} only (finite-difference kernel)
  void calc_tau_local(Workspace& ws, int t, const VectorX<Scalar>& q_prev,
                      const VectorX<Scalar>& q, const VectorX<Scalar>& q_next,
                      VectorX<Scalar>& tau) const;
  void assemble(Workspace& ws, const Values& values) const;
  void assemble_constraint_jacobian(Workspace& ws, const VectorX<Scalar>& D) const;
  void calc_scaling(Workspace& ws, VectorX<Scalar>& D) const;
  // dogleg on the cached (scaled) quantities into ws.p; returns the boundary flag
  bool calc_dogleg_step(Workspace& ws, Scalar radius) const;
  void apply_step(const Trajectory& q, const VectorX<Scalar>& dq, Trajectory& q_out) const;
  Scalar calc_merit(const Values& values, const VectorX<Scalar>& lambda) const;
  void fill_solution(const State& state, Solution& solution) const;
  bool check_convergence(Scalar cost_prev, Scalar cost_new, Scalar g_dot_dq, Scalar step_norm,
                         Scalar q_norm) const;

  // the two halves of an iteration: derivatives and the Gauss-Newton point (shared), then one
  // step of a globalization strategy, which returns whether it moved the iterate
  bool prepare_iteration(State& state, IterationStats& it, Stats& stats,
                         Clock::time_point& start) const;
  bool trust_region_step(State& state, IterationStats& it, Clock::time_point& start) const;
  bool linesearch_step(State& state, IterationStats& it, Stats& stats,
                       Clock::time_point& start) const;

  // (s Map_a)^T x accumulated into y; Map = identity except 3x3 blocks rot[j] at free joints
  void add_map_transpose_times(Scalar s, const Matrix3<Scalar>* rot, const VectorX<Scalar>& x,
                               Eigen::Ref<VectorX<Scalar>> y) const;
  // H += (s1 Map_1)^T diag(w) (s2 Map_2)
  void add_map_gram(Scalar s1, const Matrix3<Scalar>* rot1, Scalar s2, const Matrix3<Scalar>* rot2,
                    const VectorX<Scalar>& w, MatrixX<Scalar>& H) const;
  // out (+)= s X Map
  void right_multiply_map(const MatrixX<Scalar>& X, Scalar s, const Matrix3<Scalar>* rot,
                          MatrixX<Scalar>& out, bool accumulate) const;
  const Matrix3<Scalar>* rot_at(const std::vector<Matrix3<Scalar>>& rot, int t) const {
    return nfree_ > 0 ? &rot[t * nfree_] : nullptr;
  }

  Model model_;
  EnvironmentTpl<Scalar> environment_;
  Problem problem_;
  Parameters parameters_;
  bool has_contact_ = false;
  int nspheres_ = 0;
  Scalar phi_max_;
  int N_;
  int nq_;
  int nv_;
  int nu_;
  int nfree_;
  /// h_[t] = h_t, the interval [t-1, t] (t = 1..N), and inv_h_[t] = 1 / h_t; entry 0 unused
  std::vector<Scalar> h_, inv_h_;
  /// w_[t] = h_{t+1} s_t, the weight of knot t's running cost (t = 0..N-1)
  std::vector<Scalar> w_;
  Scalar h_min_;  ///< the shortest interval (the round-off level of the trust ratio)
  std::vector<int> free_iv_;  // angular velocity offset of each free joint
  std::vector<int> unactuated_;
};

using TrajectoryOptimizer = TrajectoryOptimizerTpl<double>;
using Solution = SolutionTpl<double>;
using SolverStats = SolverStatsTpl<double>;
using IterationStats = IterationStatsTpl<double>;
using TrajectoryOptimizerState = TrajectoryOptimizerStateTpl<double>;
using WarmStart = WarmStartTpl<double>;

namespace internal {
// The plan at the share lambda of interval [k, k+1]: q_k ⊕ (lambda (q_{k+1} ⊖ q_k)), v linear,
// tau_k held; tau_out is the tangent-space scratch before it receives tau_k.
template <typename Scalar>
void interpolate_in_interval(const ModelTpl<Scalar>& model, const SolutionTpl<Scalar>& solution, int k,
                             const Scalar& lambda, RefVectorX<Scalar> q_out, RefVectorX<Scalar> v_out,
                             RefVectorX<Scalar> tau_out) {
  difference(model, solution.q[k], solution.q[k + 1], tau_out);
  tau_out *= lambda;
  integrate(model, solution.q[k], tau_out, q_out);
  v_out = (Scalar(1) - lambda) * solution.v[k] + lambda * solution.v[k + 1];
  tau_out = solution.tau[k];
}
}  // namespace internal

/// The plan at time `time` in [0, N dt] (clamped), for a low-level controller between
/// replans: q(s) = q_k ⊕ (lambda (q_{k+1} ⊖ q_k)), v linear between knots, tau piecewise
/// constant (tau_k acts over [k, k+1]). Does not allocate.
/// @param q_out size nq; v_out, tau_out size nv
template <typename Scalar>
void interpolate_solution(const ModelTpl<Scalar>& model, const SolutionTpl<Scalar>& solution,
                          const Scalar& time_step, const Scalar& time, RefVectorX<Scalar> q_out,
                          RefVectorX<Scalar> v_out, RefVectorX<Scalar> tau_out) {
  using std::floor;
  const int N = static_cast<int>(solution.tau.size());
  CIMPC_CHECK_AS(ConfigError, N >= 1 && static_cast<int>(solution.q.size()) == N + 1 &&
                  static_cast<int>(solution.v.size()) == N + 1,
              "interpolate_solution: the solution is empty or inconsistent");
  CIMPC_CHECK_AS(ConfigError, time_step > Scalar(0), "interpolate_solution: time_step must be > 0");
  CIMPC_CHECK_AS(NumericalError, std::isfinite(value_of(time)), "interpolate_solution: the time is not finite");
  CIMPC_CHECK_SIZE(q_out.size(), model.nq, "q_out");
  CIMPC_CHECK_SIZE(v_out.size(), model.nv, "v_out");
  CIMPC_CHECK_SIZE(tau_out.size(), model.nv, "tau_out");
  const Scalar s = std::clamp(time / time_step, Scalar(0), Scalar(N));
  const int k = std::min(static_cast<int>(floor(s)), N - 1);
  internal::interpolate_in_interval(model, solution, k, Scalar(s - Scalar(k)), q_out, v_out, tau_out);
}

/// The same on any grid: knot_times[k] is the time of knot k (knot_times[0] = 0, increasing,
/// size N + 1; ProblemDefinition::knot_time), `time` in [0, knot_times[N]] (clamped), and
/// lambda = (time - t_k) / (t_{k+1} - t_k) within the interval [t_k, t_{k+1}] holding `time`.
/// Does not allocate.
template <typename Scalar>
void interpolate_solution(const ModelTpl<Scalar>& model, const SolutionTpl<Scalar>& solution,
                          const std::vector<Scalar>& knot_times, const Scalar& time,
                          RefVectorX<Scalar> q_out, RefVectorX<Scalar> v_out, RefVectorX<Scalar> tau_out) {
  const int N = static_cast<int>(solution.tau.size());
  CIMPC_CHECK_AS(ConfigError, N >= 1 && static_cast<int>(solution.q.size()) == N + 1 &&
                  static_cast<int>(solution.v.size()) == N + 1,
              "interpolate_solution: the solution is empty or inconsistent");
  CIMPC_CHECK_SIZE(static_cast<int>(knot_times.size()), N + 1, "knot_times");
  CIMPC_CHECK_SIZE(q_out.size(), model.nq, "q_out");
  CIMPC_CHECK_SIZE(v_out.size(), model.nv, "v_out");
  CIMPC_CHECK_SIZE(tau_out.size(), model.nv, "tau_out");
  for (int k = 0; k < N; ++k) {
    CIMPC_CHECK_AS(ConfigError, knot_times[k + 1] > knot_times[k],
                   "interpolate_solution: knot_times must increase (entry " << k + 1 << ")");
  }
  CIMPC_CHECK_AS(NumericalError, std::isfinite(value_of(time)), "interpolate_solution: the time is not finite");
  const Scalar t = std::clamp(time, knot_times[0], knot_times[N]);
  // the interval holding t: the last k < N with t_k <= t
  const int k = static_cast<int>(std::upper_bound(knot_times.begin() + 1, knot_times.end() - 1, t) -
                                 knot_times.begin()) - 1;
  const Scalar lambda = (t - knot_times[k]) / (knot_times[k + 1] - knot_times[k]);
  internal::interpolate_in_interval(model, solution, k, lambda, q_out, v_out, tau_out);
}

/// Text of an exit status ("converged", "max_iterations", ...).
inline const char* to_string(ExitStatus status) {
  switch (status) {
    case ExitStatus::kConverged: return "converged";
    case ExitStatus::kMaxIterations: return "max_iterations";
    case ExitStatus::kLinesearchFailed: return "linesearch_failed";
    case ExitStatus::kFactorizationFailed: return "factorization_failed";
    case ExitStatus::kNonFinite: return "non_finite";
  }
  return "unknown";
}

}  // namespace cimpc::idto

#include "cimpc/idto/trajectory_optimizer.hxx"
