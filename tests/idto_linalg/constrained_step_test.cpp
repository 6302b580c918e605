#include <limits>
#include <random>

#include <catch2/catch.hpp>
#include <Eigen/Dense>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/idto/constrained_step.hpp"
#include "idto_linalg/random_penta.hpp"

using cimpc::idto::BandedConstraintJacobian;
using cimpc::idto::ConstrainedStep;
using cimpc::idto::ConstrainedStepMethod;
using cimpc::idto::ConstrainedStepParameters;
using cimpc::idto::PentaDiagonalMatrix;

namespace {

struct KktSolution {
  Eigen::VectorXd dx;
  Eigen::VectorXd lambda;
};

// independent oracle: dense KKT [H J^T; J 0] [dx; lambda] = -[g; h] by full-pivoting LU
KktSolution dense_kkt(const Eigen::MatrixXd& H, const Eigen::MatrixXd& J, const Eigen::VectorXd& g,
                      const Eigen::VectorXd& h) {
  const Eigen::Index n = H.rows();
  const Eigen::Index m = J.rows();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = H;
  K.topRightCorner(n, m) = J.transpose();
  K.bottomLeftCorner(m, n) = J;
  Eigen::VectorXd rhs(n + m);
  rhs << -g, -h;
  const Eigen::VectorXd z = K.fullPivLu().solve(rhs);
  return {z.head(n), z.tail(m)};
}

void fill_random_jacobian(std::mt19937& rng, BandedConstraintJacobian& J) {
  for (int r = 0; r < J.num_row_blocks(); ++r) {
    J.Jm(r) = cimpc::test::random_matrix(rng, J.constraint_block_size(), J.block_size());
    J.Jt(r) = cimpc::test::random_matrix(rng, J.constraint_block_size(), J.block_size());
    J.Jp(r) = cimpc::test::random_matrix(rng, J.constraint_block_size(), J.block_size());
  }
  // Jm(0) lies outside the matrix: poison it to prove it is never read
  J.Jm(0).setConstant(std::numeric_limits<double>::quiet_NaN());
}

using cimpc::test::relative_error;

}  // namespace

TEST_CASE("banded_constraint_jacobian: products match the dense matrix",
          "[constrained_step]") {
  std::mt19937 rng(1);
  BandedConstraintJacobian J(3, 2, 5, 3);
  fill_random_jacobian(rng, J);
  J.Jm(0).setZero();
  const Eigen::MatrixXd dense = J.to_dense();
  REQUIRE(dense.rows() == 6);
  REQUIRE(dense.cols() == 15);
  CHECK(dense.block(2, 0, 2, 3) == J.Jm(1));
  CHECK(dense.block(2, 3, 2, 3) == J.Jt(1));
  CHECK(dense.block(2, 6, 2, 3) == J.Jp(1));
  CHECK(dense.block(0, 6, 2, 9).norm() == 0.0);
  const Eigen::VectorXd x = cimpc::test::random_vector(rng, 15);
  const Eigen::VectorXd lambda = cimpc::test::random_vector(rng, 6);
  Eigen::VectorXd y(6), w(15);
  J.multiply(x, y);
  J.multiply_transpose(lambda, w);
  CHECK((y - dense * x).norm() < 1e-13);
  CHECK((w - dense.transpose() * lambda).norm() < 1e-13);
}

TEST_CASE("constrained_step: matches the dense KKT solution", "[constrained_step]") {
  std::mt19937 rng(2024);
  struct Case {
    int n, bs, m, nc;
  };
  // m = n-1 is the IDTO layout; m < n-1 leaves dummy blocks at the end; nc = 1 and bs = 1 edges
  const Case cases[] = {{2, 1, 1, 1}, {2, 3, 1, 2}, {3, 2, 2, 1}, {3, 4, 1, 3},
                        {6, 5, 5, 2}, {9, 4, 6, 3}, {26, 24, 25, 6}};
  for (const auto method :
       {ConstrainedStepMethod::kBandedKkt, ConstrainedStepMethod::kSchurComplement}) {
    for (const Case& c : cases) {
      CAPTURE(static_cast<int>(method), c.n, c.bs, c.m, c.nc);
      PentaDiagonalMatrix H(c.n, c.bs);
      cimpc::test::fill_random_spd(rng, H);
      BandedConstraintJacobian J(c.m, c.nc, c.n, c.bs);
      fill_random_jacobian(rng, J);
      const Eigen::VectorXd g = cimpc::test::random_vector(rng, c.n * c.bs);
      const Eigen::VectorXd h = cimpc::test::random_vector(rng, c.m * c.nc);

      ConstrainedStepParameters parameters;
      parameters.method = method;
      ConstrainedStep step(c.n, c.bs, c.m, c.nc, parameters);
      REQUIRE(step.compute(H, J) == Eigen::Success);
      CHECK(step.damping() == 0.0);
      Eigen::VectorXd dx(c.n * c.bs), lambda(c.m * c.nc);
      step.solve(g, h, dx, lambda);

      const Eigen::MatrixXd J_dense = J.to_dense();
      REQUIRE(J_dense.allFinite());  // the poisoned padding block is not part of J
      const Eigen::MatrixXd H_dense = H.to_dense();
      const KktSolution reference = dense_kkt(H_dense, J_dense, g, h);
      CHECK(relative_error(dx, reference.dx) < 1e-8);
      CHECK(relative_error(lambda, reference.lambda) < 1e-8);
      // the linearized constraint holds and the stationarity condition too
      CHECK((J_dense * dx + h).norm() <= 1e-9 * (1.0 + h.norm()));
      CHECK((H_dense * dx + J_dense.transpose() * lambda + g).norm() <=
            1e-9 * (1.0 + g.norm() + H_dense.norm() * dx.norm()));
      // lambda follows the Schur-complement formula (J H^-1 J^T)^-1 (h - J H^-1 g)
      const Eigen::LDLT<Eigen::MatrixXd> H_ldlt(H_dense);
      const Eigen::MatrixXd S = J_dense * H_ldlt.solve(J_dense.transpose());
      const Eigen::VectorXd lambda_formula =
          S.ldlt().solve(h - J_dense * H_ldlt.solve(g));
      CHECK(relative_error(lambda, lambda_formula) < 1e-7);
    }
  }
}

TEST_CASE("constrained_step: IDTO layout with fixed q_0 block", "[constrained_step]") {
  // H_00 = I uncoupled, h_0 depends on q_1 only, h_1 not on q_0
  std::mt19937 rng(77);
  const int n = 8, bs = 5, m = 7, nc = 2;
  PentaDiagonalMatrix H(n, bs);
  cimpc::test::fill_random_spd(rng, H);
  H.C(0).setIdentity();
  H.B(1).setZero();
  H.A(2).setZero();
  BandedConstraintJacobian J(m, nc, n, bs);
  fill_random_jacobian(rng, J);
  J.Jt(0).setZero();
  J.Jm(1).setZero();
  const Eigen::VectorXd g = cimpc::test::random_vector(rng, n * bs);
  const Eigen::VectorXd h = cimpc::test::random_vector(rng, m * nc);
  ConstrainedStep step(n, bs, m, nc);
  REQUIRE(step.compute(H, J) == Eigen::Success);
  Eigen::VectorXd dx(n * bs), lambda(m * nc);
  step.solve(g, h, dx, lambda);
  const Eigen::MatrixXd J_dense = J.to_dense();
  const KktSolution reference = dense_kkt(H.to_dense(), J_dense, g, h);
  CHECK(relative_error(dx, reference.dx) < 1e-9);
  CHECK(relative_error(lambda, reference.lambda) < 1e-9);
  CHECK((J_dense * dx + h).norm() < 1e-10 * (1.0 + h.norm()));
}

TEST_CASE("constrained_step: refinement removes the KKT regularization", "[constrained_step]") {
  std::mt19937 rng(5);
  const int n = 6, bs = 4, m = 5, nc = 2;
  PentaDiagonalMatrix H(n, bs);
  cimpc::test::fill_random_spd(rng, H);
  BandedConstraintJacobian J(m, nc, n, bs);
  fill_random_jacobian(rng, J);
  const Eigen::VectorXd g = cimpc::test::random_vector(rng, n * bs);
  const Eigen::VectorXd h = cimpc::test::random_vector(rng, m * nc);
  const Eigen::MatrixXd J_dense = J.to_dense();
  const KktSolution reference = dense_kkt(H.to_dense(), J_dense, g, h);

  ConstrainedStepParameters parameters;
  parameters.kkt_regularization = 1e-3;  // large on purpose
  parameters.refinement_steps = 0;
  ConstrainedStep rough(n, bs, m, nc, parameters);
  REQUIRE(rough.compute(H, J) == Eigen::Success);
  Eigen::VectorXd dx(n * bs), lambda(m * nc);
  rough.solve(g, h, dx, lambda);
  const double rough_error = relative_error(dx, reference.dx);
  CHECK(rough_error > 1e-8);

  parameters.refinement_steps = 6;
  ConstrainedStep refined(n, bs, m, nc, parameters);
  REQUIRE(refined.compute(H, J) == Eigen::Success);
  refined.solve(g, h, dx, lambda);
  CHECK(relative_error(dx, reference.dx) < 1e-3 * rough_error);
  CHECK((J_dense * dx + h).norm() < 1e-8);
}

TEST_CASE("constrained_step: indefinite H is damped and reported", "[constrained_step]") {
  std::mt19937 rng(31);
  const int n = 5, bs = 3, m = 4, nc = 1;
  PentaDiagonalMatrix H(n, bs);
  cimpc::test::fill_random_spd(rng, H);
  H.C(2)(0, 0) -= 1e3;
  BandedConstraintJacobian J(m, nc, n, bs);
  fill_random_jacobian(rng, J);
  const Eigen::VectorXd g = cimpc::test::random_vector(rng, n * bs);
  const Eigen::VectorXd h = cimpc::test::random_vector(rng, m * nc);
  const Eigen::MatrixXd J_dense = J.to_dense();

  for (const auto method :
       {ConstrainedStepMethod::kBandedKkt, ConstrainedStepMethod::kSchurComplement}) {
    CAPTURE(static_cast<int>(method));
    ConstrainedStepParameters parameters;
    parameters.method = method;
    parameters.damp_on_failure = false;
    ConstrainedStep strict(n, bs, m, nc, parameters);
    CHECK(strict.compute(H, J) == Eigen::NumericalIssue);
    Eigen::VectorXd dx(n * bs), lambda(m * nc);
    CHECK_THROWS_AS(strict.solve(g, h, dx, lambda), cimpc::NumericalError);

    parameters.damp_on_failure = true;
    ConstrainedStep damped(n, bs, m, nc, parameters);
    REQUIRE(damped.compute(H, J) == Eigen::Success);
    const double mu = damped.damping();
    CHECK(mu > 0.0);
    damped.solve(g, h, dx, lambda);
    const Eigen::MatrixXd H_damped =
        H.to_dense() + mu * Eigen::MatrixXd::Identity(n * bs, n * bs);
    const KktSolution reference = dense_kkt(H_damped, J_dense, g, h);
    CHECK(relative_error(dx, reference.dx) < 1e-7);
    CHECK((J_dense * dx + h).norm() < 1e-8 * (1.0 + h.norm()));
  }
}

TEST_CASE("constrained_step: size mismatches throw DimensionError", "[constrained_step]") {
  PentaDiagonalMatrix H(4, 3);
  H.add_to_diagonal(1.0);
  BandedConstraintJacobian J(3, 2, 4, 3);
  ConstrainedStep step(4, 3, 3, 2);
  PentaDiagonalMatrix H_wrong(5, 3);
  CHECK_THROWS_AS(step.compute(H_wrong, J), cimpc::DimensionError);
  BandedConstraintJacobian J_wrong(2, 2, 4, 3);
  CHECK_THROWS_AS(step.compute(H, J_wrong), cimpc::DimensionError);
  BandedConstraintJacobian J_wrong_nc(3, 1, 4, 3);
  CHECK_THROWS_AS(step.compute(H, J_wrong_nc), cimpc::DimensionError);
  CHECK_THROWS_AS(BandedConstraintJacobian(4, 2, 4, 3), cimpc::Error);  // m > n - 1
  CHECK_THROWS_AS(ConstrainedStep(1, 3, 1, 2), cimpc::Error);

  for (int r = 0; r < 3; ++r) J.Jp(r).setIdentity();
  REQUIRE(step.compute(H, J) == Eigen::Success);
  Eigen::VectorXd dx(12), lambda(6), bad_dx(11), bad_lambda(5);
  const Eigen::VectorXd g = Eigen::VectorXd::Ones(12), h = Eigen::VectorXd::Ones(6);
  CHECK_THROWS_AS(step.solve(Eigen::VectorXd::Ones(11), h, dx, lambda), cimpc::DimensionError);
  CHECK_THROWS_AS(step.solve(g, Eigen::VectorXd::Ones(7), dx, lambda), cimpc::DimensionError);
  CHECK_THROWS_AS(step.solve(g, h, bad_dx, lambda), cimpc::DimensionError);
  CHECK_THROWS_AS(step.solve(g, h, dx, bad_lambda), cimpc::DimensionError);
  Eigen::VectorXd y(5);
  CHECK_THROWS_AS(J.multiply(g, y), cimpc::DimensionError);
  CHECK_THROWS_AS(J.multiply_transpose(h, y), cimpc::DimensionError);
}
