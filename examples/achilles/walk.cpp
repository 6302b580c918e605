// achilles_walk: runs one scenario of the Achilles humanoid in closed loop and writes
// log.csv, summary.json, velocity.svg, gait.svg and replay.html into --out. All logic lives in the library
// (cimpc/sim/closed_loop.hpp); this file parses arguments and writes the outputs.

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cimpc/io/replay.hpp"
#include "cimpc/io/urdf.hpp"
#include "cimpc/io/walk_output.hpp"
#include "cimpc/io/walker_yaml.hpp"
#include "cimpc/sim/closed_loop.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Achilles humanoid walking in the built-in simulator"};
  std::string scenario_name = "walk", controller_name = "proposed", out_dir = "achilles_out";
  std::string urdf = CIMPC_ACHILLES_URDF;
  std::vector<std::string> configs;
  double duration = -1;
  unsigned seed = 0;
  bool quiet = false;
  app.add_option("--scenario", scenario_name, "stand|walk|backward|turn|push|terrain|wall|heights")
      ->capture_default_str();
  app.add_option("--controller", controller_name, "hlip, proposed (HLIP + CI-MPC) or mpc (CI-MPC only)")
      ->capture_default_str();
  app.add_option("--duration", duration, "simulated seconds (default: the scenario's)");
  app.add_option("--seed", seed, "seed of the scenario's random draws")->capture_default_str();
  std::optional<double> push_time;
  app.add_option("--push-time", push_time,
                 "start of the push [s] (push and wall; default: drawn from --seed)");
  app.add_option("--out", out_dir, "output directory")->capture_default_str();
  app.add_option("--urdf", urdf, "robot description")->capture_default_str();
  app.add_option("--config", configs,
                 "settings YAML, repeatable: each file overlays the previous ones (every key is "
                 "optional). Default: " CIMPC_ACHILLES_DIR "/walker.yaml");
  app.add_flag("--quiet", quiet, "no progress line");
  CLI11_PARSE(app, argc, argv);

  try {
    const cimpc::Model model = cimpc::io::load_urdf(urdf);
    cimpc::sim::Scenario scenario = cimpc::sim::make_scenario(scenario_name, seed);
    if (duration > 0) scenario.duration = duration;
    if (push_time) scenario.set_push_start(*push_time);
    const cimpc::sim::ControllerKind controller = cimpc::sim::parse_controller(controller_name);
    if (configs.empty()) configs.push_back(std::string(CIMPC_ACHILLES_DIR) + "/walker.yaml");
    const cimpc::sim::WalkerParameters params = cimpc::io::load_walker_parameters(configs);
    if (!quiet) {
      std::fprintf(stderr, "settings:");
      for (const auto& c : configs) std::fprintf(stderr, " %s", c.c_str());
      std::fprintf(stderr, "\n");
    }
    std::filesystem::create_directories(out_dir);
    int last_percent = -1;
    auto progress = [&](double t) {
      if (quiet) return;
      const int percent = static_cast<int>(100.0 * t / scenario.duration);
      if (percent == last_percent) return;  // one update per percent
      last_percent = percent;
      std::fprintf(stderr, "\r%s/%s: t = %6.2f s of %.1f s (%3d%%)", scenario_name.c_str(),
                   controller_name.c_str(), t, scenario.duration, percent);
    };
    const cimpc::sim::RunResult run =
        cimpc::sim::run_closed_loop(model, scenario, controller, params, progress);
    if (!quiet) std::fprintf(stderr, "\n");
    cimpc::io::write_walk_log_csv(out_dir + "/log.csv", model, run);
    cimpc::io::write_walk_summary_json(out_dir + "/summary.json", scenario_name, controller_name, run.summary);
    cimpc::io::write_velocity_plot_svg(out_dir + "/velocity.svg", run);
    cimpc::io::write_gait_diagram_svg(out_dir + "/gait.svg", run);
    const auto& s = run.summary;
    // the replay inlines the three.js bundle that scripts/setup.sh builds when npm is there
    cimpc::io::ReplayOptions replay;
    replay.three_js_path = CIMPC_REPLAY_JS;
    replay.title = "achilles_walk: " + scenario_name + " / " + controller_name;
    replay.subtitle = std::string(s.fell ? "FELL" : "ok") + " after " + std::to_string(s.duration_s) + " s";
    std::string replay_name = ",replay.html";
    if (std::filesystem::exists(replay.three_js_path)) {
      cimpc::io::write_replay_html(out_dir + "/replay.html", model, scenario.environment, run, replay);
    } else {
      replay_name.clear();
      std::fprintf(stderr, "achilles_walk: no replay.html: %s is missing (bash tools/replay/build.sh; needs node and npm)\n",
                   CIMPC_REPLAY_JS);
    }
    std::printf("%s/%s: %s after %.2f s, distance %.2f m, |vx error| %.3f m/s (hold), heel-first %.2f, "
                "real-time factor %.1f\nwrote %s/{log.csv,summary.json,velocity.svg,gait.svg%s}\n",
                scenario_name.c_str(), controller_name.c_str(), s.fell ? "FELL" : "ok", s.duration_s,
                s.distance_m, s.mean_abs_vx_error_hold, s.heel_first_fraction, s.real_time_factor,
                out_dir.c_str(), replay_name.c_str());
    if (s.fell) std::printf("reason: %s\n", s.failure.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "achilles_walk: %s\n", e.what());
    return 1;
  }
}
