#include <catch2/catch.hpp>

#include <random>

#include "cimpc/algorithm/inverse_kinematics.hpp"
#include "cimpc/cimpc.hpp"
#include "test_utils/achilles_biped.hpp"
#include "cimpc/hlip/leg_inverse_kinematics.hpp"
#include "cimpc/io/urdf.hpp"
#include "test_utils/models.hpp"

using namespace cimpc;
using Eigen::VectorXd;

namespace {

// ankle target of the left leg in the torso frame from the model's own kinematics
struct LegTarget {
  Eigen::Vector3d d_T, foot_x_T;
};

LegTarget model_leg_target(const Model& model, Data& data, const VectorXd& q) {
  forward_kinematics(model, data, q);
  update_frame_placements(model, data);
  const Transform X_WT = data.X_WF[model.frame_id("torso")];
  const Transform X_WH = data.X_WF[model.frame_id("left_hip_center")];
  const Transform X_WA = data.X_WF[model.frame_id("left_foot")];
  return {X_WT.R.transpose() * (X_WA.p - X_WH.p), X_WT.R.transpose() * X_WA.R.col(0)};
}

VectorXd standing_base(const Model& model) {
  VectorXd q = neutral(model);
  q[6] = 1.0;
  return q;
}

}  // namespace

TEST_CASE("closed-form leg IK inverts the model's kinematics of the Achilles leg", "[ik][achilles]") {
  const Model model = io::load_urdf(test::achilles_urdf_path());
  Data data(model);
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const hlip::LegGeometry geometry = test::achilles::leg_geometry();
  int checked = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    VectorXd q = standing_base(model);
    // random leg angles well inside the limits (knee bent, away from singular stretch)
    const double lo[5] = {-0.8, -0.5, -1.2, 0.2, -0.8}, hi[5] = {0.8, 0.5, 1.0, 1.8, 0.8};
    for (int j = 0; j < 5; ++j) q[7 + j] = lo[j] + (hi[j] - lo[j]) * unit(rng);
    const LegTarget target = model_leg_target(model, data, q);
    const auto ik = hlip::leg_inverse_kinematics<double>(target.d_T, target.foot_x_T, geometry);
    if (ik.status != hlip::IkStatus::kSolved) continue;
    VectorXd q_ik = q;
    q_ik.segment<5>(7) = ik.q;
    const LegTarget reached = model_leg_target(model, data, q_ik);
    CHECK((reached.d_T - target.d_T).norm() < 1e-9);
    CHECK((reached.foot_x_T - target.foot_x_T).norm() < 1e-9);
    ++checked;
  }
  CHECK(checked > 900);
}

TEST_CASE("closed-form leg IK recovers the leg angles of q0 on the model", "[ik][achilles]") {
  const Model model = io::load_urdf(test::achilles_urdf_path());
  Data data(model);
  VectorXd q = standing_base(model);
  q.segment<5>(7) << 0.0, -0.0002, -0.4752, 1.0012, -0.5245;
  const LegTarget target = model_leg_target(model, data, q);
  const auto ik = hlip::leg_inverse_kinematics<double>(target.d_T, target.foot_x_T, test::achilles::leg_geometry());
  CHECK((ik.q - q.segment<5>(7)).norm() < 1e-9);
}

TEST_CASE("damped-Newton IK reaches reachable foot poses and reports unreachable ones", "[ik]") {
  const Model model = io::load_urdf(test::achilles_urdf_path());
  Data data(model);
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const std::vector<int> left_leg = {6, 7, 8, 9, 10};
  const int foot = model.frame_id("left_foot");
  for (int trial = 0; trial < 20; ++trial) {
    VectorXd q_goal = standing_base(model);
    q_goal.segment<5>(7) << 0.3 * unit(rng), 0.2 * unit(rng), -0.5 + 0.3 * unit(rng),
        1.0 + 0.3 * unit(rng), -0.5 + 0.3 * unit(rng);
    forward_kinematics(model, data, q_goal);
    update_frame_placements(model, data);
    const Transform X_target = data.X_WF[foot];
    VectorXd q_start = standing_base(model);
    q_start.segment<5>(7) << 0.0, 0.0, -0.4, 0.9, -0.5;
    const InverseKinematicsResult ik = frame_inverse_kinematics(model, data, q_start, foot, X_target, left_leg);
    CHECK(ik.converged);
    forward_kinematics(model, data, ik.q);
    update_frame_placements(model, data);
    CHECK((data.X_WF[foot].p - X_target.p).norm() < 1e-9);
  }
  // a foot 2 m below the hip cannot be reached: not converged, best effort returned
  Transform far;
  far.p = Eigen::Vector3d(0, 0.09, -1.5);
  const InverseKinematicsResult ik = frame_inverse_kinematics(model, data, standing_base(model), foot, far, left_leg);
  CHECK_FALSE(ik.converged);
  CHECK(std::isfinite(ik.error));
  CHECK_THROWS_WITH(frame_inverse_kinematics(model, data, standing_base(model), foot, far, std::vector<int>{}),
                    Catch::Contains("no free"));
}
