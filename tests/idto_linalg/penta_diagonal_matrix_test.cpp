#include <random>

#include <catch2/catch.hpp>
#include <Eigen/Dense>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/idto/penta_diagonal_matrix.hpp"
#include "idto_linalg/random_penta.hpp"

using cimpc::idto::PentaDiagonalMatrix;
using cimpc::idto::PentaDiagonalMatrixTpl;

TEST_CASE("penta_diagonal_matrix: dense and sparse copies hold the named bands",
          "[penta_diagonal_matrix]") {
  std::mt19937 rng(7);
  PentaDiagonalMatrix H(4, 2);
  cimpc::test::fill_random_spd(rng, H);
  const Eigen::MatrixXd dense = H.to_dense();
  REQUIRE(dense.rows() == 8);
  CHECK((dense - dense.transpose()).norm() == 0.0);
  // named diagonals: A_i = H(i, i-2), B_i = H(i, i-1), C_i = H(i, i)
  CHECK(dense.block(6, 2, 2, 2) == H.A(3));
  CHECK(dense.block(4, 2, 2, 2) == H.B(2));
  CHECK(dense.block(2, 2, 2, 2) == H.C(1));
  // nothing outside the band
  CHECK(dense.block(6, 0, 2, 2).norm() == 0.0);
  CHECK(dense.block(0, 6, 2, 2).norm() == 0.0);

  const Eigen::MatrixXd from_sparse = Eigen::MatrixXd(H.to_sparse());
  CHECK(from_sparse == dense);
  const Eigen::SparseMatrix<double> lower = H.to_sparse(PentaDiagonalMatrix::SparseStorage::kLower);
  CHECK(Eigen::MatrixXd(lower) == Eigen::MatrixXd(dense.triangularView<Eigen::Lower>()));
  // pattern is the whole band: 4 diagonal lower triangles, 3 B blocks, 2 A blocks
  CHECK(lower.nonZeros() == 4 * 3 + 3 * 4 + 2 * 4);
}

TEST_CASE("penta_diagonal_matrix: multiply matches the dense product", "[penta_diagonal_matrix]") {
  std::mt19937 rng(11);
  for (const int n : {1, 2, 3, 7}) {
    for (const int bs : {1, 3}) {
      PentaDiagonalMatrix H(n, bs);
      cimpc::test::fill_random_spd(rng, H);
      const Eigen::VectorXd x = cimpc::test::random_vector(rng, n * bs);
      Eigen::VectorXd y(n * bs);
      H.multiply(x, y);
      CHECK((y - H.to_dense() * x).norm() <= 1e-12 * (1.0 + y.norm()));
      CHECK((H * x - y).norm() == 0.0);
    }
  }
}

TEST_CASE("penta_diagonal_matrix: fixed block size matches dynamic", "[penta_diagonal_matrix]") {
  std::mt19937 rng(3);
  PentaDiagonalMatrixTpl<double, 4> H_fixed(5, 4);
  cimpc::test::fill_random_spd(rng, H_fixed);
  PentaDiagonalMatrix H_dynamic(5, 4);
  for (int i = 0; i < 5; ++i) {
    H_dynamic.A(i) = H_fixed.A(i);
    H_dynamic.B(i) = H_fixed.B(i);
    H_dynamic.C(i) = H_fixed.C(i);
  }
  CHECK(H_fixed.to_dense() == H_dynamic.to_dense());
  H_fixed.set_zero();
  CHECK(H_fixed.to_dense().norm() == 0.0);
  H_fixed.add_to_diagonal(2.0);
  CHECK(H_fixed.to_dense() == 2.0 * Eigen::MatrixXd::Identity(20, 20));
}

TEST_CASE("penta_diagonal_matrix: bad sizes and indices throw", "[penta_diagonal_matrix]") {
  CHECK_THROWS_AS(PentaDiagonalMatrix(0, 3), cimpc::Error);
  CHECK_THROWS_AS(PentaDiagonalMatrix(3, 0), cimpc::Error);
  CHECK_THROWS_AS((PentaDiagonalMatrixTpl<double, 4>(3, 5)), cimpc::DimensionError);
  PentaDiagonalMatrix H(3, 2);
  CHECK_THROWS_AS(H.A(3), cimpc::Error);
  CHECK_THROWS_AS(H.C(-1), cimpc::Error);
  CHECK_THROWS_AS(H.block(0, 3), cimpc::Error);
  Eigen::VectorXd x(5), y(6);
  CHECK_THROWS_AS(H.multiply(x, y), cimpc::DimensionError);
  Eigen::VectorXd x6(6), y5(5);
  CHECK_THROWS_AS(H.multiply(x6, y5), cimpc::DimensionError);
}
