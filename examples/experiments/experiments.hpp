#pragma once
// The experiment runner of cimpc-experiments as functions (docs/experiments.md): run_experiments
// runs the selected protocols into a folder, merge unites shard outputs. Used by the program
// (main.cpp) and by the Python module (bindings/python).
//
// Needs CIMPC_SOURCE_DIR, CIMPC_ACHILLES_DIR and CIMPC_ACHILLES_URDF defined by the build.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include <unistd.h>
#include <yaml-cpp/yaml.h>
#include "aggregate.hpp"
#include "cimpc/experiment/runner.hpp"
#include "cimpc/io/biped_yaml.hpp"
#include "cimpc/io/urdf.hpp"
#include "cimpc/control/walker_yaml.hpp"
#include "cimpc/control/closed_loop.hpp"
#include "protocols.hpp"

namespace cimpc_experiments {

namespace fs = std::filesystem;
namespace ex = cimpc::experiment;

/// A YAML node as JSON: maps and sequences recursively; scalars as bool, integer, number or
/// string, whichever reads back the same.
inline Json yaml_to_json(const YAML::Node& n) {
  if (n.IsMap()) {
    Json out = Json::object();
    for (const auto& kv : n) out[kv.first.as<std::string>()] = yaml_to_json(kv.second);
    return out;
  }
  if (n.IsSequence()) {
    Json out = Json::array();
    for (const auto& v : n) out.push_back(yaml_to_json(v));
    return out;
  }
  if (!n.IsScalar()) return nullptr;
  const std::string text = n.Scalar();
  if (text == "true" || text == "false") return text == "true";
  try {
    std::size_t used = 0;
    const long long i = std::stoll(text, &used);
    if (used == text.size()) return i;
  } catch (...) {
  }
  try {
    std::size_t used = 0;
    const double d = std::stod(text, &used);
    if (used == text.size()) return d;
  } catch (...) {
  }
  return text;
}

/// b over a: maps merge key by key, anything else replaces (the walker's overlay rule).
inline void merge_into(Json& a, const Json& b) {
  if (!a.is_object() || !b.is_object()) {
    a = b;
    return;
  }
  for (const auto& [key, value] : b.items()) {
    if (a.contains(key)) merge_into(a[key], value);
    else a[key] = value;
  }
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `git rev-parse` of the source tree, "unknown" outside a checkout; "+dirty" with local changes.
inline std::string source_commit() {
  const std::string dir = CIMPC_SOURCE_DIR;
  auto run = [](const std::string& cmd) {
    std::string out;
    if (FILE* p = ::popen(cmd.c_str(), "r")) {
      char buf[256];
      while (std::fgets(buf, sizeof(buf), p)) out += buf;
      ::pclose(p);
    }
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    return out;
  };
  std::string commit = run("git -C '" + dir + "' rev-parse --short=12 HEAD 2>/dev/null");
  if (commit.empty()) return "unknown";
  if (!run("git -C '" + dir + "' status --porcelain --untracked-files=no 2>/dev/null").empty()) commit += "+dirty";
  return commit;
}

inline std::string hex(std::uint64_t h) {
  char buf[20];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

struct RunConfig {
  std::vector<std::string> experiments;
  std::vector<std::string> controllers;
  std::optional<int> trials;
  bool quick = false;
  std::vector<std::string> configs;
  std::string robot = std::string(CIMPC_ACHILLES_DIR) + "/achilles.yaml";  ///< biped description
  std::string urdf;  ///< default: the description's
  int jobs = 1;
  std::string out = "experiments_out";
  std::string shard_text;
  bool resume = false;
  bool quiet = false;
  std::string noise_reach = "reference";
  std::optional<std::string> simulator;  ///< overrides the settings' simulator.engine
  std::string seed_set = "report";       ///< which draws: report (the docs' tables) or tuning
};

/// Everything the results depend on besides the trial key: the merged walker settings, the
/// config files' text, the protocol's settings and rows.
inline Json settings_json(const RunConfig& c, const ProtocolSettings& ps, const Protocol& p) {
  Json walker = Json::object();
  Json files = Json::array();
  for (const std::string& path : c.configs) {
    merge_into(walker, yaml_to_json(YAML::LoadFile(path)));
    files.push_back(Json{{"path", path}, {"fnv1a64", hex(fnv1a(read_text(path)))}});
  }
  Json rows = Json::array();
  for (const Row& r : p.rows) rows.push_back(Json{{"name", r.name}, {"parameters", r.parameters}});
  Json settings{{"walker", walker},
                {"config_files", files},
                {"urdf_fnv1a64", hex(fnv1a(read_text(c.urdf)))},
                {"robot_fnv1a64", hex(fnv1a(read_text(c.robot)))},
                {"protocol", ps.to_json()},
                {"rows", rows}};
  if (c.seed_set != "report") settings["seed_set"] = c.seed_set;  // the report set keeps its hashes
  return settings;
}

inline std::string settings_hash(const Json& settings) {
  // the file paths do not change a result, their contents do
  Json hashed = settings;
  for (auto& f : hashed["config_files"]) f.erase("path");
  return hex(fnv1a(hashed.dump()));
}

/// Writes trials.jsonl (canonical order), summary.json, table.md and table.csv of one experiment.
inline void write_results(const fs::path& dir, const Protocol& protocol, const std::vector<std::string>& controllers,
                   const std::vector<Json>& records, const Json& settings, const std::string& hash,
                   const std::string& commit, const std::string& shard) {
  std::string lines;
  for (const Json& r : records) lines += r.dump() + "\n";
  cimpc::io::write_file_atomically((dir / "trials.jsonl").string(), lines);
  Aggregate a = aggregate(protocol, controllers, records, settings, hash);
  a.summary["commit"] = commit;
  if (!shard.empty()) a.summary["shard"] = shard;
  cimpc::io::write_file_atomically((dir / "summary.json").string(), a.summary.dump(2) + "\n");
  cimpc::io::write_file_atomically((dir / "table.md").string(), a.table_md);
  cimpc::io::write_file_atomically((dir / "table.csv").string(), a.table_csv);
}

inline cimpc::control::ControllerKind controller_kind(const std::string& name) { return cimpc::control::parse_controller(name); }

inline int run_experiments(RunConfig c) {
  if (c.configs.empty()) c.configs.push_back(std::string(CIMPC_ACHILLES_DIR) + "/walker.yaml");
  // the robot by name (docs/walker.md#robot-description)
  const cimpc::control::Biped biped = cimpc::control::load_biped(c.robot, c.urdf);
  if (c.urdf.empty()) c.urdf = biped.description.urdf;  // hashed into the settings
  const cimpc::Model& model = biped.model;
  cimpc::control::WalkerParameters params = cimpc::control::load_walker_parameters(c.configs);
  if (c.simulator) {
    params.simulator.engine = cimpc::sim::parse_simulator_engine(*c.simulator);
    params.simulator.validate();
  }
  // fail before the first trial, not in every one
  if (params.simulator.engine == cimpc::sim::SimulatorEngine::kMujoco && !cimpc::sim::mujoco_available())
    cimpc::sim::make_simulator(model, cimpc::Environment::flat_ground(), params.simulator);
  ProtocolSettings ps;
  ps.t_ssp = params.gait.t_ssp;
  ps.simulator = cimpc::sim::simulator_engine_name(params.simulator.engine);
  ps.nbodies = model.nbodies;
  if (c.noise_reach == "reference") ps.noise_reach = cimpc::control::StateNoiseReach::kReferenceOnly;
  else if (c.noise_reach == "controller") ps.noise_reach = cimpc::control::StateNoiseReach::kWholeController;
  else throw cimpc::ConfigError("--noise-reach must be reference or controller, got '" + c.noise_reach + "'");
  const std::vector<Protocol> protocols = make_protocols(ps);
  const ex::Shard shard = c.shard_text.empty() ? ex::Shard{} : ex::parse_shard(c.shard_text);
  if (c.trials && *c.trials < 1) throw cimpc::ConfigError("--trials must be >= 1");
  if (c.seed_set != "report" && c.seed_set != "tuning")
    throw cimpc::ConfigError("--seed-set must be report or tuning, got '" + c.seed_set + "'");

  std::vector<const Protocol*> selected;
  for (const std::string& name : c.experiments) {
    bool found = false;
    for (const Protocol& p : protocols) {
      if (name == "all" || p.name == name) {
        selected.push_back(&p);
        found = true;
      }
    }
    if (!found) {
      std::string known;
      for (const Protocol& p : protocols) known += " " + p.name;
      throw cimpc::ConfigError("unknown experiment '" + name + "' (known: all" + known + ")");
    }
  }
  for (const std::string& ctrl : c.controllers) controller_kind(ctrl);  // validates the names
  fs::create_directories(c.out);
  const std::string commit = source_commit();

  for (const Protocol* protocol : selected) {
    const fs::path dir = fs::path(c.out) / protocol->name;
    fs::create_directories(dir / "series");
    const fs::path trials_path = dir / "trials.jsonl";
    if (!c.resume && fs::exists(trials_path) && fs::file_size(trials_path) > 0)
      throw cimpc::ConfigError(trials_path.string() + " exists: pass --resume to go on with it, or choose another --out");
    const std::vector<std::string> controllers = c.controllers.empty() ? protocol->controllers : c.controllers;
    const int requested = c.trials ? *c.trials : (c.quick ? protocol->quick_trials : protocol->default_trials);
    std::vector<ex::TrialKey> keys;  // canonical order: row, index, controller
    for (const Row& row : protocol->rows) {
      const int n = trials_of(*protocol, row, requested);
      for (int i = 0; i < n; ++i)
        for (const std::string& ctrl : controllers) keys.push_back(ex::TrialKey{protocol->name, row.name, ctrl, i});
    }
    const std::vector<ex::TrialKey> mine = ex::select_shard(keys, shard);
    const Json settings = settings_json(c, ps, *protocol);
    const std::string hash = settings_hash(settings);

    const auto run_one = [&](const ex::TrialKey& key) {
      const Row* row = nullptr;
      for (const Row& r : protocol->rows)
        if (r.name == key.row) row = &r;
      const std::uint64_t seed = trial_seed(key.experiment, key.row, key.index, c.seed_set);
      std::mt19937_64 rng(seed);
      TrialSetup setup = protocol->setup(*row, key.index, rng);
      const auto tic = std::chrono::steady_clock::now();
      const cimpc::control::RunResult run = cimpc::control::run_closed_loop(biped, setup.scenario, controller_kind(key.controller), params);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - tic).count();
      ex::TrialOutput out;
      out.record["seed"] = hex(seed);
      out.record["draws"] = setup.draws;
      const Json outcome = outcome_json(run);  // named: items() of a temporary would dangle
      for (const auto& [k, v] : outcome.items()) out.record[k] = v;
      out.record["metrics"] = protocol->metrics ? protocol->metrics(*row, setup, run) : Json::object();
      out.timing = Json{{"wall_s", round_to(wall, 3)}, {"simulated_s", round_to(run.summary.duration_s, 3)},
                        {"solve_ms_p50", round_to(run.summary.controller_ms_p50, 3)},
                        {"solve_ms_p99", round_to(run.summary.controller_ms_p99, 3)}};
      if (protocol->series_csv && key.index == 0) {
        cimpc::io::write_file_atomically((dir / "series" / (key.row + "_" + key.controller + ".csv")).string(),
                                  protocol->series_csv(*row, setup, run));
      }
      return out;
    };

    ex::RunnerOptions options;
    options.jobs = c.jobs;
    options.quiet = c.quiet;
    options.trials_path = trials_path.string();
    options.timing_path = (dir / "timing.jsonl").string();
    options.settings_hash = hash;
    options.progress_label = protocol->name + (c.shard_text.empty() ? "" : " shard " + c.shard_text);
    const auto tic = std::chrono::steady_clock::now();
    const std::vector<Json> records = ex::run_trials(mine, run_one, options);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - tic).count();
    write_results(dir, *protocol, controllers, records, settings, hash, commit, c.shard_text);
    char host[256] = "unknown";
    ::gethostname(host, sizeof(host) - 1);
    cimpc::io::write_file_atomically(
        (dir / "run.json").string(),
        Json{{"commit", commit}, {"host", host}, {"hardware_threads", std::thread::hardware_concurrency()},
             {"jobs", c.jobs}, {"shard", c.shard_text.empty() ? "1/1" : c.shard_text}, {"trials", records.size()},
             {"wall_s", round_to(wall, 1)}}
                .dump(2) + "\n");
    if (!c.quiet) std::fprintf(stderr, "%s: %zu trials in %.0f s -> %s\n", protocol->name.c_str(), records.size(), wall,
                               (dir / "table.md").string().c_str());
  }
  std::printf("wrote %s (tables: %s/<experiment>/table.md; figures: tools/plots/plot_experiments.py %s)\n",
              c.out.c_str(), c.out.c_str(), c.out.c_str());
  return 0;
}

/// Unites shard outputs: the same records and settings give the same files as one run.
inline int merge(const std::vector<std::string>& inputs, const std::string& out, bool quiet) {
  const cimpc::Model model = cimpc::io::load_urdf(CIMPC_ACHILLES_URDF);
  ProtocolSettings ps;
  ps.nbodies = model.nbodies;
  const std::vector<Protocol> protocols = make_protocols(ps);
  int merged_experiments = 0;
  for (const Protocol& protocol : protocols) {
    std::map<ex::TrialKey, Json> records;
    std::optional<Json> settings;
    std::string hash, commit;
    std::vector<std::string> controllers;
    for (const std::string& in : inputs) {
      const fs::path dir = fs::path(in) / protocol.name;
      if (!fs::exists(dir / "summary.json")) continue;
      const Json summary = Json::parse(read_text((dir / "summary.json").string()));
      if (!settings) {
        settings = summary["settings"];
        hash = summary["settings_hash"];
        commit = summary["commit"];
        controllers = summary["controllers"].get<std::vector<std::string>>();
      } else if (summary["settings_hash"] != hash) {
        throw cimpc::ConfigError(dir.string() + ": other settings than the first input (settings_hash " +
                                 summary["settings_hash"].get<std::string>() + " vs " + hash + ")");
      }
      if (summary["commit"] != commit) commit = "mixed";
      for (Json& r : ex::read_json_lines((dir / "trials.jsonl").string())) {
        if (r.value("settings", std::string()) != hash) continue;
        const ex::TrialKey key = ex::key_of(r);
        const auto it = records.find(key);
        if (it != records.end() && it->second != r)
          throw cimpc::ConfigError("trial " + key.label() + " differs between inputs");
        records[key] = std::move(r);
      }
      if (fs::exists(dir / "series"))
        for (const auto& f : fs::directory_iterator(dir / "series")) {
          fs::create_directories(fs::path(out) / protocol.name / "series");
          fs::copy_file(f.path(), fs::path(out) / protocol.name / "series" / f.path().filename(),
                        fs::copy_options::overwrite_existing);
        }
    }
    if (!settings) continue;
    // canonical order: the protocol's rows, then index, then controller order
    std::vector<Json> ordered;
    for (const Row& row : protocol.rows) {
      std::map<int, std::vector<const Json*>> by_index;
      for (const auto& [key, r] : records)
        if (key.row == row.name) by_index[key.index].push_back(&r);
      for (const auto& [index, rs] : by_index)
        for (const std::string& ctrl : controllers)
          for (const Json* r : rs)
            if ((*r)["controller"] == ctrl) ordered.push_back(*r);
    }
    const fs::path dir = fs::path(out) / protocol.name;
    fs::create_directories(dir);
    write_results(dir, protocol, controllers, ordered, *settings, hash, commit, "");
    ++merged_experiments;
    if (!quiet) std::fprintf(stderr, "merge: %s: %zu trials\n", protocol.name.c_str(), ordered.size());
  }
  if (merged_experiments == 0) throw cimpc::ConfigError("merge: no experiment results in the inputs");
  std::printf("wrote %s\n", out.c_str());
  return 0;
}

}  // namespace cimpc_experiments
