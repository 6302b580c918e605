#include <limits>
#include <vector>

#include <catch2/catch.hpp>

#include "cimpc/hlip/gait.hpp"

using namespace cimpc::hlip;

namespace {

struct Switch {
  double time;
  double phase_after;
};

std::vector<Switch> run_clock(bool lagged, double duration) {
  GaitParameters params;
  GaitClock clock;
  FootPose left, right;
  left.p_W << 0.0, 0.09, 0.0;
  right.p_W << 0.0, -0.09, 0.0;
  std::vector<Switch> switches;
  for (int k = 0; k * 0.02 <= duration + 1e-12; ++k) {
    const double t = 0.02 * k;
    clock = tick_gait_clock(clock, t, left, right, params, lagged);
    if (clock.switched && clock.step > 0) switches.push_back({t, clock.phase});
  }
  return switches;
}

}  // namespace

TEST_CASE("gait: even steps stand on the right foot", "[gait]") {
  CHECK(stance_foot_of_step(0) == Foot::kRight);
  CHECK(swing_foot_of_step(0) == Foot::kLeft);
  CHECK(stance_foot_of_step(1) == Foot::kLeft);
  CHECK(stance_foot_of_step(6) == Foot::kRight);
}

TEST_CASE("gait: lagged clock switches at 0.40, 0.74, 1.10, 1.44 s", "[gait]") {
  const auto switches = run_clock(true, 1.5);
  REQUIRE(switches.size() == 4);
  const double expected[] = {0.40, 0.74, 1.10, 1.44};
  for (int i = 0; i < 4; ++i) CHECK(switches[i].time == Approx(expected[i]).margin(1e-9));
  CHECK(switches[0].phase_after == Approx(0.03).margin(1e-9));
}

TEST_CASE("gait: lagged phase exceeds T_SSP on the tick before a switch", "[gait]") {
  GaitClock clock;
  const FootPose foot;
  for (int k = 0; k <= 19; ++k) clock = tick_gait_clock(clock, 0.02 * k, foot, foot, GaitParameters{});
  CHECK(clock.step == 0);
  CHECK(clock.phase == Approx(0.36).margin(1e-9));
}

TEST_CASE("gait: current-time clock switches at the first tick past T_SSP", "[gait]") {
  const auto switches = run_clock(false, 1.5);
  REQUIRE(switches.size() == 4);
  const double expected[] = {0.36, 0.70, 1.06, 1.40};
  for (int i = 0; i < 4; ++i) CHECK(switches[i].time == Approx(expected[i]).margin(1e-9));
  for (const auto& s : switches) {
    // never negative, not even by a rounding error (1.4 - 4 * 0.35 < 0 in doubles): the horizon
    // partition rejects a negative phase
    CHECK(s.phase_after >= 0.0);
    CHECK(s.phase_after < 0.02);
    CHECK_NOTHROW(partition_horizon(s.phase_after, 0.05, 20, 0.35));
  }
}

TEST_CASE("gait: the switch latches stance, swing start and stance yaw", "[gait]") {
  FootPose left, right;
  left.p_W << 0.1, 0.09, 0.01;
  left.yaw = 0.2;
  right.p_W << -0.1, -0.09, 0.0;
  right.yaw = -0.3;
  GaitClock clock = tick_gait_clock(GaitClock{}, 0.0, left, right, GaitParameters{});
  CHECK(clock.step == 0);
  CHECK(clock.stance == Foot::kRight);
  CHECK(clock.p_stance_W == right.p_W);
  CHECK(clock.p_swing_start_W == left.p_W);
  CHECK(clock.yaw_stance == -0.3);
  // feet move mid-step: nothing is re-latched until the next switch
  FootPose moved = left;
  moved.p_W.x() = 0.5;
  clock = tick_gait_clock(clock, 0.02, moved, right, GaitParameters{});
  CHECK(clock.p_swing_start_W == left.p_W);
  CHECK_FALSE(clock.switched);
}

// the examples of docs/method/hlip.md#partition-of-the-horizon-into-steps
TEST_CASE("gait: partition examples", "[gait]") {
  const auto phases_of = [](const std::vector<HorizonStep>& steps) {
    std::vector<std::vector<double>> out;
    for (const auto& s : steps) out.push_back(s.phases);
    return out;
  };
  const auto check_phases = [](const std::vector<std::vector<double>>& got,
                               const std::vector<std::vector<double>>& want) {
    REQUIRE(got.size() == want.size());
    for (std::size_t j = 0; j < got.size(); ++j) {
      REQUIRE(got[j].size() == want[j].size());
      for (std::size_t i = 0; i < got[j].size(); ++i) {
        CHECK(got[j][i] == Approx(want[j][i]).margin(1e-9));
      }
    }
  };
  // t_ph = 0: three steps of seven knots
  const auto zero = partition_horizon(0.0, 0.05, 20, 0.35);
  check_phases(phases_of(zero), {{0, .05, .1, .15, .2, .25, .3},
                                 {0, .05, .1, .15, .2, .25, .3},
                                 {0, .05, .1, .15, .2, .25, .3}});
  CHECK(zero[1].first_knot == 7);
  CHECK(zero[2].first_knot == 14);
  // t_ph = 0.12
  check_phases(phases_of(partition_horizon(0.12, 0.05, 20, 0.35)),
               {{.12, .17, .22, .27, .32},
                {.02, .07, .12, .17, .22, .27, .32},
                {.02, .07, .12, .17, .22, .27, .32},
                {.02, .07}});
  // t_ph = 0.36, the lag case
  check_phases(phases_of(partition_horizon(0.36, 0.05, 20, 0.35)),
               {{.36},
                {.06, .11, .16, .21, .26, .31},
                {.01, .06, .11, .16, .21, .26, .31},
                {.01, .06, .11, .16, .21, .26, .31}});
}

TEST_CASE("gait: bad inputs raise named errors", "[gait]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const FootPose foot;
  CHECK_THROWS_AS(tick_gait_clock(GaitClock{}, nan, foot, foot, GaitParameters{}),
                  cimpc::NumericalError);
  FootPose bad = foot;
  bad.p_W.x() = nan;
  CHECK_THROWS_WITH(tick_gait_clock(GaitClock{}, 0.0, bad, foot, GaitParameters{}),
                    Catch::Contains("left.p_W"));
  const GaitClock started = tick_gait_clock(GaitClock{}, 1.0, foot, foot, GaitParameters{});
  CHECK_THROWS_AS(tick_gait_clock(started, 0.5, foot, foot, GaitParameters{}), cimpc::Error);
  CHECK_THROWS_AS(partition_horizon(0.0, 0.0, 20, 0.35), cimpc::ConfigError);
}
