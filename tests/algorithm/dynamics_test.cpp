#include <catch2/catch.hpp>

#include <random>

#include "cimpc/cimpc.hpp"
#include "cimpc/io/urdf.hpp"
#include "test_utils/models.hpp"

using namespace cimpc;
using Eigen::MatrixXd;
using Eigen::VectorXd;


TEST_CASE("crba: M is symmetric positive definite and rnea = M a + nle", "[crba][rnea]") {
  std::mt19937 rng(1);
  for (const Model& model : test::sample_models_with_achilles()) {
    Data data(model);
    for (int trial = 0; trial < 5; ++trial) {
      const auto s = test::random_state(model, rng);
      const MatrixXd M = crba(model, data, s.q);
      CHECK((M - M.transpose()).norm() < 1e-12 * (1 + M.norm()));
      CHECK(Eigen::LLT<MatrixXd>(M).info() == Eigen::Success);
      const VectorXd nle = nonlinear_effects(model, data, s.q, s.v);
      const VectorXd tau = rnea(model, data, s.q, s.v, s.a);
      CHECK(test::relative_error(tau, M * s.a + nle) < 1e-12);
    }
  }
}

TEST_CASE("aba inverts rnea and rnea inverts aba", "[aba][rnea]") {
  std::mt19937 rng(2);
  for (const Model& model : test::sample_models_with_achilles()) {
    Data data(model);
    for (int trial = 0; trial < 5; ++trial) {
      const auto s = test::random_state(model, rng);
      const VectorXd tau = rnea(model, data, s.q, s.v, s.a);
      CHECK(test::relative_error(aba(model, data, s.q, s.v, tau), s.a) < 1e-10);
      const VectorXd a2 = aba(model, data, s.q, s.v, s.a);  // s.a used as a torque
      CHECK(test::relative_error(rnea(model, data, s.q, s.v, a2), s.a) < 1e-10);
    }
  }
}

TEST_CASE("generalized gravity is the gradient of the potential energy", "[rnea]") {
  std::mt19937 rng(3);
  for (const Model& model : test::sample_models_with_achilles()) {
    Data data(model);
    const auto s = test::random_state(model, rng);
    const VectorXd g = generalized_gravity(model, data, s.q);
    const MatrixXd dU = test::tangent_finite_difference(model, s.q, [&](const VectorXd& q) {
      forward_kinematics(model, data, q);
      return VectorXd::Constant(1, potential_energy(model, data));
    });
    CHECK(test::relative_error(g.transpose(), dU) < 1e-7);
  }
}

TEST_CASE("power balance: dE/dt = v^T tau along the forward dynamics", "[aba][energy]") {
  std::mt19937 rng(4);
  for (const Model& model : test::sample_models_with_achilles()) {
    Data data(model);
    const auto s = test::random_state(model, rng);
    const VectorXd tau = s.a;  // arbitrary applied generalized force
    const VectorXd a = aba(model, data, s.q, s.v, tau);
    auto energy = [&](double t) {
      const VectorXd q = integrate(model, s.q, VectorXd(s.v * t + 0.5 * a * t * t));
      const VectorXd v = s.v + a * t;
      forward_kinematics(model, data, q, v);
      return kinetic_energy(model, data) + potential_energy(model, data);
    };
    const double h = 1e-5;
    const double dE_dt = (energy(h) - energy(-h)) / (2 * h);
    CHECK(dE_dt == Approx(s.v.dot(tau)).margin(1e-6).epsilon(1e-6));
    forward_kinematics(model, data, s.q, s.v);
    CHECK(kinetic_energy(model, data) ==
          Approx(0.5 * s.v.dot(crba(model, data, s.q) * s.v)).epsilon(1e-12));
  }
}

TEST_CASE("rnea with external forces subtracts J^T f", "[rnea]") {
  std::mt19937 rng(5);
  for (const Model& model : test::sample_models_with_achilles()) {
    Data data(model);
    const auto s = test::random_state(model, rng);
    const int body = model.nbodies - 1;
    forward_kinematics(model, data, s.q);
    const Vector3<double> p_W = data.X_WB[body].act_point(Vector3<double>(0.1, -0.2, 0.05));
    const Vector3<double> f_W(3.0, -1.0, 2.0);
    Matrix3X<double> J(3, model.nv);
    point_jacobian(model, data, body, p_W, J);
    std::vector<Vector6<double>> f_ext(model.nbodies, Vector6<double>::Zero());
    f_ext[body] = point_force(p_W, f_W);
    const VectorXd tau_free = rnea(model, data, s.q, s.v, s.a);
    const VectorXd tau_ext = rnea(model, data, s.q, s.v, s.a, f_ext);
    CHECK(test::relative_error(tau_ext, VectorXd(tau_free - J.transpose() * f_W)) < 1e-12);
    // and aba with the same force moves the same way
    const VectorXd a_ext = aba(model, data, s.q, s.v, tau_ext, f_ext);
    CHECK(test::relative_error(a_ext, s.a) < 1e-10);
  }
}

TEST_CASE("rnea derivatives match central finite differences", "[rnea_derivatives]") {
  std::mt19937 rng(6);
  for (const Model& model : test::sample_models_with_achilles()) {
    Data data(model);
    for (int trial = 0; trial < 3; ++trial) {
      const auto s = test::random_state(model, rng);
      compute_rnea_derivatives(model, data, s.q, s.v, s.a);
      const MatrixXd dq = data.dtau_dq, dv = data.dtau_dv, M = data.M;
      const VectorXd tau = data.tau;
      Data data_fd(model);
      const MatrixXd dq_fd = test::tangent_finite_difference(
          model, s.q, [&](const VectorXd& q) { return VectorXd(rnea(model, data_fd, q, s.v, s.a)); });
      const MatrixXd dv_fd = test::vector_finite_difference(
          s.v, [&](const VectorXd& v) { return VectorXd(rnea(model, data_fd, s.q, v, s.a)); });
      const MatrixXd da_fd = test::vector_finite_difference(
          s.a, [&](const VectorXd& a) { return VectorXd(rnea(model, data_fd, s.q, s.v, a)); });
      CHECK(test::relative_error(dq, dq_fd) < 1e-7);
      CHECK(test::relative_error(dv, dv_fd) < 1e-7);
      CHECK(test::relative_error(M, da_fd) < 1e-7);
      CHECK(test::relative_error(tau, VectorXd(rnea(model, data_fd, s.q, s.v, s.a))) < 1e-14);
    }
  }
}

TEST_CASE("aba derivatives match central finite differences", "[aba_derivatives]") {
  std::mt19937 rng(7);
  for (const Model& model : test::sample_models_with_achilles()) {
    Data data(model);
    const auto s = test::random_state(model, rng);
    const VectorXd tau = s.a * 5.0;
    compute_aba_derivatives(model, data, s.q, s.v, tau);
    const MatrixXd dq = data.ddq_dq, dv = data.ddq_dv, dtau = data.ddq_dtau;
    Data data_fd(model);
    const MatrixXd dq_fd = test::tangent_finite_difference(
        model, s.q, [&](const VectorXd& q) { return VectorXd(aba(model, data_fd, q, s.v, tau)); });
    const MatrixXd dv_fd = test::vector_finite_difference(
        s.v, [&](const VectorXd& v) { return VectorXd(aba(model, data_fd, s.q, v, tau)); });
    const MatrixXd dtau_fd = test::vector_finite_difference(
        tau, [&](const VectorXd& t) { return VectorXd(aba(model, data_fd, s.q, s.v, t)); });
    CHECK(test::relative_error(dq, dq_fd) < 1e-6);
    CHECK(test::relative_error(dv, dv_fd) < 1e-6);
    CHECK(test::relative_error(dtau, dtau_fd) < 1e-6);
  }
}

TEST_CASE("float and double agree", "[cast]") {
  std::mt19937 rng(8);
  const Model model = io::load_urdf(test::achilles_urdf_path());
  const ModelTpl<float> model_f = model.cast<float>();
  Data data(model);
  DataTpl<float> data_f(model_f);
  const auto s = test::random_state(model, rng);
  const VectorXd tau = rnea(model, data, s.q, s.v, s.a);
  VectorX<float> q_f = s.q.cast<float>();
  normalize(model_f, q_f);
  const VectorX<float> tau_f = rnea(model_f, data_f, q_f, s.v.cast<float>(), s.a.cast<float>());
  CHECK(test::relative_error(tau_f.cast<double>(), tau) < 1e-4);
  const VectorX<float> a_f = aba(model_f, data_f, q_f, s.v.cast<float>(), tau_f);
  CHECK(test::relative_error(a_f.cast<double>(), s.a) < 1e-2);
}

TEST_CASE("algorithms do not allocate", "[no_malloc]") {
  std::mt19937 rng(9);
  const Model model = io::load_urdf(test::achilles_urdf_path());
  Data data(model);
  const auto s = test::random_state(model, rng);
  Matrix6X<double> J(6, model.nv);
  Eigen::internal::set_is_malloc_allowed(false);
  forward_kinematics(model, data, s.q, s.v, s.a);
  update_frame_placements(model, data);
  frame_jacobian(model, data, 3, ReferenceFrame::kLocalWorldAligned, J);
  rnea(model, data, s.q, s.v, s.a);
  crba(model, data, s.q);
  aba(model, data, s.q, s.v, s.a);
  compute_rnea_derivatives(model, data, s.q, s.v, s.a);
  Eigen::internal::set_is_malloc_allowed(true);
  SUCCEED("no allocation");
}

TEST_CASE("dynamics entry points reject bad input by name", "[errors]") {
  const Model model = build_random_tree<double>(4, true, 2);
  Data data(model);
  const VectorXd q = neutral(model), v = VectorXd::Zero(model.nv);
  CHECK_THROWS_WITH(rnea(model, data, q, VectorXd::Zero(model.nv + 1), v), Catch::Contains("'v'"));
  CHECK_THROWS_AS(aba(model, data, q, v, VectorXd::Zero(2)), DimensionError);
  VectorXd q_nan = q;
  q_nan[7] = std::nan("");
  CHECK_THROWS_AS(crba(model, data, q_nan), NumericalError);
  VectorXd q_bad = q;
  q_bad.head<4>() << 1, 1, 0, 0;
  CHECK_THROWS_WITH(rnea(model, data, q_bad, v, v), Catch::Contains("quaternion"));
  VectorXd a_nan = v;
  a_nan[0] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(compute_rnea_derivatives(model, data, q, v, a_nan), NumericalError);
  const Model other = build_pendulum<double>();
  CHECK_THROWS_WITH(rnea(other, data, VectorXd::Zero(1), VectorXd::Zero(1), VectorXd::Zero(1)),
                    Catch::Contains("another model"));
}
