// report.html (cimpc/io/report.hpp): the page's content and data for a walker run and for a
// solved trajectory, the errors, and ([optional]: Chromium, node and the page bundle) the page
// in headless Chromium through tools/report/test/report_browser_test.mjs: ready, every plot
// drawn with data, a click on a time plot seeks the replay.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cimpc/control/walk_report.hpp"
#include "cimpc/io/trajopt_yaml.hpp"
#include "cimpc/io/urdf.hpp"
#include "cimpc/control/closed_loop.hpp"
#include "test_utils/optional.hpp"
#include "test_utils/achilles_walker.hpp"

using namespace cimpc;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The JSON between <script type="application/json" id="cimpc-report-data"> and </script>.
std::string data_block(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"cimpc-report-data\">";
  const std::size_t a = html.find(open);
  if (a == std::string::npos) return "";
  const std::size_t b = html.find("</script>", a);
  return html.substr(a + open.size(), b - a - open.size());
}

/// Full path of an executable on PATH, empty when absent.
std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) return candidate.string();
  }
  return "";
}

Model achilles() { return io::load_urdf(std::string(CIMPC_SOURCE_DIR) + "/examples/achilles/achilles.urdf"); }

/// Standing with a small push, so the page has a band to shade.
control::Scenario pushed_standing() {
  control::Scenario scenario = control::make_scenario("stand");
  scenario.duration = 0.4;
  scenario.pushes = {control::Push{0.1, 0.1, Eigen::Vector3d(20.0, -10.0, 0.0)}};
  return scenario;
}

/// 0.4 s of standing under the HLIP-guided CI-MPC (replans with iterations to plot).
const control::RunResult& standing_run(const Model&) {
  static const control::RunResult run = control::run_closed_loop(test::achilles_biped(), pushed_standing(), control::ControllerKind::kProposed,
                                                         control::WalkerParameters::paper_defaults());
  return run;
}

control::Scenario scenario_with_odd_names() {
  control::Scenario scenario = pushed_standing();
  Box step;
  step.name = "step </script> & <!-- x";  // must not break the page
  step.p_WO = Eigen::Vector3d(1.0, 0.0, 0.05);
  step.half_extents = Eigen::Vector3d(0.2, 0.5, 0.05);
  step.R_WO = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  scenario.environment.boxes.push_back(step);
  return scenario;
}

fs::path test_dir() {
  const fs::path dir = fs::temp_directory_path() / ("cimpc_report_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

const std::string kBundle = std::string(CIMPC_SOURCE_DIR) + "/tools/report/dist/cimpc-report.js";

const json& plot_by_id(const json& data, const std::string& id) {
  for (const json& p : data["plots"])
    if (p["id"] == id) return p;
  FAIL("no plot " << id);
  throw std::logic_error("unreachable");
}

const json& series_by_label(const json& plot, const std::string& label) {
  for (const json& s : plot["series"])
    if (s["label"] == label) return s;
  FAIL("no series " << label << " in " << plot["id"]);
  throw std::logic_error("unreachable");
}

io::TrajoptConfig hopper(int iterations) {
  io::TrajoptConfig config = io::load_trajopt_file(std::string(CIMPC_SOURCE_DIR) + "/examples/trajopt/hopper.yaml");
  config.solver.max_iterations = iterations;
  return config;
}

}  // namespace

TEST_CASE("report: a walker page holds the run as JSON, the bundle and no external reference", "[report]") {
  const Model model = achilles();
  const control::RunResult& run = standing_run(model);
  REQUIRE(run.log.size() >= 30);
  REQUIRE_FALSE(run.replans.empty());
  io::ReportOptions options;
  options.bundle_source = "window.x = 1; /* a '</script>' and '<!--' in a comment */";
  options.title = "stand <test>";
  const fs::path path = test_dir() / "report.html";
  const control::Scenario scenario = scenario_with_odd_names();
  control::write_walk_report_html(path.string(), model, scenario, run, options);
  CHECK_FALSE(fs::exists(path.string() + ".tmp"));
  const std::string html = read_text(path);

  CHECK(html.rfind("<!DOCTYPE html>", 0) == 0);
  CHECK(html.find("<title>stand &lt;test&gt;</title>") != std::string::npos);
  CHECK(html.find("data-ready=\"false\"") != std::string::npos);
  CHECK(html.find("window.x = 1; /* a '<\\/script>' and '<\\!--' in a comment */") != std::string::npos);
  // standalone: no external script, stylesheet or module
  CHECK(html.find("src=") == std::string::npos);
  CHECK(html.find("<link") == std::string::npos);
  CHECK(html.find("type=\"module\"") == std::string::npos);
  // exactly two scripts: the data and the bundle; the data has no "<"
  std::size_t scripts = 0;
  for (std::size_t at = html.find("<script"); at != std::string::npos; at = html.find("<script", at + 1)) ++scripts;
  CHECK(scripts == 2);
  const std::string block = data_block(html);
  REQUIRE_FALSE(block.empty());
  CHECK(block.find('<') == std::string::npos);

  const json data = json::parse(block);
  CHECK(data["version"] == 2);
  CHECK(data["kind"] == "walk");
  CHECK(data["title"] == "stand <test>");
  CHECK(data["failed"] == false);
  const json& R = data["replay"];
  const std::size_t nb = static_cast<std::size_t>(model.nbodies - 1), ns = model.contact_spheres.size();
  CHECK(R["bodies"].size() == nb);
  CHECK(R["spheres"].size() == ns);
  CHECK(R["points"].size() == nb + ns);
  CHECK(R["env"]["boxes"][0]["name"] == "step </script> & <!-- x");
  CHECK(R["env"]["boxes"][0]["q"][2].get<double>() == Approx(std::sin(0.15)).margin(1e-6));

  // replay frames: 50 fps over the logged time, forward kinematics of the nearest row
  const double t_span = run.log.back().t - run.log.front().t;
  const json& frames = R["frames"];
  CHECK(frames.size() == static_cast<std::size_t>(std::floor(t_span * 50 + 1e-6)) + 1);
  Data fk(model);
  forward_kinematics(model, fk, run.log.front().q);
  for (const json& f : frames) REQUIRE(f["p"].size() == 3 * (nb + ns));
  for (std::size_t b = 0; b < nb; ++b)
    for (std::size_t i = 0; i < 3; ++i)
      CHECK(frames[0]["p"][3 * b + i].get<double>() == Approx(fk.X_WB[b + 1].p[static_cast<int>(i)]).margin(6e-5));
  for (const json& f : frames) {
    std::size_t feet = 0;
    for (const json& c : f["c"]) feet += model.contact_spheres[c.get<std::size_t>()].name.find("foot") != std::string::npos;
    CHECK(feet > 0);  // standing: a foot touches in every frame
  }

  // plots: every series as long as its x values, values that are the log's
  const std::vector<std::string> ids = {"velocity", "yaw_rate", "height", "contacts", "normal_forces", "torques", "replans"};
  REQUIRE(data["plots"].size() == ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const json& p = data["plots"][i];
    INFO("plot " << ids[i]);
    CHECK(p["id"] == ids[i]);
    CHECK(p["time_axis"] == true);
    CHECK_FALSE(p["x_label"].get<std::string>().empty());
    REQUIRE_FALSE(p["series"].empty());
    for (const json& s : p["series"]) CHECK(s["values"].size() == p["xs"].size());
    // the push is shaded
    REQUIRE(p["bands"].size() == 1);
    CHECK(p["bands"][0]["t0"].get<double>() == Approx(0.1));
    CHECK(p["bands"][0]["t1"].get<double>() == Approx(0.2));
    CHECK(p["bands"][0]["label"] == "push (20, -10, 0) N");
  }
  const json& velocity = plot_by_id(data, "velocity");
  REQUIRE(velocity["xs"].size() == run.log.size());
  const std::size_t k = run.log.size() / 2;
  const control::LogRow& row = run.log[k];
  const double vx = std::cos(row.heading) * row.v[3] + std::sin(row.heading) * row.v[4];
  CHECK(series_by_label(velocity, "v_x measured")["values"][k].get<double>() == Approx(vx).margin(6e-5));
  CHECK(series_by_label(plot_by_id(data, "height"), "base z")["values"][k].get<double>() == Approx(row.q[6]).margin(6e-5));
  const json& torques = plot_by_id(data, "torques");
  CHECK(torques["series"].size() == static_cast<std::size_t>(model.nv - 6 + 2));  // joints and +-limit
  const json& knee = series_by_label(torques, "left_knee_pitch_joint");
  const int knee_v = model.idx_v[static_cast<std::size_t>(model.joint_id("left_knee_pitch_joint"))];
  CHECK(knee["values"][k].get<double>() == Approx(row.tau[knee_v] / model.effort_limit[knee_v]).margin(6e-5));
  const json& contacts = plot_by_id(data, "contacts");
  CHECK(contacts["rows"].size() == ns);
  CHECK(contacts["series"].size() == ns + 1);  // a row per sphere and the touchdowns
  const json& replans = plot_by_id(data, "replans");
  CHECK(replans["xs"].size() == run.replans.size());
  CHECK(series_by_label(replans, "iterations")["values"][0].get<double>() == run.replans[0].iterations);
  CHECK(run.replans[0].iterations == 3);  // the paper's 3 Gauss-Newton iterations per replan
  CHECK(data["summary"].size() >= 6);
}

TEST_CASE("report: a trajopt page replays the knots and plots the solver's history", "[report]") {
  const io::TrajoptConfig config = hopper(15);
  idto::Solution solution;
  idto::SolverStats stats;
  io::solve_trajopt(config, solution, stats);
  io::ReportOptions options;
  options.bundle_source = "window.x = 1;";
  options.title = "hopper";
  const json data = io::trajopt_report_json(config.model, config.environment, config.problem.time_step, solution,
                                            stats, options);
  CHECK(data["kind"] == "trajopt");
  const json& frames = data["replay"]["frames"];
  REQUIRE(frames.size() == solution.q.size());
  CHECK(frames.back()["t"].get<double>() == Approx(config.problem.time_step * (solution.q.size() - 1)));
  const json& cost = plot_by_id(data, "cost");
  CHECK(cost["time_axis"] == false);
  REQUIRE(cost["xs"].size() == stats.iterations.size());
  CHECK(cost["series"][0]["values"][0].get<double>() == Approx(stats.iterations[0].cost).epsilon(1e-9));
  CHECK(plot_by_id(data, "convergence")["log_y"] == true);
  const json& forces = plot_by_id(data, "contact_forces");
  CHECK(forces["time_axis"] == true);
  CHECK(forces["series"].size() == config.model.contact_spheres.size());
  const json& tau = plot_by_id(data, "tau");
  CHECK(tau["series"].size() == static_cast<std::size_t>(config.model.nv));
  // tau has N values, the last knot none
  CHECK(tau["series"][2]["values"].back().is_null());
  CHECK(tau["series"][2]["values"][0].get<double>() == Approx(solution.tau[0][2]).margin(6e-5));
}

TEST_CASE("report: a 20 s walker page stays far below 10 MB", "[report]") {
  const Model model = achilles();
  const control::RunResult& stand = standing_run(model);
  control::RunResult run;
  run.sphere_names = stand.sphere_names;
  for (int k = 0; k <= 2000; ++k) {  // 20 s at 100 Hz
    control::LogRow row = stand.log[static_cast<std::size_t>(k) % stand.log.size()];
    row.t = 0.01 * k;
    row.q[4] = 0.5 * row.t;  // walking forward
    run.log.push_back(row);
  }
  for (int k = 0; k < 1000; ++k) run.replans.push_back({0.02 * k, 3.5, 3});
  const std::string text = control::walk_report_json(model, control::make_scenario("walk"), run).dump();
  INFO("data bytes: " << text.size());
  CHECK(text.size() < 4'000'000);  // + the 0.63 MB bundle: < 5 MB per 20 s page
}

TEST_CASE("report: errors name the problem and leave no file behind", "[report]") {
  const Model model = achilles();
  const control::RunResult& run = standing_run(model);
  const control::Scenario scenario = pushed_standing();
  const fs::path dir = test_dir();
  const std::string out = (dir / "errors.html").string();
  io::ReportOptions options;
  options.bundle_path = (dir / "no_such_bundle.js").string();
  CHECK_THROWS_WITH(control::write_walk_report_html(out, model, scenario, run, options), Catch::Contains("no_such_bundle.js"));
  options.bundle_path = dir.string();
  CHECK_THROWS_WITH(control::write_walk_report_html(out, model, scenario, run, options), Catch::Contains("is a directory"));
  CHECK_THROWS_WITH(control::write_walk_report_html(out, model, scenario, run, io::ReportOptions()),
                    Catch::Contains("no page bundle"));
  options.bundle_source = "window.x = 1;";
  const std::string bad = (dir / "no_such_dir" / "report.html").string();
  CHECK_THROWS_AS(control::write_walk_report_html(bad, model, scenario, run, options), Error);
  CHECK_THROWS_WITH(control::write_walk_report_html(bad, model, scenario, run, options), Catch::Contains(bad));
  CHECK_THROWS_WITH(control::write_walk_report_html(out, model, scenario, control::RunResult(), options),
                    Catch::Contains("no log rows"));
  control::RunResult wrong = run;
  wrong.log[3].q.resize(7);
  CHECK_THROWS_WITH(control::write_walk_report_html(out, model, scenario, wrong, options), Catch::Contains("model 25"));
  options.fps = std::nan("");
  CHECK_THROWS_WITH(control::write_walk_report_html(out, model, scenario, run, options), Catch::Contains("fps"));
  CHECK_FALSE(fs::exists(out));
  CHECK_FALSE(fs::exists(out + ".tmp"));
}

TEST_CASE("report: the pages work in headless Chromium", "[report][optional]") {
  const std::string node = find_on_path("node");
  CIMPC_REQUIRE_OPTIONAL(fs::exists("/usr/bin/chromium"), "Debian's chromium (apt-get install chromium)");
  CIMPC_REQUIRE_OPTIONAL(!node.empty(), "node on PATH (apt-get install nodejs npm)");
  CIMPC_REQUIRE_OPTIONAL(fs::exists(kBundle), "the page bundle " << kBundle << " (bash tools/report/build.sh)");
  CIMPC_REQUIRE_OPTIONAL(fs::exists(std::string(CIMPC_SOURCE_DIR) + "/tools/report/node_modules/playwright-core"),
                         "playwright-core in tools/report/node_modules (bash tools/report/build.sh)");
  const fs::path dir = test_dir();
  const std::string script = std::string(CIMPC_SOURCE_DIR) + "/tools/report/test/report_browser_test.mjs";
  const auto run_browser_test = [&](const fs::path& page) {
    const fs::path log = dir / (page.stem().string() + "_browser.log");
    const int status = std::system(("'" + node + "' '" + script + "' '" + page.string() + "' --screenshot '" +
                                    (dir / (page.stem().string() + ".png")).string() + "' >'" + log.string() + "' 2>&1")
                                       .c_str());
    INFO("browser test of " << page << ":\n" << read_text(log));
    CHECK(status == 0);
  };

  const Model model = achilles();
  io::ReportOptions options;
  options.bundle_path = kBundle;
  options.title = "cimpc report test: pushed standing";
  const fs::path walk_page = dir / "walk_report.html";
  control::write_walk_report_html(walk_page.string(), model, scenario_with_odd_names(), standing_run(model), options);
  run_browser_test(walk_page);

  const io::TrajoptConfig config = hopper(15);
  idto::Solution solution;
  idto::SolverStats stats;
  io::solve_trajopt(config, solution, stats);
  options.title = "cimpc report test: hopper";
  const fs::path trajopt_page = dir / "trajopt_report.html";
  io::write_trajopt_report_html(trajopt_page.string(), config.model, config.environment, config.problem.knot_times(),
                                solution, stats, options);
  run_browser_test(trajopt_page);
}
