// Linear algebra of one Gauss-Newton iteration at the humanoid size
// (docs/method/idto.md#humanoid-problem-size):
// N = 25 steps, so N + 1 = 26 blocks of nv = 24 (tangent-space variant), 6 unactuated DoFs.
// Factor + one solve of H, by the banded Cholesky, CHOLMOD and dense LDLT; the constrained step
// by the banded KKT, the original IDTO code's Schur complement and the CHOLMOD Schur path.
#include <random>

#include <benchmark/benchmark.h>
#include <Eigen/Dense>

#include "cimpc/idto/constrained_step.hpp"
#include "cimpc/idto/penta_diagonal_solver.hpp"
#include "cimpc/idto/sparse_solver.hpp"
#include "idto_linalg/random_penta.hpp"

namespace {

using cimpc::idto::BandedConstraintJacobian;
using cimpc::idto::PentaDiagonalMatrixTpl;

template <int BlockSize>
PentaDiagonalMatrixTpl<double, BlockSize> make_hessian(int num_steps, int nv) {
  std::mt19937 rng(2024);
  PentaDiagonalMatrixTpl<double, BlockSize> H(num_steps + 1, nv);
  cimpc::test::fill_random_spd(rng, H);
  return H;
}

BandedConstraintJacobian make_jacobian(int num_steps, int nv, int nu) {
  std::mt19937 rng(7);
  BandedConstraintJacobian J(num_steps, nu, num_steps + 1, nv);
  for (int r = 0; r < num_steps; ++r) {
    J.Jm(r) = cimpc::test::random_matrix(rng, nu, nv);
    J.Jt(r) = cimpc::test::random_matrix(rng, nu, nv);
    J.Jp(r) = cimpc::test::random_matrix(rng, nu, nv);
  }
  return J;
}

template <int BlockSize>
void penta_factor_solve(benchmark::State& state, int num_steps, int nv) {
  const auto H = make_hessian<BlockSize>(num_steps, nv);
  cimpc::idto::PentaDiagonalSolverTpl<double, BlockSize> solver(num_steps + 1, nv);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(H.rows());
  Eigen::VectorXd x(H.rows());
  for (auto _ : state) {
    solver.compute(H);
    solver.solve(b, x);
    benchmark::DoNotOptimize(x.data());
  }
  if (solver.info() != Eigen::Success) state.SkipWithError("factorization failed");
}

template <int BlockSize>
void penta_solve(benchmark::State& state, int num_steps, int nv) {
  const auto H = make_hessian<BlockSize>(num_steps, nv);
  cimpc::idto::PentaDiagonalSolverTpl<double, BlockSize> solver(num_steps + 1, nv);
  solver.compute(H);
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(H.rows());
  Eigen::VectorXd x(H.rows());
  for (auto _ : state) {
    solver.solve(b, x);
    benchmark::DoNotOptimize(x.data());
  }
}

// fixed_block selects the compile-time block size 24 (the humanoid's nv)
void BM_PentaFactorSolve(benchmark::State& state, bool fixed_block, int num_steps, int nv) {
  if (fixed_block && nv == 24) {
    penta_factor_solve<24>(state, num_steps, nv);
  } else {
    penta_factor_solve<Eigen::Dynamic>(state, num_steps, nv);
  }
}

void BM_PentaSolve(benchmark::State& state, int num_steps, int nv) {
  penta_solve<Eigen::Dynamic>(state, num_steps, nv);
}

void BM_CholmodFactorSolve(benchmark::State& state, cimpc::idto::SparseSolver::Mode mode,
                           int num_steps, int nv) {
  const auto H = make_hessian<Eigen::Dynamic>(num_steps, nv);
  cimpc::idto::SparseSolver solver(mode);
  solver.compute(H);  // symbolic analysis once, outside the loop
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(H.rows());
  Eigen::VectorXd x(H.rows());
  for (auto _ : state) {
    solver.compute(H);  // value assembly + numeric factorization
    solver.solve(b, x);
    benchmark::DoNotOptimize(x.data());
  }
  if (solver.info() != Eigen::Success) state.SkipWithError("factorization failed");
  state.counters["supernodal"] = solver.is_supernodal() ? 1 : 0;
  state.counters["lnz"] = solver.factor_nonzeros();
}

void BM_DenseLdltFactorSolve(benchmark::State& state, int num_steps, int nv) {
  const Eigen::MatrixXd H = make_hessian<Eigen::Dynamic>(num_steps, nv).to_dense();
  Eigen::LDLT<Eigen::MatrixXd> ldlt(H.rows());
  const Eigen::VectorXd b = Eigen::VectorXd::Ones(H.rows());
  Eigen::VectorXd x(H.rows());
  for (auto _ : state) {
    ldlt.compute(H);
    x = ldlt.solve(b);
    benchmark::DoNotOptimize(x.data());
  }
}

void BM_ConstrainedStep(benchmark::State& state, cimpc::idto::ConstrainedStepMethod method,
                        int num_steps, int nv, int nu) {
  const auto H = make_hessian<Eigen::Dynamic>(num_steps, nv);
  const BandedConstraintJacobian J = make_jacobian(num_steps, nv, nu);
  cimpc::idto::ConstrainedStepParameters parameters;
  parameters.method = method;
  cimpc::idto::ConstrainedStep step(num_steps + 1, nv, num_steps, nu, parameters);
  const Eigen::VectorXd g = Eigen::VectorXd::Ones(H.rows());
  const Eigen::VectorXd h = Eigen::VectorXd::Ones(J.rows());
  Eigen::VectorXd dx(H.rows()), lambda(J.rows());
  for (auto _ : state) {
    step.compute(H, J);
    step.solve(g, h, dx, lambda);
    benchmark::DoNotOptimize(dx.data());
  }
  if (step.info() != Eigen::Success) state.SkipWithError("factorization failed");
}

void BM_CholmodConstrainedStep(benchmark::State& state, int num_steps, int nv, int nu) {
  const auto H = make_hessian<Eigen::Dynamic>(num_steps, nv);
  const BandedConstraintJacobian J = make_jacobian(num_steps, nv, nu);
  cimpc::idto::SparseConstrainedStep step(num_steps + 1, nv, num_steps, nu);
  const Eigen::VectorXd g = Eigen::VectorXd::Ones(H.rows());
  const Eigen::VectorXd h = Eigen::VectorXd::Ones(J.rows());
  Eigen::VectorXd dx(H.rows()), lambda(J.rows());
  for (auto _ : state) {
    step.compute(H, J);
    step.solve(g, h, dx, lambda);
    benchmark::DoNotOptimize(dx.data());
  }
  if (step.info() != Eigen::Success) state.SkipWithError("factorization failed");
}

}  // namespace

BENCHMARK_CAPTURE(BM_PentaFactorSolve, N25_nv24, false, 25, 24)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PentaFactorSolve, N25_nv24_fixed, true, 25, 24)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_PentaSolve, N25_nv24, 25, 24)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CholmodFactorSolve, N25_nv24, cimpc::idto::SparseSolver::Mode::kAuto, 25,
                  24)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CholmodFactorSolve, N25_nv24_simplicial,
                  cimpc::idto::SparseSolver::Mode::kSimplicial, 25, 24)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_DenseLdltFactorSolve, N25_nv24, 25, 24)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ConstrainedStep, banded_kkt_N25_nv24_nu6,
                  cimpc::idto::ConstrainedStepMethod::kBandedKkt, 25, 24, 6)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ConstrainedStep, schur_N25_nv24_nu6,
                  cimpc::idto::ConstrainedStepMethod::kSchurComplement, 25, 24, 6)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CholmodConstrainedStep, schur_N25_nv24_nu6, 25, 24, 6)
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
