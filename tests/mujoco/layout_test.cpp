// Converters of cimpc/multibody/state_layout.hpp, without MuJoCo: hand-written values, round trips,
// invariance of power, kinetic energy and J v, the acceleration maps against finite
// differences along a trajectory, Pinocchio's layout against cimpc's internal coordinates,
// named errors and the no-allocation guarantee of the writing overloads.

#include <cmath>
#include <random>

#include <catch2/catch.hpp>

#include "cimpc/cimpc.hpp"
#include "cimpc/multibody/state_layout.hpp"
#include "cimpc/io/urdf.hpp"
#include "test_utils/models.hpp"

namespace {

using cimpc::Model;
using Eigen::MatrixXd;
using Eigen::VectorXd;

std::vector<Model> layout_models() {
  std::vector<Model> models = {cimpc::build_free_box<double>(),
                               cimpc::build_random_tree<double>(9, true, 5),
                               cimpc::build_double_pendulum<double>()};
  models.push_back(cimpc::io::load_urdf(cimpc::test::achilles_urdf_path()));
  return models;
}

// Trajectory through (q, v) with constant acceleration a: q(t), v(t) for small t.
struct Trajectory {
  const Model& model;
  VectorXd q, v, a;
  VectorXd q_at(double t) const {
    return cimpc::integrate(model, q, VectorXd(t * v + 0.5 * t * t * a));
  }
  VectorXd v_at(double t) const { return v + t * a; }
};

}  // namespace

TEST_CASE("mujoco layout: hand-written free-joint values", "[mujoco][layout]") {
  const Model model = cimpc::build_free_box<double>();
  REQUIRE(model.nq == 7);
  REQUIRE(model.nv == 6);
  // base yawed by +90 degrees: R maps body x to world y
  const double c = std::sqrt(0.5);
  VectorXd q(7);
  q << c, 0, 0, c, 1, 2, 3;
  VectorXd q_mj_expected(7);
  q_mj_expected << 1, 2, 3, c, 0, 0, c;
  CHECK((cimpc::q_to_mujoco(model, q) - q_mj_expected).norm() < 1e-15);
  VectorXd q_pin_expected(7);
  q_pin_expected << 1, 2, 3, 0, 0, c, c;
  CHECK((cimpc::q_to_pinocchio(model, q) - q_pin_expected).norm() < 1e-15);

  // w_W = (1, 0, 0) is w_B = (0, -1, 0); v_W = (0, 5, 0) is v_B = (5, 0, 0)
  VectorXd v(6);
  v << 1, 0, 0, 0, 5, 0;
  VectorXd v_mj_expected(6);
  v_mj_expected << 0, 5, 0, 0, -1, 0;
  CHECK((cimpc::v_to_mujoco(model, q, v) - v_mj_expected).norm() < 1e-14);
  VectorXd v_pin_expected(6);
  v_pin_expected << 5, 0, 0, 0, -1, 0;
  CHECK((cimpc::v_to_pinocchio(model, q, v) - v_pin_expected).norm() < 1e-14);
  // a generalized force pairs like v: torque (1,0,0) in W, force (0,5,0) in W
  CHECK((cimpc::tau_to_mujoco(model, q, v) - v_mj_expected).norm() < 1e-14);
}

TEST_CASE("mujoco layout: round trips and joint entries untouched", "[mujoco][layout]") {
  std::mt19937 rng(42);
  for (const Model& model : layout_models()) {
    INFO("model " << model.name << " nq " << model.nq);
    for (int trial = 0; trial < 10; ++trial) {
      const auto s = cimpc::test::random_state(model, rng);
      const MatrixXd M = MatrixXd::Random(model.nv, model.nv);
      const MatrixXd J = MatrixXd::Random(3, model.nv);
      const VectorXd q_mj = cimpc::q_to_mujoco(model, s.q);
      const VectorXd q_pin = cimpc::q_to_pinocchio(model, s.q);
      CHECK((cimpc::q_from_mujoco(model, q_mj) - s.q).norm() < 1e-15);
      CHECK((cimpc::q_from_pinocchio(model, q_pin) - s.q).norm() < 1e-15);
      CHECK((cimpc::v_from_mujoco(model, q_mj, cimpc::v_to_mujoco(model, s.q, s.v)) - s.v)
                .norm() < 1e-13);
      CHECK((cimpc::a_from_mujoco(model, q_mj, cimpc::a_to_mujoco(model, s.q, s.a)) - s.a)
                .norm() < 1e-13);
      CHECK((cimpc::tau_from_mujoco(model, q_mj, cimpc::tau_to_mujoco(model, s.q, s.a)) -
             s.a).norm() < 1e-13);
      CHECK((cimpc::mass_matrix_from_mujoco(
                 model, q_mj, cimpc::mass_matrix_to_mujoco(model, s.q, M)) - M)
                .norm() < 1e-12);
      CHECK((cimpc::jacobian_from_mujoco(model, q_mj, cimpc::jacobian_to_mujoco(model, s.q, J)) -
             J).norm() < 1e-12);
      const VectorXd v_pin = cimpc::v_to_pinocchio(model, s.q, s.v);
      CHECK((cimpc::v_from_pinocchio(model, q_pin, v_pin) - s.v).norm() < 1e-13);
      CHECK((cimpc::a_from_pinocchio(model, q_pin, v_pin,
                                         cimpc::a_to_pinocchio(model, s.q, s.v, s.a)) - s.a)
                .norm() < 1e-13);
      CHECK((cimpc::tau_from_pinocchio(model, q_pin, cimpc::tau_to_pinocchio(model, s.q, s.a)) -
             s.a).norm() < 1e-13);
      CHECK((cimpc::mass_matrix_from_pinocchio(
                 model, q_pin, cimpc::mass_matrix_to_pinocchio(model, s.q, M)) - M)
                .norm() < 1e-12);

      // joints after the base keep index and value
      const int first = model.has_floating_base() ? 7 : 0;
      const int first_v = model.has_floating_base() ? 6 : 0;
      CHECK((q_mj.tail(model.nq - first) - s.q.tail(model.nq - first)).norm() == 0.0);
      const VectorXd v_mj = cimpc::v_to_mujoco(model, s.q, s.v);
      CHECK((v_mj.tail(model.nv - first_v) - s.v.tail(model.nv - first_v)).norm() == 0.0);
    }
  }
}

TEST_CASE("mujoco layout: power, kinetic energy and J v are invariant", "[mujoco][layout]") {
  std::mt19937 rng(7);
  for (const Model& model : layout_models()) {
    INFO("model " << model.name);
    cimpc::Data data(model);
    for (int trial = 0; trial < 10; ++trial) {
      const auto s = cimpc::test::random_state(model, rng);
      const VectorXd tau = s.a;
      const MatrixXd M = cimpc::crba(model, data, s.q);
      cimpc::forward_kinematics(model, data, s.q);
      Eigen::Matrix3Xd J(3, model.nv);
      const int body = model.nbodies - 1;
      const Eigen::Vector3d p_W = data.X_WB[body].act_point(Eigen::Vector3d(0.1, -0.2, 0.3));
      cimpc::point_jacobian(model, data, body, p_W, J);

      const VectorXd v_mj = cimpc::v_to_mujoco(model, s.q, s.v);
      const VectorXd v_pin = cimpc::v_to_pinocchio(model, s.q, s.v);
      const double power = tau.dot(s.v);
      CHECK(std::abs(cimpc::tau_to_mujoco(model, s.q, tau).dot(v_mj) - power) < 1e-12);
      CHECK(std::abs(cimpc::tau_to_pinocchio(model, s.q, tau).dot(v_pin) - power) < 1e-12);
      const double energy = s.v.dot(M * s.v);
      CHECK(std::abs(v_mj.dot(cimpc::mass_matrix_to_mujoco(model, s.q, M) * v_mj) - energy) <
            1e-11 * std::max(1.0, energy));
      CHECK(std::abs(v_pin.dot(cimpc::mass_matrix_to_pinocchio(model, s.q, M) * v_pin) -
                     energy) < 1e-11 * std::max(1.0, energy));
      const MatrixXd J_mj = cimpc::jacobian_to_mujoco(model, s.q, MatrixXd(J));
      CHECK((J_mj * v_mj - J * s.v).norm() < 1e-12);
    }
  }
}

TEST_CASE("mujoco layout: accelerations are time derivatives of the converted velocities",
          "[mujoco][layout]") {
  std::mt19937 rng(3);
  const double h = 1e-5;
  for (const Model& model : layout_models()) {
    INFO("model " << model.name);
    for (int trial = 0; trial < 5; ++trial) {
      const auto s = cimpc::test::random_state(model, rng);
      const Trajectory traj{model, s.q, s.v, s.a};
      const auto v_mj_at = [&](double t) {
        return cimpc::v_to_mujoco(model, traj.q_at(t), traj.v_at(t));
      };
      const auto v_pin_at = [&](double t) {
        return cimpc::v_to_pinocchio(model, traj.q_at(t), traj.v_at(t));
      };
      const VectorXd fd_mj = (v_mj_at(h) - v_mj_at(-h)) / (2 * h);
      const VectorXd fd_pin = (v_pin_at(h) - v_pin_at(-h)) / (2 * h);
      CHECK((cimpc::a_to_mujoco(model, s.q, s.a) - fd_mj).cwiseAbs().maxCoeff() < 1e-8);
      CHECK((cimpc::a_to_pinocchio(model, s.q, s.v, s.a) - fd_pin).cwiseAbs().maxCoeff() <
            1e-8);
    }
  }
  // the Pinocchio bias term is not zero in general, so the check above can fail without it
  const Model box = cimpc::build_free_box<double>();
  std::mt19937 rng2(5);
  const auto s = cimpc::test::random_state(box, rng2);
  const VectorXd without_bias = cimpc::v_to_pinocchio(box, s.q, s.a);
  CHECK((cimpc::a_to_pinocchio(box, s.q, s.v, s.a) - without_bias).norm() > 1e-3);
}

TEST_CASE("mujoco layout: Pinocchio's layout is cimpc's internal one, reordered",
          "[mujoco][layout]") {
  std::mt19937 rng(11);
  const Model model = cimpc::io::load_urdf(cimpc::test::achilles_urdf_path());
  for (int trial = 0; trial < 10; ++trial) {
    const auto s = cimpc::test::random_state(model, rng);
    const Eigen::Matrix3d R = cimpc::internal::base_rotation(model, s.q);
    VectorXd v_int(model.nv), a_int(model.nv);
    cimpc::internal::velocity_to_internal(model, R, s.v, v_int);
    cimpc::internal::acceleration_to_internal(model, R, v_int, s.a, a_int);
    // internal = [w_B; v_B; s], Pinocchio = [v_B; w_B; s]
    const auto swap = [&](const VectorXd& x) {
      VectorXd y = x;
      y.head<3>() = x.segment<3>(3);
      y.segment<3>(3) = x.head<3>();
      return y;
    };
    CHECK((cimpc::v_to_pinocchio(model, s.q, s.v) - swap(v_int)).norm() < 1e-13);
    CHECK((cimpc::a_to_pinocchio(model, s.q, s.v, s.a) - swap(a_int)).norm() < 1e-13);
  }
}

TEST_CASE("mujoco layout: named errors", "[mujoco][layout]") {
  const Model model = cimpc::build_free_box<double>();
  const VectorXd q = cimpc::neutral(model);
  const VectorXd v = VectorXd::Zero(model.nv);
  CHECK_THROWS_AS(cimpc::q_to_mujoco(model, VectorXd(VectorXd::Zero(6))), cimpc::DimensionError);
  CHECK_THROWS_AS(cimpc::v_to_mujoco(model, q, VectorXd(VectorXd::Zero(5))),
                  cimpc::DimensionError);
  CHECK_THROWS_AS(cimpc::tau_from_mujoco(model, VectorXd(VectorXd::Zero(8)), v),
                  cimpc::DimensionError);
  CHECK_THROWS_AS(cimpc::mass_matrix_to_mujoco(model, q, MatrixXd(MatrixXd::Zero(6, 5))),
                  cimpc::DimensionError);
  VectorXd bad_quat = q;
  bad_quat[0] = 2.0;
  CHECK_THROWS_AS(cimpc::v_to_mujoco(model, bad_quat, v), cimpc::Error);
  CHECK_THROWS_WITH(cimpc::q_to_mujoco(model, bad_quat), Catch::Contains("norm"));
  VectorXd bad_quat_mj = cimpc::q_to_mujoco(model, q);
  bad_quat_mj[3] = 0.5;  // MuJoCo's w
  CHECK_THROWS_WITH(cimpc::v_from_mujoco(model, bad_quat_mj, v), Catch::Contains("norm"));
  VectorXd nan_v = v;
  nan_v[2] = std::nan("");
  CHECK_THROWS_AS(cimpc::v_to_mujoco(model, q, nan_v), cimpc::NumericalError);
}

TEST_CASE("mujoco layout: writing overloads do not allocate", "[mujoco][layout]") {
  const Model model = cimpc::io::load_urdf(cimpc::test::achilles_urdf_path());
  std::mt19937 rng(1);
  const auto s = cimpc::test::random_state(model, rng);
  const MatrixXd M = MatrixXd::Random(model.nv, model.nv);
  const MatrixXd J = MatrixXd::Random(3, model.nv);
  VectorXd q_mj(model.nq), q_back(model.nq), v_mj(model.nv), v_back(model.nv);
  MatrixXd M_mj(model.nv, model.nv), M_back(model.nv, model.nv), J_mj(3, model.nv);
  Eigen::internal::set_is_malloc_allowed(false);
  cimpc::q_to_mujoco(model, s.q, q_mj);
  cimpc::q_from_mujoco(model, q_mj, q_back);
  cimpc::v_to_mujoco(model, s.q, s.v, v_mj);
  cimpc::v_from_mujoco(model, q_mj, v_mj, v_back);
  cimpc::a_to_mujoco(model, s.q, s.a, v_mj);
  cimpc::tau_to_mujoco(model, s.q, s.a, v_mj);
  cimpc::tau_from_mujoco(model, q_mj, v_mj, v_back);
  cimpc::mass_matrix_to_mujoco(model, s.q, M, M_mj);
  cimpc::mass_matrix_from_mujoco(model, q_mj, M_mj, M_back);
  cimpc::jacobian_to_mujoco(model, s.q, J, J_mj);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK((q_back - s.q).norm() < 1e-15);
  CHECK((M_back - M).norm() < 1e-12);
  CHECK((v_back - s.a).norm() < 1e-13);
}
