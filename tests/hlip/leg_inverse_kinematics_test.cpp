#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "cimpc/hlip/leg_inverse_kinematics.hpp"
#include "test_utils/achilles_biped.hpp"

using namespace cimpc::hlip;
using Vec3 = cimpc::Vector3<double>;
using Mat3 = cimpc::Matrix3<double>;

namespace {

const LegGeometry kGeometry = cimpc::test::achilles::leg_geometry();

// independent reference: the leg joint chain of examples/achilles/achilles.urdf, composed joint by joint
// (origin offset in the parent, then the rotation about the joint axis)
struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
};
Pose urdf_leg_chain(const LegAngles& q, Foot side) {
  const double s = side == Foot::kLeft ? 1.0 : -1.0;
  const Vec3 offsets[5] = {{0, s * 0.090, -0.334}, {-0.055, 0, -0.083}, {0.055, s * 0.0395, 0},
                           {0, -s * 0.0395, -0.275}, {0, 0, -0.275}};
  const Vec3 axes[5] = {Vec3::UnitZ(), Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitY(), Vec3::UnitY()};
  Pose X;
  for (int i = 0; i < 5; ++i) {
    X.p += X.R * offsets[i];
    X.R = X.R * Eigen::AngleAxisd(q(i), axes[i]).toRotationMatrix();
  }
  return X;
}

LegAngles random_angles(std::mt19937& rng) {
  LegAngles q;
  for (int i = 0; i < 5; ++i) {
    // stay 0.02 rad inside the limits, and away from the knee's straight-leg end
    const double lo = kGeometry.lower_limits(i) + (i == 3 ? 0.1 : 0.02);
    const double hi = kGeometry.upper_limits(i) - 0.02;
    q(i) = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

}  // namespace

TEST_CASE("leg_inverse_kinematics: closed-form FK equals the URDF joint chain", "[leg_ik]") {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const LegAngles q = random_angles(rng);
    for (Foot side : {Foot::kLeft, Foot::kRight}) {
      const Pose X = urdf_leg_chain(q, side);
      const LegPose fk = leg_forward_kinematics(q, kGeometry);
      CHECK((kGeometry.hip_center_T(side) + fk.d_T - X.p).norm() < 1e-14);
      CHECK((fk.R_TF - X.R).norm() < 1e-14);
    }
  }
}

TEST_CASE("leg_inverse_kinematics: recovers the leg angles of q0", "[leg_ik]") {
  const LegAngles left(0.0000, -0.0002, -0.4752, 1.0012, -0.5245);
  const LegAngles right(-0.0000, 0.0002, -0.4752, 1.0012, -0.5245);
  for (const LegAngles& q0 : {left, right}) {
    const LegPose fk = leg_forward_kinematics(q0, kGeometry);
    const LegIkResult ik = leg_inverse_kinematics(fk.d_T, Vec3(fk.foot_x_T()), kGeometry);
    CHECK(ik.status == IkStatus::kSolved);
    CHECK((ik.q - q0).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("leg_inverse_kinematics: FK(IK(y)) == y on 2000 random reachable targets", "[leg_ik]") {
  std::mt19937 rng(2024);
  double worst_position = 0.0, worst_axis = 0.0, worst_angle = 0.0;
  for (int trial = 0; trial < 2000; ++trial) {
    const LegAngles q = random_angles(rng);
    const LegPose target = leg_forward_kinematics(q, kGeometry);
    const LegIkResult ik =
        leg_inverse_kinematics(target.d_T, Vec3(target.foot_x_T()), kGeometry,
                               IkFailurePolicy::kThrow);
    REQUIRE(ik.status == IkStatus::kSolved);
    const LegPose back = leg_forward_kinematics(ik.q, kGeometry);
    worst_position = std::max(worst_position, (back.d_T - target.d_T).norm());
    worst_axis = std::max(worst_axis, (back.foot_x_T() - target.foot_x_T()).norm());
    worst_angle = std::max(worst_angle, (ik.q - q).cwiseAbs().maxCoeff());
  }
  CHECK(worst_position < 1e-9);
  CHECK(worst_axis < 1e-9);
  CHECK(worst_angle < 1e-9);  // the branch choice (a_y > 0, knee >= 0) is unique in the limits
}

// the example of docs/method/hlip.md#closed-form-leg-ik
TEST_CASE("leg_inverse_kinematics: flat-foot examples", "[leg_ik]") {
  // feet 0.15 m to the side of the COM point, COM point z0 above the ankle
  const auto solve = [](double z0) {
    const Vec3 p_foot_com(0.0, 0.15, -z0);
    const Vec3 d = p_foot_com + kGeometry.static_com_T - kGeometry.hip_center_T(Foot::kLeft);
    return leg_inverse_kinematics(d, Vec3(Vec3::UnitX()), kGeometry);
  };
  const LegIkResult high = solve(0.62);
  CHECK(high.status == IkStatus::kSolved);
  CHECK(high.q(0) == Approx(0.0).margin(1e-12));
  CHECK(high.q(1) == Approx(0.124).margin(1e-3));
  // three-decimal values; pitch and ankle agree to 2.5 mrad
  CHECK(high.q(2) == Approx(-0.480).margin(3e-3));
  CHECK(high.q(3) == Approx(0.969).margin(1e-3));
  CHECK(high.q(4) == Approx(-0.489).margin(3e-3));
  CHECK(high.q(4) == Approx(-(high.q(2) + high.q(3))).margin(1e-12));  // flat foot
  CHECK(solve(0.45).q(3) == Approx(1.906).margin(1e-3));
  CHECK(kGeometry.min_reach() == Approx(0.2972).margin(1e-4));
}

TEST_CASE("leg_inverse_kinematics: unreachable targets follow the policy", "[leg_ik]") {
  const Vec3 x_hat = Vec3::UnitX();
  const Vec3 too_far(0.3, 0.0, -0.5);     // |d| = 0.583 > 0.999 * 0.55
  const Vec3 too_close(0.0, 0.0, -0.25);  // |d| = 0.25 < 0.297, the knee would pass 2 rad

  // kClamp: the leg length is clamped, the result reports it, angles are in their limits
  const LegIkResult far = leg_inverse_kinematics(too_far, x_hat, kGeometry, IkFailurePolicy::kClamp);
  CHECK(far.status == IkStatus::kClamped);
  CHECK(far.reach_clamped);
  CHECK(far.leg_length == Approx(too_far.norm()));
  const LegPose reached = leg_forward_kinematics(far.q, kGeometry);
  CHECK(reached.d_T.norm() == Approx(kGeometry.max_reach()).margin(1e-12));
  CHECK((reached.d_T.normalized() - too_far.normalized()).norm() < 1e-9);  // same direction
  const LegIkResult close =
      leg_inverse_kinematics(too_close, x_hat, kGeometry, IkFailurePolicy::kClamp);
  CHECK(close.status == IkStatus::kClamped);
  CHECK(close.q(3) == Approx(2.0).margin(1e-9));
  CHECK(leg_forward_kinematics(close.q, kGeometry).d_T.norm() ==
        Approx(kGeometry.min_reach()).margin(1e-12));

  // kReportFailure: all-zero angles and kFailed, like the original solver
  const LegIkResult failed =
      leg_inverse_kinematics(too_far, x_hat, kGeometry, IkFailurePolicy::kReportFailure);
  CHECK(failed.status == IkStatus::kFailed);
  CHECK(failed.q.isZero());
  CHECK(leg_inverse_kinematics(too_close, x_hat, kGeometry, IkFailurePolicy::kReportFailure)
            .status == IkStatus::kFailed);

  // kThrow: a named error
  CHECK_THROWS_WITH(leg_inverse_kinematics(too_far, x_hat, kGeometry, IkFailurePolicy::kThrow),
                    Catch::Contains("leg length"));

  // a reachable target with an angle beyond its limit: clamped (kClamp) or flagged only
  const Vec3 sideways = Vec3(0.0, 0.35, -0.3);  // needs hip roll ~0.86 ... within limits
  CHECK_FALSE(leg_inverse_kinematics(sideways, x_hat, kGeometry).outside_limits);
  const Vec3 up_sideways = Vec3(0.0, 0.45, -0.1);  // hip roll atan2(0.45, 0.1) = 1.35 > 1
  const LegIkResult roll_clamped = leg_inverse_kinematics(up_sideways, x_hat, kGeometry);
  CHECK(roll_clamped.status == IkStatus::kClamped);
  CHECK(roll_clamped.outside_limits);
  CHECK(roll_clamped.q(1) == 1.0);
  const LegIkResult roll_flagged =
      leg_inverse_kinematics(up_sideways, x_hat, kGeometry, IkFailurePolicy::kReportFailure);
  CHECK(roll_flagged.status == IkStatus::kSolved);
  CHECK(roll_flagged.outside_limits);
  CHECK(roll_flagged.q(1) > 1.0);

  // the foot axis along the leg is degenerate
  CHECK(leg_inverse_kinematics(Vec3(0, 0, -0.45), Vec3(0, 0, 1), kGeometry,
                               IkFailurePolicy::kReportFailure)
            .status == IkStatus::kFailed);
}

TEST_CASE("leg_inverse_kinematics: non-finite inputs raise a named error", "[leg_ik]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(leg_inverse_kinematics(Vec3(nan, 0, -0.4), Vec3(Vec3::UnitX()), kGeometry),
                  cimpc::NumericalError);
  CHECK_THROWS_WITH(leg_inverse_kinematics(Vec3(0, 0, -0.4), Vec3(nan, 0, 0), kGeometry),
                    Catch::Contains("foot_x_T"));
  CHECK_THROWS_AS(leg_inverse_kinematics(Vec3(0, 0, -0.4), Vec3(Vec3::Zero()), kGeometry),
                  cimpc::Error);
}

TEST_CASE("leg_inverse_kinematics: float and double agree", "[leg_ik]") {
  const LegAngles q(0.1, -0.2, -0.6, 1.1, -0.4);
  const LegGeometryTpl<float> geometry_f = cimpc::test::achilles::leg_geometry<float>();
  const LegPoseTpl<float> fk = leg_forward_kinematics(LegAnglesTpl<float>(q.cast<float>()), geometry_f);
  const LegIkResultTpl<float> ik =
      leg_inverse_kinematics(fk.d_T, cimpc::Vector3<float>(fk.foot_x_T()), geometry_f);
  CHECK((ik.q.cast<double>() - q).cwiseAbs().maxCoeff() < 1e-3);
}
