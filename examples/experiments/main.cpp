// cimpc-experiments: the paper's evaluation as batch experiments (docs/experiments.md).
//
//   cimpc-experiments --experiment all --jobs 2 --out experiments_out
//   cimpc-experiments --experiment random_push --shard 2/4 --out shard2
//   cimpc-experiments merge --out merged shard1 shard2 shard3 shard4
//
// Per experiment, DIR/<name>/ holds trials.jsonl (one record per trial, appended as each
// finishes, sorted at the end), timing.jsonl (wall-clock figures), summary.json, table.md,
// table.csv, series/ (time series for figures) and run.json (when, where, how long).

#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "experiments.hpp"

using namespace cimpc_experiments;

int main(int argc, char** argv) {
  CLI::App app{"The paper's evaluation as batch experiments with statistics (docs/experiments.md). "
               "Experiments: velocity_tracking, random_push, push_schedule, push_phase_sweep, uncertainty, "
               "scenarios."};
  app.get_formatter()->column_width(36);
  RunConfig c;
  c.experiments = {"all"};
  app.add_option("--experiment", c.experiments, "experiment name(s) or all (repeatable)")->capture_default_str();
  app.add_option("--controllers", c.controllers, "subset of proposed, mpc, hlip (default: each experiment's)")
      ->delimiter(',');
  app.add_option("--trials", c.trials, "trials per row and controller, >= 1 (default: each experiment's, "
                                       "e.g. 200 for random_push)");
  app.add_flag("--quick", c.quick, "a handful of trials per row (checks every output, for CI)");
  app.add_option("--config", c.configs, "walker settings YAML, repeatable overlays (default: "
                                        "examples/achilles/walker.yaml)");
  app.add_option("--robot", c.robot, "biped description YAML (docs/walker.md#robot-description)")->capture_default_str();
  app.add_option("--urdf", c.urdf, "robot model (default: the description's urdf)");
  app.add_option("--jobs,-j", c.jobs, "trials run at once (threads), >= 1")->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--out", c.out, "output folder")->capture_default_str();
  app.add_option("--shard", c.shard_text, "run shard K/N of the trials (merge the N outputs with `merge`)");
  app.add_flag("--resume", c.resume, "go on with DIR's trial logs: finished trials are skipped");
  app.add_option("--noise-reach", c.noise_reach,
                 "where state noise reaches: reference (the reference generator only, as the paper's code) "
                 "or controller (the MPC's initial state too)")
      ->capture_default_str();
  app.add_option("--simulator", c.simulator,
                 std::string("builtin or mujoco (default: the settings' simulator.engine, builtin)") +
                     (cimpc::sim::mujoco_available() ? "" : "; this build has no MuJoCo"));
  app.add_option("--seed-set", c.seed_set,
                 "which random draws: report (the tables of docs/experiments.md) or tuning (independent "
                 "draws to tune on, so the reported trials stay held out)")
      ->capture_default_str();
  app.add_flag("--quiet", c.quiet, "no progress on stderr");

  CLI::App* merge_cmd = app.add_subcommand("merge", "unite the outputs of shards into one result");
  std::vector<std::string> merge_inputs;
  std::string merge_out;
  merge_cmd->add_option("inputs", merge_inputs, "output folders of the shards")->required();
  merge_cmd->add_option("--out", merge_out, "merged output folder")->required();
  CLI11_PARSE(app, argc, argv);

  try {
    if (*merge_cmd) return merge(merge_inputs, merge_out, c.quiet);
    return run_experiments(c);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cimpc-experiments: error: %s\n", e.what());
    return 1;
  }
}
