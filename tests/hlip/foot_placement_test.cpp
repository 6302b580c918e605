#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include "cimpc/hlip/foot_placement.hpp"

using namespace cimpc::hlip;
using cimpc::Matrix2;
using cimpc::Quaternion4;
using cimpc::Vector2;

TEST_CASE("foot_placement: deadbeat error map is nilpotent", "[foot_placement]") {
  for (double t_dsp : {0.0, 0.05, 0.1}) {
    HlipParameters params;
    params.t_dsp = t_dsp;
    for (double z0 : {0.45, 0.62, 0.63}) {
      const HlipConstants c = compute_hlip_constants(z0, params);
      const Matrix2<double> M = s2s_error_map(c, deadbeat_gains(c));
      CHECK(M.norm() > 1e-3);               // not zero itself ...
      CHECK((M * M).norm() < 1e-12);        // ... but its square is
    }
  }
}

TEST_CASE("foot_placement: deadbeat returns to the orbit in two steps", "[foot_placement]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> perturb(-0.2, 0.2);
  const StepLimits wide{10.0, 10.0};
  for (double t_dsp : {0.0, 0.1}) {
    HlipParameters params;
    params.t_dsp = t_dsp;
    const HlipConstants c = compute_hlip_constants(0.62, params);
    const FeedbackGains gains = deadbeat_gains(c);
    for (int trial = 0; trial < 50; ++trial) {
      // sagittal P1 at vx = 0.4
      const double vx = 0.4;
      const Vector2<double> target = p1_orbit_pre_impact(vx, c);
      Vector2<double> x = target + Vector2<double>(perturb(rng), 2.0 * perturb(rng));
      for (int step = 0; step < 2; ++step) {
        const double u = clip_symmetric(foot_placement(p1_nominal_step(vx, c), x, target, gains),
                                        wide.ux_max)
                             .value;
        x = step_to_step(x, u, c);
      }
      CHECK((x - target).norm() < 1e-10);

      // lateral P2 at vy = 0.1: targets alternate between the left and right steps
      const double vy = 0.1;
      Foot swing = Foot::kLeft;
      Vector2<double> y = p2_orbit_pre_impact(p2_nominal_step(swing, vy, 0.3, c), vy, c) +
                          Vector2<double>(perturb(rng), 2.0 * perturb(rng));
      for (int step = 0; step < 2; ++step) {
        const double u_star = p2_nominal_step(swing, vy, 0.3, c);
        const Vector2<double> desired = p2_orbit_pre_impact(u_star, vy, c);
        y = step_to_step(y, foot_placement(u_star, y, desired, gains), c);
        swing = other_foot(swing);
      }
      const Vector2<double> desired_now =
          p2_orbit_pre_impact(p2_nominal_step(swing, vy, 0.3, c), vy, c);
      CHECK((y - desired_now).norm() < 1e-10);
    }
  }
}

TEST_CASE("foot_placement: one deadbeat step is not enough in general", "[foot_placement]") {
  const HlipConstants c = compute_hlip_constants(0.62, HlipParameters{});
  const Vector2<double> target = p1_orbit_pre_impact(0.3, c);
  Vector2<double> x = target + Vector2<double>(0.0, 0.1);
  x = step_to_step(x, foot_placement(p1_nominal_step(0.3, c), x, target, deadbeat_gains(c)), c);
  CHECK((x - target).norm() > 1e-3);
}

TEST_CASE("foot_placement: LQR gains stabilize the S2S map", "[foot_placement]") {
  const HlipConstants c = compute_hlip_constants(0.62, HlipParameters{});
  for (double r : {0.01, 1.0, 100.0}) {
    LqrWeights w;
    w.r_step = r;
    const FeedbackGains gains = lqr_gains(c, w);
    const Matrix2<double> M = s2s_error_map(c, gains);
    const double rho = M.eigenvalues().cwiseAbs().maxCoeff();
    CHECK(rho < 1.0);
    // cheap steps approach deadbeat: the position gain tends to 1
    if (r == 0.01) {
      CHECK(gains.kp == Approx(1.0).margin(0.05));
    }
  }
  LqrWeights bad;
  bad.r_step = 0.0;
  CHECK_THROWS_AS(lqr_gains(c, bad), cimpc::ConfigError);
  CHECK(feedback_gains(FootPlacementGain::kDeadbeat, c, LqrWeights{}).kd == Approx(c.kd));
}

TEST_CASE("foot_placement: step limits clip symmetrically and report", "[foot_placement]") {
  const StepLimits limits;  // 0.6, 0.4
  const auto big = clip_symmetric(0.75, limits.ux_max);
  CHECK(big.value == 0.6);
  CHECK(big.requested == 0.75);
  CHECK(big.clipped);
  const auto small = clip_symmetric(-0.45, limits.uy_max);
  CHECK(small.value == -0.4);
  CHECK(small.clipped);
  const auto inside = clip_symmetric(0.2, limits.uy_max);
  CHECK(inside.value == 0.2);
  CHECK_FALSE(inside.clipped);
}
