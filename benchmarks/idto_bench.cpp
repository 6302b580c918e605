// IDTO iteration cost on Achilles (N = 25, dt = 0.05, contact spheres on flat ground):
// one Gauss-Newton iteration, a warm-started 3-iteration MPC solve, and the iteration with
// finite-difference partials. Standing reference (q0 of paper-config.yaml at every knot).

#include <benchmark/benchmark.h>

#include "cimpc/idto/trajectory_optimizer.hpp"
#include "fixture.hpp"

namespace {

using namespace cimpc;

Eigen::VectorXd achilles_q0() {
  Eigen::VectorXd q(25);
  q << 1.0, -0.0, 0.0031, -0.0, 0.0, 0.0, 0.9501,                    //
      0.0, -0.0002, -0.4752, 1.0012, -0.5245, 0.0001, 0.0, 0.0, 0.0,  //
      -0.0, 0.0002, -0.4752, 1.0012, -0.5245, 0.0001, 0.0, 0.0, 0.0;
  q.head<4>().normalize();
  return q;
}

// [HUMANOID] weights of idto-method.md §10.2 in v order, terminal 10x.
idto::ProblemDefinition standing_problem(int N, double dt) {
  idto::ProblemDefinition p;
  p.num_steps = N;
  p.time_step = dt;
  p.q_init = achilles_q0();
  p.v_init = Eigen::VectorXd::Zero(24);
  p.q_nom.assign(N + 1, p.q_init);
  p.v_nom.assign(N + 1, p.v_init);
  p.Qq.resize(24);
  p.Qv.resize(24);
  p.R.resize(24);
  const auto set = [&](int i, double q, double v, double r) {
    p.Qq[i] = q;
    p.Qv[i] = v;
    p.R[i] = r;
  };
  for (int i = 0; i < 3; ++i) set(i, 4.0, 0.4, 100);
  for (int i = 3; i < 6; ++i) set(i, 1.0, 0.1, 100);
  for (int side = 0; side < 2; ++side) {
    const int leg = 6 + 9 * side, arm = leg + 5;
    for (int j = 0; j < 3; ++j) set(leg + j, 0.4, 0.03, 0.001);
    set(leg + 3, 0.3, 0.03, 0.001);
    set(leg + 4, 0.8, 0.08, 0.0005);
    set(arm + 0, 0.1, 0.01, 0.005);
    set(arm + 1, 0.1, 0.01, 0.005);
    set(arm + 2, 0.01, 0.001, 0.005);
    set(arm + 3, 0.01, 0.003, 0.005);
  }
  p.Qf_q = 10 * p.Qq;
  p.Qf_v = 10 * p.Qv;
  return p;
}

idto::SolverParameters paper_contact(int iterations, idto::DerivativeMethod derivatives) {
  idto::SolverParameters params;
  params.contact.stiffness = 2000;
  params.contact.dissipation_velocity = 0.1;
  params.contact.smoothing = 0.008;
  params.contact.friction_coefficient = 0.5;
  params.contact.stiction_velocity = 0.5;
  params.max_iterations = iterations;
  params.derivatives = derivatives;
  return params;
}

// Each benchmark iteration: warm start from a converged plan, then `iterations` GN iterations.
void run(benchmark::State& state, int iterations, idto::DerivativeMethod derivatives) {
  const Model& model = bench::achilles().model;
  const idto::ProblemDefinition problem = standing_problem(25, 0.05);
  idto::TrajectoryOptimizer warm(model, Environment::flat_ground(), problem,
                                 paper_contact(10, idto::DerivativeMethod::kAnalytic));
  idto::Solution solution;
  idto::SolverStats stats;
  warm.solve(solution, stats);
  const std::vector<Eigen::VectorXd> guess = solution.q;

  idto::TrajectoryOptimizer opt(model, Environment::flat_ground(), problem,
                                paper_contact(iterations, derivatives));
  opt.set_initial_guess(guess);
  opt.solve(solution, stats);  // sizes Solution and SolverStats
  double derivatives_ms = 0, assembly_ms = 0, factorization_ms = 0, count = 0;
  for (auto _ : state) {
    opt.set_initial_guess(guess);
    opt.solve(solution, stats);
    benchmark::DoNotOptimize(solution.q.back().data());
    for (const auto& it : stats.iterations) {
      derivatives_ms += it.time_derivatives_ms;
      assembly_ms += it.time_assembly_ms;
      factorization_ms += it.time_factorization_ms;
      count += 1;
    }
  }
  state.counters["derivatives_ms"] = derivatives_ms / count;
  state.counters["assembly_ms"] = assembly_ms / count;
  state.counters["factorization_ms"] = factorization_ms / count;
}

void BM_IdtoIteration(benchmark::State& state) { run(state, 1, idto::DerivativeMethod::kAnalytic); }
void BM_IdtoIterationFiniteDifferences(benchmark::State& state) {
  run(state, 1, idto::DerivativeMethod::kCentralDifferences);
}
void BM_MpcSolve(benchmark::State& state) { run(state, 3, idto::DerivativeMethod::kAnalytic); }

}  // namespace

BENCHMARK(BM_IdtoIteration)->Name("BM_IdtoIteration/achilles_N25")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MpcSolve)->Name("BM_MpcSolve/achilles_N25_3it")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IdtoIterationFiniteDifferences)
    ->Name("BM_IdtoIteration/achilles_N25_central_differences")
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
