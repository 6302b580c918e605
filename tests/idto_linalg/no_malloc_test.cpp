// Hot-path allocation test: compute() and solve() of the banded solvers allocate nothing after
// construction. Two independent guards: Eigen's runtime check (EIGEN_RUNTIME_NO_MALLOC, set for
// every test target) and a count of global operator new calls (std::vector and friends).
#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

#include <catch2/catch.hpp>
#include <Eigen/Core>

#include "cimpc/idto/constrained_step.hpp"
#include "cimpc/idto/penta_diagonal_solver.hpp"
#include "idto_linalg/random_penta.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "no_malloc_test.cpp needs EIGEN_RUNTIME_NO_MALLOC"
#endif

namespace {
std::atomic<long> g_new_calls{0};
}  // namespace

// replaceable global allocation functions, counting calls (this executable only); GCC cannot
// see that the replaced new and delete are a malloc/free pair
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
// The whole non-aligned family is replaced so that every new pairs with a free-based delete
// (a partial set mixes the runtime's and ours, which AddressSanitizer reports as a mismatch).
void* operator new(std::size_t size) {
  g_new_calls.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  g_new_calls.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return ::operator new(size, tag);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace {

// runs f with both guards on and returns the number of operator new calls it made
template <typename F>
long count_allocations(F&& f) {
  const long before = g_new_calls.load();
  Eigen::internal::set_is_malloc_allowed(false);
  f();
  Eigen::internal::set_is_malloc_allowed(true);
  return g_new_calls.load() - before;
}

}  // namespace

TEST_CASE("no_malloc: the guards themselves detect allocations", "[no_malloc]") {
  // the counter sees operator new, Eigen's flag is honoured
  const long before = g_new_calls.load();
  // a direct call: unlike a new-expression it cannot be elided
  void* p = ::operator new(16);
  ::operator delete(p);
  CHECK(g_new_calls.load() - before == 1);
  CHECK(Eigen::internal::is_malloc_allowed());
  Eigen::internal::set_is_malloc_allowed(false);
  CHECK_FALSE(Eigen::internal::is_malloc_allowed());
  Eigen::internal::set_is_malloc_allowed(true);
}

TEST_CASE("no_malloc: banded Cholesky compute and solve", "[no_malloc]") {
  std::mt19937 rng(1);
  SECTION("dynamic block size, humanoid size N = 25, nv = 24") {
    cimpc::idto::PentaDiagonalMatrix H(26, 24);
    cimpc::test::fill_random_spd(rng, H);
    cimpc::idto::PentaDiagonalSolver solver(26, 24);
    Eigen::VectorXd b = cimpc::test::random_vector(rng, 26 * 24);
    Eigen::VectorXd x(26 * 24);
    Eigen::MatrixXd X = cimpc::test::random_matrix(rng, 26 * 24, 6);
    const long calls = count_allocations([&] {
      solver.compute(H);
      solver.solve(b, x);
      solver.solve_in_place(X);
      solver.compute(H, 1e-3);
      solver.solve_in_place(b);
    });
    CHECK(calls == 0);
    CHECK(solver.info() == Eigen::Success);
  }
  SECTION("fixed block size 24") {
    cimpc::idto::PentaDiagonalMatrixTpl<double, 24> H(26, 24);
    cimpc::test::fill_random_spd(rng, H);
    cimpc::idto::PentaDiagonalSolverTpl<double, 24> solver(26, 24);
    Eigen::VectorXd b = cimpc::test::random_vector(rng, 26 * 24);
    Eigen::VectorXd x(26 * 24);
    const long calls = count_allocations([&] {
      solver.compute(H);
      solver.solve(b, x);
    });
    CHECK(calls == 0);
    CHECK(solver.info() == Eigen::Success);
  }
  SECTION("damping fallback on an indefinite matrix") {
    cimpc::idto::PentaDiagonalMatrix H(6, 3);
    cimpc::test::fill_random_spd(rng, H);
    H.C(4)(2, 2) -= 1e3;
    cimpc::idto::PentaDiagonalSolver solver(6, 3);
    const long calls = count_allocations([&] { solver.compute_with_damping(H); });
    CHECK(calls == 0);
    CHECK(solver.info() == Eigen::Success);
    CHECK(solver.damping() > 0.0);
  }
}

TEST_CASE("no_malloc: constrained step compute and solve", "[no_malloc]") {
  std::mt19937 rng(2);
  const int n = 26, bs = 24, m = 25, nc = 6;
  cimpc::idto::PentaDiagonalMatrix H(n, bs);
  cimpc::test::fill_random_spd(rng, H);
  cimpc::idto::BandedConstraintJacobian J(m, nc, n, bs);
  for (int r = 0; r < m; ++r) {
    J.Jm(r) = cimpc::test::random_matrix(rng, nc, bs);
    J.Jt(r) = cimpc::test::random_matrix(rng, nc, bs);
    J.Jp(r) = cimpc::test::random_matrix(rng, nc, bs);
  }
  const Eigen::VectorXd g = cimpc::test::random_vector(rng, n * bs);
  const Eigen::VectorXd h = cimpc::test::random_vector(rng, m * nc);
  Eigen::VectorXd dx(n * bs), lambda(m * nc);
  for (const auto method : {cimpc::idto::ConstrainedStepMethod::kBandedKkt,
                            cimpc::idto::ConstrainedStepMethod::kSchurComplement}) {
    CAPTURE(static_cast<int>(method));
    cimpc::idto::ConstrainedStepParameters parameters;
    parameters.method = method;
    cimpc::idto::ConstrainedStep step(n, bs, m, nc, parameters);
    const long calls = count_allocations([&] {
      step.compute(H, J);
      step.solve(g, h, dx, lambda);
    });
    CHECK(calls == 0);
    CHECK(step.info() == Eigen::Success);
  }
}
