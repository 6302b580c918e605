#include <limits>
#include <random>

#include <catch2/catch.hpp>
#include <Eigen/Dense>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/idto/penta_diagonal_solver.hpp"
#include "idto_linalg/random_penta.hpp"

using cimpc::idto::FactorizationFailure;
using cimpc::idto::PentaDiagonalMatrix;
using cimpc::idto::PentaDiagonalMatrixTpl;
using cimpc::idto::PentaDiagonalSolver;
using cimpc::idto::PentaDiagonalSolverTpl;

namespace {

using cimpc::test::relative_error;

}  // namespace

TEST_CASE("penta_diagonal_solver: matches dense LDLT on random SPD matrices",
          "[penta_diagonal_solver]") {
  std::mt19937 rng(42);
  // block size 1 and N = 1, 2, 3 are the edge cases of the band recursions
  for (const int n : {1, 2, 3, 4, 9, 26}) {
    for (const int bs : {1, 2, 5, 24}) {
      CAPTURE(n, bs);
      PentaDiagonalMatrix H(n, bs);
      cimpc::test::fill_random_spd(rng, H);
      const Eigen::MatrixXd dense = H.to_dense();
      const Eigen::VectorXd b = cimpc::test::random_vector(rng, n * bs);

      PentaDiagonalSolver solver(n, bs);
      REQUIRE(solver.compute(H) == Eigen::Success);
      CHECK(solver.failure() == FactorizationFailure::kNone);
      CHECK(solver.damping() == 0.0);
      const Eigen::VectorXd x = solver.solve(b);
      const Eigen::VectorXd x_dense = dense.ldlt().solve(b);
      CHECK(relative_error(x, x_dense) < 1e-9);
      CHECK((dense * x - b).norm() <= 1e-10 * (dense.norm() * x.norm() + b.norm()));
    }
  }
}

TEST_CASE("penta_diagonal_solver: factor once, solve many right-hand sides",
          "[penta_diagonal_solver]") {
  std::mt19937 rng(5);
  const int n = 6;
  const int bs = 3;
  PentaDiagonalMatrix H(n, bs);
  cimpc::test::fill_random_spd(rng, H);
  PentaDiagonalSolver solver(n, bs);
  REQUIRE(solver.compute(H) == Eigen::Success);
  const Eigen::MatrixXd B = cimpc::test::random_matrix(rng, n * bs, 7);
  Eigen::MatrixXd X = B;
  solver.solve_in_place(X);
  CHECK(relative_error(X, H.to_dense().ldlt().solve(B)) < 1e-10);
  // column by column gives the same result
  for (int j = 0; j < B.cols(); ++j) {
    Eigen::VectorXd x(n * bs);
    solver.solve(B.col(j), x);
    CHECK((x - X.col(j)).norm() <= 1e-12 * (1.0 + x.norm()));
  }
}

TEST_CASE("penta_diagonal_solver: fixed block size matches dynamic", "[penta_diagonal_solver]") {
  std::mt19937 rng(9);
  constexpr int kBs = 6;
  PentaDiagonalMatrixTpl<double, kBs> H(5, kBs);
  cimpc::test::fill_random_spd(rng, H);
  PentaDiagonalSolverTpl<double, kBs> solver(5, kBs);
  REQUIRE(solver.compute(H) == Eigen::Success);
  const Eigen::VectorXd b = cimpc::test::random_vector(rng, 5 * kBs);
  CHECK(relative_error(solver.solve(b), H.to_dense().ldlt().solve(b)) < 1e-10);
}

TEST_CASE("penta_diagonal_solver: float factorization is close to double",
          "[penta_diagonal_solver]") {
  std::mt19937 rng(13);
  PentaDiagonalMatrix H(5, 3);
  cimpc::test::fill_random_spd(rng, H, 1.0);
  PentaDiagonalMatrixTpl<float> H_float(5, 3);
  for (int i = 0; i < 5; ++i) {
    H_float.A(i) = H.A(i).cast<float>();
    H_float.B(i) = H.B(i).cast<float>();
    H_float.C(i) = H.C(i).cast<float>();
  }
  PentaDiagonalSolver solver(5, 3);
  PentaDiagonalSolverTpl<float> solver_float(5, 3);
  REQUIRE(solver.compute(H) == Eigen::Success);
  REQUIRE(solver_float.compute(H_float) == Eigen::Success);
  const Eigen::VectorXd b = cimpc::test::random_vector(rng, 15);
  const Eigen::VectorXd x = solver.solve(b);
  const Eigen::VectorXd x_float = solver_float.solve(b.cast<float>()).cast<double>();
  CHECK(relative_error(x_float, x) < 1e-3);
}

TEST_CASE("penta_diagonal_solver: indefinite matrix is detected and damped",
          "[penta_diagonal_solver]") {
  std::mt19937 rng(17);
  const int n = 5;
  const int bs = 3;
  PentaDiagonalMatrix H(n, bs);
  cimpc::test::fill_random_spd(rng, H, 1e-2);
  // one negative eigen-direction: H <- H - 2 lambda_min-ish shift on a single entry
  H.C(3)(1, 1) -= 1e3;
  const Eigen::MatrixXd dense = H.to_dense();
  REQUIRE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(dense).eigenvalues()(0) < 0.0);

  PentaDiagonalSolver solver(n, bs);
  CHECK(solver.compute(H) == Eigen::NumericalIssue);
  CHECK(solver.failure() == FactorizationFailure::kNonPositivePivot);
  CHECK(solver.failed_block() == 3);
  CHECK_THROWS_AS(solver.solve(Eigen::VectorXd::Ones(n * bs)), cimpc::NumericalError);

  // Levenberg-Marquardt fallback: factorizes H + mu I with the mu it reports
  REQUIRE(solver.compute_with_damping(H) == Eigen::Success);
  const double mu = solver.damping();
  CHECK(mu > 0.0);
  CHECK(solver.num_attempts() > 1);
  const Eigen::MatrixXd damped = dense + mu * Eigen::MatrixXd::Identity(n * bs, n * bs);
  CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(damped).eigenvalues()(0) > 0.0);
  const Eigen::VectorXd b = cimpc::test::random_vector(rng, n * bs);
  CHECK(relative_error(solver.solve(b), damped.ldlt().solve(b)) < 1e-8);

  // explicit damping gives the same factorization
  PentaDiagonalSolver explicit_solver(n, bs);
  REQUIRE(explicit_solver.compute(H, mu) == Eigen::Success);
  CHECK((explicit_solver.solve(b) - solver.solve(b)).norm() == 0.0);

  // no attempts left: the failure is reported, not hidden
  cimpc::idto::FactorizationDamping no_retries;
  no_retries.max_attempts = 0;
  CHECK(solver.compute_with_damping(H, no_retries) == Eigen::NumericalIssue);
}

TEST_CASE("penta_diagonal_solver: zero and singular matrices fail", "[penta_diagonal_solver]") {
  PentaDiagonalMatrix H(3, 2);
  PentaDiagonalSolver solver(3, 2);
  CHECK(solver.compute(H) == Eigen::NumericalIssue);
  CHECK(solver.failed_block() == 0);
  // rank-one PSD matrix: exact cancellation must not pass as a tiny positive pivot
  PentaDiagonalMatrix R(1, 2);
  R.C(0) << 1.0, 1.0, 1.0, 1.0;
  PentaDiagonalSolver small(1, 2);
  CHECK(small.compute(R) == Eigen::NumericalIssue);
  CHECK(small.failure() == FactorizationFailure::kNonPositivePivot);
}

TEST_CASE("penta_diagonal_solver: non-finite entries are reported and not damped",
          "[penta_diagonal_solver]") {
  std::mt19937 rng(23);
  PentaDiagonalMatrix H(4, 2);
  cimpc::test::fill_random_spd(rng, H);
  SECTION("NaN in a sub-diagonal band") { H.A(2)(1, 0) = std::numeric_limits<double>::quiet_NaN(); }
  SECTION("infinity on the diagonal") { H.C(3)(1, 1) = std::numeric_limits<double>::infinity(); }
  SECTION("NaN in the last off-diagonal entry") {
    H.C(3)(1, 0) = std::numeric_limits<double>::quiet_NaN();
  }
  PentaDiagonalSolver solver(4, 2);
  CHECK(solver.compute(H) == Eigen::NumericalIssue);
  CHECK(solver.failure() == FactorizationFailure::kNonFinite);
  CHECK(solver.compute_with_damping(H) == Eigen::NumericalIssue);
  CHECK(solver.num_attempts() == 1);
}

TEST_CASE("penta_diagonal_solver: signed factorization of a quasi-definite matrix",
          "[penta_diagonal_solver]") {
  // blocks [x_i; y_i] with SPD coupling on x and negative definite on y: H = L S L^T
  std::mt19937 rng(29);
  const int n = 5;
  const int bs = 4;
  const int num_negative = 1;
  PentaDiagonalMatrix H(n, bs);
  cimpc::test::fill_random_spd(rng, H, 1.0);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < bs; ++j) {
      if (j >= bs - num_negative) {
        H.C(i)(j, j) = -H.C(i)(j, j) - 50.0;
        H.C(i).row(j).head(j) *= 0.1;
        H.C(i).col(j).head(j) *= 0.1;
      }
    }
  }
  const Eigen::MatrixXd dense = H.to_dense();
  const Eigen::VectorXd b = cimpc::test::random_vector(rng, n * bs);
  PentaDiagonalSolver solver(n, bs, num_negative);
  REQUIRE(solver.compute(H) == Eigen::Success);
  CHECK(relative_error(solver.solve(b), dense.fullPivLu().solve(b)) < 1e-9);
  // the plain Cholesky rejects the same matrix
  PentaDiagonalSolver cholesky(n, bs);
  CHECK(cholesky.compute(H) == Eigen::NumericalIssue);
}

TEST_CASE("penta_diagonal_solver: size mismatches throw DimensionError",
          "[penta_diagonal_solver]") {
  PentaDiagonalMatrix H(4, 3);
  H.add_to_diagonal(1.0);
  PentaDiagonalSolver wrong_rows(5, 3);
  CHECK_THROWS_AS(wrong_rows.compute(H), cimpc::DimensionError);
  PentaDiagonalSolver wrong_block(4, 2);
  CHECK_THROWS_AS(wrong_block.compute(H), cimpc::DimensionError);
  CHECK_THROWS_AS((PentaDiagonalSolverTpl<double, 3>(4, 2)), cimpc::DimensionError);
  CHECK_THROWS_AS(PentaDiagonalSolver(4, 3, 4), cimpc::Error);
  PentaDiagonalSolver solver(4, 3);
  REQUIRE(solver.compute(H) == Eigen::Success);
  CHECK_THROWS_AS(solver.solve(Eigen::VectorXd::Ones(11)), cimpc::DimensionError);
  Eigen::VectorXd x(11);
  CHECK_THROWS_AS(solver.solve(Eigen::VectorXd::Ones(12), x), cimpc::DimensionError);
  Eigen::MatrixXd X(13, 2);
  CHECK_THROWS_AS(solver.solve_in_place(X), cimpc::DimensionError);
  CHECK_THROWS_AS(solver.compute(H, -1.0), cimpc::Error);
}
