#include <cmath>
#include <limits>

#include <catch2/catch.hpp>

#include "cimpc/hlip/reference_generator.hpp"
#include "test_utils/achilles_biped.hpp"

using namespace cimpc::hlip;
using cimpc::Matrix2;
using cimpc::Quaternion4;
using cimpc::Vector2;
using Vec3 = cimpc::Vector3<double>;
using VecX = cimpc::VectorX<double>;
namespace ach = cimpc::test::achilles;

namespace {

const LegGeometry kLegGeometry = ach::leg_geometry();
const BodyLayout kLayout = ach::layout();

// gait clock started from q's feet at t = 0, and the measured state at rest with the README's
// whole-body COM of q0
struct Setup {
  VecX q0 = ach::standing_configuration<double>();
  GaitClock clock;
  MeasuredState measured;
  Setup() {
    const auto feet = foot_poses_from_configuration<double>(q0, kLayout, kLegGeometry);
    clock = tick_gait_clock(GaitClock{}, 0.0, feet.first, feet.second, GaitParameters{});
    measured.q = q0;
    measured.v = VecX::Zero(ach::kNv);
    measured.p_com_W = Vec3(0.0064, 0.0, 0.6707);
    measured.v_com_W.setZero();
  }
};

}  // namespace

TEST_CASE("reference_generator: closed-form feet and COM point of q0 match the README", "[reference]") {
  const VecX q0 = ach::standing_configuration<double>();
  const auto feet = foot_poses_from_configuration<double>(q0, kLayout, kLegGeometry);
  CHECK((feet.first.p_W - Vec3(-0.0178, 0.0899, 0.0508)).cwiseAbs().maxCoeff() < 1e-4);
  CHECK((feet.second.p_W - Vec3(-0.0178, -0.0899, 0.0508)).cwiseAbs().maxCoeff() < 1e-4);
  CHECK(std::abs(feet.first.yaw) < 1e-6);
  CHECK((static_com_position<double>(q0, kLayout, kLegGeometry) - Vec3(-0.0027, 0.0, 0.6701))
            .cwiseAbs()
            .maxCoeff() < 1e-4);
  // the COM point is 0.619 m above the ankles: hence z0 = 0.62
  CHECK(static_com_position<double>(q0, kLayout, kLegGeometry).z() - feet.first.p_W.z() ==
        Approx(0.619).margin(5e-4));
}

TEST_CASE("reference_generator: standing reference at zero command", "[reference]") {
  const Setup s;
  ReferenceOptions options;
  const ReferenceTrajectory as_coded =
      make_standing_reference<double>(s.q0, 0.0, 0.0, HlipCommand{}, 0.0, options, kLayout, kLegGeometry);
  REQUIRE(as_coded.num_knots() == 21);
  for (int k = 0; k < 21; ++k) {
    const VecX& q = as_coded.q[static_cast<std::size_t>(k)];
    CHECK(q.segment<5>(ach::kLeftLegQ) == s.q0.segment<5>(ach::kLeftLegQ));
    CHECK(q.segment<5>(ach::kRightLegQ) == s.q0.segment<5>(ach::kRightLegQ));
    CHECK(q.segment<4>(ach::kLeftArmQ).isZero());  // as coded: arm reference 0
    CHECK(q.segment<4>(ach::kQuaternionQ) == Eigen::Vector4d(1, 0, 0, 0));
    CHECK(q.segment<3>(ach::kBasePositionQ).isApprox(Vec3(0.0, 0.0, 0.62 + 0.28)));
    CHECK(as_coded.v[static_cast<std::size_t>(k)].isZero());
  }
  // corrected height and standing arms reproduce q0 up to its 0.0062 rad base pitch
  options.conventions.arms = ArmReference::kStanding;
  options.conventions.base_height = BaseHeightConvention::kAnkleCorrected;
  const ReferenceTrajectory corrected =
      make_standing_reference<double>(s.q0, 0.0, 0.0, HlipCommand{}, 0.0, options, kLayout, kLegGeometry);
  const VecX& q = corrected.q.back();
  CHECK(q.tail<18>() == s.q0.tail<18>());
  CHECK(q(6) == Approx(0.9501).margin(2e-3));
  CHECK(q(6) - as_coded.q.back()(6) == Approx(0.05159));
  CHECK((q.head<4>() - s.q0.head<4>()).cwiseAbs().maxCoeff() <= 0.0031 + 1e-12);
}

TEST_CASE("reference_generator: zero command gives the standing reference", "[reference]") {
  const Setup s;
  ReferenceGeneratorParameters params = ach::reference_parameters();
  const WholeBodyReference ref =
      make_whole_body_reference(s.clock, s.measured, HlipCommand{}, s.q0, params);
  REQUIRE(ref.reference.num_knots() == 21);
  CHECK(ref.phi == 0.0);
  CHECK(ref.alpha == Approx(0.0067).margin(1e-4));
  CHECK(ref.ik_failures == 0);
  double worst = 0.0;
  for (std::size_t k = 0; k < 21; ++k) {
    const VecX dq = ref.reference.q[k] - ref.standing.q[k];
    // only alpha(0) of the HLIP difference remains, on the legs
    CHECK(dq.cwiseAbs().maxCoeff() <=
          ref.alpha * (ref.hlip.q[k] - ref.standing.q[k]).cwiseAbs().maxCoeff() + 1e-12);
    CHECK(dq.head<7>().isZero());  // base identical after the base overwrite
    worst = std::max(worst, dq.cwiseAbs().maxCoeff());
  }
  CHECK(worst < 0.01);  // rad

  // alpha forced to zero: exactly the standing pose q0 (legs, arms) at every knot, v = 0
  params.options.alpha_override = 0.0;
  params.options.conventions.arms = ArmReference::kStanding;
  params.options.conventions.base_height = BaseHeightConvention::kAnkleCorrected;
  const WholeBodyReference standing =
      make_whole_body_reference(s.clock, s.measured, HlipCommand{}, s.q0, params);
  for (std::size_t k = 0; k < 21; ++k) {
    CHECK(standing.reference.q[k].tail<18>() == s.q0.tail<18>());
    CHECK(standing.reference.q[k](6) == Approx(s.q0(6)).margin(2e-3));
    CHECK(standing.reference.v[k].isZero());
  }
}

TEST_CASE("reference_generator: HLIP legs put the feet on the task-space targets", "[reference]") {
  const Setup s;
  ReferenceGeneratorParameters params = ach::reference_parameters();
  params.options.alpha_override = 1.0;
  HlipCommand command;
  command.vx = 0.4;
  command.vy = 0.1;
  command.z0 = 0.55;
  const WholeBodyReference ref = make_whole_body_reference(s.clock, s.measured, command, s.q0, params);
  REQUIRE(ref.ik_failures == 0);
  for (std::size_t k = 0; k < ref.targets.size(); ++k) {
    const KnotTargets& t = ref.targets[k];
    const VecX& q = ref.hlip.q[k];
    for (Foot side : {Foot::kLeft, Foot::kRight}) {
      const LegAngles angles = closed_form_leg_angles<double>(q, kLayout, side);
      const LegPose leg = leg_forward_kinematics(angles, kLegGeometry);
      // IK torso pose (upright, yaw psi) composed with the closed-form leg FK
      const Vec3 p_foot = t.p_torso_W + internal::rot_z(t.yaw) * (kLegGeometry.hip_center_T(side) + leg.d_T);
      const Vec3& target = side == Foot::kLeft ? t.p_left_foot_W : t.p_right_foot_W;
      CHECK((p_foot - target).norm() < 1e-9);
      // flat foot: zero pitch relative to the torso
      CHECK(angles(2) + angles(3) + angles(4) == Approx(0.0).margin(1e-12));
      CHECK(angles(0) == Approx(0.0).margin(1e-12));
    }
    // COM point target z0 above the stance ankle level; torso 0.28 m above it
    CHECK(t.p_com_W.z() == Approx(0.55));
    CHECK(t.p_torso_W.z() == Approx(0.55 + 0.28));
  }
  // the blend with alpha = 1 keeps the HLIP legs and the standing (zero) arms
  CHECK(ref.reference.q[5].segment<5>(ach::kLeftLegQ) == ref.hlip.q[5].segment<5>(ach::kLeftLegQ));
  CHECK(ref.reference.q[5].segment<4>(ach::kLeftArmQ).isZero());
}

TEST_CASE("reference_generator: forward-difference velocities and base from commands", "[reference]") {
  const Setup s;
  ReferenceGeneratorParameters params = ach::reference_parameters();
  params.options.alpha_override = 1.0;
  HlipCommand command;
  command.vx = 0.3;
  command.vy = -0.1;
  const WholeBodyReference ref = make_whole_body_reference(s.clock, s.measured, command, s.q0, params);
  const double dt = params.options.dt;
  const std::size_t n = ref.hlip.q.size();
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const VecX dq = (ref.hlip.q[k + 1] - ref.hlip.q[k]) / dt;
    CHECK((ref.hlip.v[k].tail<18>() - dq.tail<18>()).cwiseAbs().maxCoeff() < 1e-12);
    // scripted base: identity quaternion, moving at the world-frame command, zero angular rate
    CHECK(ref.reference.q[k].head<4>() == Eigen::Vector4d(1, 0, 0, 0));
    CHECK(ref.reference.q[k](4) == Approx(0.3 * dt * k).margin(1e-12));
    CHECK(ref.reference.q[k](5) == Approx(-0.1 * dt * k).margin(1e-12));
    CHECK(ref.reference.v[k].segment<3>(ach::kBaseLinearV).isApprox(Vec3(0.3, -0.1, 0.0)));
    CHECK(ref.reference.v[k].head<3>().isZero());
  }
  CHECK(ref.hlip.v[n - 1] == ref.hlip.v[n - 2]);
}

TEST_CASE("reference_generator: gamepad mode turns the base quaternion", "[reference]") {
  Setup s;
  s.clock.yaw_stance = 0.3;
  ReferenceGeneratorParameters params = ach::reference_parameters();
  params.options.base_mode = BaseReferenceMode::kGamepad;
  HlipCommand command;
  command.vx = 0.2;
  command.wz = 0.4;
  const WholeBodyReference faithful = make_whole_body_reference(s.clock, s.measured, command, s.q0, params);
  params.options.conventions.base_angular_velocity = BaseAngularVelocity::kFromBaseReference;
  const WholeBodyReference turning = make_whole_body_reference(s.clock, s.measured, command, s.q0, params);
  for (std::size_t k = 0; k < 21; ++k) {
    const double yaw = 0.3 + 0.4 * 0.05 * static_cast<double>(k);
    CHECK((faithful.reference.q[k].head<4>() - internal::yaw_quaternion(yaw)).norm() < 1e-12);
    // velocity command rotated by psi_st
    CHECK(faithful.reference.v[k](3) == Approx(0.2 * std::cos(0.3)));
    CHECK(faithful.reference.v[k](4) == Approx(0.2 * std::sin(0.3)));
    // as coded the angular-velocity reference stays zero even while turning
    CHECK(faithful.reference.v[k].head<3>().isZero());
    CHECK(turning.reference.v[k].head<3>().isApprox(Vec3(0.0, 0.0, 0.4), 1e-9));
  }
}

TEST_CASE("reference_generator: planned turns rotate footholds, feet and base together", "[reference]") {
  Setup s;
  s.clock.yaw_stance = 0.2;
  s.clock.phase = 0.1;
  ReferenceGeneratorParameters params = ach::reference_parameters();
  params.options.alpha_override = 1.0;
  HlipCommand command;
  command.vx = 0.3;
  command.wz = 0.35;
  // the two switches go together; one without the other is refused
  params.options.base_mode = BaseReferenceMode::kTurning;
  CHECK_THROWS_AS(make_whole_body_reference(s.clock, s.measured, command, s.q0, params),
                  cimpc::ConfigError);
  params.hlip.plan_turns = true;
  params.options.conventions.base_angular_velocity = BaseAngularVelocity::kFromBaseReference;
  const WholeBodyReference ref = make_whole_body_reference(s.clock, s.measured, command, s.q0, params);
  REQUIRE(ref.ik_failures == 0);
  REQUIRE(ref.ik_clamped == 0);
  const double dt = params.options.dt, t_ssp = params.hlip.hlip.t_ssp;
  // step j lives in a frame turned by wz j T_SSP; its step vector is rotated with it
  for (std::size_t j = 0; j < ref.plan.steps.size(); ++j) {
    const PlannedStep& step = ref.plan.steps[j];
    CHECK(step.yaw == Approx(0.2 + 0.35 * t_ssp * static_cast<double>(j)));
    const Eigen::Vector2d u_local = internal::rot_2d(step.yaw).transpose() * step.u_W;
    CHECK((u_local - step.decision.u_local()).norm() < 1e-12);
  }
  for (std::size_t k = 0; k < ref.targets.size(); ++k) {
    const KnotTargets& t = ref.targets[k];
    // one continuous heading psi(t) = psi_st + wz (phase + t) for the IK torso and the base
    const double yaw = 0.2 + 0.35 * (0.1 + dt * static_cast<double>(k));
    CHECK(t.yaw == Approx(yaw).margin(1e-12));
    CHECK((ref.hlip.q[k].head<4>() - internal::yaw_quaternion(yaw)).norm() < 1e-12);
    CHECK(ref.hlip.v[k].head<3>().isApprox(Vec3(0.0, 0.0, 0.35), 1e-9));
    // base velocity along the heading
    CHECK(ref.hlip.v[k](3) == Approx(0.3 * std::cos(yaw)).margin(1e-12));
    CHECK(ref.hlip.v[k](4) == Approx(0.3 * std::sin(yaw)).margin(1e-12));
    for (Foot side : {Foot::kLeft, Foot::kRight}) {
      // the leg angles put each foot on its target with its planned heading (hip yaw != 0)
      const LegPose leg = leg_forward_kinematics(closed_form_leg_angles<double>(ref.hlip.q[k], kLayout, side), kLegGeometry);
      const Vec3 p_foot = t.p_torso_W + internal::rot_z(t.yaw) * (kLegGeometry.hip_center_T(side) + leg.d_T);
      const Vec3& target = side == Foot::kLeft ? t.p_left_foot_W : t.p_right_foot_W;
      CHECK((p_foot - target).norm() < 1e-9);
      const Vec3 foot_x_W = internal::rot_z(t.yaw) * leg.foot_x_T();
      const double foot_yaw = side == Foot::kLeft ? t.left_foot_yaw : t.right_foot_yaw;
      CHECK(std::atan2(foot_x_W.y(), foot_x_W.x()) == Approx(foot_yaw).margin(1e-9));
      CHECK(foot_x_W.z() == Approx(0.0).margin(1e-9));  // still flat
    }
  }
  // base position integrated along the turning heading: the arc, not the chord
  const double t_end = dt * params.options.num_intervals, psi0 = 0.2 + 0.35 * 0.1;
  const double x_arc = 0.3 / 0.35 * (std::sin(psi0 + 0.35 * t_end) - std::sin(psi0));
  const double y_arc = -0.3 / 0.35 * (std::cos(psi0 + 0.35 * t_end) - std::cos(psi0));
  CHECK(ref.hlip.q.back()(4) - s.q0(4) == Approx(x_arc).margin(1e-12));
  CHECK(ref.hlip.q.back()(5) - s.q0(5) == Approx(y_arc).margin(1e-12));
  // without planned turns every knot keeps psi_st and zero hip yaw (as coded)
  ReferenceGeneratorParameters faithful = ach::reference_parameters();
  faithful.options.alpha_override = 1.0;
  const WholeBodyReference straight = make_whole_body_reference(s.clock, s.measured, command, s.q0, faithful);
  for (const KnotTargets& t : straight.targets) {
    CHECK(t.yaw == 0.2);
    CHECK(t.left_foot_yaw == 0.2);
    CHECK(t.right_foot_yaw == 0.2);
  }
}

TEST_CASE("reference_generator: IK failures follow the chosen handling", "[reference]") {
  const Setup s;
  ReferenceGeneratorParameters params = ach::reference_parameters();
  params.options.alpha_override = 1.0;
  params.geometry.max_reach_fraction = 0.7;  // 0.385 m: every knot is out of reach
  const WholeBodyReference reuse =
      make_whole_body_reference(s.clock, s.measured, HlipCommand{}, s.q0, params);
  CHECK(reuse.ik_failures == 42);
  // nothing to reuse yet: the standing legs; then every knot reuses them
  for (const VecX& q : reuse.hlip.q) {
    CHECK(q.segment<5>(ach::kLeftLegQ) == s.q0.segment<5>(ach::kLeftLegQ));
  }
  // with the previous tick's last solution, that one is reused
  const LegAngles previous_left(0.0, 0.1, -0.5, 1.0, -0.5);
  const LegAngles previous_right(0.0, -0.1, -0.4, 0.9, -0.5);
  const WholeBodyReference reuse_previous = make_whole_body_reference(
      s.clock, s.measured, HlipCommand{}, s.q0, params, std::make_pair(previous_left, previous_right));
  CHECK(reuse_previous.hlip.q[7].segment<5>(ach::kRightLegQ) == previous_right);
  CHECK(reuse_previous.last_legs.first == previous_left);

  params.options.conventions.ik_failure = IkFailureHandling::kClamp;
  const WholeBodyReference clamped =
      make_whole_body_reference(s.clock, s.measured, HlipCommand{}, s.q0, params);
  CHECK(clamped.ik_failures == 0);
  CHECK(clamped.ik_clamped == 42);
  for (const VecX& q : clamped.hlip.q) {
    const LegPose leg = leg_forward_kinematics(LegAngles(q.segment<5>(ach::kLeftLegQ)), params.geometry);
    CHECK(leg.d_T.norm() == Approx(params.geometry.max_reach()).margin(1e-9));
  }
}

TEST_CASE("reference_generator: blend mixes base and legs only", "[reference]") {
  ReferenceTrajectory a, b;
  a.q.assign(2, VecX::Constant(ach::kNq, 1.0));
  a.v.assign(2, VecX::Constant(ach::kNv, 1.0));
  b.q.assign(2, VecX::Constant(ach::kNq, 3.0));
  b.v.assign(2, VecX::Constant(ach::kNv, 3.0));
  const ReferenceTrajectory mixed = blend_references(0.25, a, b, kLayout);
  const VecX& q = mixed.q[1];
  const VecX& v = mixed.v[1];
  CHECK(q(4) == Approx(2.5));                           // base position
  CHECK(q.segment<5>(ach::kLeftLegQ).isConstant(2.5));  // legs
  CHECK(q.segment<5>(ach::kRightLegQ).isConstant(2.5));
  CHECK(q.segment<4>(ach::kLeftArmQ).isConstant(3.0));  // arms from the standing reference
  CHECK(q.segment<4>(ach::kRightArmQ).isConstant(3.0));
  CHECK(q.head<4>().norm() == Approx(1.0));             // renormalized quaternion
  CHECK(v.head<11>().isConstant(2.5));
  CHECK(v.segment<5>(ach::kRightLegV).isConstant(2.5));
  CHECK(v.segment<4>(ach::kLeftArmQ - 1).isConstant(3.0));
  CHECK_THROWS_AS(blend_references(1.5, a, b, kLayout), cimpc::Error);
}

TEST_CASE("reference_generator: inputs are checked and commands clipped", "[reference]") {
  Setup s;
  const ReferenceGeneratorParameters params = ach::reference_parameters();
  HlipCommand command;
  command.vx = 1.2;
  const WholeBodyReference ref = make_whole_body_reference(s.clock, s.measured, command, s.q0, params);
  CHECK(ref.plan.command.vx_clipped);
  CHECK(ref.plan.command.command.vx == 0.7);
  CHECK(ref.reference.v[0](3) == 0.7);

  MeasuredState bad = s.measured;
  bad.v(3) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(make_whole_body_reference(s.clock, bad, HlipCommand{}, s.q0, params),
                    Catch::Contains("measured.v"));
  bad = s.measured;
  bad.q.resize(20);
  CHECK_THROWS_AS(make_whole_body_reference(s.clock, bad, HlipCommand{}, s.q0, params),
                  cimpc::DimensionError);
  VecX q = s.q0;
  q(0) = 2.0;
  CHECK_THROWS_AS(foot_poses_from_configuration<double>(q, kLayout, kLegGeometry), cimpc::Error);
}
