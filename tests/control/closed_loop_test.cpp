#include <numbers>
#include <catch2/catch.hpp>
#include <algorithm>
#include <cstdio>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <limits>
#include <sstream>

#include "cimpc/io/urdf.hpp"
#include "cimpc/control/walk_output.hpp"
#include "cimpc/control/walker_yaml.hpp"
#include "cimpc/control/closed_loop.hpp"
#include "test_utils/achilles_walker.hpp"

using namespace cimpc;

namespace {
using Use = control::RunMetrics::SphereUse;
constexpr Side kL = Side::kLeft, kR = Side::kRight;
// feet left (heel, toe), right (heel, toe), as the metrics tests lay them out
const std::vector<Use> kFeet = {{kL, SphereRole::kHeel}, {kL, SphereRole::kToe}, {kR, SphereRole::kHeel},
                                {kR, SphereRole::kToe}};
}  // namespace

TEST_CASE("closed loop: Achilles stands 2 s under the HLIP-only controller", "[closed_loop][achilles]") {
  const control::Biped& biped = test::achilles_biped();
  const Model& model = biped.model;
  control::Scenario scenario = control::make_scenario("stand");
  scenario.duration = 2.0;
  const control::RunResult run = control::run_closed_loop(biped, scenario, control::ControllerKind::kHlip,
                                                  control::WalkerParameters::paper_defaults());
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
  control::write_walk_log_csv(dir + "/log.csv", model, run);
  control::write_walk_summary_json(dir + "/summary.json", "stand", "hlip", run.summary);
  std::ifstream csv(dir + "/log.csv");
  std::string header;
  std::getline(csv, header);
  CHECK(header.rfind("t,q_base_qw", 0) == 0);
  CHECK(header.find("q_left_knee_pitch_joint") != std::string::npos);
  CHECK(header.find("f_left_foot_toe_z") != std::string::npos);
  CHECK(header.find(",heading,") != std::string::npos);
  CHECK(header.find(",fn_left_foot_toe") != std::string::npos);
  // every row has as many cells as the header, and the file ends with a newline (not cut)
  const auto cells = [](const std::string& line) { return std::count(line.begin(), line.end(), ',') + 1; };
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line); ++rows) REQUIRE(cells(line) == cells(header));
  CHECK(rows == run.log.size());
  CHECK_FALSE(std::filesystem::exists(dir + "/log.csv.tmp"));
  std::stringstream json;
  json << std::ifstream(dir + "/summary.json").rdbuf();
  for (const char* key : {"\"fell\": false", "\"distance_m\"", "\"mean_abs_vx_error_hold\"",
                          "\"rms_vx_error_hold\"", "\"heel_first_fraction\"", "\"toe_first_fraction\"",
                          "\"solve_ms_p50\"", "\"solve_ms_p99\"", "\"solve_ms_max\"",
                          "\"real_time_factor\"", "\"hand_contact\": false"})
    CHECK(json.str().find(key) != std::string::npos);
  // the file and the console agree: the values are rounded to the decimals the console prints
  const nlohmann::json summary = nlohmann::json::parse(json.str());
  for (const control::SummaryField& f : control::summary_fields(run.summary)) {
    INFO(f.key);
    REQUIRE(summary.contains(f.key));
    const double written = summary[f.key].get<double>();
    CHECK(std::abs(written - f.value) <= 0.5 * std::pow(10.0, -f.decimals) + 1e-12);
    char text[64];
    std::snprintf(text, sizeof(text), "%.*f", f.decimals, written);
    CHECK(control::format_summary_field(control::summary_fields(run.summary), f.key) == text);
  }
}

TEST_CASE("closed loop: Achilles stands under the HLIP-guided CI-MPC", "[closed_loop][achilles][mpc]") {
  control::Scenario scenario = control::make_scenario("stand");
  scenario.duration = 0.5;
  const control::RunResult run = control::run_closed_loop(test::achilles_biped(), scenario, control::ControllerKind::kProposed,
                                                  control::WalkerParameters::paper_defaults());
  CHECK_FALSE(run.summary.fell);
  CHECK(run.summary.failure.empty());
  CHECK(run.summary.duration_s == Approx(0.5).margin(2e-3));
  CHECK(run.log.back().q[6] > 0.85);
  // the MPC feed-forward carries most of the joint torque: the knees are loaded
  CHECK(std::abs(run.log.back().tau[9]) > 1.0);
}

TEST_CASE("closed loop: scenarios and controllers are checked by name", "[closed_loop][errors]") {
  CHECK_THROWS_WITH(control::make_scenario("moonwalk"), Catch::Contains("unknown scenario 'moonwalk'"));
  CHECK_THROWS_WITH(control::parse_controller("pid"), Catch::Contains("unknown controller 'pid'"));
  CHECK(control::parse_controller("proposed") == control::ControllerKind::kProposed);
  CHECK(control::parse_controller("mpc") == control::ControllerKind::kMpc);
  control::Scenario s = control::make_scenario("walk");
  CHECK(s.command_at(0.5).vx == 0.0);
  CHECK(s.command_at(2.5).vx == Approx(0.25));
  CHECK(s.command_at(7.0).vx == Approx(0.5));
  CHECK(s.command_at(20.0).vx == 0.0);
  s.duration = -1;
  CHECK_THROWS_AS(s.validate(), ConfigError);
  const control::Scenario push = control::make_scenario("push", 3);
  REQUIRE(push.pushes.size() == 1);
  const double t0 = push.pushes[0].start;
  CHECK(std::abs(t0 - 7.0) <= 0.35);
  CHECK(t0 != control::make_scenario("push", 4).pushes[0].start);  // the seed draws the phase
  CHECK(t0 == control::make_scenario("push", 3).pushes[0].start);  // reproducibly
  CHECK(push.push_force_at(t0 + 0.1, 24).segment<3>(3).isApprox(Eigen::Vector3d(50, -50, 0)));
  CHECK(push.push_force_at(t0 + 0.3, 24).norm() == 0.0);
  // a phase sweep moves the push and keeps its force and duration
  control::Scenario moved = push;
  moved.set_push_start(6.5);
  CHECK(moved.pushes[0].start == 6.5);
  CHECK(moved.pushes[0].duration == push.pushes[0].duration);
  CHECK(moved.push_force_at(6.6, 24).segment<3>(3).isApprox(Eigen::Vector3d(50, -50, 0)));
  CHECK_THROWS_WITH(moved.set_push_start(-1.0), Catch::Contains("push start must be finite and >= 0"));
  CHECK_THROWS_WITH(moved.set_push_start(std::nan("")), Catch::Contains("push start"));
  control::Scenario walk = control::make_scenario("walk");
  CHECK_THROWS_WITH(walk.set_push_start(1.0), Catch::Contains("needs exactly one push, it has 0"));
  moved.pushes[0].force_W.x() = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(moved.validate(), Catch::Contains("push force is not finite"));
  // a scenario built in code is checked whole: commands, hold window, faults, masses
  const control::Scenario good = control::make_scenario("walk");
  REQUIRE_NOTHROW(good.validate());
  const double nan = std::nan("");
  const std::pair<std::function<void(control::Scenario&)>, const char*> broken[] = {
      {[&](control::Scenario& b) { b.commands[1].command.vx = nan; }, "command keyframe 1 is not finite"},
      {[&](control::Scenario& b) { b.commands[0].t = nan; }, "command keyframe 0 is not finite"},
      {[&](control::Scenario& b) { std::swap(b.commands[0], b.commands[1]); }, "must be sorted in time"},
      {[&](control::Scenario& b) { b.hold_end = b.hold_start - 1; }, "hold_start <= hold_end"},
      {[&](control::Scenario& b) { b.faults.solve_failure_every = -1; }, "faults.solve_failure_every must be >= 0"},
      {[&](control::Scenario& b) { b.faults.stale_state_end = nan; }, "a fault interval bound is NaN"},
      {[&](control::Scenario& b) { b.link_mass_scale = std::numeric_limits<double>::infinity(); },
       "link_mass_scale must be finite and > 0"},
  };
  for (const auto& [mend, message] : broken) {
    control::Scenario b = good;
    mend(b);
    CHECK_THROWS_WITH(b.validate(), Catch::Contains(message));
  }
}

namespace {
/// Every setting the walker reads, compared one by one (the names say which differs).
// a per-joint setting expanded for Achilles
Eigen::VectorXd on_achilles(const control::JointValues& values) {
  const control::Biped& a = test::achilles_biped();
  return values.resolve(a.model, a.description, "test");
}

void check_same_settings(const control::WalkerParameters& file, const control::WalkerParameters& code) {
  CHECK(on_achilles(file.kp) == on_achilles(code.kp));
  CHECK(on_achilles(file.kd) == on_achilles(code.kd));
  CHECK(file.simulator.time_step == code.simulator.time_step);
  CHECK(file.simulator.contact_stiffness == code.simulator.contact_stiffness);
  CHECK(file.simulator.friction_coefficient == code.simulator.friction_coefficient);
  CHECK(file.mpc.num_steps == code.mpc.num_steps);
  CHECK(file.mpc.time_step == code.mpc.time_step);
  CHECK(file.mpc.solver.max_iterations == code.mpc.solver.max_iterations);
  CHECK(file.mpc.replan_period == code.mpc.replan_period);
  CHECK(file.mpc.coarse_stride == code.mpc.coarse_stride);
  CHECK(file.mpc.fine_steps == code.mpc.fine_steps);
  const control::Biped& a = test::achilles_biped();
  const control::MpcParameters::Weights wf = file.mpc.weights(a.model, a.description);
  const control::MpcParameters::Weights wc = code.mpc.weights(a.model, a.description);
  CHECK(wf.Qq == wc.Qq);
  CHECK(wf.Qv == wc.Qv);
  CHECK(wf.R == wc.R);
  CHECK(wf.Qf_q == wc.Qf_q);
  CHECK(wf.Qf_v == wc.Qf_v);
  CHECK(file.mpc.solver.trust_region_initial == code.mpc.solver.trust_region_initial);
  CHECK(file.mpc.solver.equality_constraints == code.mpc.solver.equality_constraints);
  CHECK(file.mpc.solver.max_iterations == 3);
  CHECK(file.mpc.solver.contact.stiffness == code.mpc.solver.contact.stiffness);
  CHECK(file.mpc.solver.contact.smoothing == code.mpc.solver.contact.smoothing);
  CHECK(file.mpc.solver.contact.friction_coefficient == code.mpc.solver.contact.friction_coefficient);
  CHECK(file.mpc.solver.contact.stiction_velocity == code.mpc.solver.contact.stiction_velocity);
  const auto& h = file.reference.hlip;
  CHECK(h.hlip.t_ssp == code.reference.hlip.hlip.t_ssp);
  CHECK(file.gait.t_ssp == code.gait.t_ssp);
  CHECK(file.conventions == code.conventions);
  CHECK(file.estimator.enabled == code.estimator.enabled);
  CHECK(file.estimator.measurement_std == code.estimator.measurement_std);
  CHECK(file.estimator.acceleration_std == code.estimator.acceleration_std);
  CHECK(file.estimator.settle_time == code.estimator.settle_time);
  CHECK(h.swing.apex_height == code.reference.hlip.swing.apex_height);
  CHECK(h.hip_bias == code.reference.hlip.hip_bias);
  CHECK(h.step_limits.ux_max == code.reference.hlip.step_limits.ux_max);
  CHECK(h.command_limits.wz_max == Approx(code.reference.hlip.command_limits.wz_max));
  CHECK(h.command_limits.z0_max == code.reference.hlip.command_limits.z0_max);
  CHECK(file.reference.blend.rho1 == code.reference.blend.rho1);
  CHECK(file.reference.blend.rho2 == code.reference.blend.rho2);
  CHECK(file.reference.blend.wz_base_threshold == Approx(code.reference.blend.wz_base_threshold));
  CHECK(file.plan_turns == code.plan_turns);
  CHECK(file.heading_gain == code.heading_gain);
}
}  // namespace

TEST_CASE("closed loop: walker.yaml holds cimpc's defaults, paper.yaml over it the paper's", "[closed_loop][yaml]") {
  const std::string dir = std::string(CIMPC_SOURCE_DIR) + "/examples/achilles/";
  SECTION("walker.yaml") { check_same_settings(control::load_walker_parameters(dir + "walker.yaml"), control::WalkerParameters::defaults()); }
  SECTION("walker.yaml + long_horizon.yaml: only the knots change") {
    control::WalkerParameters expected = control::WalkerParameters::defaults();
    expected.mpc.fine_steps = 12;
    expected.mpc.coarse_stride = 4;
    const control::WalkerParameters overlay =
        control::load_walker_parameters(std::vector<std::string>{dir + "walker.yaml", dir + "long_horizon.yaml"});
    check_same_settings(overlay, expected);
    CHECK(overlay.mpc.knot_times().back() == Approx(1.28));
  }
  SECTION("walker.yaml + paper.yaml") {
    check_same_settings(control::load_walker_parameters(std::vector<std::string>{dir + "walker.yaml", dir + "paper.yaml"}),
                        control::WalkerParameters::paper_defaults());
  }
  // the two differ exactly where docs/walker.md#changelog says
  const control::WalkerParameters ours = control::WalkerParameters::defaults(), paper = control::WalkerParameters::paper_defaults();
  CHECK(ours.mpc.time_step == 0.02);
  CHECK(paper.mpc.time_step == 0.05);
  CHECK(ours.mpc.num_steps == paper.mpc.num_steps);
  CHECK(on_achilles(ours.kp) == on_achilles(paper.kp));
  CHECK(ours.mpc.solver.contact.stiffness == paper.mpc.solver.contact.stiffness);
  const control::Biped& a = test::achilles_biped();
  const control::MpcParameters::Weights w = ours.mpc.weights(a.model, a.description);
  const control::MpcParameters::Weights wp = paper.mpc.weights(a.model, a.description);
  for (const int leg : {6, 15}) {
    CHECK(w.Qq[leg] == 0.2);      // hip yaw
    CHECK(w.Qq[leg + 4] == 0.3);  // ankle pitch
    CHECK(w.R[leg + 4] == 0.003);
    CHECK(w.Qq.segment<3>(leg + 1) == wp.Qq.segment<3>(leg + 1));  // hip roll, pitch, knee
  }
  CHECK(w.Qq.segment<3>(3) == wp.Qq.segment<3>(3));  // base position
  CHECK(w.Qv.segment<3>(3) == wp.Qv.segment<3>(3));
}

TEST_CASE("closed loop: walker YAML errors name the key", "[closed_loop][yaml][errors]") {
  const auto read = [](const std::string& text) {
    return control::read_walker_parameters(io::load_yaml_string(text, "walker.yaml"));
  };
  CHECK_THROWS_WITH(read("mpc:\n  num_step: 20\n"), Catch::Contains("unknown key 'num_step'"));
  CHECK_THROWS_WITH(read("pd:\n  kp: {legs: [1, 2, 3]}\n"), Catch::Contains("'pd.kp.legs' has 3 entries, expected 5"));
  CHECK_THROWS_WITH(read("pd:\n  kp: {legs: {knee_pitch: 1}}\n"), Catch::Contains("unknown key 'knee_pitch'"));
  CHECK_THROWS_WITH(read("pd:\n  kp_leg: [1, 2, 3, 4, 5]\n"), Catch::Contains("unknown key 'kp_leg'"));
  CHECK_THROWS_WITH(read("hlip:\n  t_ssp: -0.3\n"), Catch::Contains("t_ssp"));
  CHECK_THROWS_WITH(read("mpc:\n  Qq: [1, .nan]\n"), Catch::Contains("Qq"));
  CHECK_THROWS_WITH(read("mpc:\n  solver:\n    method: newton\n"), Catch::Contains("method"));
  CHECK_THROWS_WITH(read("walker:\n  heading_gain: -1\n"), Catch::Contains("heading_gain"));
  CHECK_THROWS_AS(read("simulator: [1, 2"), YamlError);
  // every setting has a range, named with the key and the value found
  const std::pair<const char*, const char*> out_of_range[] = {
      {"walker:\n  fall_height: -1e9\n", "walker.yaml:2: 'walker.fall_height' must be in [0, 10], got -1e+09"},
      {"hlip:\n  ux_max: -1\n", "walker.yaml:2: 'hlip.ux_max' must be in (0, 5], got -1"},
      {"hlip:\n  z_apex: -0.1\n", "walker.yaml:2: 'hlip.z_apex' must be in [0, 0.5], got -0.1"},
      {"hlip:\n  blend_rho1: -1e300\n", "walker.yaml:2: 'hlip.blend_rho1' must be in (0, 1000], got -1e+300"},
      {"mpc:\n  iterations: 1000000\n", "walker.yaml:2: 'mpc.iterations' must be in [1, 50], got 1000000"},
      {"mpc:\n  num_steps: 100000\n", "walker.yaml:2: 'mpc.num_steps' must be in [1, 200], got 100000"},
      {"mpc:\n  Qv: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, -2]\n",
       "walker.yaml:2: 'mpc.Qv' entry 23 must be in [0, 1e+09], got -2"},
      {"simulator:\n  time_step: 1\n", "walker.yaml:2: 'simulator.time_step' must be in (0, 0.01], got 1"},
      {"simulator:\n  mujoco: {substeps: 0}\n", "simulator.mujoco: substeps must be in [1, 1000]"},
      {"pd:\n  kp: {arms: [1, 2, 3, -4]}\n", "walker.yaml:2: 'pd.kp.arms' must be in [0, 1e+06], got -4"},
      {"pd:\n  kd:\n    joints: {left_elbow_pitch_joint: -1}\n",
       "walker.yaml:3: 'pd.kd.joints.left_elbow_pitch_joint' must be in [0, 1e+06], got -1"},
      {"mpc:\n  solver:\n    max_iterations: 4\n",
       "walker.yaml:3: 'mpc.solver.max_iterations' is set by mpc.iterations in a walker file"},
      {"hlip:\n  lagged_phase: false\n", "walker.yaml:2: 'hlip.lagged_phase' is conventions.lagged_phase now"},
      {"conventions:\n  preset: faithful\n", "'conventions.preset'"},
      {"conventions:\n  arms: folded\n", "'conventions.arms'"},
      {"estimator:\n  measurement_std: 0\n", "walker.yaml:2: 'estimator.measurement_std' must be in (0, 10], got 0"},
      {"estimator:\n  acceleration_std: -5\n", "walker.yaml:2: 'estimator.acceleration_std' must be in (0, 1e+06], got -5"},
      {"mpc:\n  foothold_patches: {max_speed: 0}\n",
       "walker.yaml:2: 'mpc.foothold_patches.max_speed' must be in (0, 10], got 0"},
      {"mpc:\n  foothold_patches: {min_height: 0.2, max_height: 0.1}\n",
       "walker.yaml:2: 'mpc.foothold_patches.max_height' must be above min_height"},
      {"mpc:\n  foothold_patches: {size: 1}\n", "unknown key 'size'"},
      {"mpc:\n  coarse_stride: 0\n", "walker.yaml:2: 'mpc.coarse_stride' must be in [1, 10], got 0"},
      {"mpc:\n  fine_steps: 26\n", "walker.yaml:2: 'mpc.fine_steps' must be in [0, 25], got 26"},
      {"mpc:\n  num_steps: 10\n  fine_steps: 12\n", "walker.yaml:3: 'mpc.fine_steps' must be in [0, 10], got 12"},
  };
  for (const auto& [text, message] : out_of_range) {
    INFO(text);
    CHECK_THROWS_WITH(read(text), Catch::Contains(message));
  }
  // a partial file changes only what it names
  const control::WalkerParameters p = read("mpc:\n  iterations: 5\nwalker:\n  plan_turns: false\n");
  CHECK(p.mpc.solver.max_iterations == 5);
  CHECK_FALSE(p.plan_turns);
  CHECK(p.mpc.num_steps == 25);
  CHECK(p.conventions.lagged_phase);
  CHECK_FALSE(read("conventions:\n  lagged_phase: false\n").conventions.lagged_phase);
  // the presets, then any switch by name over them
  CHECK(p.conventions == hlip::Conventions::cimpc_default());
  CHECK(read("conventions:\n  preset: paper_code\n").conventions == hlip::Conventions::paper_code());
  const hlip::Conventions mixed =
      read("conventions:\n  preset: paper_code\n  base_height: ankle_corrected\n  blend_phi: paper\n").conventions;
  CHECK(mixed.base_height == hlip::BaseHeightConvention::kAnkleCorrected);
  CHECK(mixed.blend_phi == hlip::BlendPhiMode::kPaper);
  CHECK(mixed.base_angular_velocity == hlip::BaseAngularVelocity::kFromIkQuaternion);
  CHECK(hlip::Conventions::paper_code() != hlip::Conventions::cimpc_default());
  // an overlay keeps an earlier file's terminal scaling
  const control::WalkerParameters first = read("mpc:\n  Qf_v_scaling: 2.0\n");
  const control::WalkerParameters second =
      control::read_walker_parameters(io::load_yaml_string("mpc:\n  iterations: 4\n", "b.yaml"), first);
  const control::Biped& a = test::achilles_biped();
  const control::MpcParameters::Weights w = second.mpc.weights(a.model, a.description);
  CHECK(w.Qf_v == 2.0 * w.Qv);
  CHECK(second.mpc.solver.max_iterations == 4);
}

TEST_CASE("closed loop: settings built in code are checked as the file is", "[closed_loop][yaml][errors]") {
  // every ranged setting, one at a time out of its range: validate() and the YAML reader both
  // refuse it, naming the same block.key (one list of ranges: WalkerParameters::for_each_range)
  const control::WalkerParameters defaults = control::WalkerParameters::defaults();
  REQUIRE_NOTHROW(defaults.validate());
  REQUIRE_NOTHROW(control::WalkerParameters::paper_defaults().validate());
  int count = 0, visited = 0;
  control::WalkerParameters::for_each_range(defaults, [&](const char*, const char*, const auto&, const SettingRange&,
                                                          double) { ++count; });
  REQUIRE(count > 40);
  for (int target = 0; target < count; ++target) {
    control::WalkerParameters p = defaults;
    std::string name, yaml;
    int index = 0;
    control::WalkerParameters::for_each_range(
        p, [&](const char* block, const char* key, auto& value, const SettingRange& range, double unit) {
          if (index++ != target) return;
          name = std::string(block) + "." + key;
          // above the range: an int, a double (unit-scaled) or every entry of a per-joint value
          const double bad = range.hi + 1.0;
          std::ostringstream text;
          text << std::setprecision(17) << bad;
          std::string file_value = text.str();
          if constexpr (std::is_same_v<std::decay_t<decltype(value)>, control::JointValues>) {
            value.others = bad;
            file_value = "{others: " + file_value + "}";
          } else if constexpr (std::is_same_v<std::decay_t<decltype(value)>, int>) {
            value = static_cast<int>(bad);
          } else {
            value = bad * unit;
          }
          const std::string b(block);
          const auto dot = b.find('.');
          yaml = dot == std::string::npos
                     ? b + ":\n  " + key + ": " + file_value + "\n"
                     : b.substr(0, dot) + ":\n  " + b.substr(dot + 1) + ":\n    " + key + ": " + file_value + "\n";
        });
    INFO(name << " from\n" << yaml);
    CHECK_THROWS_WITH(p.validate(), Catch::Contains(name + (name == "pd.kp" || name == "pd.kd" || name == "mpc.Qq" ||
                                                                    name == "mpc.Qv" || name == "mpc.R"
                                                                ? ".others must be in "
                                                                : " must be in ")));
    CHECK_THROWS_WITH(control::read_walker_parameters(io::load_yaml_string(yaml, "walker.yaml")),
                      Catch::Contains("'" + name) && Catch::Contains("must be in"));
    ++visited;
  }
  CHECK(visited == count);
  // NaN is in no range; the rules between settings hold for code as for files
  control::WalkerParameters p = defaults;
  p.reference.blend.rho2 = std::nan("");
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("hlip.blend_rho2 must be in [-1000, 1000], got nan"));
  p = defaults;
  p.reference.hlip.command_limits.wz_max = 800 * std::numbers::pi / 180;  // stored in rad, checked in degrees
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("hlip.wz_max_deg must be in (0, 720], got 800"));
  p = defaults;
  p.reference.hlip.command_limits.z0_min = p.reference.hlip.command_limits.z0_max + 0.1;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("hlip.z_com_lower must be <= z_com_upper"));
  p = defaults;
  p.mpc.foothold_patches.max_height = p.mpc.foothold_patches.min_height;
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("mpc.foothold_patches.max_height must be above min_height"));
  p = defaults;
  p.mpc.Qq.joints.emplace_back("left_knee_pitch_joint", -1.0);
  CHECK_THROWS_WITH(p.validate(), Catch::Contains("mpc.Qq.joints.left_knee_pitch_joint must be in [0, 1e+09], got -1"));
  // and a run refuses them before it starts
  p = defaults;
  p.fall_height = -1;
  CHECK_THROWS_WITH(control::run_closed_loop(test::achilles_biped(), control::make_scenario("walk"),
                                             control::ControllerKind::kProposed, p),
                    Catch::Contains("walker.fall_height must be in [0, 10], got -1"));
}

TEST_CASE("closed loop: the wall scenario gives the MPC a thicker wall", "[closed_loop]") {
  const control::Scenario wall = control::make_scenario("wall");
  REQUIRE(wall.environment.boxes.size() == 1);
  REQUIRE(wall.controller_environment.boxes.size() == 1);
  // inner faces at y = 0.45 (simulator) and 0.40 (MPC)
  CHECK(wall.environment.boxes[0].p_WO.y() - wall.environment.boxes[0].half_extents.y() == Approx(0.45));
  CHECK(wall.controller_environment.boxes[0].p_WO.y() -
            wall.controller_environment.boxes[0].half_extents.y() == Approx(0.40));
  CHECK(wall.push_force_at(wall.pushes.at(0).start + 0.05, 24).segment<3>(3).isApprox(Eigen::Vector3d(0, 85, 0)));
  // the terrain bumps stay unknown to the MPC
  const control::Scenario terrain = control::make_scenario("terrain");
  CHECK(terrain.environment.spheres.size() == 50);  // the paper's terrain (tests/control/scenario_test.cpp)
  CHECK(terrain.controller_environment.spheres.empty());
}

TEST_CASE("closed loop: the metrics count touchdowns by the sphere that lands first", "[closed_loop][metrics]") {
  // feet left (0, 1), right (2, 3); sphere 4 is a hand
  std::vector<Use> spheres = kFeet;
  spheres.push_back({kL, SphereRole::kHand});
  control::RunMetrics metrics(spheres, 1.0, 3.0);
  std::vector<sim::SphereContact> contacts(5);
  hlip::HlipCommand command;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(24);
  double t = 0.0;
  const auto step = [&](std::initializer_list<int> active, double vx) {
    for (auto& c : contacts) c.active = false;
    for (int s : active) contacts[s].active = true;
    command.vx = vx;
    metrics.add_step(t, command, 0.0, v, contacts);
    t += 0.5;
  };
  step({}, 0.5);
  step({0}, 0.5);        // left heel first, walking forward
  step({0, 1}, 0.5);     // the rest of the same landing
  step({0, 1, 3}, 0.5);  // right toe first
  step({3}, 0.5);        // left foot lifts
  step({0, 1, 3}, 0.5);  // flat landing: neither heel nor toe first
  step({0, 1}, -0.3);    // right foot lifts
  step({0, 1, 3}, -0.3); // right toe first, walking backward
  step({3}, 0.0);
  step({0, 3, 4}, 0.0);  // no touchdown counted at a near-zero command; a hand touches
  control::RunSummary s;
  metrics.summarize(s);
  CHECK(s.forward_touchdowns == 2);
  CHECK(s.heel_first_fraction == 0.5);
  CHECK(s.backward_touchdowns == 1);
  CHECK(s.toe_first_fraction == 1.0);
  CHECK(s.hand_contact);
}

TEST_CASE("closed loop: touchdowns are debounced: a bouncing landing counts once", "[closed_loop][metrics]") {
  // 1 ms steps; the left foot (spheres 0 heel, 1 toe) lands heel first and bounces, as feet do
  // in MuJoCo's soft contact; the right foot stands throughout
  control::RunMetrics metrics(kFeet, 0.0, 0.0);
  std::vector<sim::SphereContact> contacts(4);
  hlip::HlipCommand command;
  command.vx = 0.4;
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(24);
  double t = 0.0;
  const auto run = [&](bool heel, bool toe, int steps) {
    for (int i = 0; i < steps; ++i) {
      contacts[0].active = heel;
      contacts[1].active = toe;
      contacts[2].active = contacts[3].active = true;
      metrics.add_step(t, command, 0.0, v, contacts);
      t += 0.001;
    }
  };
  run(true, true, 50);    // standing: no touchdown
  run(false, false, 3);   // a 3 ms lift is no flight
  run(false, true, 20);   // ... so this is no (toe-first) touchdown
  run(false, false, 200); // swing
  run(true, false, 2);    // heel touches, bounces off for 2 ms, touches again
  run(false, false, 2);
  run(true, false, 1);
  run(false, true, 1);    // one step on the toe only, still the same landing
  run(true, true, 100);
  control::RunSummary s;
  metrics.summarize(s);
  CHECK(s.forward_touchdowns == 1);
  CHECK(s.heel_first_fraction == 1.0);
  // a scuff shorter than the contact minimum after a flight is no touchdown either
  run(false, false, 100);
  run(false, true, 3);
  run(false, false, 100);
  metrics.summarize(s);
  CHECK(s.forward_touchdowns == 1);
}

TEST_CASE("closed loop: the metrics score v_x in the hold window and the replan times", "[closed_loop][metrics]") {
  control::RunMetrics metrics(kFeet, 1.0, 2.0);
  const std::vector<sim::SphereContact> contacts(4);
  hlip::HlipCommand command;
  command.vx = 0.5;
  Eigen::VectorXd v = Eigen::VectorXd::Zero(24);
  v[3] = 9.0;  // outside the window: not scored
  metrics.add_step(0.5, command, 0.0, v, contacts);
  v[3] = 0.6;  // error +0.1 along the heading
  metrics.add_step(1.0, command, 0.0, v, contacts);
  v[3] = 0.0;
  v[4] = 0.2;  // heading 90 deg: v_x in that frame is the world v_y, error -0.3
  metrics.add_step(1.5, command, std::numbers::pi / 2, v, contacts);
  metrics.add_step(2.0, command, 0.0, v, contacts);  // the window is half-open
  CHECK(metrics.last_controller_ms() == 0.0);
  for (double ms : {5.0, 1.0, 4.0, 2.0, 3.0}) metrics.add_controller_time(ms);
  CHECK(metrics.last_controller_ms() == 3.0);
  control::RunSummary s;
  metrics.summarize(s);
  CHECK(s.mean_abs_vx_error_hold == Approx(0.2));
  CHECK(s.rms_vx_error_hold == Approx(std::sqrt(0.05)));
  CHECK(s.forward_touchdowns == 0);
  CHECK(s.heel_first_fraction == 0.0);
  CHECK_FALSE(s.hand_contact);
  CHECK(s.controller_ms_p50 == 3.0);
  CHECK(s.controller_ms_p99 == Approx(4.96));
  CHECK(s.controller_ms_max == 5.0);
}

TEST_CASE("closed loop: between replans the MPC controller and the metrics do not allocate", "[closed_loop][mpc][no_malloc]") {
  const control::Biped& biped = test::achilles_biped();
  const Model& model = biped.model;
  const control::WalkerParameters params = control::WalkerParameters::paper_defaults();
  control::MpcController mpc(biped, Environment::flat_ground(), params, /*standing_only=*/false);
  const hlip::HlipCommand command = control::make_scenario("stand").command_at(0.0);
  const Eigen::VectorXd q = biped.q_standing(), v = Eigen::VectorXd::Zero(model.nv);
  sim::Simulator::PdTarget target{q, Eigen::VectorXd::Zero(model.nv), on_achilles(params.kp), on_achilles(params.kd)};
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.nv);
  CHECK(mpc.update(0.0, q, v, command, 0.0, target, tau));  // the first step plans
  control::RunMetrics metrics(control::RunMetrics::sphere_uses(model, biped.description), 0.0, 1.0, 10);
  const std::vector<sim::SphereContact> contacts(model.contact_spheres.size());
  tau.setZero();
  Eigen::internal::set_is_malloc_allowed(false);
  const bool replanned = mpc.update(0.001, q, v, command, 0.0, target, tau);
  metrics.add_step(0.001, command, 0.0, v, contacts);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK_FALSE(replanned);  // next replan at 20 ms
  CHECK(target.q_ref.allFinite());
  CHECK(tau.head<6>().norm() == 0.0);  // feed-forward on the joints only
  CHECK(tau.tail(18).norm() > 1.0);    // the knees carry the weight
}

TEST_CASE("closed loop: the MPC's knots spaced unevenly", "[closed_loop][mpc][uneven]") {
  control::WalkerParameters params = control::WalkerParameters::defaults();
  control::MpcParameters& m = params.mpc;
  CHECK_FALSE(m.uneven());
  CHECK(m.intervals().empty());
  CHECK(m.grid_intervals() == 25);
  m.fine_steps = 12;
  m.coarse_stride = 3;
  REQUIRE(m.uneven());
  CHECK(m.grid_index(12) == 12);
  CHECK(m.grid_index(13) == 15);
  CHECK(m.grid_intervals() == 12 + 13 * 3);
  const std::vector<double> h = m.intervals();
  REQUIRE(h.size() == 25);
  CHECK(h.front() == Approx(0.02));
  CHECK(h.back() == Approx(0.06));
  CHECK(m.knot_times().back() == Approx(12 * 0.02 + 13 * 0.06));
  // a reference on the 0.02 s grid read at the knots: knot k is grid entry grid_index(k)
  std::vector<Eigen::VectorXd> grid(52), knots;
  for (int i = 0; i <= 51; ++i) grid[i] = Eigen::VectorXd::Constant(1, i);
  m.sample_at_knots(grid, knots);
  REQUIRE(knots.size() == 26);
  CHECK(knots[12][0] == 12);
  CHECK(knots[13][0] == 15);
  CHECK(knots[25][0] == 51);
  grid.pop_back();
  CHECK_THROWS_AS(m.sample_at_knots(grid, knots), DimensionError);
  // the reference is planned on the 0.02 s grid over the whole horizon
  const hlip::ReferenceGeneratorParameters r = control::MpcController::reference_parameters(params, false);
  CHECK(r.options.num_intervals == 51);
  CHECK(r.options.dt == 0.02);
  // between replans: the plan read on the uneven grid, without allocating
  const control::Biped& biped = test::achilles_biped();
  const Model& model = biped.model;
  control::MpcController mpc(biped, Environment::flat_ground(), params, /*standing_only=*/false);
  const hlip::HlipCommand command = control::make_scenario("stand").command_at(0.0);
  const Eigen::VectorXd q = biped.q_standing(), v = Eigen::VectorXd::Zero(model.nv);
  sim::Simulator::PdTarget target{q, Eigen::VectorXd::Zero(model.nv), on_achilles(params.kp), on_achilles(params.kd)};
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(model.nv);
  CHECK(mpc.update(0.0, q, v, command, 0.0, target, tau));
  tau.setZero();
  Eigen::internal::set_is_malloc_allowed(false);
  mpc.update(0.001, q, v, command, 0.0, target, tau);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(target.q_ref.allFinite());
  CHECK(tau.tail(18).norm() > 1.0);
  // and it walks
  control::Scenario walk = control::make_scenario("walk");
  walk.duration = 4.0;  // the command ramps to 0.5 m/s over 1..4 s
  const control::RunResult run = control::run_closed_loop(biped, walk, control::ControllerKind::kProposed, params);
  CHECK_FALSE(run.summary.fell);
  CHECK(run.summary.solver_failures == 0);
  CHECK(run.summary.distance_m > 0.3);  // 0.48 m: standing still would be below 0.05 m
  // settings out of range are refused by name
  m.fine_steps = -1;
  CHECK_THROWS_WITH(control::MpcController(biped, Environment::flat_ground(), params, false),
                    Catch::Contains("mpc.fine_steps must be in [0, 25], got -1"));
  m.fine_steps = 26;
  CHECK_THROWS_WITH(m.validate(), Catch::Contains("got 26"));
  m.fine_steps = 12;
  m.coarse_stride = 11;
  CHECK_THROWS_WITH(params.validate(), Catch::Contains("mpc.coarse_stride must be in [1, 10], got 11"));
}

TEST_CASE("closed loop: the controller survives its own failures", "[closed_loop][faults]") {
  const control::Biped& model = test::achilles_biped();
  const control::WalkerParameters params = control::WalkerParameters::paper_defaults();
  // a failed solve at every 10th replan: the last good plan carries the robot through
  control::Scenario walk = control::make_scenario("walk");
  walk.faults.solve_failure_every = 10;
  const control::RunResult failing = control::run_closed_loop(model, walk, control::ControllerKind::kProposed, params);
  INFO(failing.summary.failure);
  CHECK_FALSE(failing.summary.fell);
  CHECK(failing.summary.duration_s == Approx(walk.duration));
  CHECK(failing.summary.distance_m > 4.0);
  CHECK(failing.summary.solver_failures == static_cast<int>(failing.replans.size()) / 10);
  CHECK(failing.summary.state_faults == 0);

  // a NaN estimate for 0.1 s and a frozen one for 0.12 s while walking: detected, survived
  control::Scenario faulty = control::make_scenario("walk");
  faulty.duration = 9.0;
  faulty.faults.nan_state_start = 6.0;
  faulty.faults.nan_state_end = 6.1;
  faulty.faults.stale_state_start = 7.5;
  faulty.faults.stale_state_end = 7.62;
  for (const auto kind : {control::ControllerKind::kProposed, control::ControllerKind::kHlip}) {
    const control::RunResult run = control::run_closed_loop(model, faulty, kind, params);
    INFO(run.summary.failure);
    CHECK_FALSE(run.summary.fell);
    // NaN: the 5 replans (MPC, 50 Hz) or 100 steps (HLIP) of 0.1 s; stale: the ticks after 50 ms
    if (kind == control::ControllerKind::kProposed) {
      CHECK(run.summary.state_faults >= 5 + 3);
      CHECK(run.summary.state_faults <= 6 + 4);
    } else {
      CHECK(run.summary.state_faults >= 100 + 65);
      CHECK(run.summary.state_faults <= 101 + 71);
    }
    CHECK(run.summary.solver_failures == 0);
  }
  // a frozen estimate from t = 0: the controller starts from the last measurement before the
  // run, the resting start state (with the estimator off it reads the measurement directly)
  control::Scenario frozen_start = control::make_scenario("stand");
  frozen_start.duration = 1.0;
  frozen_start.faults.stale_state_start = 0.0;
  frozen_start.faults.stale_state_end = 0.1;
  REQUIRE_FALSE(params.estimator.enabled);
  for (const auto kind : {control::ControllerKind::kProposed, control::ControllerKind::kHlip}) {
    const control::RunResult run = control::run_closed_loop(model, frozen_start, kind, params);
    INFO(run.summary.failure);
    CHECK_FALSE(run.summary.fell);
    CHECK(run.summary.solver_failures == 0);
    CHECK(run.summary.state_faults > 0);  // the ticks after 50 ms without an update
    constexpr int z = hlip::BodyLayout::kBasePositionQ + 2;
    CHECK(std::abs(run.log.back().q[z] - model.q_standing()[z]) < 0.02);  // still standing
  }
  // and without faults nothing is counted
  control::Scenario stand = control::make_scenario("stand");
  stand.duration = 1.0;
  const control::RunResult clean = control::run_closed_loop(model, stand, control::ControllerKind::kProposed, params);
  CHECK(clean.summary.solver_failures == 0);
  CHECK(clean.summary.state_faults == 0);
}

TEST_CASE("closed loop: the estimator settles on the resting robot before the first plan",
          "[closed_loop][estimator]") {
  // Trial 4 of the uncertainty row sigma_x 0.05 (report draws; docs/walker.md#changelog). The
  // noise reaches the reference only, so the MPC starts from the true state. Without settling
  // the first plan is made from one raw measurement (5 cm, 0.05 rad off): the robot lurches
  // back at 0.5 m/s within 20 ms (and in the full trial falls at 0.68 s).
  control::Scenario scenario = control::make_scenario("stand");
  scenario.duration = 1.5;
  scenario.commands = {{0.0, hlip::HlipCommand{0.0, 0.0, 0.0, 0.62}},
                       {4.0, hlip::HlipCommand{0.5, 0.0, 0.0, 0.62}}};
  scenario.state_noise_std = 0.05;
  scenario.state_noise_on_quaternion = true;
  scenario.state_noise_reach = control::StateNoiseReach::kReferenceOnly;
  scenario.seed = 2806428214u;
  // the fastest horizontal base speed in the first 0.1 s, from the log (v = [w, v_B, joints])
  const auto start_speed = [](const control::RunResult& run) {
    double peak = 0.0;
    for (const control::LogRow& row : run.log)
      if (row.t <= 0.1) peak = std::max(peak, std::hypot(row.v[3], row.v[4]));
    return peak;
  };
  control::WalkerParameters params = control::WalkerParameters::defaults();
  REQUIRE(params.estimator.enabled);
  REQUIRE(params.estimator.settle_time == 0.2);
  const control::RunResult settled = control::run_closed_loop(test::achilles_biped(), scenario,
                                                              control::ControllerKind::kProposed, params);
  INFO(settled.summary.failure);
  CHECK_FALSE(settled.summary.fell);
  CHECK(start_speed(settled) < 0.25);  // 0.14 m/s; without noise 0.08
  params.estimator.settle_time = 0.0;
  const control::RunResult raw = control::run_closed_loop(test::achilles_biped(), scenario,
                                                          control::ControllerKind::kProposed, params);
  CHECK(start_speed(raw) > 0.4);  // 0.53 m/s

  // the settling is bounded like the run: 10 s at 0.1 us would be 1e8 filter updates
  params.estimator.settle_time = 10.0;
  params.simulator.time_step = 1e-7;
  scenario.duration = 1e-3;
  CHECK_THROWS_WITH(
      control::run_closed_loop(test::achilles_biped(), scenario, control::ControllerKind::kProposed, params),
      Catch::Contains("estimator.settle_time 10 s at time_step 1e-07 s is 1e+08 steps; the limit is 3.6e+07"));
}

TEST_CASE("closed loop: a fall is recorded with its cause", "[closed_loop][faults]") {
  const control::Biped& biped = test::achilles_biped();
  const control::WalkerParameters params = control::WalkerParameters::paper_defaults();
  control::Scenario shove = control::make_scenario("stand");
  shove.duration = 3.0;
  shove.pushes = {control::Push{0.5, 0.2, Eigen::Vector3d(0.0, 2000.0, 0.0)}};  // 400 N s sideways
  const control::RunResult run = control::run_closed_loop(biped, shove, control::ControllerKind::kHlip, params);
  REQUIRE(run.summary.fell);
  CHECK(run.summary.fall_cause == control::FallCause::kHeight);
  CHECK_THAT(run.summary.failure, Catch::StartsWith("torso origin below"));
  CHECK(run.summary.duration_s < shove.duration);
  const nlohmann::ordered_json j = control::walk_summary_json("stand", "hlip", run.summary);
  CHECK(j["fall_cause"] == "height");
  // no fall, no cause
  control::Scenario stand = control::make_scenario("stand");
  stand.duration = 0.5;
  const control::RunResult calm = control::run_closed_loop(biped, stand, control::ControllerKind::kHlip, params);
  CHECK_FALSE(calm.summary.fell);
  CHECK(calm.summary.fall_cause == control::FallCause::kNone);
  CHECK(control::walk_summary_json("stand", "hlip", calm.summary)["fall_cause"] == "");
}

TEST_CASE("closed loop: a state that blows up is the simulator's failure, measured before it",
          "[closed_loop][faults]") {
  // 1e8 N for one step: 4.5e3 m/s of base speed, beyond what any fall reaches (a fallen robot's
  // chattering joints stay below 1e3 rad/s in the runs of docs/experiments.md)
  const control::Biped& biped = test::achilles_biped();
  control::Scenario blow = control::make_scenario("stand");
  blow.duration = 1.0;
  blow.pushes = {control::Push{0.5, 0.001, Eigen::Vector3d(1e8, 0.0, 0.0)}};
  const control::RunResult run =
      control::run_closed_loop(biped, blow, control::ControllerKind::kHlip, control::WalkerParameters::paper_defaults());
  REQUIRE(run.summary.fell);
  CHECK(run.summary.fall_cause == control::FallCause::kSimulator);
  CHECK_THAT(run.summary.failure, Catch::StartsWith("simulator: the state diverged at t = 0.50"));
  CHECK_THAT(run.summary.failure, Catch::EndsWith("the limit is 1000 m/s or rad/s)"));
  CHECK(run.summary.duration_s > 0.5);  // the step of the push, whichever side of 0.5 s it rounds to
  CHECK(run.summary.duration_s < 0.5025);
  // distance and heading from the state before the blow-up (HLIP only steps in place: a few
  // centimetres), not the 4.5 m the pushed step moves the base
  CHECK(run.summary.distance_m < 0.3);
  CHECK(std::isfinite(run.summary.final_heading_error_deg));
}
