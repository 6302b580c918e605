#include <numbers>
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "cimpc/cimpc.hpp"
#include "test_utils/models.hpp"

using namespace cimpc;
using Eigen::VectorXd;

TEST_CASE("state layout: free joint is [quat wxyz, p] and [w world, v world]", "[configuration]") {
  const Model model = build_free_box<double>();
  REQUIRE(model.nq == 7);
  REQUIRE(model.nv == 6);
  // a yaw rate integrates into a quaternion about z, scalar first
  VectorXd v = VectorXd::Zero(6);
  v[StateLayout::kAngular + 2] = std::numbers::pi / 2;
  const VectorXd q1 = integrate(model, neutral(model), v);
  CHECK(q1[StateLayout::kQuaternionW] == Approx(std::cos(std::numbers::pi / 4)));
  CHECK(q1[3] == Approx(std::sin(std::numbers::pi / 4)));
  // after the yaw, a linear velocity along world x still moves along world x
  VectorXd v_lin = VectorXd::Zero(6);
  v_lin[StateLayout::kLinear] = 1.0;
  const VectorXd q2 = integrate(model, q1, v_lin);
  CHECK(q2[StateLayout::kPosition] == Approx(1.0));
  CHECK(std::abs(q2[StateLayout::kPosition + 1]) < 1e-15);
  // the angular velocity is world-frame: rotating by exp(dw) on the left
  Data data(model);
  VectorXd v_rot = VectorXd::Zero(6);
  v_rot[0] = 0.3;
  const VectorXd q3 = integrate(model, q1, v_rot);
  forward_kinematics(model, data, q3);
  const Matrix3<double> R_expected = rotation_exp<double>(Vector3<double>(0.3, 0, 0)) *
                                     rotation_exp<double>(Vector3<double>(0, 0, std::numbers::pi / 2));
  CHECK((data.X_WB[1].R - R_expected).norm() < 1e-12);
}

TEST_CASE("state layout: q index is v index + 1 after the base", "[configuration]") {
  const Model model = build_random_tree<double>(6, true, 3);
  for (int b = 2; b < model.nbodies; ++b) CHECK(model.idx_q[b] == model.idx_v[b] + 1);
}

TEST_CASE("integrate and difference are inverse on every sample model", "[configuration]") {
  std::mt19937 rng(7);
  for (const Model& model : test::sample_models()) {
    for (int trial = 0; trial < 10; ++trial) {
      const VectorXd q0 = random_configuration(model, rng);
      const VectorXd dv = VectorXd::Random(model.nv);
      const VectorXd q1 = integrate(model, q0, dv);
      CHECK((difference(model, q0, q1) - dv).norm() < 1e-10);
      CHECK((integrate(model, q0, difference(model, q0, q1)) - q1).norm() < 1e-10);
    }
  }
}

TEST_CASE("N(q) maps v to qdot and N+(q) inverts it", "[configuration]") {
  std::mt19937 rng(9);
  for (const Model& model : test::sample_models()) {
    const VectorXd q = random_configuration(model, rng);
    const VectorXd v = VectorXd::Random(model.nv);
    const Eigen::MatrixXd N = velocity_to_qdot_map(model, q);
    const Eigen::MatrixXd Np = qdot_to_velocity_map(model, q);
    CHECK((Np * N - Eigen::MatrixXd::Identity(model.nv, model.nv)).norm() < 1e-12);
    const double h = 1e-7;
    const VectorXd qdot_fd = (integrate(model, q, VectorXd(v * h)) - integrate(model, q, VectorXd(-v * h))) / (2 * h);
    CHECK((N * v - qdot_fd).norm() < 1e-7);
  }
}

TEST_CASE("normalize and random configurations give unit quaternions", "[configuration]") {
  const Model model = build_random_tree<double>(4, true, 1);
  std::mt19937 rng(2);
  VectorXd q = random_configuration(model, rng);
  CHECK(std::abs(q.head<4>().norm() - 1.0) < 1e-14);
  q.head<4>() *= 3.0;
  normalize(model, q);
  CHECK(std::abs(q.head<4>().norm() - 1.0) < 1e-14);
  for (int b = 2; b < model.nbodies; ++b) {
    const int iq = model.idx_q[b];
    CHECK(q[iq] >= model.lower_position_limit[iq]);
    CHECK(q[iq] <= model.upper_position_limit[iq]);
  }
}

TEST_CASE("configuration errors are named", "[configuration][errors]") {
  const Model model = build_free_box<double>();
  VectorXd q = neutral(model);
  CHECK_THROWS_AS(check_configuration(model, VectorXd::Zero(3)), DimensionError);
  CHECK_THROWS_WITH(check_configuration(model, VectorXd::Zero(3)), Catch::Contains("'q'"));
  VectorXd q_nan = q;
  q_nan[5] = std::nan("");
  CHECK_THROWS_AS(check_configuration(model, q_nan), NumericalError);
  VectorXd q_bad = q;
  q_bad[0] = 0.5;
  CHECK_THROWS_WITH(check_configuration(model, q_bad), Catch::Contains("quaternion"));
  CHECK_THROWS_AS(integrate(model, q, VectorXd::Zero(5)), DimensionError);
  CHECK_THROWS_AS(difference(model, q, VectorXd::Zero(6)), DimensionError);
}

TEST_CASE("model builder rejects bad joints", "[model][errors]") {
  Model model;
  const Inertia unit_inertia(1.0, Vector3<double>::Zero(), Matrix3<double>::Identity());
  CHECK_THROWS_WITH(model.add_body(0, JointType::kRevolute, Transform(), Vector3<double>::Zero(),
                                   "j", "b", unit_inertia),
                    Catch::Contains("zero axis"));
  CHECK_THROWS_WITH(model.add_body(3, JointType::kRevolute, Transform(), Vector3<double>::UnitX(),
                                   "j", "b", unit_inertia),
                    Catch::Contains("out of range"));
  CHECK_THROWS_WITH(model.add_body(0, JointType::kRevolute, Transform(), Vector3<double>::UnitX(),
                                   "j", "b", Inertia(-1.0, Vector3<double>::Zero(), Matrix3<double>::Identity())),
                    Catch::Contains("negative mass"));
  const int b1 = model.add_body(0, JointType::kRevolute, Transform(), Vector3<double>::UnitX(),
                                "j1", "b1", unit_inertia);
  CHECK_THROWS_WITH(model.add_body(b1, JointType::kFree, Transform(), Vector3<double>::Zero(),
                                   "j2", "b2", unit_inertia),
                    Catch::Contains("free joint"));
  CHECK_THROWS_WITH(model.body_id("nope"), Catch::Contains("nope"));
}

TEST_CASE("model cast keeps the structure", "[model]") {
  const Model model = build_random_tree<double>(5, true, 8);
  const ModelTpl<float> model_f = model.cast<float>();
  CHECK(model_f.nq == model.nq);
  CHECK(model_f.nv == model.nv);
  CHECK(model_f.total_mass() == Approx(model.total_mass()).epsilon(1e-6));
  CHECK(model_f.frames.size() == model.frames.size());
}

TEST_CASE("merged inertia follows the parallel-axis theorem", "[model]") {
  // two unit point-like masses 1 m apart combine to m = 2 with I = 2 * 0.5^2 about y and z
  const Inertia a(1.0, Vector3<double>(0, 0, 0), Matrix3<double>::Zero());
  const Inertia b(1.0, Vector3<double>(1, 0, 0), Matrix3<double>::Zero());
  const Inertia c = a + b;
  CHECK(c.mass == 2.0);
  CHECK(c.com.x() == Approx(0.5));
  CHECK(c.rotational(1, 1) == Approx(0.5));
  CHECK(c.rotational(2, 2) == Approx(0.5));
  CHECK(std::abs(c.rotational(0, 0)) < 1e-15);
}
