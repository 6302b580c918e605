// achilles_walk: runs one scenario of the Achilles humanoid in closed loop and writes log.csv,
// summary.json and report.html (3-D replay and plots) into --out. All logic lives in the
// library (cimpc/control/closed_loop.hpp); this file parses arguments and writes the outputs.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

#include <CLI/CLI.hpp>

#include "cimpc/control/walk_report.hpp"
#include "cimpc/control/walk_output.hpp"
#include "cimpc/control/walker_yaml.hpp"
#include "cimpc/control/closed_loop.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Achilles humanoid walking in closed loop (built-in simulator or MuJoCo). Writes DIR/log.csv, "
               "DIR/summary.json and DIR/report.html (3-D replay and plots, opens offline)."};
  app.get_formatter()->column_width(34);
  std::string scenario_name = "walk", controller_name = "proposed", out_dir = "achilles_out";
  std::string robot = std::string(CIMPC_ACHILLES_DIR) + "/achilles.yaml", urdf;
  std::vector<std::string> configs;
  std::optional<double> duration, push_time;
  std::optional<std::string> simulator_name;
  unsigned seed = 0;
  bool quiet = false;
  app.add_option("--scenario", scenario_name, "stand|walk|backward|stroll|turn|push|terrain|wall|heights")
      ->capture_default_str();
  app.add_option("--controller", controller_name, "proposed (HLIP + CI-MPC), mpc (CI-MPC only) or hlip (HLIP only)")
      ->capture_default_str();
  app.add_option("--duration", duration, "simulated time [s], in (0, 3600] (default: the scenario's, 16 s for walk)");
  app.add_option("--seed", seed, "seed of the scenario's random draws (push time, terrain, noise)")
      ->capture_default_str();
  app.add_option("--push-time", push_time,
                 "start of the push [s], >= 0 (push and wall; default: drawn from --seed)");
  app.add_option("--simulator", simulator_name,
                 std::string("builtin or mujoco (default: the settings' simulator.engine, builtin)") +
                     (cimpc::sim::mujoco_available() ? "" : "; this build has no MuJoCo"));
  app.add_option("--out", out_dir, "output directory (created if missing)")->capture_default_str();
  app.add_option("--robot", robot, "biped description YAML (docs/walker.md#robot-description)")
      ->capture_default_str();
  app.add_option("--urdf", urdf, "robot model (default: the description's urdf)");
  app.add_option("--config", configs,
                 "settings YAML, repeatable: each file overlays the previous ones (every key is "
                 "optional). Default: " CIMPC_ACHILLES_DIR "/walker.yaml");
  app.add_flag("--quiet", quiet, "no progress line on stderr");
  CLI11_PARSE(app, argc, argv);

  try {
    // checked here, not by CLI11: its range messages print DBL_MAX in full, and a NaN passes them
    const auto number = [](double x) {
      std::ostringstream s;
      s << x;
      return s.str();
    };
    if (duration && !(*duration > 0 && *duration <= cimpc::control::Scenario::kMaxDuration))
      throw cimpc::ConfigError("--duration must be in (0, 3600] s, got " + number(*duration));
    if (push_time && !(*push_time >= 0 && std::isfinite(*push_time)))
      throw cimpc::ConfigError("--push-time must be a finite time >= 0 s, got " + number(*push_time));
    const cimpc::control::Biped biped = cimpc::control::load_biped(robot, urdf);
    const cimpc::Model& model = biped.model;
    cimpc::control::Scenario scenario = cimpc::control::make_scenario(scenario_name, seed);
    if (duration) scenario.duration = *duration;
    if (push_time) scenario.set_push_start(*push_time);
    const cimpc::control::ControllerKind controller = cimpc::control::parse_controller(controller_name);
    if (configs.empty()) configs.push_back(std::string(CIMPC_ACHILLES_DIR) + "/walker.yaml");
    cimpc::control::WalkerParameters params = cimpc::control::load_walker_parameters(configs);
    if (simulator_name) {
      params.simulator.engine = cimpc::sim::parse_simulator_engine(*simulator_name);
      params.simulator.validate();
    }
    if (!quiet) {
      std::fprintf(stderr, "settings:");
      for (const auto& c : configs) std::fprintf(stderr, " %s", c.c_str());
      std::fprintf(stderr, "\n");
    }
    std::filesystem::create_directories(out_dir);
    int last_percent = -1;
    const bool terminal = ::isatty(2) == 1;
    auto progress = [&](double t) {
      if (quiet) return;
      const int percent = static_cast<int>(100.0 * t / scenario.duration);
      // one update per percent on a terminal (redrawn in place), per 10 % in a log file
      if (percent == last_percent || (!terminal && percent % 10 != 0)) return;
      last_percent = percent;
      std::fprintf(stderr, terminal ? "\r%s/%s: t = %6.2f s of %.1f s (%3d%%)" : "%s/%s: t = %6.2f s of %.1f s (%3d%%)\n",
                   scenario_name.c_str(), controller_name.c_str(), t, scenario.duration, percent);
    };
    const cimpc::control::RunResult run =
        cimpc::control::run_closed_loop(biped, scenario, controller, params, progress);
    if (!quiet && terminal) std::fprintf(stderr, "\n");
    // a run that stopped in its first step has nothing to show: say why, write nothing
    if (run.log.empty())
      throw cimpc::Error("the run stopped in its first step: " +
                         (run.summary.failure.empty() ? std::string("no log row") : run.summary.failure));
    const auto& s = run.summary;
    const auto fields = cimpc::control::summary_fields(s);
    const auto field = [&](const char* key) { return cimpc::control::format_summary_field(fields, key); };
    const std::string outcome = std::string(s.fell ? "FELL" : "ok") + " after " +
                                cimpc::io::internal::report::fixed(s.duration_s, 1) + " s";

    // the report inlines the page bundle that scripts/setup.sh builds when node and npm are there
    cimpc::io::ReportOptions report;
    report.bundle_path = CIMPC_REPORT_JS;
    report.title = "achilles_walk: " + scenario_name + " / " + controller_name + " (" + s.simulator + ")";
    report.subtitle = outcome + (s.fell ? ": " + s.failure : std::string());
    const bool with_report = std::filesystem::exists(report.bundle_path);

    // All or nothing: the previous run's outputs go first, so the folder never mixes two runs;
    // each file is written whole (temporary name, checked, renamed), and when one fails the
    // ones already written are removed again.
    // (the figures are tools/plots/plot_run.py's, which scripts/run.sh draws from log.csv)
    const std::vector<std::string> outputs = {"log.csv",      "summary.json", "report.html",
                                              "velocity.png", "velocity.svg", "gait.png",
                                              "gait.svg",     "torques.png",  "torques.svg"};
    for (const std::string& name : outputs) std::filesystem::remove(out_dir + "/" + name);
    std::vector<std::string> written;
    try {
      cimpc::control::write_walk_log_csv(out_dir + "/log.csv", model, run);
      written.push_back("log.csv");
      cimpc::control::write_walk_summary_json(out_dir + "/summary.json", scenario_name, controller_name, run.summary);
      written.push_back("summary.json");
      if (with_report) {
        cimpc::control::write_walk_report_html(out_dir + "/report.html", model, scenario, run, report);
        written.push_back("report.html");
      }
    } catch (...) {
      std::error_code ignored;
      for (const std::string& name : written) std::filesystem::remove(out_dir + "/" + name, ignored);
      throw;
    }
    if (!with_report)
      std::fprintf(stderr, "achilles_walk: WARNING: no report.html: the page bundle %s is missing "
                           "(bash tools/report/build.sh; needs node and npm)\n", CIMPC_REPORT_JS);
    std::printf("%s/%s (%s): %s, distance %s m, mean |vx error| %s m/s (hold), heel-first %s, "
                "real-time factor %s\n",
                scenario_name.c_str(), controller_name.c_str(), s.simulator.c_str(), outcome.c_str(), field("distance_m").c_str(),
                field("mean_abs_vx_error_hold").c_str(), field("heel_first_fraction").c_str(),
                field("real_time_factor").c_str());
    if (s.fell) std::printf("reason: %s\n", s.failure.c_str());
    std::string list;
    for (const std::string& name : written) list += (list.empty() ? "" : ", ") + name;
    std::printf("wrote %s into %s\n", list.c_str(), out_dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "achilles_walk: error: %s\n", e.what());
    return 1;
  }
}
