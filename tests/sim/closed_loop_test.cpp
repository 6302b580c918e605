#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cimpc/io/urdf.hpp"
#include "cimpc/io/walk_output.hpp"
#include "cimpc/sim/closed_loop.hpp"

using namespace cimpc;

namespace {
Model achilles() {
  return io::load_urdf(std::string(CIMPC_SOURCE_DIR) + "/examples/achilles/achilles.urdf");
}
}  // namespace

TEST_CASE("closed loop: Achilles stands 2 s under the HLIP-only controller", "[closed_loop][achilles]") {
  const Model model = achilles();
  sim::Scenario scenario = sim::make_scenario("stand");
  scenario.duration = 2.0;
  const sim::RunResult run = sim::run_closed_loop(model, scenario, sim::ControllerKind::kHlip,
                                                  sim::WalkerParameters::paper_defaults());
  CHECK_FALSE(run.summary.fell);
  CHECK(run.summary.failure.empty());
  CHECK(run.summary.duration_s == Approx(2.0).margin(2e-3));
  CHECK(run.summary.distance_m < 0.3);
  CHECK_FALSE(run.summary.hand_contact);
  CHECK(run.summary.real_time_factor > 0.0);
  CHECK(run.summary.controller_ms_p50 <= run.summary.controller_ms_p99);
  CHECK(run.summary.controller_ms_p99 <= run.summary.controller_ms_max);
  REQUIRE(run.log.size() > 150);
  CHECK(run.log.back().q[6] > 0.85);  // torso still high
  CHECK(run.sphere_names.size() == 6);

  // the outputs are written and name every field
  const std::string dir = (std::filesystem::temp_directory_path() / "cimpc_closed_loop_test").string();
  std::filesystem::create_directories(dir);
  io::write_walk_log_csv(dir + "/log.csv", model, run);
  io::write_walk_summary_json(dir + "/summary.json", "stand", "hlip", run.summary);
  io::write_velocity_plot_svg(dir + "/velocity.svg", run);
  io::write_gait_diagram_svg(dir + "/gait.svg", run);
  std::ifstream csv(dir + "/log.csv");
  std::string header;
  std::getline(csv, header);
  CHECK(header.rfind("t,q_base_qw", 0) == 0);
  CHECK(header.find("q_left_knee_pitch_joint") != std::string::npos);
  CHECK(header.find("f_left_foot_toe_z") != std::string::npos);
  std::stringstream json;
  json << std::ifstream(dir + "/summary.json").rdbuf();
  for (const char* key : {"\"fell\": false", "\"distance_m\"", "\"mean_abs_vx_error_hold\"",
                          "\"rms_vx_error_hold\"", "\"heel_first_fraction\"", "\"toe_first_fraction\"",
                          "\"solve_ms_p50\"", "\"solve_ms_p99\"", "\"solve_ms_max\"",
                          "\"real_time_factor\"", "\"hand_contact\": false"})
    CHECK(json.str().find(key) != std::string::npos);
  std::stringstream svg;
  svg << std::ifstream(dir + "/gait.svg").rdbuf();
  CHECK(svg.str().find("<rect x=") != std::string::npos);  // some contact bars were drawn
}

TEST_CASE("closed loop: Achilles stands under the HLIP-guided CI-MPC", "[closed_loop][achilles][mpc]") {
  const Model model = achilles();
  sim::Scenario scenario = sim::make_scenario("stand");
  scenario.duration = 0.5;
  const sim::RunResult run = sim::run_closed_loop(model, scenario, sim::ControllerKind::kProposed,
                                                  sim::WalkerParameters::paper_defaults());
  CHECK_FALSE(run.summary.fell);
  CHECK(run.summary.failure.empty());
  CHECK(run.summary.duration_s == Approx(0.5).margin(2e-3));
  CHECK(run.log.back().q[6] > 0.85);
  // the MPC feed-forward carries most of the joint torque: the knees are loaded
  CHECK(std::abs(run.log.back().tau[9]) > 1.0);
}

TEST_CASE("closed loop: scenarios and controllers are checked by name", "[closed_loop][errors]") {
  CHECK_THROWS_WITH(sim::make_scenario("moonwalk"), Catch::Contains("unknown scenario 'moonwalk'"));
  CHECK_THROWS_WITH(sim::parse_controller("pid"), Catch::Contains("unknown controller 'pid'"));
  CHECK(sim::parse_controller("proposed") == sim::ControllerKind::kProposed);
  CHECK(sim::parse_controller("mpc") == sim::ControllerKind::kMpc);
  sim::Scenario s = sim::make_scenario("walk");
  CHECK(s.command_at(0.5).vx == 0.0);
  CHECK(s.command_at(2.5).vx == Approx(0.25));
  CHECK(s.command_at(7.0).vx == Approx(0.5));
  CHECK(s.command_at(20.0).vx == 0.0);
  s.duration = -1;
  CHECK_THROWS_AS(s.validate(), ConfigError);
  const sim::Scenario push = sim::make_scenario("push");
  CHECK(push.push_force_at(7.1, 24).segment<3>(3).isApprox(Eigen::Vector3d(50, -50, 0)));
  CHECK(push.push_force_at(7.3, 24).norm() == 0.0);
}
