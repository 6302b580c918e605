#include <limits>
#include <random>

#include <catch2/catch.hpp>
#include <Eigen/Dense>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/idto/constrained_step.hpp"
#include "cimpc/idto/sparse_solver.hpp"
#include "idto_linalg/random_penta.hpp"

using cimpc::idto::BandedConstraintJacobian;
using cimpc::idto::FactorizationFailure;
using cimpc::idto::PentaDiagonalMatrix;
using cimpc::idto::PentaDiagonalMatrixTpl;
using cimpc::idto::SparseConstrainedStep;
using cimpc::idto::SparseSolver;

namespace {

using cimpc::test::relative_error;

}  // namespace

TEST_CASE("sparse_solver: CHOLMOD matches dense LDLT on random SPD matrices", "[sparse_solver]") {
  std::mt19937 rng(101);
  for (const int n : {1, 2, 3, 8, 26}) {
    for (const int bs : {1, 4, 24}) {
      CAPTURE(n, bs);
      PentaDiagonalMatrix H(n, bs);
      cimpc::test::fill_random_spd(rng, H);
      const Eigen::MatrixXd dense = H.to_dense();
      SparseSolver solver;
      REQUIRE(solver.compute(H) == Eigen::Success);
      const Eigen::VectorXd b = cimpc::test::random_vector(rng, n * bs);
      CHECK(relative_error(solver.solve(b), dense.ldlt().solve(b)) < 1e-9);
      for (const auto mode : {SparseSolver::Mode::kSimplicial, SparseSolver::Mode::kSupernodal}) {
        SparseSolver forced(mode);
        REQUIRE(forced.compute(H) == Eigen::Success);
        CHECK(forced.is_supernodal() == (mode == SparseSolver::Mode::kSupernodal));
        CHECK(relative_error(forced.solve(b), dense.ldlt().solve(b)) < 1e-9);
      }
      // the in-place assembly writes the values in to_sparse's pattern order
      CHECK(Eigen::MatrixXd(solver.assembled()) ==
            Eigen::MatrixXd(H.to_sparse(PentaDiagonalMatrix::SparseStorage::kLower)));

      // new values, same pattern: numeric factorization only
      cimpc::test::fill_random_spd(rng, H);
      REQUIRE(solver.compute(H) == Eigen::Success);
      CHECK(Eigen::MatrixXd(solver.assembled()) ==
            Eigen::MatrixXd(H.to_sparse(PentaDiagonalMatrix::SparseStorage::kLower)));
      const Eigen::MatrixXd B = cimpc::test::random_matrix(rng, n * bs, 3);
      Eigen::MatrixXd X = B;
      solver.solve_in_place(X);
      CHECK(relative_error(X, H.to_dense().ldlt().solve(B)) < 1e-9);
    }
  }
}

TEST_CASE("sparse_solver: general sparse input, full or lower storage", "[sparse_solver]") {
  std::mt19937 rng(3);
  PentaDiagonalMatrixTpl<double, 3> H(6, 3);
  cimpc::test::fill_random_spd(rng, H);
  const Eigen::VectorXd b = cimpc::test::random_vector(rng, 18);
  const Eigen::VectorXd reference = H.to_dense().ldlt().solve(b);
  SparseSolver full;
  REQUIRE(full.compute(H.to_sparse()) == Eigen::Success);
  CHECK(relative_error(full.solve(b), reference) < 1e-10);
  SparseSolver lower;
  lower.analyze_pattern(H.to_sparse(PentaDiagonalMatrixTpl<double, 3>::SparseStorage::kLower));
  REQUIRE(lower.factorize(H.to_sparse(PentaDiagonalMatrixTpl<double, 3>::SparseStorage::kLower)) ==
          Eigen::Success);
  CHECK(relative_error(lower.solve(b), reference) < 1e-10);
  // a factorize with another pattern is refused, compute re-analyzes
  CHECK_THROWS_AS(lower.factorize(H.to_sparse()), cimpc::Error);
  REQUIRE(lower.compute(H.to_sparse()) == Eigen::Success);
  CHECK(relative_error(lower.solve(b), reference) < 1e-10);
}

TEST_CASE("sparse_solver: indefinite and non-finite matrices are reported", "[sparse_solver]") {
  std::mt19937 rng(8);
  PentaDiagonalMatrix H(5, 3);
  cimpc::test::fill_random_spd(rng, H, 1e-2);
  H.C(3)(1, 1) -= 1e3;
  SparseSolver solver;
  CHECK(solver.compute(H) == Eigen::NumericalIssue);
  CHECK(solver.failure() == FactorizationFailure::kNonPositivePivot);
  CHECK_THROWS_AS(solver.solve(Eigen::VectorXd::Ones(15)), cimpc::NumericalError);

  REQUIRE(solver.compute_with_damping(H) == Eigen::Success);
  const double mu = solver.damping();
  CHECK(mu > 0.0);
  const Eigen::MatrixXd damped = H.to_dense() + mu * Eigen::MatrixXd::Identity(15, 15);
  const Eigen::VectorXd b = cimpc::test::random_vector(rng, 15);
  CHECK(relative_error(solver.solve(b), damped.ldlt().solve(b)) < 1e-8);

  H.B(2)(0, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK(solver.compute(H) == Eigen::NumericalIssue);
  CHECK(solver.failure() == FactorizationFailure::kNonFinite);
}

TEST_CASE("sparse_solver: size errors throw", "[sparse_solver]") {
  SparseSolver solver;
  Eigen::SparseMatrix<double> rectangular(3, 4);
  rectangular.makeCompressed();
  CHECK_THROWS_AS(solver.compute(rectangular), cimpc::DimensionError);
  PentaDiagonalMatrix H(2, 2);
  H.add_to_diagonal(1.0);
  REQUIRE(solver.compute(H) == Eigen::Success);
  CHECK_THROWS_AS(solver.solve(Eigen::VectorXd::Ones(3)), cimpc::DimensionError);
  Eigen::VectorXd x(5);
  CHECK_THROWS_AS(solver.solve(Eigen::VectorXd::Ones(4), x), cimpc::DimensionError);
  SparseSolver empty;
  CHECK_THROWS_AS(empty.solve(Eigen::VectorXd::Ones(4)), cimpc::Error);
}

TEST_CASE("sparse_solver: constrained step on the CHOLMOD path matches dense KKT",
          "[sparse_solver]") {
  std::mt19937 rng(55);
  const int n = 26, bs = 24, m = 25, nc = 6;
  PentaDiagonalMatrix H(n, bs);
  cimpc::test::fill_random_spd(rng, H);
  BandedConstraintJacobian J(m, nc, n, bs);
  for (int r = 0; r < m; ++r) {
    J.Jm(r) = cimpc::test::random_matrix(rng, nc, bs);
    J.Jt(r) = cimpc::test::random_matrix(rng, nc, bs);
    J.Jp(r) = cimpc::test::random_matrix(rng, nc, bs);
  }
  const Eigen::VectorXd g = cimpc::test::random_vector(rng, n * bs);
  const Eigen::VectorXd h = cimpc::test::random_vector(rng, m * nc);
  SparseConstrainedStep step(n, bs, m, nc);
  REQUIRE(step.compute(H, J) == Eigen::Success);
  Eigen::VectorXd dx(n * bs), lambda(m * nc);
  step.solve(g, h, dx, lambda);

  const Eigen::MatrixXd J_dense = J.to_dense();
  const int nx = n * bs, nl = m * nc;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nx + nl, nx + nl);
  K.topLeftCorner(nx, nx) = H.to_dense();
  K.topRightCorner(nx, nl) = J_dense.transpose();
  K.bottomLeftCorner(nl, nx) = J_dense;
  Eigen::VectorXd rhs(nx + nl);
  rhs << -g, -h;
  const Eigen::VectorXd z = K.fullPivLu().solve(rhs);
  CHECK(relative_error(dx, z.head(nx)) < 1e-8);
  CHECK(relative_error(lambda, z.tail(nl)) < 1e-8);
  CHECK((J_dense * dx + h).norm() < 1e-9 * (1.0 + h.norm()));
  // the banded KKT gives the same step
  cimpc::idto::ConstrainedStep banded(n, bs, m, nc);
  REQUIRE(banded.compute(H, J) == Eigen::Success);
  Eigen::VectorXd dx_banded(nx), lambda_banded(nl);
  banded.solve(g, h, dx_banded, lambda_banded);
  CHECK(relative_error(dx_banded, dx) < 1e-8);
}
