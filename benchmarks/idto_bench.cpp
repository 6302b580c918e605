// IDTO iteration cost on Achilles (N = 25, dt = 0.05, contact spheres on flat ground):
// one Gauss-Newton iteration, a warm-started 3-iteration MPC solve, and the iteration with
// finite-difference partials (whole tau, or only the contact q-partial). Walking-like
// reference: the base advances at 0.4 m/s with a 1 cm bob, hips, knees and arms swing in
// anti-phase with a 0.8 s gait period around the standing q0 (examples/achilles/achilles.yaml).
//
// Two settings on the same reference and warm start:
//  - the humanoid MPC's ("achilles_N25" and its "..._central_differences" variants,
//    BM_MpcSolve/achilles_N25_3it):
//    exactly control::MpcParameters::paper_defaults() (the paper's weights, N, dt, Delta_0 = 10, no
//    equality constraints: the paper relies on the base-torque penalty R = 100,
//    docs/method/idto.md#achilles-humanoid). Only the reference differs from the closed loop
//    (the walking-like one above instead of the HLIP reference). Until 2026-12-15 this was
//    "achilles_N25_mpc_settings";
//  - generic IDTO ("..._constrained"): the bench weights below, six base equality constraints
//    (the IDTO default, banded KKT), Delta_0 = 0.1.
//
// The JSON context key "cimpc_simd" names the SIMD instruction sets Eigen was compiled for
// (SSE2 in a portable x86-64 build, AVX512/FMA with -DCIMPC_NATIVE=ON on this machine).
//
// Instruction counts: every timed solve goes through measured_solve(), so
//   valgrind --tool=callgrind --toggle-collect='*measured_solve*' cimpc_bench_idto ...
// counts exactly the timed work; divide by the calls of measured_solve.

#include <numbers>
#include <algorithm>
#include <cmath>

#include <benchmark/benchmark.h>

#include "cimpc/idto/trajectory_optimizer.hpp"
#include "cimpc/control/closed_loop.hpp"
#include "cimpc/io/biped_yaml.hpp"
#include "fixture.hpp"
#include "test_utils/achilles_problem.hpp"

namespace {

using namespace cimpc;

// Walking-like reference around q0 with the paper's weights
// (docs/method/idto.md#achilles-humanoid).
idto::ProblemDefinition walking_problem(int N, double dt) {
  idto::ProblemDefinition p;
  p.num_steps = N;
  p.time_step = dt;
  p.q_init = test::achilles_q0();
  p.v_init = Eigen::VectorXd::Zero(24);
  // walking-like nominal: q_nom(t) = q0 + gait offsets, v_nom = finite differences of q_nom
  const Model& model = bench::achilles().model;
  const double omega = 2 * std::numbers::pi / 0.8, speed = 0.4;
  const auto nominal = [&](double time) {
    Eigen::VectorXd q = p.q_init;
    const double s = std::sin(omega * time), c = std::cos(omega * time);
    q[4] += speed * time;
    q[6] += 0.01 * std::cos(2 * omega * time);
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;
      const int leg = 7 + 9 * side, arm = leg + 5;  // q indices (v index + 1)
      q[leg + 2] += 0.25 * sign * s;                                  // hip pitch
      q[leg + 3] += 0.3 * std::max(0.0, sign * c);                   // knee lift in swing
      q[leg + 4] += -0.25 * sign * s - 0.15 * std::max(0.0, sign * c);  // ankle keeps the foot flat
      q[arm] -= 0.2 * sign * s;                                       // arm counter-swing
    }
    return q;
  };
  p.q_nom.resize(N + 1);
  p.v_nom.resize(N + 1);
  for (int t = 0; t <= N; ++t) p.q_nom[t] = nominal(t * dt);
  for (int t = 0; t <= N; ++t)
    p.v_nom[t] = difference(model, nominal(t * dt - dt), p.q_nom[t]) / dt;
  p.q_init = p.q_nom[0];
  p.v_init = p.v_nom[0];
  test::set_achilles_weights(p);
  return p;
}

idto::SolverParameters paper_contact(int iterations, idto::DerivativeMethod derivatives,
                                     idto::ContactDerivativeMethod contact_derivatives =
                                         idto::ContactDerivativeMethod::kAnalytic) {
  idto::SolverParameters params;
  params.contact.stiffness = 2000;
  params.contact.dissipation_velocity = 0.1;
  params.contact.smoothing = 0.008;
  params.contact.friction_coefficient = 0.5;
  params.contact.stiction_velocity = 0.5;
  params.max_iterations = iterations;
  params.derivatives = derivatives;
  params.contact_derivatives = contact_derivatives;
  return params;
}

[[gnu::noinline]] void measured_solve(const idto::TrajectoryOptimizer& opt,
                                     idto::TrajectoryOptimizerState& opt_state,
                                     const std::vector<Eigen::VectorXd>& guess,
                                     idto::Solution& solution, idto::SolverStats& stats) {
  opt.set_initial_guess(opt_state, guess);
  opt.solve(opt_state, solution, stats);
}

idto::ProblemDefinition mpc_problem(const control::MpcParameters& mpc) {
  idto::ProblemDefinition p = walking_problem(mpc.num_steps, mpc.time_step);
  // the weights by role, expanded for Achilles as the controller does
  static const BipedDescription description = [] {
    BipedDescription d = io::load_biped_description(std::string(CIMPC_SOURCE_DIR) + "/examples/achilles/achilles.yaml");
    resolve_biped(bench::achilles().model, d);
    return d;
  }();
  const control::MpcParameters::Weights w = mpc.weights(bench::achilles().model, description);
  p.Qq = w.Qq;
  p.Qv = w.Qv;
  p.R = w.R;
  p.Qf_q = w.Qf_q;
  p.Qf_v = w.Qf_v;
  return p;
}

idto::SolverParameters mpc_solver(const control::MpcParameters& mpc, int iterations) {
  idto::SolverParameters params = mpc.solver;  // as closed_loop.hpp's MpcController::solve
  params.max_iterations = iterations;
  return params;
}

// Each benchmark iteration: warm start from a converged plan, then `iterations` GN iterations.
void run(benchmark::State& state, const idto::ProblemDefinition& problem,
         const idto::SolverParameters& params) {
  const Model& model = bench::achilles().model;
  idto::SolverParameters warm_params = params;
  warm_params.max_iterations = 10;
  warm_params.derivatives = idto::DerivativeMethod::kAnalytic;
  warm_params.contact_derivatives = idto::ContactDerivativeMethod::kAnalytic;
  const idto::TrajectoryOptimizer warm(model, Environment::flat_ground(), problem, warm_params);
  idto::Solution solution;
  idto::SolverStats stats;
  idto::TrajectoryOptimizerState warm_state = warm.make_state();
  warm.solve(warm_state, solution, stats);
  const std::vector<Eigen::VectorXd> guess = solution.q;

  const idto::TrajectoryOptimizer opt(model, Environment::flat_ground(), problem, params);
  idto::TrajectoryOptimizerState opt_state = opt.make_state();
  opt.set_initial_guess(opt_state, guess);
  opt.solve(opt_state, solution, stats);  // sizes Solution and SolverStats
  double derivatives_ms = 0, assembly_ms = 0, factorization_ms = 0, count = 0;
  for (auto _ : state) {
    measured_solve(opt, opt_state, guess, solution, stats);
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

void run_generic(benchmark::State& state, int iterations, idto::DerivativeMethod derivatives,
                 idto::ContactDerivativeMethod contact_derivatives =
                     idto::ContactDerivativeMethod::kAnalytic) {
  run(state, walking_problem(25, 0.05), paper_contact(iterations, derivatives, contact_derivatives));
}

void run_mpc(benchmark::State& state, int iterations,
             idto::DerivativeMethod derivatives = idto::DerivativeMethod::kAnalytic,
             idto::ContactDerivativeMethod contact_derivatives =
                 idto::ContactDerivativeMethod::kAnalytic) {
  const control::MpcParameters mpc = control::MpcParameters::paper_defaults();
  idto::SolverParameters params = mpc_solver(mpc, iterations);
  params.derivatives = derivatives;
  params.contact_derivatives = contact_derivatives;
  run(state, mpc_problem(mpc), params);
}

void BM_IdtoIteration(benchmark::State& state) { run_mpc(state, 1); }
void BM_IdtoIterationConstrained(benchmark::State& state) {
  run_generic(state, 1, idto::DerivativeMethod::kAnalytic);
}
// the named iteration with finite-difference partials: whole tau, or the contact q-partial only
void BM_IdtoIterationFiniteDifferences(benchmark::State& state) {
  run_mpc(state, 1, idto::DerivativeMethod::kCentralDifferences);
}
void BM_IdtoIterationContactFiniteDifferences(benchmark::State& state) {
  run_mpc(state, 1, idto::DerivativeMethod::kAnalytic,
          idto::ContactDerivativeMethod::kCentralDifferences);
}
void BM_MpcSolveConstrained(benchmark::State& state) {
  run_generic(state, 3, idto::DerivativeMethod::kAnalytic);
}
void BM_MpcSolve(benchmark::State& state) {
  run_mpc(state, control::MpcParameters::paper_defaults().solver.max_iterations);
}

}  // namespace

BENCHMARK(BM_IdtoIteration)->Name("BM_IdtoIteration/achilles_N25")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IdtoIterationConstrained)
    ->Name("BM_IdtoIteration/achilles_N25_constrained")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MpcSolve)->Name("BM_MpcSolve/achilles_N25_3it")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MpcSolveConstrained)
    ->Name("BM_MpcSolve/achilles_N25_3it_constrained")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IdtoIterationFiniteDifferences)
    ->Name("BM_IdtoIteration/achilles_N25_central_differences")
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IdtoIterationContactFiniteDifferences)
    ->Name("BM_IdtoIteration/achilles_N25_contact_central_differences")
    ->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  benchmark::AddCustomContext("cimpc_simd", Eigen::SimdInstructionSetsInUse());
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
