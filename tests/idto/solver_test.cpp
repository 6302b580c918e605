// Trust-region solves (docs/method/idto.md#trust-region-method): pendulum swing-up, a
// free-floating box (quaternion path), the ratio test and radius updates, warm start and MPC
// shift, no allocation.

#include <numbers>
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "cimpc/idto/trajectory_optimizer.hpp"
#include "idto/problems.hpp"

using namespace cimpc;
using Trajectory = std::vector<Eigen::VectorXd>;

namespace {

Model damped_pendulum(double mass = 1.0) {
  Model model = build_pendulum<double>(mass, 0.5);
  model.damping[0] = 0.1;
  return model;
}

// Free box: move 0.5 m in x and turn 90 degrees about z in 1 s, no gravity penalty on thrusters.
idto::ProblemDefinition box_problem(const Model& model, int N, double dt) {
  idto::ProblemDefinition p;
  p.num_steps = N;
  p.time_step = dt;
  p.q_init = neutral(model);
  p.v_init = Eigen::VectorXd::Zero(6);
  Eigen::VectorXd q_goal = p.q_init;
  q_goal.head<4>() << std::cos(std::numbers::pi / 4), 0, 0, std::sin(std::numbers::pi / 4);
  q_goal.segment<3>(4) << 0.5, 0, 0;
  p.Qq = Eigen::VectorXd::Constant(6, 0.1);
  p.Qv = Eigen::VectorXd::Constant(6, 0.1);
  p.R = Eigen::VectorXd::Constant(6, 0.01);
  p.Qf_q = Eigen::VectorXd::Constant(6, 100.0);
  p.Qf_v = Eigen::VectorXd::Constant(6, 1.0);
  idto::set_linear_nominal(model, p, p.q_init, q_goal);
  return p;
}

// An optimizer, its state and one solve from its default guess: the set-up most tests share.
struct SolvedProblem {
  idto::TrajectoryOptimizer opt;
  idto::TrajectoryOptimizerState state;
  idto::Solution solution;
  idto::SolverStats stats;
  idto::ExitStatus status;
  SolvedProblem(const Model& model, const idto::ProblemDefinition& problem, const idto::SolverParameters& params)
      : opt(model, problem, params), state(opt.make_state()), status(opt.solve(state, solution, stats)) {}
};

}  // namespace

TEST_CASE("pendulum swing-up reaches the upright goal (IDTO example settings)", "[idto][solve]") {
  // The IDTO example's weights, N, dt and guess (docs/method/idto.md#pendulum). The bob is
  // 0.25 kg: with 1 kg and R = 5 staying near horizontal (L = 57.9) is cheaper than any
  // swing-up (L ~ 60.8), see docs/idto.md.
  const double mass = 0.25;
  const Model model = damped_pendulum(mass);
  const idto::ProblemDefinition p = test::pendulum_swing_up();
  idto::SolverParameters params;
  params.max_iterations = 50;
  params.equality_constraints = false;
  SolvedProblem run(model, p, params);
  CHECK(run.status == idto::ExitStatus::kMaxIterations);
  REQUIRE(run.stats.num_iterations == 50);
  // within 0.1 rad of upright (the terminal weight trades ~0.05 rad against torque)
  CHECK(std::abs(run.solution.q.back()[0] - 3.1415) < 0.1);
  CHECK(std::abs(run.solution.v.back()[0]) < 1.0);
  CHECK(run.stats.final_cost < 0.5 * run.stats.initial_cost);
  // every accepted step decreased the cost, rejected ones left it unchanged
  for (std::size_t k = 0; k + 1 < run.stats.iterations.size(); ++k) {
    const auto& it = run.stats.iterations[k];
    const auto& next = run.stats.iterations[k + 1];
    INFO("iteration " << k);
    if (it.accepted) {
      CHECK(next.cost < it.cost);
      CHECK(it.trust_ratio > 0.0);
    } else {
      CHECK(next.cost == it.cost);
    }
    CHECK(std::isfinite(it.cost));
  }
  // tau_t = m l^2 a_t + m g l sin(q_{t+1}) + b v_{t+1} holds along the solution
  const double ml2 = mass * 0.25 + 1e-3;
  Data data(model);
  for (int t = 0; t < p.num_steps; ++t) {
    const double a = (run.solution.v[t + 1][0] - run.solution.v[t][0]) / p.time_step;
    const double g = generalized_gravity(model, data, run.solution.q[t + 1])[0];
    CHECK(run.solution.tau[t][0] == Approx(ml2 * a + g + 0.1 * run.solution.v[t + 1][0]).margin(1e-9));
  }
}

TEST_CASE("trust-region ratio and radius updates follow the trust-region rules", "[idto][solve]") {
  const Model model = damped_pendulum();
  idto::SolverParameters params;
  params.max_iterations = 30;
  params.trust_region_initial = 1e-3;  // small: the first steps hit the boundary
  SolvedProblem run(model, test::pendulum_swing_up(20), params);
  for (std::size_t k = 0; k + 1 < run.stats.iterations.size(); ++k) {
    const auto& it = run.stats.iterations[k];
    const double next_radius = run.stats.iterations[k + 1].trust_region_radius;
    INFO("iteration " << k << " rho " << it.trust_ratio);
    if (it.trust_ratio < 0.25) {
      CHECK(next_radius == Approx(it.trust_region_radius / 4));
    } else if (it.trust_ratio > 0.75 && next_radius != it.trust_region_radius) {
      CHECK(next_radius == Approx(std::min(2 * it.trust_region_radius, 1e5)));
    } else {
      CHECK(next_radius == it.trust_region_radius);
    }
    CHECK(it.accepted == (it.trust_ratio > 0));
  }
  // the radius grew from the small start at least once
  bool grew = false;
  for (const auto& it : run.stats.iterations) grew = grew || it.trust_region_radius > 1e-3;
  CHECK(grew);
}

TEST_CASE("a step that raises the merit is never taken, even below round-off", "[idto][solve]") {
  using idto::internal::trust_step;
  const double dt = 1e-9;  // round-off level 10 eps / dt^2 = 2220
  // the old rule took both of these with rho = 1/2: a merit increase of 1000 and of 1e-13
  CHECK_FALSE(trust_step(-1000.0, 10.0, dt).accepted);
  CHECK_FALSE(trust_step(-1e-13, 1e-13, dt).accepted);
  CHECK(trust_step(-1000.0, 10.0, dt).rho == Approx(-100.0));
  // no change, or a decrease, below round-off: taken, radius kept
  CHECK(trust_step(0.0, 0.0, dt).accepted);
  CHECK(trust_step(0.0, 0.0, dt).rho == 0.5);
  CHECK(trust_step(1e-3, -1e-3, dt).accepted);
  // above round-off, the ratio decides; a negative predicted decrease takes no increase
  CHECK(trust_step(3.0, 4.0, 0.05).rho == Approx(0.75));
  CHECK(trust_step(3.0, 4.0, 0.05).accepted);
  CHECK_FALSE(trust_step(-3.0, -4.0, 0.05).accepted);
  CHECK_FALSE(trust_step(-3.0, 4.0, 0.05).accepted);
}

TEST_CASE("the trust-region iterates never increase the cost", "[idto][solve]") {
  const Model model = damped_pendulum();
  for (const double dt : {0.05, 1e-4}) {
    for (const double radius : {1e-3, 1.0, 1e300}) {
      idto::SolverParameters params;
      params.max_iterations = 30;
      params.trust_region_initial = radius;
      params.trust_region_max = std::max(radius, 1e5);
      idto::ProblemDefinition problem = test::pendulum_swing_up(20);
      problem.time_step = dt;
      SolvedProblem run(model, problem, params);
      INFO("dt " << dt << " radius " << radius);
      for (std::size_t k = 0; k + 1 < run.stats.iterations.size(); ++k) {
        const auto& it = run.stats.iterations[k];
        const double next = run.stats.iterations[k + 1].cost;
        CHECK(next <= it.cost);
        if (!it.accepted) CHECK(next == it.cost);
      }
      CHECK(run.stats.final_cost <= run.stats.initial_cost);
    }
  }
}

TEST_CASE("a linear system with quadratic cost has trust ratio 1", "[idto][solve]") {
  // no gravity, no damping: tau is linear in q, so the Gauss-Newton model is exact
  Model model = build_pendulum<double>(1.0, 0.5);
  model.gravity.setZero();
  idto::SolverParameters params;
  params.max_iterations = 3;
  SolvedProblem run(model, test::pendulum_swing_up(10), params);
  REQUIRE(!run.stats.iterations.empty());
  CHECK(run.stats.iterations[0].trust_ratio == Approx(1.0).epsilon(1e-6));
}

TEST_CASE("free-floating box converges through the quaternion path", "[idto][solve]") {
  const Model model = build_free_box<double>();
  const int N = 20;
  const idto::ProblemDefinition p = box_problem(model, N, 0.05);
  idto::SolverParameters params;
  params.max_iterations = 40;
  params.equality_constraints = false;  // thrusters allowed, penalized by R
  SolvedProblem run(model, p, params);
  const Eigen::VectorXd err = difference(model, p.q_nom.back(), run.solution.q.back());
  CHECK(err.norm() < 0.05);
  CHECK(run.stats.final_cost < 2e-2 * run.stats.initial_cost);
  for (const auto& q : run.solution.q) CHECK(std::abs(q.head<4>().norm() - 1.0) < 1e-12);
  // gradient norm has dropped by orders of magnitude
  CHECK(run.stats.iterations.back().gradient_norm < 1e-3 * run.stats.iterations.front().gradient_norm);
}

TEST_CASE("equality constraints drive the base wrench of a free box to zero", "[idto][solve]") {
  // with tau[U] = 0 on all six DoFs the box can only fall freely: a ballistic nominal is feasible
  const Model model = build_free_box<double>();
  const int N = 10;
  const double dt = 0.05;
  idto::ProblemDefinition p = box_problem(model, N, dt);
  p.v_init << 0.3, -0.2, 0.1, 0.5, 0.0, 1.0;
  idto::SolverParameters params;
  params.max_iterations = 15;
  idto::TrajectoryOptimizer opt(model, p, params);
  idto::TrajectoryOptimizerState opt_state = opt.make_state();
  REQUIRE(opt.has_constraints());
  idto::Solution solution;
  idto::SolverStats stats;
  opt.solve(opt_state, solution, stats);
  CHECK(stats.max_constraint_violation < 1e-6);
  for (const auto& tau : solution.tau) CHECK(tau.cwiseAbs().maxCoeff() < 1e-6);
  CHECK(stats.iterations.front().constraint_violation > 1.0);
}

TEST_CASE("bad solver parameters raise ConfigError", "[idto][errors]") {
  const Model model = damped_pendulum();
  idto::SolverParameters params;
  params.trust_region_initial = -1;
  CHECK_THROWS_AS(idto::TrajectoryOptimizer(model, test::pendulum_swing_up(), params),
                  ConfigError);
  params = {};
  params.num_threads = 4;
  CHECK_THROWS_WITH(idto::TrajectoryOptimizer(model, test::pendulum_swing_up(), params),
                    Catch::Contains("num_threads"));
  params = {};
  params.max_iterations = -2;
  CHECK_THROWS_AS(params.validate(), ConfigError);
}

TEST_CASE("warm start, MPC shift and no allocation after the first solve", "[idto][mpc][no_malloc]") {
  const Model model = damped_pendulum();
  const idto::ProblemDefinition p = test::pendulum_swing_up(20);
  idto::SolverParameters params;
  params.max_iterations = 30;
  SolvedProblem run(model, p, params);
  const double cold_cost = run.stats.final_cost;

  // warm start from the solution: the cost starts where it ended
  run.opt.set_initial_guess(run.state, run.solution.q);
  run.opt.solve(run.state, run.solution, run.stats);
  CHECK(run.stats.initial_cost == Approx(cold_cost));

  // shift by one knot: knot t of the new guess is knot t+1 of the old one
  const Trajectory before = run.state.warm_start().q;
  run.opt.set_initial_state(before[1], run.solution.v[1]);
  run.opt.shift_warm_start(run.state);
  const Trajectory& after = run.state.warm_start().q;
  for (int t = 0; t < p.num_steps; ++t) CHECK(after[t][0] == before[t + 1][0]);
  CHECK(after[p.num_steps][0] == before[p.num_steps][0]);

  // MPC solves: no heap allocation once Solution and SolverStats are sized
  run.opt.solve(run.state, run.solution, run.stats);
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k < 3; ++k) {
    run.opt.set_initial_state(run.state.warm_start().q[1], run.solution.v[1]);
    run.opt.shift_warm_start(run.state);
    run.opt.solve(run.state, run.solution, run.stats);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(std::isfinite(run.stats.final_cost));
}

TEST_CASE("free box MPC solves with constraints do not allocate", "[idto][no_malloc]") {
  const Model model = build_free_box<double>();
  const idto::ProblemDefinition p = box_problem(model, 8, 0.05);
  idto::SolverParameters params;
  params.max_iterations = 3;
  SolvedProblem run(model, p, params);
  Eigen::internal::set_is_malloc_allowed(false);
  run.opt.shift_warm_start(run.state);
  run.opt.solve(run.state, run.solution, run.stats);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(run.stats.num_iterations == 3);
}

TEST_CASE("Armijo line search decreases the cost at every iteration", "[idto][solve]") {
  const Model model = damped_pendulum(0.25);
  idto::SolverParameters params;
  params.method = idto::SolverMethod::kLinesearch;
  params.max_iterations = 30;
  SolvedProblem run(model, test::pendulum_swing_up(), params);
  REQUIRE(run.stats.num_iterations >= 2);
  for (std::size_t k = 0; k + 1 < run.stats.iterations.size(); ++k) {
    CHECK(run.stats.iterations[k].accepted);
    CHECK(run.stats.iterations[k + 1].cost < run.stats.iterations[k].cost);
  }
  CHECK(std::abs(run.solution.q.back()[0] - 3.1415) < 0.1);
}

TEST_CASE("convergence checks stop the solve with status kConverged", "[idto][solve]") {
  const Model model = damped_pendulum(0.25);
  idto::SolverParameters params;
  params.max_iterations = 200;
  params.check_convergence = true;
  params.cost_reduction_rel_tol = 1e-5;  // as the original IDTO code's pendulum tests
  idto::TrajectoryOptimizer opt(model, test::pendulum_swing_up(), params);
  idto::TrajectoryOptimizerState opt_state = opt.make_state();
  idto::Solution solution;
  idto::SolverStats stats;
  CHECK(opt.solve(opt_state, solution, stats) == idto::ExitStatus::kConverged);
  CHECK(stats.num_iterations < 200);
  CHECK(std::string(idto::to_string(stats.status)) == "converged");
}

TEST_CASE("scaling changes neither the cost landscape nor the Gauss-Newton point", "[idto][solve]") {
  // with a huge radius the dogleg takes the full Gauss-Newton step, scaled or not
  const Model model = build_free_box<double>();
  const idto::ProblemDefinition p = box_problem(model, 6, 0.05);
  idto::SolverParameters scaled, unscaled;
  scaled.max_iterations = unscaled.max_iterations = 1;
  scaled.trust_region_initial = unscaled.trust_region_initial = 1e4;
  unscaled.scaling = false;
  idto::TrajectoryOptimizer a(model, p, scaled), b(model, p, unscaled);
  idto::TrajectoryOptimizerState a_state = a.make_state();
  idto::TrajectoryOptimizerState b_state = b.make_state();
  idto::Solution sa, sb;
  idto::SolverStats ta, tb;
  a.solve(a_state, sa, ta);
  b.solve(b_state, sb, tb);
  REQUIRE(ta.iterations.size() == 1);
  CHECK(ta.iterations[0].step_norm == Approx(tb.iterations[0].step_norm).epsilon(1e-8));
  CHECK(ta.iterations[0].trust_ratio == Approx(tb.iterations[0].trust_ratio).epsilon(1e-8));
  for (int t = 0; t <= p.num_steps; ++t)
    CHECK((sa.q[t] - sb.q[t]).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("the plan is interpolated between knots without allocation", "[idto][mpc]") {
  const Model model = build_free_box<double>();
  const idto::ProblemDefinition p = box_problem(model, 10, 0.05);
  idto::SolverParameters params;
  params.max_iterations = 5;
  SolvedProblem run(model, p, params);
  Eigen::VectorXd q(7), v(6), tau(6);
  Eigen::internal::set_is_malloc_allowed(false);
  idto::interpolate_solution(model, run.solution, 0.05, 3 * 0.05, q, v, tau);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK((q - run.solution.q[3]).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((v - run.solution.v[3]).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((tau - run.solution.tau[3]).cwiseAbs().maxCoeff() == 0.0);
  // halfway between knots 3 and 4: half the tangent-space step, mean velocity, tau_3
  idto::interpolate_solution(model, run.solution, 0.05, 3.5 * 0.05, q, v, tau);
  const Eigen::VectorXd half = 0.5 * difference(model, run.solution.q[3], run.solution.q[4]);
  CHECK((difference(model, run.solution.q[3], q) - half).norm() < 1e-12);
  CHECK((v - 0.5 * (run.solution.v[3] + run.solution.v[4])).norm() < 1e-12);
  CHECK((tau - run.solution.tau[3]).norm() == 0.0);
  // clamped at the ends
  idto::interpolate_solution(model, run.solution, 0.05, 10.0, q, v, tau);
  CHECK((q - run.solution.q.back()).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((tau - run.solution.tau.back()).norm() == 0.0);
  CHECK_THROWS_AS(idto::interpolate_solution(model, run.solution, 0.05, 0.0, v, v, tau),
                  DimensionError);
}

TEST_CASE("on an uneven grid the plan is interpolated within the interval holding the time",
          "[idto][mpc]") {
  const Model model = build_free_box<double>();
  idto::ProblemDefinition p = box_problem(model, 6, 0.05);
  p.time_steps = {0.02, 0.02, 0.02, 0.06, 0.06, 0.06};
  idto::SolverParameters params;
  params.max_iterations = 5;
  SolvedProblem run(model, p, params);
  std::vector<double> times = p.knot_times();
  Eigen::VectorXd q(7), v(6), tau(6);
  Eigen::internal::set_is_malloc_allowed(false);
  idto::interpolate_solution(model, run.solution, times, times[4], q, v, tau);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK((q - run.solution.q[4]).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((tau - run.solution.tau[4]).norm() == 0.0);
  // a quarter into the interval [0.06, 0.12]: a quarter of its tangent step, tau_3
  idto::interpolate_solution(model, run.solution, times, 0.075, q, v, tau);
  const Eigen::VectorXd quarter = 0.25 * difference(model, run.solution.q[3], run.solution.q[4]);
  CHECK((difference(model, run.solution.q[3], q) - quarter).norm() < 1e-12);
  CHECK((v - (0.75 * run.solution.v[3] + 0.25 * run.solution.v[4])).norm() < 1e-12);
  CHECK((tau - run.solution.tau[3]).norm() == 0.0);
  // in the fine part the even formula with 0.02 s agrees
  Eigen::VectorXd q_even(7), v_even(6), tau_even(6);
  idto::interpolate_solution(model, run.solution, times, 0.031, q, v, tau);
  idto::interpolate_solution(model, run.solution, 0.02, 0.031, q_even, v_even, tau_even);
  CHECK((q - q_even).norm() < 1e-12);
  CHECK((v - v_even).norm() < 1e-12);
  // clamped at both ends; times that do not increase are refused
  idto::interpolate_solution(model, run.solution, times, 1.0, q, v, tau);
  CHECK((q - run.solution.q.back()).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((tau - run.solution.tau.back()).norm() == 0.0);
  idto::interpolate_solution(model, run.solution, times, -1.0, q, v, tau);
  CHECK((q - run.solution.q.front()).cwiseAbs().maxCoeff() < 1e-12);
  times[2] = times[1];
  CHECK_THROWS_WITH(idto::interpolate_solution(model, run.solution, times, 0.0, q, v, tau),
                    Catch::Contains("knot_times must increase (entry 2)"));
  times.pop_back();
  CHECK_THROWS_AS(idto::interpolate_solution(model, run.solution, times, 0.0, q, v, tau), DimensionError);
  times = p.knot_times();
  CHECK_THROWS_AS(idto::interpolate_solution(model, run.solution, times, std::nan(""), q, v, tau), NumericalError);
  CHECK_THROWS_AS(idto::interpolate_solution(model, run.solution, 0.05, std::nan(""), q, v, tau), NumericalError);
  // a shift by one knot is no fixed time on this grid
  CHECK_THROWS_WITH(run.opt.shift_warm_start(run.state), Catch::Contains("the knots are spaced unevenly"));
}

TEST_CASE("the warm start is a value: copied, restored and replayed bit for bit", "[idto][mpc]") {
  const Model model = build_free_box<double>();
  const idto::ProblemDefinition p = box_problem(model, 8, 0.05);
  idto::SolverParameters params;
  params.max_iterations = 2;
  params.scaling_method = idto::ScalingMethod::kAdaptiveSqrt;  // D carries over too
  const idto::TrajectoryOptimizer opt(model, p, params);
  idto::TrajectoryOptimizerState state = opt.make_state();
  CHECK(state.warm_start().trust_region_radius == params.trust_region_initial);
  CHECK(state.warm_start().scaling == Eigen::VectorXd::Ones(9 * 6));
  idto::Solution first, second, replay;
  idto::SolverStats stats, replay_stats;
  opt.solve(state, first, stats);
  const idto::WarmStart saved = state.warm_start();  // a copy
  CHECK(saved.q == first.q);
  CHECK(saved.scaling.minCoeff() < 1.0);  // the adaptive scaling moved

  // diagnostics are const and work on their own workspace: the solve state is untouched
  Eigen::VectorXd g;
  idto::PentaDiagonalMatrix H(9, 6);
  opt.calc_gradient_and_hessian(first.q, g, H);
  CHECK(std::isfinite(opt.calc_cost(saved.q)));
  CHECK(state.warm_start().q == saved.q);
  CHECK(state.warm_start().trust_region_radius == saved.trust_region_radius);

  opt.solve(state, second, stats);
  // a fresh state given the saved warm start repeats the second solve exactly
  idto::TrajectoryOptimizerState restored = opt.make_state();
  opt.set_warm_start(restored, saved);
  opt.solve(restored, replay, replay_stats);
  CHECK(replay.q == second.q);
  CHECK(replay.tau == second.tau);
  REQUIRE(replay_stats.iterations.size() == stats.iterations.size());
  CHECK(replay_stats.iterations[0].trust_region_radius == saved.trust_region_radius);
  CHECK(replay_stats.final_cost == stats.final_cost);
  // and a cold start does not: the radius and D were part of what carried over
  idto::TrajectoryOptimizerState cold = opt.make_state();
  opt.set_initial_guess(cold, saved.q);
  opt.solve(cold, replay, replay_stats);
  CHECK(replay.q != second.q);
}

TEST_CASE("a state or warm start that does not fit is refused by name", "[idto][mpc][errors]") {
  const Model model = build_free_box<double>();
  const idto::TrajectoryOptimizer opt(model, box_problem(model, 8, 0.05));
  const idto::TrajectoryOptimizer longer(model, box_problem(model, 10, 0.05));
  idto::TrajectoryOptimizerState state = longer.make_state();
  idto::Solution solution;
  idto::SolverStats stats;
  CHECK_THROWS_AS(opt.solve(state, solution, stats), LogicError);
  CHECK_THROWS_WITH(opt.solve(state, solution, stats),
                    Catch::Contains("made by an optimizer of other sizes (N = 10"));
  state = opt.make_state();
  idto::WarmStart bad = state.warm_start();
  bad.q.pop_back();
  CHECK_THROWS_AS(opt.set_warm_start(state, bad), DimensionError);
  bad = state.warm_start();
  bad.trust_region_radius = 0.0;
  CHECK_THROWS_WITH(opt.set_warm_start(state, bad),
                    Catch::Contains("warm_start.trust_region_radius = 0, must be > 0"));
  bad = state.warm_start();
  bad.scaling[7] = std::nan("");
  CHECK_THROWS_WITH(opt.set_warm_start(state, bad), Catch::Contains("warm_start.scaling[7] = nan"));
  bad = state.warm_start();
  bad.scaling.resize(3);
  CHECK_THROWS_AS(opt.set_warm_start(state, bad), DimensionError);
  bad = state.warm_start();
  bad.q[4][0] = 2.0;  // not a unit quaternion
  CHECK_THROWS_AS(opt.set_warm_start(state, bad), Error);
  // nothing was half-applied
  CHECK(state.warm_start().q == opt.make_state().warm_start().q);
}
