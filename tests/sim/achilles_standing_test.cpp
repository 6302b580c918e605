#include <catch2/catch.hpp>

#include "cimpc/cimpc.hpp"
#include "cimpc/io/urdf.hpp"
#include "cimpc/sim/simulator.hpp"
#include "test_utils/models.hpp"

using namespace cimpc;
using Eigen::VectorXd;

namespace {

// the paper's joint PD gains (its parameter file: examples/achilles/walker.yaml `pd:`), per
// velocity index
struct Gains {
  VectorXd kp, kd;
};
Gains paper_gains(const Model& model) {
  Gains gains{VectorXd::Zero(model.nv), VectorXd::Zero(model.nv)};
  const double leg_kp[5] = {800, 800, 800, 900, 150}, leg_kd[5] = {10, 10, 10, 10, 1};
  const double arm_kp[4] = {100, 100, 100, 100}, arm_kd[4] = {5, 5, 5, 5};
  for (int side = 0; side < 2; ++side) {
    const int leg = 6 + 9 * side, arm = leg + 5;
    for (int j = 0; j < 5; ++j) {
      gains.kp[leg + j] = leg_kp[j];
      gains.kd[leg + j] = leg_kd[j];
    }
    for (int j = 0; j < 4; ++j) {
      gains.kp[arm + j] = arm_kp[j];
      gains.kd[arm + j] = arm_kd[j];
    }
  }
  return gains;
}

}  // namespace

TEST_CASE("achilles stands on q0 under implicit PD for 2 s without falling or slipping", "[simulator][achilles]") {
  const Model model = io::load_urdf(test::achilles_urdf_path());
  sim::Simulator simulator(model, Environment::flat_ground(), sim::SimulatorParameters());
  const Gains gains = paper_gains(model);
  const VectorXd q0 = test::achilles_q0();
  const sim::Simulator::PdTarget target{q0, VectorXd::Zero(model.nv), gains.kp, gains.kd};
  simulator.set_state(q0, VectorXd::Zero(model.nv));
  const VectorXd zero = VectorXd::Zero(model.nv);
  Data data(model);
  auto foot_positions = [&]() {
    forward_kinematics(model, data, simulator.q());
    update_frame_placements(model, data);
    Eigen::Matrix<double, 3, 2> feet;
    feet.col(0) = data.X_WF[model.frame_id("left_foot")].p;
    feet.col(1) = data.X_WF[model.frame_id("right_foot")].p;
    return feet;
  };
  // settle, then hold
  for (int i = 0; i < 500; ++i) simulator.step(zero, &target);
  const VectorXd q_settled = simulator.q();
  const auto feet_settled = foot_positions();
  // a step with four contacts and PD allocates nothing (Eigen's runtime guard)
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 500; ++i) simulator.step(zero, &target);
  Eigen::internal::set_is_malloc_allowed(true);
  for (int i = 0; i < 1000; ++i) simulator.step(zero, &target);
  CHECK(std::abs(simulator.q()[6] - q0[6]) < 0.01);  // base height near the published pose
  // PD to a fixed pose leaves a lightly damped sagittal sway about the ankles (ankle Kd = 1):
  // bounded, with no lateral drift and no yaw
  CHECK(std::abs(simulator.q()[4] - q_settled[4]) < 0.03);
  CHECK(std::abs(simulator.q()[5]) < 1e-4);
  CHECK(std::abs(simulator.q()[3]) < 1e-4);
  CHECK((foot_positions() - feet_settled).cwiseAbs().maxCoeff() < 1e-3);  // no foot slip
  int in_contact = 0;
  for (const auto& c : simulator.contacts()) in_contact += c.active ? 1 : 0;
  CHECK(in_contact == 4);  // heels and toes, no hands
}
