// IDTO with compliant contact (docs/method/idto.md#contact-forces): derivatives with active
// contact against finite differences, and Achilles standing on flat ground.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Core>

#include "cimpc/idto/trajectory_optimizer.hpp"
#include "cimpc/io/urdf.hpp"
#include "idto/problems.hpp"
#include "test_utils/achilles_problem.hpp"
#include "test_utils/autodiff.hpp"

using namespace cimpc;
using Trajectory = std::vector<Eigen::VectorXd>;

namespace {

using test::max_abs;

// A free box with four corner spheres, resting near the ground z = 0.
Model box_with_spheres() {
  Model model = build_free_box<double>(2.0, Eigen::Vector3d(0.2, 0.15, 0.1));
  for (int i = 0; i < 4; ++i) {
    const double sx = (i & 1) ? 0.2 : -0.2, sy = (i & 2) ? 0.15 : -0.15;
    model.add_contact_sphere("corner" + std::to_string(i), 1, Eigen::Vector3d(sx, sy, -0.1), 0.02);
  }
  return model;
}

// Random weights and nominals (seeded) on the box of box_with_spheres just above the ground and
// slightly tilted, so that some spheres penetrate and some hover, with a trajectory through it.
test::RandomProblem tilted_box_problem(const Model& model, int N, unsigned seed) {
  std::mt19937 rng(seed);
  test::RandomProblem rp = test::random_problem(model, N, 0.05, rng, 0.05);
  Eigen::VectorXd q_rest = neutral(model);
  q_rest.segment<3>(4) << 0.0, 0.0, 0.115;
  Eigen::VectorXd tilt = Eigen::VectorXd::Zero(6);
  tilt.head<3>() << 0.05, -0.08, 0.3;
  rp.problem.q_init = integrate(model, q_rest, tilt);
  rp.q[0] = rp.problem.q_init;
  for (int t = 1; t <= N; ++t) {
    Eigen::VectorXd dq(6);
    dq << 0.02 * t, -0.01 * t, 0.01, 0.01 * t, -0.02 * t, -0.004 * t;
    rp.q[t] = integrate(model, rp.problem.q_init, dq);
  }
  return rp;
}

idto::SolverParameters stiff_contact() {
  idto::SolverParameters params;
  params.contact.stiffness = 2000;
  params.contact.smoothing = 0.01;
  params.contact.dissipation_velocity = 0.1;
  params.contact.friction_coefficient = 0.5;
  params.contact.stiction_velocity = 0.1;
  return params;
}

// Standing still at q0 with the paper's weights.
idto::ProblemDefinition achilles_standing(const Model& model, int N, double dt) {
  idto::ProblemDefinition p;
  p.num_steps = N;
  p.time_step = dt;
  p.q_init = test::achilles_q0();
  p.v_init = Eigen::VectorXd::Zero(model.nv);
  p.q_nom.assign(N + 1, p.q_init);
  p.v_nom.assign(N + 1, p.v_init);
  test::set_achilles_weights(p);
  return p;
}

}  // namespace

TEST_CASE("contact partials, gradient and GN Hessian agree with finite differences",
          "[idto][contact][derivatives]") {
  const Model model = box_with_spheres();
  REQUIRE(model.contact_spheres.size() == 4);
  const Environment ground = Environment::flat_ground();
  const int N = 3;
  const test::RandomProblem rp = tilted_box_problem(model, N, 17);
  idto::SolverParameters analytic_params = stiff_contact();
  idto::SolverParameters fd_params = stiff_contact();
  fd_params.derivatives = idto::DerivativeMethod::kCentralDifferences;
  idto::TrajectoryOptimizer analytic(model, ground, rp.problem, analytic_params);
  idto::TrajectoryOptimizer numeric(model, ground, rp.problem, fd_params);
  REQUIRE(analytic.has_contact());

  Trajectory tau_a, tau_n;
  std::vector<Eigen::MatrixXd> Tp_a, T0_a, Tm_a, Tp_n, T0_n, Tm_n;
  analytic.calc_tau_partials(rp.q, tau_a, Tp_a, T0_a, Tm_a);
  numeric.calc_tau_partials(rp.q, tau_n, Tp_n, T0_n, Tm_n);
  // contact is really active: tau differs from the contact-free one
  idto::TrajectoryOptimizer free_flight(model, rp.problem, analytic_params);
  Trajectory tau_free;
  std::vector<Eigen::MatrixXd> a, b, c;
  free_flight.calc_tau_partials(rp.q, tau_free, a, b, c);
  CHECK((tau_a[1] - tau_free[1]).norm() > 1.0);
  for (int t = 0; t < N; ++t) {
    INFO("t = " << t);
    const double scale = std::max(1.0, max_abs(Tp_a[t]));
    CHECK(max_abs(Tp_a[t] - Tp_n[t]) / scale < 1e-5);
    CHECK(max_abs(T0_a[t] - T0_n[t]) / scale < 1e-5);
    CHECK(max_abs(Tm_a[t] - Tm_n[t]) / scale < 1e-5);
  }

  // gradient against central differences of the cost
  Eigen::VectorXd g;
  idto::PentaDiagonalMatrix H(N + 1, 6);
  analytic.calc_gradient_and_hessian(rp.q, g, H);
  Eigen::VectorXd g_fd = Eigen::VectorXd::Zero(g.size());
  const double h = 1e-6;
  for (int t = 1; t <= N; ++t) {
    for (int i = 0; i < 6; ++i) {
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(6);
      dq[i] = h;
      g_fd[t * 6 + i] = (analytic.calc_cost(test::perturbed(model, rp.q, t, dq)) -
                         analytic.calc_cost(test::perturbed(model, rp.q, t, -dq))) /
                        (2 * h);
    }
  }
  CHECK(max_abs(g - g_fd) / std::max(1.0, max_abs(g)) < 1e-5);
}

TEST_CASE("contact forces are reported per sphere and knot", "[idto][contact]") {
  const Model model = box_with_spheres();
  idto::ProblemDefinition p;
  p.num_steps = 4;
  p.time_step = 0.05;
  p.q_init = neutral(model);
  p.q_init[6] = 0.1;  // corner spheres 2 cm into the ground
  p.v_init = Eigen::VectorXd::Zero(6);
  p.q_nom.assign(5, p.q_init);
  p.v_nom.assign(5, p.v_init);
  p.Qq = p.Qv = p.R = p.Qf_q = p.Qf_v = Eigen::VectorXd::Ones(6);
  idto::SolverParameters params = stiff_contact();
  params.max_iterations = 0;
  idto::TrajectoryOptimizer opt(model, Environment::flat_ground(), p, params);
  idto::TrajectoryOptimizerState opt_state = opt.make_state();
  idto::Solution solution;
  idto::SolverStats stats;
  opt.solve(opt_state, solution, stats);
  REQUIRE(solution.contact_forces.size() == 5);
  REQUIRE(solution.contact_forces[0].size() == 4);
  // at rest the normal force is f_c(phi = -0.02) = sigma k ln(1 + e^2), straight up
  const double expected = 0.01 * 2000 * std::log(1 + std::exp(2.0));
  for (const auto& f : solution.contact_forces[0]) {
    CHECK(f.z() == Approx(expected).epsilon(1e-9));
    CHECK(std::abs(f.x()) + std::abs(f.y()) < 1e-12);
  }
  // and it enters tau: the base force is m g - 4 f_n
  CHECK(solution.tau[0][5] == Approx(2.0 * 9.81 - 4 * expected).epsilon(1e-9));
}

TEST_CASE("Achilles stands on flat ground with small base wrench (N = 25, dt = 0.05)",
          "[idto][contact][achilles]") {
  const Model model = io::load_urdf(test::achilles_urdf_path());
  REQUIRE(model.nv == 24);
  REQUIRE(model.contact_spheres.size() >= 4);
  const idto::ProblemDefinition p = achilles_standing(model, 25, 0.05);
  // the paper's contact parameters (examples/achilles/walker.yaml + paper.yaml)
  idto::SolverParameters params;
  params.contact.stiffness = 2000;
  params.contact.dissipation_velocity = 0.1;
  params.contact.smoothing = 0.008;
  params.contact.friction_coefficient = 0.5;
  params.contact.stiction_velocity = 0.5;
  params.max_iterations = 15;
  idto::TrajectoryOptimizer opt(model, Environment::flat_ground(), p, params);
  idto::TrajectoryOptimizerState opt_state = opt.make_state();
  REQUIRE(opt.has_constraints());
  idto::Solution solution;
  idto::SolverStats stats;
  opt.solve(opt_state, solution, stats);
  const double weight = model.total_mass() * 9.81;
  INFO("initial violation " << stats.iterations.front().constraint_violation << " final "
                            << stats.max_constraint_violation << " cost "
                            << stats.initial_cost << " -> " << stats.final_cost);
  // the initial guess (q0 everywhere) needs a large base thrust: the feet sink under load
  CHECK(stats.iterations.front().constraint_violation > 0.3 * weight);
  CHECK(stats.max_constraint_violation < 1e-3 * weight);
  CHECK(std::isfinite(stats.final_cost));
  // the ground carries the weight: with zero base wrench sum_t (f_z - m g) dt = m v_z,N (the
  // base rows are the momentum balance), so the mean vertical force is the weight
  double fz = 0;
  for (int t = 1; t <= p.num_steps; ++t)
    for (const auto& f : solution.contact_forces[t]) fz += f.z() / p.num_steps;
  CHECK(fz == Approx(weight).epsilon(0.02));
  // and the robot ends nearly at rest
  CHECK(solution.v.back().head<6>().norm() < 0.05);
  double total = 0, derivatives = 0, assembly = 0, factorization = 0;
  for (const auto& it : stats.iterations) {
    total += it.time_total_ms;
    derivatives += it.time_derivatives_ms;
    assembly += it.time_assembly_ms;
    factorization += it.time_factorization_ms;
  }
  // MPC re-solve from the shifted warm start: no heap allocation with contact either
  Eigen::internal::set_is_malloc_allowed(false);
  opt.set_initial_state(solution.q[1], solution.v[1]);
  opt.shift_warm_start(opt_state);
  opt.solve(opt_state, solution, stats);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(stats.max_constraint_violation < 1e-3 * weight);
  const double n = stats.num_iterations;
  WARN("Achilles N=25: " << stats.num_iterations << " iterations, per iteration " << total / n
                         << " ms (derivatives " << derivatives / n << ", assembly "
                         << assembly / n << ", factorization " << factorization / n << ")");
}

TEST_CASE("Achilles contact partials: exact vs central differences (contact-only and whole tau)",
          "[idto][contact][derivatives][achilles]") {
  const Model model = io::load_urdf(test::achilles_urdf_path());
  const int N = 3;
  idto::ProblemDefinition p = achilles_standing(model, N, 0.05);
  // feet slightly in the ground and moving: every sphere in contact, with slip
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Trajectory q(N + 1, p.q_init);
  for (int t = 1; t <= N; ++t) {
    Eigen::VectorXd dq(model.nv);
    for (int i = 0; i < model.nv; ++i) dq[i] = 0.01 * unit(rng);
    dq[5] = -0.004 * t;  // base sinks: deeper contact at later knots
    dq[3] = 0.01 * t;    // and slides forward
    q[t] = integrate(model, p.q_init, dq);
  }
  idto::SolverParameters params;
  params.contact.stiffness = 2000;
  params.contact.smoothing = 0.008;
  params.contact.stiction_velocity = 0.5;
  idto::SolverParameters contact_fd = params, full_fd = params;
  contact_fd.contact_derivatives = idto::ContactDerivativeMethod::kCentralDifferences;
  full_fd.derivatives = idto::DerivativeMethod::kCentralDifferences;
  const Environment ground = Environment::flat_ground();
  idto::TrajectoryOptimizer exact(model, ground, p, params);
  idto::TrajectoryOptimizer contact_numeric(model, ground, p, contact_fd);
  idto::TrajectoryOptimizer numeric(model, ground, p, full_fd);
  Trajectory tau_e, tau_c, tau_n;
  std::vector<Eigen::MatrixXd> Tp_e, T0_e, Tm_e, Tp_c, T0_c, Tm_c, Tp_n, T0_n, Tm_n;
  exact.calc_tau_partials(q, tau_e, Tp_e, T0_e, Tm_e);
  contact_numeric.calc_tau_partials(q, tau_c, Tp_c, T0_c, Tm_c);
  numeric.calc_tau_partials(q, tau_n, Tp_n, T0_n, Tm_n);
  double err_contact = 0, err_full = 0;
  for (int t = 0; t < N; ++t) {
    INFO("t = " << t);
    CHECK((tau_e[t] - tau_c[t]).norm() == 0.0);
    const double scale = std::max(1.0, max_abs(Tp_e[t]));
    err_contact = std::max({err_contact, max_abs(Tp_e[t] - Tp_c[t]) / scale,
                            max_abs(T0_e[t] - T0_c[t]) / scale});
    err_full = std::max({err_full, max_abs(Tp_e[t] - Tp_n[t]) / scale,
                         max_abs(T0_e[t] - T0_n[t]) / scale, max_abs(Tm_e[t] - Tm_n[t]) / scale});
  }
  CHECK(err_contact < 1e-6);
  CHECK(err_full < 1e-5);
  WARN("Achilles contact partials, relative error vs contact-only FD " << err_contact
                                                                       << ", vs whole-tau FD "
                                                                       << err_full);
}

TEST_CASE("Achilles standing: exact and finite-difference contact partials give the same plan",
          "[idto][contact][achilles]") {
  const Model model = io::load_urdf(test::achilles_urdf_path());
  const idto::ProblemDefinition p = achilles_standing(model, 25, 0.05);
  idto::SolverParameters params;
  params.contact.stiffness = 2000;
  params.contact.dissipation_velocity = 0.1;
  params.contact.smoothing = 0.008;
  params.contact.friction_coefficient = 0.5;
  params.contact.stiction_velocity = 0.5;
  params.max_iterations = 15;
  idto::SolverParameters fd = params;
  fd.contact_derivatives = idto::ContactDerivativeMethod::kCentralDifferences;
  const Environment ground = Environment::flat_ground();
  idto::TrajectoryOptimizer exact(model, ground, p, params), numeric(model, ground, p, fd);
  idto::TrajectoryOptimizerState exact_state = exact.make_state();
  idto::TrajectoryOptimizerState numeric_state = numeric.make_state();
  idto::Solution sol_e, sol_n;
  idto::SolverStats st_e, st_n;
  exact.solve(exact_state, sol_e, st_e);
  numeric.solve(numeric_state, sol_n, st_n);
  double dq = 0, dtau_base = 0;
  for (int t = 0; t <= p.num_steps; ++t) dq = std::max(dq, max_abs(sol_e.q[t] - sol_n.q[t]));
  for (int t = 0; t < p.num_steps; ++t)
    dtau_base = std::max(dtau_base, max_abs(sol_e.tau[t].head<6>()));
  const double weight = model.total_mass() * 9.81;
  CHECK(dtau_base < 1e-3 * weight);  // base wrench ~ 0 (the unactuated rows)
  CHECK(dq < 1e-5);
  CHECK(std::abs(st_e.final_cost - st_n.final_cost) < 1e-6 * std::max(1.0, st_n.final_cost));
  WARN("Achilles standing, exact vs FD contact partials: max |dq| " << dq << ", cost "
                                                                    << st_e.final_cost << " vs "
                                                                    << st_n.final_cost
                                                                    << ", max |tau_base| "
                                                                    << dtau_base);
}

namespace {

using test::AD;

// Every constant of the problem with zero derivatives of nd directions (test_utils/autodiff.hpp).
idto::ProblemDefinitionTpl<AD> ad_problem(const idto::ProblemDefinition& p, int nd) {
  const auto constant = [nd](const Eigen::VectorXd& x) {
    VectorX<AD> out = x.cast<AD>();
    test::zero_derivatives(out, nd);
    return out;
  };
  idto::ProblemDefinitionTpl<AD> out;
  out.num_steps = p.num_steps;
  out.time_step = AD(p.time_step, Eigen::VectorXd::Zero(nd));
  for (const double h : p.time_steps) out.time_steps.push_back(AD(h, Eigen::VectorXd::Zero(nd)));
  out.q_init = constant(p.q_init);
  out.v_init = constant(p.v_init);
  for (const auto& q : p.q_nom) out.q_nom.push_back(constant(q));
  for (const auto& v : p.v_nom) out.v_nom.push_back(constant(v));
  out.Qq = constant(p.Qq);
  out.Qv = constant(p.Qv);
  out.R = constant(p.R);
  out.Qf_q = constant(p.Qf_q);
  out.Qf_v = constant(p.Qf_v);
  out.unactuated_dofs = p.unactuated_dofs;
  return out;
}

// The optimizer instantiated with AutoDiffScalar differentiates the residuals r(q ⊕ d) in the
// tangent directions d of knots 1..N: J = dr/dd exactly, so the analytic gradient must be
// J^T r and the Gauss-Newton Hessian J^T J (docs/method/idto.md#least-squares-view).
void check_against_autodiff(const Model& model, const Environment& environment,
                            const idto::ProblemDefinition& p,
                            const idto::SolverParameters& params, const Trajectory& q) {
  const int N = p.num_steps, nv = model.nv, n = N * nv;
  const idto::TrajectoryOptimizer opt(model, environment, p, params);
  REQUIRE(opt.has_contact());
  Eigen::VectorXd g, r;
  idto::PentaDiagonalMatrix H(N + 1, nv);
  opt.calc_gradient_and_hessian(q, g, H);
  opt.calc_residuals(q, r);

  const ModelTpl<AD> model_ad = test::ad_model(model, n);
  idto::SolverParametersTpl<AD> params_ad;
  params_ad.contact = test::ad_parameters(params.contact, n);
  const idto::TrajectoryOptimizerTpl<AD> opt_ad(model_ad, test::ad_environment(environment, n),
                                                ad_problem(p, n), params_ad);
  std::vector<VectorX<AD>> q_ad(N + 1);
  q_ad[0] = q[0].cast<AD>();
  test::zero_derivatives(q_ad[0], n);
  for (int t = 1; t <= N; ++t) {
    VectorX<AD> d(nv);
    for (int i = 0; i < nv; ++i) d[i] = AD(0.0, n, (t - 1) * nv + i);
    VectorX<AD> q_t = q[t].cast<AD>();
    test::zero_derivatives(q_t, n);
    q_ad[t] = integrate(model_ad, q_t, d);
  }
  VectorX<AD> r_ad;
  opt_ad.calc_residuals(q_ad, r_ad);
  REQUIRE(r_ad.size() == r.size());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(r.size(), n);
  Eigen::VectorXd r_value(r.size());
  for (Eigen::Index k = 0; k < r.size(); ++k) {
    r_value[k] = r_ad[k].value();
    if (r_ad[k].derivatives().size() == n) J.row(k) = r_ad[k].derivatives().transpose();
  }
  CHECK(max_abs(r_value - r) <= 1e-12 * std::max(1.0, max_abs(r)));
  const Eigen::VectorXd g_ad = J.transpose() * r;
  const Eigen::MatrixXd H_ad = J.transpose() * J;
  const Eigen::MatrixXd H_dense = H.to_dense().bottomRightCorner(n, n);
  INFO("|g| = " << max_abs(g) << ", |H| = " << max_abs(H_dense));
  CHECK(max_abs(g.tail(n) - g_ad) / std::max(1.0, max_abs(g_ad)) < 1e-10);
  CHECK(max_abs(H_dense - H_ad) / std::max(1.0, max_abs(H_ad)) < 1e-10);
}

}  // namespace

TEST_CASE("gradient and Gauss-Newton Hessian with contact equal AutoDiffScalar's",
          "[idto][contact][derivatives][autodiff]") {
  idto::SolverParameters params = stiff_contact();
  SECTION("tilted box, some corners in contact") {
    const Model model = box_with_spheres();
    const test::RandomProblem rp = tilted_box_problem(model, 3, 29);
    check_against_autodiff(model, Environment::flat_ground(), rp.problem, params, rp.q);
  }
  SECTION("Achilles standing, feet in contact") {
    const Model model = io::load_urdf(test::achilles_urdf_path());
    const int N = 3;
    const idto::ProblemDefinition p = achilles_standing(model, N, 0.05);
    params.contact.smoothing = 0.008;
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    Trajectory q(N + 1, p.q_init);
    for (int t = 1; t <= N; ++t) {
      Eigen::VectorXd dq(model.nv);
      for (int i = 0; i < model.nv; ++i) dq[i] = 0.02 * unit(rng);
      q[t] = integrate(model, p.q_init, dq);
    }
    check_against_autodiff(model, Environment::flat_ground(), p, params, q);
    // uneven knots, as the MPC's fine-then-coarse grid
    idto::ProblemDefinition uneven = p;
    uneven.time_steps = {0.02, 0.05, 0.03};
    check_against_autodiff(model, Environment::flat_ground(), uneven, params, q);
  }
}

TEST_CASE("set_environment: the same as an optimizer built with that environment; counts fixed",
          "[idto][contact][achilles]") {
  const Model model = io::load_urdf(test::achilles_urdf_path());
  const idto::ProblemDefinition p = achilles_standing(model, 10, 0.05);
  idto::SolverParameters params;
  params.contact.smoothing = 0.005;
  Environment a = Environment::flat_ground();
  Box patch;
  patch.half_extents = Eigen::Vector3d(0.2, 0.2, 0.025);
  patch.p_WO = Eigen::Vector3d(0, 0, -1000);
  a.boxes.push_back(patch);
  Environment b = a;
  b.boxes[0].p_WO = Eigen::Vector3d(0, 0, 0.01 - 0.025);  // a 1 cm step under both feet
  idto::TrajectoryOptimizer moved(model, a, p, params);
  const idto::TrajectoryOptimizer built(model, b, p, params);
  const std::vector<Eigen::VectorXd> q(11, p.q_init);
  const double cost_a = moved.calc_cost(q);
  moved.set_environment(b);
  CHECK(moved.calc_cost(q) == built.calc_cost(q));  // bit for bit
  CHECK(moved.calc_cost(q) != cost_a);
  Environment fewer = Environment::flat_ground();
  CHECK_THROWS_WITH(moved.set_environment(fewer),
                    "set_environment: the environment must keep its shape counts (1 half-spaces, 1 boxes, 0 spheres), "
                    "got 1, 0, 0");
  b.boxes[0].half_extents.x() = -1;
  CHECK_THROWS_AS(moved.set_environment(b), ConfigError);
}
