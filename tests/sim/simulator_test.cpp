#include <numbers>
#include <catch2/catch.hpp>

#include <cmath>

#include "cimpc/algorithm/center_of_mass.hpp"
#include "cimpc/cimpc.hpp"
#include "cimpc/sim/simulator.hpp"

using namespace cimpc;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

// free body with its COM at the origin, principal inertia of a box
Model free_body(double mass, const Vector3d& half) {
  Model model;
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  I(0, 0) = mass / 3 * (half.y() * half.y() + half.z() * half.z());
  I(1, 1) = mass / 3 * (half.x() * half.x() + half.z() * half.z());
  I(2, 2) = mass / 3 * (half.x() * half.x() + half.y() * half.y());
  model.add_body(0, JointType::kFree, Transform(), Vector3d::Zero(), "root", "body",
                 Inertia(mass, Vector3d::Zero(), I));
  return model;
}

VectorXd pose(const Eigen::Matrix3d& R, const Vector3d& p) {
  VectorXd q(7);
  q << wxyz_from_rotation<double>(R), p;
  return q;
}

double mechanical_energy(const Model& model, const VectorXd& q, const VectorXd& v) {
  Data data(model);
  forward_kinematics(model, data, q, v);
  return kinetic_energy(model, data) + potential_energy(model, data);
}

}  // namespace

TEST_CASE("simulator: a dropped sphere settles at the predicted penetration", "[simulator]") {
  Model model = free_body(1.0, Vector3d(0.05, 0.05, 0.05));
  model.add_contact_sphere("ball", 1, Vector3d::Zero(), 0.05);
  sim::SimulatorParameters params;
  sim::Simulator simulator(model, Environment::flat_ground(), params);
  simulator.set_state(pose(Eigen::Matrix3d::Identity(), Vector3d(0, 0, 0.2)), VectorXd::Zero(6));
  const VectorXd tau = VectorXd::Zero(6);
  double z_min = 1, z_max = -1;
  for (int i = 0; i < 3000; ++i) {
    simulator.step(tau);
    if (i >= 2500) {
      z_min = std::min(z_min, simulator.q()[6]);
      z_max = std::max(z_max, simulator.q()[6]);
    }
  }
  const double expected = 0.05 - 9.81 / params.contact_stiffness;
  CHECK(simulator.q()[6] == Approx(expected).margin(1e-6));
  CHECK(z_max - z_min < 1e-7);  // no jitter
  CHECK(std::abs(simulator.q()[4]) < 1e-9);  // no creep
  CHECK(simulator.contacts()[0].active);
  CHECK(simulator.contacts()[0].force_W.z() == Approx(9.81).epsilon(1e-4));
}

namespace {

// a box resting on an incline of angle theta (about y), four corner spheres; returns the
// displacement along the slope after `seconds` and the final slope velocity
std::pair<double, double> slide_on_incline(double theta, double mu, double seconds) {
  Model model = free_body(2.0, Vector3d(0.1, 0.1, 0.05));
  const double r = 0.01;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      model.add_contact_sphere("corner", 1, Vector3d(0.1 * sx, 0.1 * sy, -0.05), r);
  Environment env;
  HalfSpace slope;
  const Eigen::Matrix3d R = rotation_about_axis<double>(Vector3d::UnitY(), theta);
  slope.n = R * Vector3d::UnitZ();
  slope.h = 0.0;
  env.half_spaces.push_back(slope);
  sim::SimulatorParameters params;
  params.friction_coefficient = mu;
  sim::Simulator simulator(model, env, params);
  const Vector3d p0 = R * Vector3d(0, 0, 0.05 + r - 2.0 * 9.81 * std::cos(theta) / (4 * params.contact_stiffness));
  simulator.set_state(pose(R, p0), VectorXd::Zero(6));
  const int steps = static_cast<int>(seconds / params.time_step);
  for (int i = 0; i < steps; ++i) simulator.step(VectorXd::Zero(6));
  const Vector3d down_slope = R * Vector3d::UnitX();  // x axis of the incline
  const double s = (simulator.q().segment<3>(4) - p0).dot(down_slope);
  const double v = simulator.v().segment<3>(3).dot(down_slope);
  return {s, v};
}

}  // namespace

TEST_CASE("simulator: a box on an incline sticks below atan(mu) and slides above", "[simulator][friction]") {
  const double mu = 0.5;
  // tan(20 deg) = 0.36 < mu: it stays put
  const auto [s_stick, v_stick] = slide_on_incline(20.0 * std::numbers::pi / 180, mu, 1.0);
  CHECK(std::abs(s_stick) < 1e-4);
  CHECK(std::abs(v_stick) < 1e-4);
  // tan(35 deg) = 0.70 > mu: it accelerates at g (sin - mu cos) down the slope (+x of the incline)
  const double theta = 35.0 * std::numbers::pi / 180;
  const auto [s_slide, v_slide] = slide_on_incline(theta, mu, 1.0);
  const double accel = 9.81 * (std::sin(theta) - mu * std::cos(theta));
  CHECK(v_slide == Approx(accel * 1.0).epsilon(0.03));
  CHECK(s_slide == Approx(0.5 * accel).epsilon(0.05));
}

TEST_CASE("simulator: passive motion does not gain energy", "[simulator][energy]") {
  Model model = free_body(1.5, Vector3d(0.1, 0.15, 0.05));
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1})
        model.add_contact_sphere("corner", 1, Vector3d(0.1 * sx, 0.15 * sy, 0.05 * sz), 0.02);
  sim::Simulator simulator(model, Environment::flat_ground(), sim::SimulatorParameters());
  VectorXd v(6);
  v << 2.0, -1.0, 3.0, 0.5, 0.2, 0.0;
  simulator.set_state(pose(rotation_exp<double>(Vector3d(0.3, 0.2, 0.1)), Vector3d(0, 0, 0.4)), v);
  const double E0 = mechanical_energy(model, simulator.q(), simulator.v());
  double E_max = E0;
  for (int i = 0; i < 2000; ++i) {
    simulator.step(VectorXd::Zero(6));
    E_max = std::max(E_max, mechanical_energy(model, simulator.q(), simulator.v()));
  }
  CHECK(E_max <= E0 * (1 + 2e-3));
  CHECK(mechanical_energy(model, simulator.q(), simulator.v()) < 0.5 * E0);
}

TEST_CASE("simulator: free flight conserves momentum", "[simulator]") {
  Model model = free_body(2.0, Vector3d(0.1, 0.2, 0.3));
  model.gravity.setZero();
  sim::Simulator simulator(model, Environment(), sim::SimulatorParameters());
  VectorXd v(6);
  v << 0.5, -1.0, 2.0, 0.3, 0.1, -0.2;
  simulator.set_state(pose(Eigen::Matrix3d::Identity(), Vector3d(0, 0, 1)), v);
  Data data(model);
  auto momentum = [&]() {
    forward_kinematics(model, data, simulator.q(), simulator.v());
    return Vector6<double>(centroidal_momentum(model, data));
  };
  const Vector6<double> h0 = momentum();
  for (int i = 0; i < 1000; ++i) simulator.step(VectorXd::Zero(6));
  const Vector6<double> h1 = momentum();
  CHECK((h1.tail<3>() - h0.tail<3>()).norm() < 1e-12);
  CHECK((h1.head<3>() - h0.head<3>()).norm() < 2e-3 * h0.head<3>().norm());
}

TEST_CASE("simulator: deep penetration and NaN stop with a clear error", "[simulator][errors]") {
  Model model = free_body(1.0, Vector3d(0.05, 0.05, 0.05));
  model.add_contact_sphere("ball", 1, Vector3d::Zero(), 0.05);
  sim::Simulator simulator(model, Environment::flat_ground(), sim::SimulatorParameters());
  simulator.set_state(pose(Eigen::Matrix3d::Identity(), Vector3d(0, 0, -0.2)), VectorXd::Zero(6));
  CHECK_THROWS_WITH(simulator.step(VectorXd::Zero(6)), Catch::Contains("penetrates"));
  VectorXd q_nan = pose(Eigen::Matrix3d::Identity(), Vector3d(0, 0, 1));
  q_nan[5] = std::nan("");
  CHECK_THROWS_AS(simulator.set_state(q_nan, VectorXd::Zero(6)), NumericalError);
  simulator.set_state(pose(Eigen::Matrix3d::Identity(), Vector3d(0, 0, 1)), VectorXd::Zero(6));
  VectorXd tau_nan = VectorXd::Zero(6);
  tau_nan[2] = std::nan("");
  CHECK_THROWS_AS(simulator.step(tau_nan), NumericalError);
  sim::SimulatorParameters bad;
  bad.time_step = -1;
  CHECK_THROWS_AS(sim::Simulator(model, Environment::flat_ground(), bad), ConfigError);
}

TEST_CASE("simulator PD: feedback sign, feed-forward and saturation", "[pd]") {
  // the one PD law of cimpc (sim::PdTarget): u = tau_ff - Kp (q + dt v+ - q_ref) - Kd (v+ - v_ref),
  // read back from applied_force() after one step from rest, without gravity or contact
  Model model = build_random_tree<double>(3, true, 4);
  model.gravity.setZero();
  model.effort_limit.setConstant(5.0);
  sim::SimulatorParameters params;
  const VectorXd q = neutral(model);
  VectorXd kp = VectorXd::Constant(model.nv, 100.0), kd = VectorXd::Constant(model.nv, 2.0);
  kp.head<6>().setZero();  // the base is not actuated
  kd.head<6>().setZero();
  sim::PdTarget target{q, VectorXd::Zero(model.nv), kp, kd};
  target.q_ref[7] += 0.01;  // first joint (q index 7 = v index 6)
  VectorXd tau_ff = VectorXd::Zero(model.nv);
  tau_ff[8] = 1.0;
  const auto applied_after_one_step = [&](const sim::PdTarget& pd) {
    sim::Simulator simulator(model, Environment(), params);
    simulator.set_state(q, VectorXd::Zero(model.nv));
    simulator.step(tau_ff, &pd);
    return VectorXd(simulator.applied_force());
  };
  const VectorXd u = applied_after_one_step(target);
  CHECK(u.head<6>().norm() == 0.0);
  CHECK(u[6] == Approx(100.0 * 0.01).epsilon(0.05));  // pulls toward the reference
  CHECK(u[8] == Approx(1.0).epsilon(0.05));           // feed-forward passes through
  // damping: a reference velocity pulls the joint along it
  sim::PdTarget moving = sim::PdTarget{q, VectorXd::Zero(model.nv), kp, kd};
  moving.v_ref[7] = 0.5;
  CHECK(applied_after_one_step(moving)[7] == Approx(2.0 * 0.5).epsilon(0.05));
  target.q_ref[7] += 1.0;
  CHECK(applied_after_one_step(target)[6] == 5.0);  // saturated at the effort limit
  sim::PdTarget short_gains = target;
  short_gains.kd = VectorXd::Zero(2);
  CHECK_THROWS_AS(applied_after_one_step(short_gains), DimensionError);
}
