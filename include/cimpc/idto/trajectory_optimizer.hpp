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
/// After construction no method allocates except the first solve() with a fresh Solution /
/// SolverStats (their vectors are sized there).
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

  /// Validates the problem (ProblemDefinitionTpl::validate) and the parameters and sizes every
  /// buffer. The initial guess is q_t = q_init for every knot.
  TrajectoryOptimizerTpl(const Model& model, const Problem& problem,
                         const Parameters& parameters = {});
  /// With contact (docs/method/idto.md#contact-forces): every sphere of model.contact_spheres
  /// against every shape of the
  /// environment, with parameters.contact. tau includes -sum J_c^T f.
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

  /// MPC: replaces q_init, v_init (and knot 0 of the warm start). Does not allocate.
  void set_initial_state(ConstRefVectorX<Scalar> q_init, ConstRefVectorX<Scalar> v_init);
  /// Replaces the nominal trajectories (N + 1 knots each). Does not allocate.
  void set_nominal(const Trajectory& q_nom, const Trajectory& v_nom);
  /// Warm start from a given trajectory (N + 1 knots); knot 0 is overwritten by q_init.
  void set_initial_guess(const Trajectory& q_guess);
  /// The current iterate (the warm start of the next solve()).
  const Trajectory& current_trajectory() const { return q_; }
  /// MPC shift by one knot: q_t <- q_{t+1}, the last knot repeated. Keeps Delta and D.
  void shift_warm_start();
  /// Resets the trust-region radius and the adaptive scale factors (cold start).
  void reset_solver_state();

  /// Runs at most max_iterations from the current iterate. Never returns NaN: on a failure the
  /// last (best) iterate is returned with the reason in stats.
  ExitStatus solve(Solution& solution, Stats& stats);

  // ---- evaluation at arbitrary trajectories (tests, benchmarks, diagnostics) ----

  /// Cost L(q) (docs/method/idto.md#cost); q has N + 1 knots with q[0] = q_init.
  Scalar calc_cost(const Trajectory& q);
  /// Gradient (size (N+1) nv, block 0 zero) and Gauss-Newton Hessian (block 0 identity).
  void calc_gradient_and_hessian(const Trajectory& q, VectorX<Scalar>& g, Hessian& H);
  /// Weighted residual r with L = r^T r / 2 (docs/method/idto.md#least-squares-view), size
  /// num_residuals().
  void calc_residuals(const Trajectory& q, VectorX<Scalar>& r);
  int num_residuals() const { return (2 * N_ + 2) * nv_ + N_ * nv_; }
  /// Partials dtau_t/dq_{t+1}, dtau_t/dq_t, dtau_t/dq_{t-1} (t = 0..N-1, tangent space; blocks
  /// that refer to q_0 or q_{-1} are zero), with the configured DerivativeMethod.
  void calc_tau_partials(const Trajectory& q, Trajectory& tau, std::vector<MatrixX<Scalar>>& T_plus,
                         std::vector<MatrixX<Scalar>>& T_zero,
                         std::vector<MatrixX<Scalar>>& T_minus);
  /// Constraint values h = [tau_t[U]]_t, size N nu.
  void calc_constraints(const Trajectory& q, VectorX<Scalar>& h);

 private:
  using Clock = std::chrono::steady_clock;

  // v, a, tau and tracking errors at one trajectory, with the rotation Jacobians they need
  struct Values {
    Trajectory v;                   // N + 1
    Trajectory a;                   // N
    Trajectory tau;                 // N
    Trajectory e_q;                 // N + 1: q_nom[t] ⊖ ... i.e. difference(q_nom[t], q[t])
    std::vector<Matrix3<Scalar>> rot_q;   // (N+1) x nfree: J_l^{-1}(e_q rotation)
    std::vector<Matrix3<Scalar>> rot_v0;  // (N+1) x nfree: J_l^{-1}(phi_t), d v_t / d q_t
    std::vector<Matrix3<Scalar>> rot_vm;  // (N+1) x nfree: J_r^{-1}(phi_t), -d v_t / d q_{t-1}
    std::vector<Vector3<Scalar>> contact_force;  // (N+1) x nspheres, knot-major
    VectorX<Scalar> h;              // N nu
    Scalar cost = Scalar(0);
    Scalar merit = Scalar(0);
  };

  void check_trajectory(const Trajectory& q, const char* name) const;
  void allocate_values(Values& values) const;
  // v_t from q_{t-1}, q_t (t >= 1) and the rotation Jacobians
  void calc_velocity(const VectorX<Scalar>& q_prev, const VectorX<Scalar>& q, VectorX<Scalar>& v,
                     Matrix3<Scalar>* rot_v0, Matrix3<Scalar>* rot_vm);
  // tau = ID(q, v, a) + D v - sum J_c^T f; sphere_forces (nspheres) may be null
  void calc_inverse_dynamics(const VectorX<Scalar>& q, const VectorX<Scalar>& v,
                             const VectorX<Scalar>& a, VectorX<Scalar>& tau,
                             Vector3<Scalar>* sphere_forces = nullptr);
  // tau -= sum J_c^T f at the placements of `data` (FK at q done) and velocity v; the
  // partials are accumulated if given. Returns whether any pair lies within the cutoff.
  bool add_contact_forces(const DataTpl<Scalar>& data, const VectorX<Scalar>& v,
                          VectorX<Scalar>& tau, MatrixX<Scalar>* dtau_dq,
                          MatrixX<Scalar>* dtau_dv, Vector3<Scalar>* sphere_forces);
  // Dq, Dv += d(-sum J_c^T f)/dq, /dv at (q, v), `data` at q: exact, or central differences
  // in q (parameters.contact_derivatives)
  void add_contact_derivatives(const DataTpl<Scalar>& data, const VectorX<Scalar>& q,
                               const VectorX<Scalar>& v, MatrixX<Scalar>& Dq,
                               MatrixX<Scalar>& Dv);
  void calc_values(const Trajectory& q, Values& values);
  // T+, T0, T- into T_plus_ ... from the cached values
  void calc_partials(const Trajectory& q, const Values& values);
  void calc_partials_analytic(const Trajectory& q, const Values& values);
  void calc_partials_finite_differences(const Trajectory& q, const Values& values);
  // tau_t from q_{t-1}, q_t, q_{t+1} only (finite-difference kernel)
  void calc_tau_local(int t, const VectorX<Scalar>& q_prev, const VectorX<Scalar>& q,
                      const VectorX<Scalar>& q_next, VectorX<Scalar>& tau);
  void assemble(const Values& values);
  void assemble_constraint_jacobian();
  void calc_scaling();
  // dogleg on the cached (scaled) quantities; returns the boundary flag
  bool calc_dogleg_step(Scalar radius);
  void apply_step(const Trajectory& q, const VectorX<Scalar>& dq, Trajectory& q_out) const;
  Scalar calc_merit(const Values& values) const;
  void fill_solution(Solution& solution) const;
  bool check_convergence(Scalar cost_prev, Scalar cost_new, Scalar g_dot_dq, Scalar step_norm,
                         Scalar q_norm) const;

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
  DataTpl<Scalar> data_;
  DataTpl<Scalar> contact_data_;
  bool has_contact_ = false;
  int nspheres_ = 0;
  Scalar phi_max_;
  std::vector<SignedDistanceTpl<Scalar>> pairs_;
  ContactGeneralizedForceWorkspaceTpl<Scalar> contact_ws_;
  VectorX<Scalar> tau_c_p_, tau_c_m_, q_c_pert_;
  std::vector<char> active_dofs_;  // DoFs supporting a sphere in contact (derivative pass)
  int N_;
  int nq_;
  int nv_;
  int nu_;
  int nfree_;
  Scalar dt_;
  std::vector<int> free_iv_;  // angular velocity offset of each free joint
  std::vector<int> unactuated_;

  // iterate and trial
  Trajectory q_;
  Trajectory q_trial_;
  Values values_;
  Values trial_values_;
  bool values_valid_ = false;
  bool derivatives_valid_ = false;

  // partials and assembled quantities
  std::vector<MatrixX<Scalar>> T_plus_, T_zero_, T_minus_;
  MatrixX<Scalar> Dq_, Dv_, P_;
  MatrixX<Scalar> U_;     // sqrt(W) [T- T0 T+] of one knot, nv x 3 nv (assembly)
  MatrixX<Scalar> gram_;  // U^T U, lower triangle, 3 nv x 3 nv (assembly)
  VectorX<Scalar> sqrt_w_;
  VectorX<Scalar> g_;
  Hessian H_;
  Hessian H_scaled_;
  VectorX<Scalar> D_;       // scale factors, (N+1) nv
  VectorX<Scalar> g_scaled_;
  VectorX<Scalar> g_merit_; // scaled merit gradient g~ + J~^T lambda
  VectorX<Scalar> lambda_;
  std::optional<BandedConstraintJacobianTpl<Scalar>> J_;  // only with constraints
  PentaDiagonalSolverTpl<Scalar> hessian_solver_;
  std::optional<ConstrainedStepTpl<Scalar>> constrained_step_;  // only with constraints
  bool factorization_valid_ = false;
  Scalar radius_;

  // dogleg scratch (scaled space)
  VectorX<Scalar> p_gn_, p_cauchy_, p_, Hp_, dq_;
  // per-knot scratch
  VectorX<Scalar> v_a_, v_b_, a_tmp_, tau_p_, tau_m_, w_tmp_, dv_tmp_;
  VectorX<Scalar> q_a_, q_b_, q_c_, q_pert_;
  Trajectory fd_q_;  // trajectory copy for calc_residuals / FD
};

using TrajectoryOptimizer = TrajectoryOptimizerTpl<double>;
using Solution = SolutionTpl<double>;
using SolverStats = SolverStatsTpl<double>;
using IterationStats = IterationStatsTpl<double>;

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
  CIMPC_CHECK_SIZE(q_out.size(), model.nq, "q_out");
  CIMPC_CHECK_SIZE(v_out.size(), model.nv, "v_out");
  CIMPC_CHECK_SIZE(tau_out.size(), model.nv, "tau_out");
  const Scalar s = std::clamp(time / time_step, Scalar(0), Scalar(N));
  const int k = std::min(static_cast<int>(floor(s)), N - 1);
  const Scalar lambda = s - Scalar(k);
  // tau_out is the tangent-space scratch before it receives tau_k
  difference(model, solution.q[k], solution.q[k + 1], tau_out);
  tau_out *= lambda;
  integrate(model, solution.q[k], tau_out, q_out);
  v_out = (Scalar(1) - lambda) * solution.v[k] + lambda * solution.v[k + 1];
  tau_out = solution.tau[k];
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
