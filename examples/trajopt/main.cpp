// cimpc-trajopt: load a problem YAML (docs/trajopt.md), solve it with IDTO, write the result.
//
//   cimpc-trajopt examples/trajopt/pendulum.yaml --out pendulum_out

#include <cstdio>
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include <filesystem>

#include "cimpc/io/report.hpp"
#include "cimpc/io/trajopt_output.hpp"
#include "cimpc/io/trajopt_yaml.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Solve a trajectory-optimization problem described by a YAML file (docs/trajopt.md). "
               "Writes q.csv, v.csv, tau.csv, contact_forces.csv, stats.json and report.html "
               "(replay of the knots and the solver's history, opens offline) into --out."};
  std::string problem_file;
  std::string out_dir;
  bool quiet = false;
  std::optional<int> max_iterations;
  app.add_option("problem", problem_file, "problem YAML file")->required();
  app.add_option("--out,-o", out_dir, "output folder (created if missing)")->required();
  app.add_option("--max-iterations", max_iterations,
                 "Gauss-Newton iterations, in [0, 100000] (default: the file's solver.max_iterations)");
  app.add_flag("--quiet,-q", quiet, "print nothing but errors and warnings");
  CLI11_PARSE(app, argc, argv);

  try {
    // checked here, not by CLI11, whose range message prints INT_MAX-sized bounds in full
    if (max_iterations && (*max_iterations < 0 || *max_iterations > 100000))
      throw cimpc::ConfigError("--max-iterations must be in [0, 100000], got " + std::to_string(*max_iterations));
    cimpc::io::TrajoptConfig config = cimpc::io::load_trajopt_file(problem_file);
    if (max_iterations) config.solver.max_iterations = *max_iterations;
    cimpc::idto::Solution solution;
    cimpc::idto::SolverStats stats;
    cimpc::io::solve_trajopt(config, solution, stats);
    // an earlier run's report must not sit next to this run's files
    std::filesystem::remove(out_dir + "/report.html");
    cimpc::io::write_trajopt_output(out_dir, config.model, config.problem.knot_times(), solution,
                                    stats);
    cimpc::io::ReportOptions report;
    report.bundle_path = CIMPC_REPORT_JS;
    report.title = "cimpc-trajopt: " + std::filesystem::path(problem_file).filename().string();
    report.subtitle = std::string(cimpc::idto::to_string(stats.status)) + " after " +
                      std::to_string(stats.num_iterations) + " iterations";
    const bool with_report = std::filesystem::exists(report.bundle_path);
    if (with_report) {
      cimpc::io::write_trajopt_report_html(out_dir + "/report.html", config.model, config.environment,
                                           config.problem.knot_times(), solution, stats, report);
    } else {
      std::cerr << "cimpc-trajopt: WARNING: no report.html: the page bundle " << CIMPC_REPORT_JS
                << " is missing (bash tools/report/build.sh; needs node and npm)\n";
    }
    if (!quiet) {
      std::printf("%s: %s after %d iterations, cost %.6g -> %.6g, max constraint violation "
                  "%.3g, %.1f ms; wrote %s%s\n",
                  problem_file.c_str(), cimpc::idto::to_string(stats.status),
                  stats.num_iterations, stats.initial_cost, stats.final_cost,
                  stats.max_constraint_violation, stats.solve_time_ms, out_dir.c_str(),
                  with_report ? " (open report.html in a browser)" : "");
    }
    // a failed solve still writes its best iterate, but the exit code says so:
    // 2 = no further decrease found, 3 = a numerical failure (docs/trajopt.md)
    using cimpc::idto::ExitStatus;
    switch (stats.status) {
      case ExitStatus::kConverged:
      case ExitStatus::kMaxIterations: return 0;
      case ExitStatus::kLinesearchFailed:
        std::cerr << "cimpc-trajopt: solver stopped: " << stats.reason << "\n";
        return 2;
      case ExitStatus::kFactorizationFailed:
      case ExitStatus::kNonFinite:
        std::cerr << "cimpc-trajopt: numerical failure (" << cimpc::idto::to_string(stats.status)
                  << ") after " << stats.num_iterations << " iterations: " << stats.reason << "\n";
        return 3;
    }
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "cimpc-trajopt: error: " << e.what() << "\n";
    return 1;
  }
}
