// Partials, gradient and Gauss-Newton Hessian of the IDTO cost
// (docs/method/idto.md#partial-derivatives) against closed forms and central finite
// differences in the tangent space.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "cimpc/idto/trajectory_optimizer.hpp"
#include "cimpc/io/urdf.hpp"
#include "idto/problems.hpp"

using namespace cimpc;
using Trajectory = std::vector<Eigen::VectorXd>;

namespace {

using test::max_abs;

// Central differences of the cost in the tangent space of knots 1..N.
Eigen::VectorXd numerical_gradient(idto::TrajectoryOptimizer& opt, const Model& model,
                                   const Trajectory& q, double h) {
  const int nv = model.nv, N = opt.num_steps();
  Eigen::VectorXd g = Eigen::VectorXd::Zero((N + 1) * nv);
  for (int t = 1; t <= N; ++t) {
    for (int i = 0; i < nv; ++i) {
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(nv);
      dq[i] = h;
      const double lp = opt.calc_cost(test::perturbed(model, q, t, dq));
      const double lm = opt.calc_cost(test::perturbed(model, q, t, -dq));
      g[t * nv + i] = (lp - lm) / (2 * h);
    }
  }
  return g;
}

// Central-difference Jacobian of the residuals, columns for knots 1..N (block 0 left zero).
Eigen::MatrixXd numerical_residual_jacobian(idto::TrajectoryOptimizer& opt, const Model& model,
                                            const Trajectory& q, double h) {
  const int nv = model.nv, N = opt.num_steps();
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(opt.num_residuals(), (N + 1) * nv);
  Eigen::VectorXd rp, rm;
  for (int t = 1; t <= N; ++t) {
    for (int i = 0; i < nv; ++i) {
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(nv);
      dq[i] = h;
      opt.calc_residuals(test::perturbed(model, q, t, dq), rp);
      opt.calc_residuals(test::perturbed(model, q, t, -dq), rm);
      J.col(t * nv + i) = (rp - rm) / (2 * h);
    }
  }
  return J;
}

// Intervals h_1..h_N that differ from each other by up to a factor 4.
std::vector<double> uneven_intervals(int N) {
  const double pattern[] = {0.02, 0.05, 0.03, 0.08, 0.04};
  std::vector<double> h(N);
  for (int t = 0; t < N; ++t) h[t] = pattern[t % 5];
  return h;
}

// Running weights s_t between 0 and 1.5, one of them 0 (a knot whose running cost is off).
std::vector<double> running_weights(int N) {
  std::vector<double> s(N);
  for (int t = 0; t < N; ++t) s[t] = t == 1 ? 0.0 : 1.5 * std::exp(-0.4 * t);
  return s;
}

void check_derivatives(const Model& model, int N, unsigned seed, bool uneven = false, bool weighted = false) {
  std::mt19937 rng(seed);
  test::RandomProblem rp = test::random_problem(model, N, 0.05, rng);
  if (uneven) rp.problem.time_steps = uneven_intervals(N);
  if (weighted) rp.problem.running_weights = running_weights(N);
  idto::TrajectoryOptimizer opt(model, rp.problem);
  Eigen::VectorXd g;
  idto::PentaDiagonalMatrix H(N + 1, model.nv);
  opt.calc_gradient_and_hessian(rp.q, g, H);

  // gradient vs central differences of L
  const Eigen::VectorXd g_fd = numerical_gradient(opt, model, rp.q, 1e-6);
  const double g_scale = std::max(1.0, max_abs(g));
  CHECK(max_abs(g - g_fd) / g_scale < 1e-6);
  CHECK(max_abs(g.head(model.nv)) == 0.0);

  // Gauss-Newton Hessian vs J^T J of the finite-difference residual Jacobian
  const Eigen::MatrixXd Jr = numerical_residual_jacobian(opt, model, rp.q, 1e-6);
  Eigen::MatrixXd H_fd = Jr.transpose() * Jr;
  H_fd.topLeftCorner(model.nv, model.nv).setIdentity();
  const Eigen::MatrixXd H_dense = H.to_dense();
  CHECK(max_abs(H_dense - H_fd) / std::max(1.0, max_abs(H_fd)) < 1e-6);
  // and the gradient is J^T r
  Eigen::VectorXd r;
  opt.calc_residuals(rp.q, r);
  CHECK(max_abs(g - Jr.transpose() * r) / g_scale < 1e-6);
}

}  // namespace

TEST_CASE("pendulum partials match the closed forms of the chain rule", "[idto][derivatives]") {
  Model model = build_pendulum<double>(1.0, 0.5);
  model.damping[0] = 0.1;
  const int N = 6;
  const double dt = 0.05;
  idto::ProblemDefinition p = test::pendulum_swing_up(N, dt);
  idto::TrajectoryOptimizer opt(model, p);
  Trajectory q(N + 1, Eigen::VectorXd::Zero(1));
  for (int t = 1; t <= N; ++t) q[t][0] = 0.3 * t + 0.1 * t * t;
  Trajectory tau;
  std::vector<Eigen::MatrixXd> Tp, T0, Tm;
  opt.calc_tau_partials(q, tau, Tp, T0, Tm);
  // the pivot axis is y: the gravity torque is m g l sin(q) up to the sign of the axis
  Data data(model);
  const double ml2 = model.inertia[1].mass * 0.25 + 1e-3;  // bob plus its small inertia
  const double b = 0.1;
  for (int t = 0; t < N; ++t) {
    const double qn = q[t + 1][0];
    // gravity stiffness d tau_g / dq from the model itself
    const double h = 1e-6;
    Eigen::VectorXd qp(1), qm(1), z = Eigen::VectorXd::Zero(1);
    qp[0] = qn + h;
    qm[0] = qn - h;
    const double dg = (generalized_gravity(model, data, qp)[0] -
                       generalized_gravity(model, data, qm)[0]) / (2 * h);
    CHECK(Tp[t](0, 0) == Approx(ml2 / (dt * dt) + b / dt + dg).epsilon(1e-8));
    if (t >= 1) CHECK(T0[t](0, 0) == Approx(-2 * ml2 / (dt * dt) - b / dt).epsilon(1e-10));
    if (t >= 2) CHECK(Tm[t](0, 0) == Approx(ml2 / (dt * dt)).epsilon(1e-10));
  }
  CHECK(T0[0](0, 0) == 0.0);
  CHECK(Tm[1](0, 0) == 0.0);
}

TEST_CASE("analytic partials of tau agree with central differences", "[idto][derivatives]") {
  std::vector<Model> models = {build_double_pendulum<double>(), build_free_box<double>(),
                               build_random_tree<double>(9, true, 5),
                               io::load_urdf(test::achilles_urdf_path())};
  models[0].damping.setConstant(0.2);
  unsigned seed = 3;
  for (const bool uneven : {false, true})
  for (const Model& model : models) {
    INFO("model " << model.name << (uneven ? ", uneven knots" : ""));
    std::mt19937 rng(seed++);
    const int N = 4;
    test::RandomProblem rp = test::random_problem(model, N, 0.05, rng);
    if (uneven) rp.problem.time_steps = uneven_intervals(N);
    idto::SolverParameters fd;
    fd.derivatives = idto::DerivativeMethod::kCentralDifferences;
    idto::TrajectoryOptimizer analytic(model, rp.problem);
    idto::TrajectoryOptimizer numeric(model, rp.problem, fd);
    Trajectory tau_a, tau_n;
    std::vector<Eigen::MatrixXd> Tp_a, T0_a, Tm_a, Tp_n, T0_n, Tm_n;
    analytic.calc_tau_partials(rp.q, tau_a, Tp_a, T0_a, Tm_a);
    numeric.calc_tau_partials(rp.q, tau_n, Tp_n, T0_n, Tm_n);
    for (int t = 0; t < N; ++t) {
      INFO("t = " << t);
      const double scale = std::max(1.0, max_abs(Tp_a[t]));
      CHECK(max_abs(Tp_a[t] - Tp_n[t]) / scale < 1e-5);
      CHECK(max_abs(T0_a[t] - T0_n[t]) / scale < 1e-5);
      CHECK(max_abs(Tm_a[t] - Tm_n[t]) / scale < 1e-5);
    }
  }
}

TEST_CASE("gradient and Gauss-Newton Hessian agree with finite differences", "[idto][derivatives]") {
  SECTION("pendulum") {
    Model model = build_pendulum<double>(1.0, 0.5);
    model.damping[0] = 0.1;
    check_derivatives(model, 5, 1);
  }
  SECTION("double pendulum") { check_derivatives(build_double_pendulum<double>(), 4, 2); }
  SECTION("free box (quaternion path)") { check_derivatives(build_free_box<double>(), 4, 3); }
  SECTION("random floating tree") { check_derivatives(build_random_tree<double>(6, true, 8), 3, 4); }
  SECTION("Achilles") { check_derivatives(io::load_urdf(test::achilles_urdf_path()), 3, 5); }
  SECTION("pendulum, uneven knots") {
    Model model = build_pendulum<double>(1.0, 0.5);
    model.damping[0] = 0.1;
    check_derivatives(model, 6, 6, true);
  }
  SECTION("free box, uneven knots") { check_derivatives(build_free_box<double>(), 5, 7, true); }
  SECTION("Achilles, uneven knots") { check_derivatives(io::load_urdf(test::achilles_urdf_path()), 3, 8, true); }
  SECTION("free box, uneven knots, running weights") { check_derivatives(build_free_box<double>(), 5, 10, true, true); }
  SECTION("Achilles, running weights") {
    check_derivatives(io::load_urdf(test::achilles_urdf_path()), 3, 11, false, true);
  }
}

// The cost on an uneven grid against the pendulum's equation of motion written out by hand:
// v_t = (q_t - q_{t-1}) / h_t, a_t = (v_{t+1} - v_t) / h_{t+1},
// tau_t = m l^2 a_t + b v_{t+1} + g(q_{t+1}), L = sum_t h_{t+1} (...) + terminal terms.
TEST_CASE("the cost on an uneven grid is the hand-written sum for a pendulum", "[idto][derivatives]") {
  Model model = build_pendulum<double>(1.0, 0.5);
  model.damping[0] = 0.1;
  const int N = 5;
  idto::ProblemDefinition p = test::pendulum_swing_up(N, 0.05);
  p.time_steps = uneven_intervals(N);
  p.v_init[0] = 0.4;
  p.Qq[0] = 0.7;
  const idto::TrajectoryOptimizer opt(model, p);
  idto::ProblemDefinition weighted = p;
  weighted.running_weights = running_weights(N);
  const idto::TrajectoryOptimizer weighted_opt(model, weighted);
  Trajectory q(N + 1, Eigen::VectorXd::Zero(1));
  for (int t = 1; t <= N; ++t) q[t][0] = 0.3 * t + 0.1 * t * t;
  Data data(model);
  const double ml2 = model.inertia[1].mass * 0.25 + 1e-3;
  const auto h = [&](int t) { return p.time_steps[t - 1]; };
  std::vector<double> v(N + 1);
  v[0] = p.v_init[0];
  for (int t = 1; t <= N; ++t) v[t] = (q[t][0] - q[t - 1][0]) / h(t);
  double cost = 0, weighted_cost = 0;
  for (int t = 0; t < N; ++t) {
    const double a = (v[t + 1] - v[t]) / h(t + 1);
    const double tau = ml2 * a + 0.1 * v[t + 1] + generalized_gravity(model, data, q[t + 1])[0];
    const double eq = q[t][0] - p.q_nom[t][0], ev = v[t] - p.v_nom[t][0];
    const double running = p.Qq[0] * eq * eq + p.Qv[0] * ev * ev + p.R[0] * tau * tau;
    cost += h(t + 1) * running;
    weighted_cost += h(t + 1) * weighted.running_weights[t] * running;
  }
  const double eq = q[N][0] - p.q_nom[N][0], ev = v[N] - p.v_nom[N][0];
  cost += p.Qf_q[0] * eq * eq + p.Qf_v[0] * ev * ev;
  weighted_cost += p.Qf_q[0] * eq * eq + p.Qf_v[0] * ev * ev;  // the terminal cost is not scaled
  CHECK(opt.calc_cost(q) == Approx(cost).epsilon(1e-12));
  CHECK(weighted_opt.calc_cost(q) == Approx(weighted_cost).epsilon(1e-12));
}

TEST_CASE("time_steps all equal to time_step give the even grid bit for bit", "[idto][derivatives]") {
  const Model model = build_free_box<double>();
  std::mt19937 rng(9);
  const int N = 4;
  const test::RandomProblem rp = test::random_problem(model, N, 0.05, rng);
  idto::ProblemDefinition listed = rp.problem;
  listed.time_steps.assign(N, 0.05);
  listed.time_step = 0.0;  // not used when time_steps is given
  const idto::TrajectoryOptimizer even(model, rp.problem), uneven(model, listed);
  Eigen::VectorXd g_even, g_listed;
  idto::PentaDiagonalMatrix H_even(N + 1, model.nv), H_listed(N + 1, model.nv);
  even.calc_gradient_and_hessian(rp.q, g_even, H_even);
  uneven.calc_gradient_and_hessian(rp.q, g_listed, H_listed);
  CHECK(even.calc_cost(rp.q) == uneven.calc_cost(rp.q));
  CHECK(g_even == g_listed);
  CHECK(H_even.to_dense() == H_listed.to_dense());
}
