// The numeric leg IK (control/numeric_leg_ik.hpp) on a six-joint leg: it reaches poses the
// leg's own kinematics produce, and the reference generator uses it for every knot.

#include <catch2/catch.hpp>

#include <random>

#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/control/mpc_controller.hpp"
#include "cimpc/control/numeric_leg_ik.hpp"
#include "cimpc/io/biped_yaml.hpp"
#include "cimpc/io/urdf.hpp"

using namespace cimpc;

namespace {

const control::Biped& strider_roll() {
  static const control::Biped biped = [] {
    const BipedDescription d =
        io::load_biped_description(std::string(CIMPC_SOURCE_DIR) + "/examples/strider/strider_roll.yaml");
    return control::make_biped(io::load_urdf(d.urdf), d);
  }();
  return biped;
}

}  // namespace

TEST_CASE("numeric leg IK: a six-joint leg reaches the poses of its own kinematics", "[numeric_ik]") {
  const control::Biped& biped = strider_roll();
  REQUIRE(biped.layout.leg_size() == 6);
  control::NumericLegIk ik(biped);
  Data data(biped.model);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int solved = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const hlip::Foot side = trial % 2 ? hlip::Foot::kRight : hlip::Foot::kLeft;
    const BipedSideDescription& d = biped.description.sides[trial % 2];
    // a walking-like leg pose: knee bent, the rest near zero; flat foot (ankle undoes the leg)
    Eigen::VectorXd angles(6);
    // (inside the joint limits: the ankle pitch -(hip pitch + knee) stays within [-0.9, -0.2])
    angles << 0.2 * unit(rng), 0.1 * unit(rng), -0.45 + 0.15 * unit(rng), 1.0 + 0.2 * unit(rng), 0, 0;
    angles[4] = -(angles[2] + angles[3]);
    angles[5] = -angles[1];
    Eigen::VectorXd q = neutral(biped.model);
    for (int j = 0; j < 6; ++j) q[d.leg_q[j]] = angles[j];
    forward_kinematics(biped.model, data, q);
    update_frame_placements(biped.model, data);
    const Transform& X = data.X_WF[d.foot_frame_id];
    hlip::FootTarget target;
    target.p_T = X.p;
    target.relative_yaw = std::atan2(X.R(1, 0), X.R(0, 0));
    REQUIRE(X.R(2, 2) == Approx(1.0).margin(1e-9));  // flat: the target is reachable
    // from the standing pose's angles, as the generator's warm start would be
    Eigen::VectorXd start(6);
    for (int j = 0; j < 6; ++j) start[j] = biped.q_standing()[d.leg_q[j]];
    Eigen::VectorXd found = start;
    const hlip::IkStatus status = ik(side, target, hlip::IkFailurePolicy::kReportFailure, found);
    if (status == hlip::IkStatus::kSolved) ++solved;
    INFO("trial " << trial);
    CHECK(status == hlip::IkStatus::kSolved);
    for (int j = 0; j < 6; ++j) q[d.leg_q[j]] = found[j];
    forward_kinematics(biped.model, data, q);
    update_frame_placements(biped.model, data);
    CHECK((data.X_WF[d.foot_frame_id].p - target.p_T).norm() < 1e-8);
    CHECK((data.X_WF[d.foot_frame_id].R - X.R).norm() < 1e-8);
  }
  CHECK(solved == 40);
  // out of reach: reported, and under kClamp the best angles are kept
  hlip::FootTarget far;
  far.p_T = Eigen::Vector3d(0.0, 0.1, -2.0);
  Eigen::VectorXd angles = Eigen::VectorXd::Zero(6);
  CHECK(ik(hlip::Foot::kLeft, far, hlip::IkFailurePolicy::kReportFailure, angles) == hlip::IkStatus::kFailed);
  CHECK(ik(hlip::Foot::kLeft, far, hlip::IkFailurePolicy::kClamp, angles) == hlip::IkStatus::kClamped);
  CHECK(angles.allFinite());
}

TEST_CASE("numeric leg IK: the reference generator solves every knot with it", "[numeric_ik]") {
  const control::Biped& biped = strider_roll();
  control::WalkerParameters params = control::WalkerParameters::defaults();
  control::HlipReferencePlanner planner(biped, params, control::MpcController::reference_parameters(params, false));
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(biped.model.nv);
  hlip::HlipCommand command;
  command.vx = 0.3;  // a walking command: swing feet in the horizon
  const hlip::WholeBodyReference& ref = planner.plan(0.0, biped.q_standing(), v, command, 0.0);
  CHECK(ref.ik_failures == 0);
  CHECK(ref.ik_clamped == 0);
  REQUIRE(ref.hlip.q.size() == static_cast<std::size_t>(params.mpc.num_steps + 1));
  // every knot's feet where the targets put them (the model's own kinematics)
  Data data(biped.model);
  for (std::size_t k = 0; k < ref.hlip.q.size(); k += 5) {
    Eigen::VectorXd q = ref.hlip.q[k];
    // the IK's torso pose, before the generator overwrote the base from the command
    q.segment<4>(0) = ref.targets[k].quat_torso;
    q.segment<3>(4) = ref.targets[k].p_torso_W;
    forward_kinematics(biped.model, data, q);
    update_frame_placements(biped.model, data);
    INFO("knot " << k);
    CHECK((data.X_WF[biped.description.sides[0].foot_frame_id].p - ref.targets[k].p_left_foot_W).norm() < 1e-6);
    CHECK((data.X_WF[biped.description.sides[1].foot_frame_id].p - ref.targets[k].p_right_foot_W).norm() < 1e-6);
  }
}

TEST_CASE("numeric leg IK: a description says which IK its legs need", "[numeric_ik][errors]") {
  const auto error = [](const std::string& text) {
    try {
      io::read_biped_description(io::load_yaml_string(text, "robot.yaml"));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string five = "legs:\n  left: {joints: [a, b, c, d, e], foot: f}\n  right: {joints: [a, b, c, d, e], foot: f}\n";
  CHECK_THAT(error("leg_ik: numeric\n" + five), Catch::Contains("'legs.left.joints' has 5 names, expected 6"));
  CHECK_THAT(error("leg_ik: jacobian\n" + five), Catch::Contains("'leg_ik' has unknown value 'jacobian'"));
}
