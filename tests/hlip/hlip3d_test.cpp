#include <cmath>
#include <limits>
#include <vector>

#include <catch2/catch.hpp>

#include "cimpc/hlip/hlip3d.hpp"

using namespace cimpc::hlip;
using cimpc::Matrix2;
using cimpc::Quaternion4;
using cimpc::Vector2;
using Vec3 = cimpc::Vector3<double>;

namespace {

// Closed-loop reduced-order walk: a 3D LIP (exact flow about the actual stance foot) driven by
// the gait clock at 50 Hz and by plan_horizon(). The swing foot lands on the latest planned
// target when the planner's phase reaches T_SSP, i.e. at (m + 1) T_SSP (+ one tick with the
// lagged clock), which is how a tracked reference puts the foot down; the clock latches it at
// its next switch. The feet's yaw follows the heading wz t, as the base reference makes the
// robot turn (docs/method/hlip.md#3d-composition-and-frames). Velocities are averaged over two-step cycles between touchdowns, in the
// heading frame at mid-cycle.
struct RomRun {
  Eigen::Vector2d mean_velocity_heading = Eigen::Vector2d::Zero();
  double heading_change = 0.0;  // heading of the last cycle's displacement minus the first's
  int clipped_steps = 0;        // steps clipped after the averaging start
  double max_speed = 0.0;
};

RomRun simulate_rom(const HlipCommand& command, double duration, double average_from,
                    bool lagged, const Eigen::Vector2d& initial_velocity = Eigen::Vector2d::Zero()) {
  const double period = 0.02;
  const Hlip3dParameters params;
  GaitParameters gait;
  const double t_ssp = params.hlip.t_ssp;
  const double lambda = std::sqrt(9.81 / clip_command(command, params.command_limits).command.z0);
  const double lag = lagged ? period : 0.0;

  // start at rest sagittally and on the vy = 0 P2 orbit laterally, right after a right-foot
  // step (the first step swings the left foot); a COM at rest between the feet would be a fall
  // that the 0.4 m lateral limit cannot catch at z0 = 0.45
  const HlipConstants c = compute_hlip_constants(
      clip_command(command, params.command_limits).command.z0, params.hlip);
  const double u_right = p2_nominal_step(Foot::kRight, 0.0, params.hip_bias, c);
  const Vector2<double> y_pre = p2_orbit_pre_impact(u_right, 0.0, c);
  Eigen::Vector2d p(0.0, -0.09 + y_pre(0) - u_right);
  Eigen::Vector2d v = Eigen::Vector2d(0.0, y_pre(1)) + initial_velocity;
  FootPose feet[2];  // [left, right]
  feet[0].p_W << 0.0, 0.09, 0.0;
  feet[1].p_W << 0.0, -0.09, 0.0;
  int physical_step = 0;  // step 0: right stance
  const auto stance_index = [](int step) { return stance_foot_of_step(step) == Foot::kLeft ? 0 : 1; };
  Vec3 next_target = feet[0].p_W;
  GaitClock clock;
  RomRun run;
  std::vector<double> touch_times;
  std::vector<Eigen::Vector2d> touch_positions;
  std::vector<double> touch_headings;

  const auto flow = [&](double tau) {
    const Vec3& s = feet[stance_index(physical_step)].p_W;
    for (int axis = 0; axis < 2; ++axis) {
      const Vector2<double> x = ssp_flow(Vector2<double>(p(axis) - s(axis), v(axis)), lambda, tau);
      p(axis) = x(0) + s(axis);
      v(axis) = x(1);
    }
  };
  for (int k = 0; k * period < duration; ++k) {
    const double t = k * period;
    const double heading = command.wz * t;
    feet[0].yaw = feet[1].yaw = heading;
    clock = tick_gait_clock(clock, t, feet[0], feet[1], gait, lagged);
    const HybridSolution plan = plan_horizon(clock, Vec3(p.x(), p.y(), command.z0),
                                             Vec3(v.x(), v.y(), 0.0), command, 20, 0.05, params);
    // the plan step that belongs to the physical step (the lagged clock can trail by one)
    const std::size_t j = static_cast<std::size_t>(physical_step - clock.step);
    REQUIRE(j < 2);
    // in the lag window (j = 1) the plan assumed its own step-0 foothold; keep the real one
    next_target = feet[stance_index(physical_step)].p_W;
    next_target.head<2>() += plan.steps[j].u_W;
    if (clock.switched && t >= average_from &&
        (plan.steps[j].decision.ux.clipped || plan.steps[j].decision.uy.clipped)) {
      ++run.clipped_steps;
    }
    // flow to the next tick, switching feet at the touchdown time
    const double t_touch = (physical_step + 1) * t_ssp + lag;
    if (t_touch <= t + period) {
      flow(t_touch - t);
      feet[1 - stance_index(physical_step)].p_W = next_target;
      ++physical_step;
      touch_times.push_back(t_touch);
      touch_positions.push_back(p);
      touch_headings.push_back(command.wz * t_touch);
      flow(t + period - t_touch);
    } else {
      flow(period);
    }
    run.max_speed = std::max(run.max_speed, v.norm());
  }
  // two-step cycles between touchdowns after average_from
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int cycles = 0;
  double first_heading = 0.0, last_heading = 0.0;
  for (std::size_t i = 0; i + 2 < touch_times.size(); i += 2) {
    if (touch_times[i] < average_from) continue;
    const Eigen::Vector2d d = touch_positions[i + 2] - touch_positions[i];
    const double mid_heading = touch_headings[i + 1];
    sum += internal::rot_2d(mid_heading).transpose() * d / (touch_times[i + 2] - touch_times[i]);
    const double direction = std::atan2(d.y(), d.x());
    if (cycles == 0) first_heading = direction;
    last_heading = direction;
    ++cycles;
  }
  REQUIRE(cycles > 3);
  run.mean_velocity_heading = sum / cycles;
  run.heading_change = internal::wrap_to_pi(last_heading - first_heading);
  return run;
}

}  // namespace

TEST_CASE("hlip3d: commands are clipped to the limits and reported", "[hlip3d]") {
  HlipCommand command;
  command.vx = 0.9;
  command.vy = -0.5;
  command.wz = 0.1;
  command.z0 = 0.40;
  const CommandReport report = clip_command(command, CommandLimits{});
  CHECK(report.command.vx == 0.7);
  CHECK(report.command.vy == -0.3);
  CHECK(report.command.wz == 0.1);
  CHECK(report.command.z0 == 0.45);
  CHECK(report.vx_clipped);
  CHECK(report.vy_clipped);
  CHECK_FALSE(report.wz_clipped);
  CHECK(report.z0_clipped);
  CHECK(report.requested.vx == 0.9);
  CHECK(report.any_clipped());
  CHECK_FALSE(clip_command(HlipCommand{}, CommandLimits{}).any_clipped());
  command.vx = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(clip_command(command, CommandLimits{}), Catch::Contains("command.vx"));
}

TEST_CASE("hlip3d: a plan started on the orbit stays on it", "[hlip3d]") {
  // right stance at phase 0, COM on the P1 x P2 orbit's post-impact state
  HlipCommand command;
  command.vx = 0.4;
  command.vy = 0.1;
  const Hlip3dParameters params;
  const HlipConstants c = compute_hlip_constants(command.z0, params.hlip);
  GaitClock clock;
  clock.step = 0;
  clock.stance = Foot::kRight;
  clock.p_stance_W << 1.0, -0.15, 0.0;
  clock.p_swing_start_W << 0.86, 0.15, 0.0;
  clock.phase = 0.0;
  // post-impact state of the previous (right-foot) step, whose pre-impact state is on the orbit
  const double u_right = p2_nominal_step(Foot::kRight, command.vy, params.hip_bias, c);
  Vector2<double> x_pre = p1_orbit_pre_impact(command.vx, c);
  Vector2<double> y_pre = p2_orbit_pre_impact(u_right, command.vy, c);
  const Vec3 p_com = clock.p_stance_W + Vec3(x_pre(0) - command.vx * c.period, y_pre(0) - u_right, 0);
  const Vec3 v_com(x_pre(1), y_pre(1), 0.0);
  const HybridSolution plan = plan_horizon(clock, p_com, v_com, command, 20, 0.05, params);

  REQUIRE(plan.steps.size() == 3);
  REQUIRE(plan.knots.size() == 21);
  CHECK_FALSE(plan.any_step_clipped());
  for (std::size_t j = 0; j < plan.steps.size(); ++j) {
    const PlannedStep& step = plan.steps[j];
    CHECK(step.swing == (j % 2 == 0 ? Foot::kLeft : Foot::kRight));
    // on the orbit the feedback terms vanish: steps equal the nominal ones
    CHECK(step.decision.ux.value == Approx(command.vx * c.period).margin(1e-12));
    CHECK(step.decision.uy.value ==
          Approx(p2_nominal_step(step.swing, command.vy, params.hip_bias, c)).margin(1e-12));
    CHECK((step.decision.predicted_pre_impact.sagittal - step.decision.desired_pre_impact.sagittal)
              .norm() < 1e-12);
    CHECK((step.decision.predicted_pre_impact.lateral - step.decision.desired_pre_impact.lateral)
              .norm() < 1e-12);
    // footholds chain: the stance of step j+1 is the target of step j, at z_off
    if (j > 0) {
      CHECK(step.p_stance_W == plan.steps[j - 1].p_swing_target_W);
      CHECK(step.p_swing_start_W == plan.steps[j - 1].p_stance_W);
    }
    CHECK(step.p_swing_target_W.z() == 0.0);
  }
  // the COM point sits z0 above the stance foot, the swing foot lifts to the apex mid-step
  for (const KnotPlan& knot : plan.knots) CHECK(knot.p_com_W.z() == Approx(command.z0));
  CHECK(plan.knots[0].p_swing_W.head<2>() == clock.p_swing_start_W.head<2>());
  double highest = 0.0;
  for (const KnotPlan& knot : plan.knots) highest = std::max(highest, knot.p_swing_W.z());
  CHECK(highest > 0.07);
  CHECK(highest <= 0.08 + 1e-12);
}

TEST_CASE("hlip3d: the stance-yaw frame rotates steps into the world", "[hlip3d]") {
  HlipCommand command;
  command.vx = 0.3;
  GaitClock clock;
  clock.step = 1;
  clock.stance = Foot::kLeft;
  clock.yaw_stance = 0.5;
  const Hlip3dParameters params;
  const HybridSolution a = plan_horizon(clock, Vec3::Zero(), Vec3::Zero(), command, 20, 0.05, params);
  GaitClock unrotated = clock;
  unrotated.yaw_stance = 0.0;
  const HybridSolution b = plan_horizon(unrotated, Vec3::Zero(), Vec3::Zero(), command, 20, 0.05, params);
  for (std::size_t j = 0; j < a.steps.size(); ++j) {
    CHECK((a.steps[j].u_W - internal::rot_2d(0.5) * b.steps[j].u_W).norm() < 1e-12);
  }
  CHECK(a.steps[0].swing == Foot::kRight);
}

TEST_CASE("hlip3d: the ROM tracks commanded velocities", "[hlip3d]") {
  struct Case {
    const char* name;
    double vx, vy, wz, z0;
  };
  const Case cases[] = {{"forward", 0.5, 0.0, 0.0, 0.62},  {"backward", -0.4, 0.0, 0.0, 0.62},
                        {"lateral", 0.0, 0.2, 0.0, 0.62},  {"diagonal", 0.3, -0.15, 0.0, 0.62},
                        {"lower z0", 0.4, 0.0, 0.0, 0.45}, {"standing", 0.0, 0.0, 0.0, 0.62}};
  for (bool lagged : {true, false}) {
    for (const Case& cs : cases) {
      INFO(cs.name << (lagged ? " (lagged clock)" : " (current-time clock)"));
      HlipCommand command{cs.vx, cs.vy, cs.wz, cs.z0};
      const RomRun run = simulate_rom(command, 12.0, 4.0, lagged);
      CHECK(run.mean_velocity_heading.x() == Approx(cs.vx).margin(2e-3));
      CHECK(run.mean_velocity_heading.y() == Approx(cs.vy).margin(2e-3));
      CHECK(run.clipped_steps == 0);
      CHECK(run.max_speed < 1.5);
    }
  }
}

TEST_CASE("hlip3d: the ROM follows a turning heading", "[hlip3d]") {
  HlipCommand command;
  command.vx = 0.4;
  command.wz = 0.2;  // rad/s; the HLIP itself ignores it, the heading comes from the feet
  const RomRun run = simulate_rom(command, 12.0, 4.0, true);
  CHECK(run.mean_velocity_heading.x() == Approx(0.4).margin(0.03));
  // the HLIP frame is re-latched only at switches and never plans the turn (as coded): it trails
  // the heading, which shows up as a small sideways drift (measured -0.054 m/s at wz = 0.2)
  CHECK(run.mean_velocity_heading.y() == Approx(0.0).margin(0.08));
  // the walking direction turned with the heading: wz times the time between the cycles
  CHECK(run.heading_change == Approx(0.2 * 7.0).margin(0.15));
}

TEST_CASE("hlip3d: a push is rejected in a few steps", "[hlip3d]") {
  HlipCommand command;
  command.vx = 0.3;
  const RomRun run = simulate_rom(command, 8.0, 3.0, true, Eigen::Vector2d(0.6, -0.3));
  CHECK(run.mean_velocity_heading.x() == Approx(0.3).margin(2e-3));
  CHECK(run.mean_velocity_heading.y() == Approx(0.0).margin(2e-3));
}

TEST_CASE("hlip3d: plan_horizon input checks", "[hlip3d]") {
  GaitClock clock;
  CHECK_THROWS_AS(plan_horizon(clock, Vec3::Zero(), Vec3::Zero(), HlipCommand{}, 20, 0.05,
                               Hlip3dParameters{}),
                  cimpc::Error);
  clock.step = 0;
  CHECK_THROWS_WITH(plan_horizon(clock, Vec3(std::nan(""), 0, 0), Vec3::Zero(), HlipCommand{}, 20,
                                 0.05, Hlip3dParameters{}),
                    Catch::Contains("p_com_W"));
  Hlip3dParameters dsp;
  dsp.hlip.t_dsp = 0.1;
  CHECK_THROWS_AS(plan_horizon(clock, Vec3::Zero(), Vec3::Zero(), HlipCommand{}, 20, 0.05, dsp),
                  cimpc::ConfigError);
}

TEST_CASE("hlip3d: float and double plans agree", "[hlip3d]") {
  GaitClock clock;
  clock.step = 2;
  clock.stance = Foot::kRight;
  clock.p_stance_W << 0.3, -0.12, 0.0;
  clock.p_swing_start_W << 0.1, 0.14, 0.05;
  clock.yaw_stance = 0.2;
  clock.phase = 0.12;
  GaitClockTpl<float> clock_f;
  clock_f.step = clock.step;
  clock_f.stance = clock.stance;
  clock_f.p_stance_W = clock.p_stance_W.cast<float>();
  clock_f.p_swing_start_W = clock.p_swing_start_W.cast<float>();
  clock_f.yaw_stance = 0.2f;
  clock_f.phase = 0.12f;
  const Vec3 p_com(0.32, 0.0, 0.62), v_com(0.35, 0.1, 0.0);
  const HybridSolution plan =
      plan_horizon(clock, p_com, v_com, HlipCommand{0.4, 0.0, 0.0, 0.6}, 20, 0.05, Hlip3dParameters{});
  const HybridSolutionTpl<float> plan_f =
      plan_horizon(clock_f, cimpc::Vector3<float>(p_com.cast<float>()),
                   cimpc::Vector3<float>(v_com.cast<float>()), HlipCommandTpl<float>{0.4f, 0.f, 0.f, 0.6f},
                   20, 0.05f, Hlip3dParametersTpl<float>{});
  REQUIRE(plan_f.steps.size() == plan.steps.size());
  for (std::size_t k = 0; k < plan.knots.size(); ++k) {
    CHECK((plan_f.knots[k].p_com_W.cast<double>() - plan.knots[k].p_com_W).norm() < 1e-4);
    CHECK((plan_f.knots[k].p_swing_W.cast<double>() - plan.knots[k].p_swing_W).norm() < 1e-4);
  }
}
