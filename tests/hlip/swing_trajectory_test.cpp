#include <limits>

#include <catch2/catch.hpp>

#include "cimpc/hlip/swing_trajectory.hpp"

using namespace cimpc::hlip;
using Vec3 = cimpc::Vector3<double>;

namespace {
const Vec3 kStart(0.1, 0.2, 0.03);  // measured lift-off point, off the ground
const Vec3 kEnd(0.4, -0.1, 0.0);
constexpr double kT = 0.35;
}  // namespace

TEST_CASE("swing_trajectory: endpoints, tangency and apex, orders 5 and 7", "[swing]") {
  for (int order : {5, 7}) {
    for (double z_off : {0.0, 0.02}) {
      SwingParameters params;
      params.bezier_order = order;
      params.ground_offset = z_off;
      const SwingSample s0 = swing_foot_trajectory(kStart, kEnd, 0.0, kT, params);
      const SwingSample s1 = swing_foot_trajectory(kStart, kEnd, kT, kT, params);
      // endpoints: xy at the lift-off and target points, z at the ground offset (start z ignored)
      CHECK((s0.position.head<2>() - kStart.head<2>()).norm() < 1e-14);
      CHECK((s1.position.head<2>() - kEnd.head<2>()).norm() < 1e-14);
      CHECK(s0.position.z() == Approx(z_off).margin(1e-14));
      CHECK(s1.position.z() == Approx(z_off).margin(1e-14));
      // zero velocity at both ends; zero acceleration too for order 7
      CHECK(s0.velocity.norm() < 1e-12);
      CHECK(s1.velocity.norm() < 1e-12);
      if (order == 7) {
        CHECK(s0.acceleration.norm() < 1e-10);
        CHECK(s1.acceleration.norm() < 1e-10);
      } else {
        CHECK(s0.acceleration.norm() > 1e-3);
      }
      // apex: mid-swing height h (+ the as-coded share of z_off), a maximum with zero z speed
      const SwingSample mid = swing_foot_trajectory(kStart, kEnd, kT / 2, kT, params);
      const double share = order == 7 ? 44.0 / 64.0 : 10.0 / 16.0;
      CHECK(mid.position.z() == Approx(params.apex_height + share * z_off).margin(1e-14));
      CHECK(mid.velocity.z() == Approx(0.0).margin(1e-12));
      CHECK(mid.acceleration.z() < 0.0);
      for (double phase = 0.0; phase <= kT; phase += kT / 50) {
        CHECK(swing_foot_trajectory(kStart, kEnd, phase, kT, params).position.z() <=
              mid.position.z() + 1e-14);
      }
      // mid-swing xy is the midpoint
      CHECK((mid.position.head<2>() - 0.5 * (kStart + kEnd).head<2>()).norm() < 1e-14);
    }
  }
}

TEST_CASE("swing_trajectory: derivatives match central differences", "[swing]") {
  for (int order : {5, 7}) {
    SwingParameters params;
    params.bezier_order = order;
    const double h = 1e-5;
    for (double phase : {0.05, 0.12, 0.2, 0.31}) {
      const SwingSample s = swing_foot_trajectory(kStart, kEnd, phase, kT, params);
      const SwingSample sp = swing_foot_trajectory(kStart, kEnd, phase + h, kT, params);
      const SwingSample sm = swing_foot_trajectory(kStart, kEnd, phase - h, kT, params);
      CHECK(((sp.position - sm.position) / (2 * h) - s.velocity).norm() < 1e-7);
      CHECK(((sp.velocity - sm.velocity) / (2 * h) - s.acceleration).norm() < 1e-5);
    }
  }
}

TEST_CASE("swing_trajectory: phases outside [0, T_SSP] are clamped", "[swing]") {
  const SwingParameters params;
  const SwingSample before = swing_foot_trajectory(kStart, kEnd, -0.1, kT, params);
  const SwingSample after = swing_foot_trajectory(kStart, kEnd, 0.5, kT, params);
  CHECK((before.position - swing_foot_trajectory(kStart, kEnd, 0.0, kT, params).position).norm() ==
        0.0);
  CHECK((after.position - swing_foot_trajectory(kStart, kEnd, kT, kT, params).position).norm() ==
        0.0);
}

TEST_CASE("swing_trajectory: bad inputs raise named errors", "[swing]") {
  SwingParameters params;
  params.bezier_order = 6;
  CHECK_THROWS_AS(swing_foot_trajectory(kStart, kEnd, 0.1, kT, params), cimpc::ConfigError);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(swing_foot_trajectory(kStart, kEnd, nan, kT, SwingParameters{}),
                    Catch::Contains("phase"));
}
