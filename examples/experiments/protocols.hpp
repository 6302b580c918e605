#pragma once

// The paper's evaluation as named, seeded protocols for the Achilles walker (docs/experiments.md
// says what each measures and why its parameters are what they are). A protocol maps
// (row, trial index) to a scenario and its random draws, and a finished run to its outcome
// and metrics. The draws depend on (experiment, row, index) only, never on the controller:
// trial i of every controller meets the same push, masses, terrain and noise (paired trials).

#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cimpc/experiment/runner.hpp"
#include "cimpc/control/closed_loop.hpp"
#include "cimpc/control/scenario.hpp"

namespace cimpc_experiments {

using cimpc::experiment::Json;
namespace control = cimpc::control;
namespace sim = cimpc::sim;

/// Settings every protocol shares (from the walker settings and the command line).
struct ProtocolSettings {
  double t_ssp = 0.35;   ///< [s] step duration: the push-time window is +-t_ssp (one gait cycle)
  double z0 = 0.62;      ///< [m] COM height command of every protocol (the paper's table)
  /// where state-estimation noise reaches (uncertainty): the reference generator only, as the
  /// paper's code, or the whole controller (the MPC's initial state too), the harsher
  control::StateNoiseReach noise_reach = control::StateNoiseReach::kReferenceOnly;
  int nbodies = 0;       ///< of the robot model (mass errors per body)
  std::string simulator = "builtin";  ///< the physics engine (builtin or mujoco)

  Json to_json() const {
    return Json{{"t_ssp", t_ssp}, {"z0", z0},
                {"noise_reach", noise_reach == control::StateNoiseReach::kReferenceOnly ? "reference" : "controller"},
                {"nbodies", nbodies}, {"simulator", simulator}};
  }
};

/// A row of an experiment: its name and the parameters that define it (recorded in summaries).
struct Row {
  std::string name;
  Json parameters;
};

/// What a trial's scenario is and what was drawn for it.
struct TrialSetup {
  control::Scenario scenario;
  Json draws = Json::object();
};

struct Protocol {
  std::string name;
  std::string description;
  std::vector<Row> rows;
  std::vector<std::string> controllers = {"proposed", "mpc", "hlip"};
  int default_trials = 100;  ///< per row and controller
  int quick_trials = 2;
  /// draws vary between trials; false: trial i is fully set by i (default_trials distinct ones)
  bool random = true;
  std::function<TrialSetup(const Row&, int index, std::mt19937_64& rng)> setup;
  /// metrics of a finished run (success is "did not fall" for every protocol)
  std::function<Json(const Row&, const TrialSetup&, const control::RunResult&)> metrics;
  /// per-trial series to keep for figures (trial 0 of each row and controller), or empty
  std::function<std::string(const Row&, const TrialSetup&, const control::RunResult&)> series_csv;
  /// the paper's successes out of its trials per (row, controller), where it reports them
  std::function<Json(const Row&, const std::string& controller)> paper;
};

/// 64-bit FNV-1a: the seed of a trial from its experiment, row and index (stable across
/// platforms and runs, unlike std::hash).
inline std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

/// The seed of a trial's draws. Seed set "report" (the default) is what the tables of
/// docs/experiments.md use; any other set name (e.g. "tuning") prefixes the hashed key, so its
/// draws are independent of the reported ones: tune on one set, report on the other.
inline std::uint64_t trial_seed(const std::string& experiment, const std::string& row, int index,
                                const std::string& seed_set = "report") {
  const std::string key = experiment + "/" + row + "/" + std::to_string(index);
  return fnv1a(seed_set == "report" ? key : seed_set + ":" + key);
}

inline control::CommandKeyframe keyframe(double t, double vx, double z0, double wz = 0.0) {
  control::CommandKeyframe k;
  k.t = t;
  k.command.vx = vx;
  k.command.wz = wz;
  k.command.z0 = z0;
  return k;
}

/// v_x of the base in the commanded heading frame, per log row.
inline double heading_vx(const control::LogRow& r) { return std::cos(r.heading) * r.v[3] + std::sin(r.heading) * r.v[4]; }

inline double round_to(double x, int decimals) {
  const double s = std::pow(10.0, decimals);
  return std::round(x * s) / s;
}

/// The fall fields every record carries.
inline Json outcome_json(const control::RunResult& run) {
  return Json{{"success", !run.summary.fell}, {"fell", run.summary.fell},
              {"fall_time", run.summary.fell ? Json(round_to(run.summary.duration_s, 3)) : Json(nullptr)},
              {"fall_cause", control::fall_cause_name(run.summary.fall_cause)}, {"cause", run.summary.failure}};
}


/// docs/experiments.md#protocol-velocity-tracking: 0 -> 0.5 m/s over 4 s, hold 6 s, down over 4 s, 20 s.
inline control::Scenario velocity_profile_scenario(const ProtocolSettings& s, double duration) {
  control::Scenario sc = control::make_scenario("stand");
  sc.name = "velocity_profile";
  sc.duration = duration;
  sc.commands = {keyframe(0.0, 0.0, s.z0), keyframe(4.0, 0.5, s.z0), keyframe(10.0, 0.5, s.z0),
                 keyframe(14.0, 0.0, s.z0)};
  sc.hold_start = 4.0;
  sc.hold_end = 10.0;
  return sc;
}

/// Walking forward at 0.5 m/s (ramp over 4 s from rest, then hold) for `duration`.
inline control::Scenario forward_walk_scenario(const ProtocolSettings& s, double duration) {
  control::Scenario sc = control::make_scenario("stand");
  sc.name = "forward_walk";
  sc.duration = duration;
  sc.commands = {keyframe(0.0, 0.0, s.z0), keyframe(4.0, 0.5, s.z0), keyframe(duration, 0.5, s.z0)};
  sc.hold_start = 4.0;
  sc.hold_end = duration;
  return sc;
}

/// One CSV of the contact schedule: t, then 0/1 per sphere (|f| > 1 N), then the push force.
inline std::string contact_schedule_csv(const control::Scenario& scenario, const control::RunResult& run) {
  std::string out = "t";
  for (const auto& n : run.sphere_names) out += "," + n;
  out += ",push_fx,push_fy\n";
  char buf[64];
  for (const control::LogRow& r : run.log) {
    std::snprintf(buf, sizeof(buf), "%.3f", r.t);
    out += buf;
    for (const auto& f : r.contact_force_W) out += f.norm() > 1.0 ? ",1" : ",0";
    Eigen::Vector3d push = Eigen::Vector3d::Zero();
    for (const auto& p : scenario.pushes)
      if (r.t >= p.start && r.t < p.start + p.duration) push += p.force_W;
    std::snprintf(buf, sizeof(buf), ",%.1f,%.1f\n", push.x(), push.y());
    out += buf;
  }
  return out;
}

/// The protocols, in the order `--experiment all` runs them.
inline std::vector<Protocol> make_protocols(const ProtocolSettings& s) {
  std::vector<Protocol> out;

  {  // velocity tracking (paper figure "velocity tracking")
    Protocol p;
    p.name = "velocity_tracking";
    p.description = "the scripted profile 0 -> 0.5 m/s over 4 s, hold 6 s, down over 4 s, 20 s";
    p.rows = {Row{"profile", Json{{"v_max", 0.5}, {"ramp_s", 4.0}, {"hold_s", 6.0}, {"duration_s", 20.0}}}};
    p.random = false;
    p.default_trials = 1;
    p.quick_trials = 1;
    p.setup = [s](const Row&, int, std::mt19937_64&) { return TrialSetup{velocity_profile_scenario(s, 20.0), Json::object()}; };
    p.metrics = [](const Row&, const TrialSetup&, const control::RunResult& run) {
      double overshoot = 0, residual = 0, moved_after_stop = 0;
      int residual_samples = 0;
      const control::LogRow* at_stop = nullptr;
      for (const control::LogRow& r : run.log) {
        overshoot = std::max(overshoot, heading_vx(r) - 0.5);
        if (r.t >= 18.0) {
          residual += std::abs(heading_vx(r));
          ++residual_samples;
        }
        if (!at_stop && r.t >= 14.0) at_stop = &r;
      }
      if (at_stop) moved_after_stop = (run.log.back().q.segment<2>(4) - at_stop->q.segment<2>(4)).norm();
      return Json{{"mean_abs_vx_error_hold", round_to(run.summary.mean_abs_vx_error_hold, 4)},
                  {"rms_vx_error_hold", round_to(run.summary.rms_vx_error_hold, 4)},
                  {"overshoot", round_to(overshoot, 4)},
                  {"residual_speed_last_2s", residual_samples ? Json(round_to(residual / residual_samples, 4)) : Json(nullptr)},
                  {"distance_after_stop", round_to(moved_after_stop, 4)},
                  {"distance", round_to(run.summary.distance_m, 4)}};
    };
    p.series_csv = [](const Row&, const TrialSetup&, const control::RunResult& run) {
      std::string out = "t,cmd_vx,vx\n";
      char buf[96];
      for (const control::LogRow& r : run.log) {
        std::snprintf(buf, sizeof(buf), "%.3f,%.4f,%.4f\n", r.t, r.command.vx, heading_vx(r));
        out += buf;
      }
      return out;
    };
    out.push_back(std::move(p));
  }

  {  // random push while standing (paper figure "push recovery comparison")
    Protocol p;
    p.name = "random_push";
    p.description = "standing, zero command; a horizontal force uniform over a disk of radius R through the torso "
                    "for 0.1 s at 2.0 s + U(-T_SSP, T_SSP); success: no fall until 4 s after the push";
    p.rows = {Row{"R=175N", Json{{"radius_N", 175.0}}}, Row{"R=200N", Json{{"radius_N", 200.0}}}};
    p.default_trials = 200;
    p.quick_trials = 3;
    p.setup = [s](const Row& row, int, std::mt19937_64& rng) {
      const double R = row.parameters.at("radius_N").get<double>();
      std::uniform_real_distribution<double> unit(0.0, 1.0), offset(-s.t_ssp, s.t_ssp);
      // uniform over the disk: r = R sqrt(U1), theta = 2 pi U2
      const double r = R * std::sqrt(unit(rng)), theta = 2.0 * std::numbers::pi * unit(rng);
      const double start = 2.0 + offset(rng);
      TrialSetup t;
      t.scenario = control::make_scenario("stand");
      t.scenario.name = "random_push";
      for (auto& k : t.scenario.commands) k.command.z0 = s.z0;
      t.scenario.pushes = {control::Push{start, 0.1, Eigen::Vector3d(r * std::cos(theta), r * std::sin(theta), 0.0)}};
      t.scenario.duration = start + 0.1 + 4.0;
      // where in the gait cycle (two steps, the clock starting at t = 0) the push starts
      const double phase = std::fmod(start, 2.0 * s.t_ssp) / (2.0 * s.t_ssp);
      t.draws = Json{{"fx", round_to(r * std::cos(theta), 3)}, {"fy", round_to(r * std::sin(theta), 3)},
                     {"force", round_to(r, 3)}, {"push_start", round_to(start, 4)}, {"gait_phase", round_to(phase, 4)}};
      return t;
    };
    p.metrics = [](const Row&, const TrialSetup&, const control::RunResult& run) {
      return Json{{"distance", round_to(run.summary.distance_m, 4)}};
    };
    p.paper = [](const Row& row, const std::string& controller) -> Json {
      // the paper reports rates, not counts: 62 % (proposed) and 30 % (HLIP only), R = 175 N
      if (row.name != "R=175N") return nullptr;
      if (controller == "proposed") return Json{{"rate", 0.62}};
      if (controller == "hlip") return Json{{"rate", 0.30}};
      return nullptr;
    };
    out.push_back(std::move(p));
  }

  {  // fixed push while walking (paper figure "contact schedule")
    Protocol p;
    p.name = "push_schedule";
    p.description = "walking at 0.5 m/s, (50, -50, 0) N on the torso for 0.2 s at 6.0 s + U(-T_SSP, T_SSP), 10 s";
    p.rows = {Row{"walk_0.5", Json{{"force_N", {50.0, -50.0, 0.0}}, {"duration_s", 0.2}}}};
    p.default_trials = 100;
    p.quick_trials = 2;
    p.setup = [s](const Row&, int, std::mt19937_64& rng) {
      std::uniform_real_distribution<double> offset(-s.t_ssp, s.t_ssp);
      TrialSetup t;
      t.scenario = forward_walk_scenario(s, 10.0);
      t.scenario.name = "push_schedule";
      const double start = 6.0 + offset(rng);
      t.scenario.pushes = {control::Push{start, 0.2, Eigen::Vector3d(50.0, -50.0, 0.0)}};
      t.draws = Json{{"push_start", round_to(start, 4)}};
      return t;
    };
    p.metrics = [](const Row&, const TrialSetup&, const control::RunResult& run) {
      return Json{{"distance", round_to(run.summary.distance_m, 4)},
                  {"mean_abs_vx_error_hold", round_to(run.summary.mean_abs_vx_error_hold, 4)}};
    };
    p.series_csv = [](const Row&, const TrialSetup& t, const control::RunResult& run) {
      return contact_schedule_csv(t.scenario, run);
    };
    out.push_back(std::move(p));
  }

  {  // the same push at 35 evenly spaced times over one gait cycle
    Protocol p;
    p.name = "push_phase_sweep";
    p.description = "the push_schedule push at 6.0 s - T_SSP + i (2 T_SSP / 35), i = 0..34: one gait cycle";
    p.rows = {Row{"walk_0.5", Json{{"force_N", {50.0, -50.0, 0.0}}, {"duration_s", 0.2}, {"phases", 35}}}};
    p.random = false;  // the index sets the phase; nothing is drawn
    p.default_trials = 35;
    p.quick_trials = 3;
    p.setup = [s](const Row&, int index, std::mt19937_64&) {
      TrialSetup t;
      t.scenario = forward_walk_scenario(s, 10.0);
      t.scenario.name = "push_phase_sweep";
      const double start = 6.0 - s.t_ssp + index * (2.0 * s.t_ssp / 35.0);
      t.scenario.pushes = {control::Push{start, 0.2, Eigen::Vector3d(50.0, -50.0, 0.0)}};
      t.draws = Json{{"push_start", round_to(start, 4)}, {"cycle_fraction", round_to(index / 35.0, 4)}};
      return t;
    };
    p.metrics = [](const Row&, const TrialSetup&, const control::RunResult& run) {
      return Json{{"distance", round_to(run.summary.distance_m, 4)}};
    };
    out.push_back(std::move(p));
  }

  {  // the paper's table "success rates": state noise, link-mass error, unmodelled terrain
    Protocol p;
    p.name = "uncertainty";
    p.description = "walking at 0.5 m/s; success: standing at 10 s; per row state noise sigma_x (every state "
                    "entry, every tick), independent per-body mass error sigma_m (simulator only), terrain "
                    "(50 spheres unknown to the controller)";
    struct Spec {
      double sx, sm;
      bool terrain;
      int paper_hlip, paper_proposed;
    };
    const Spec specs[] = {{0.0, 0.0, true, 1, 7},   {0.0, 0.2, false, 10, 9}, {0.05, 0.0, false, 0, 8},
                          {0.05, 0.2, false, 0, 3}, {0.05, 0.2, true, 0, 1},  {0.01, 0.1, true, 0, 7}};
    for (const Spec& sp : specs) {
      char name[64];
      std::snprintf(name, sizeof(name), "sx=%g sm=%g terrain=%s", sp.sx, sp.sm, sp.terrain ? "yes" : "no");
      p.rows.push_back(Row{name, Json{{"sigma_x", sp.sx}, {"sigma_m", sp.sm}, {"terrain", sp.terrain},
                                      {"paper_hlip", sp.paper_hlip}, {"paper_proposed", sp.paper_proposed}}});
    }
    p.default_trials = 100;
    p.quick_trials = 1;
    p.setup = [s](const Row& row, int, std::mt19937_64& rng) {
      const double sx = row.parameters.at("sigma_x").get<double>(), sm = row.parameters.at("sigma_m").get<double>();
      TrialSetup t;
      t.scenario = forward_walk_scenario(s, 10.0);
      t.scenario.name = "uncertainty";
      // one generator per random part, each seeded from the trial's: a row without terrain
      // draws the same masses as the row with it
      const std::uint64_t noise_seed = rng(), mass_seed = rng(), terrain_seed = rng();
      t.scenario.seed = static_cast<unsigned>(noise_seed & 0xffffffffu);
      t.scenario.state_noise_std = sx;
      t.scenario.state_noise_on_quaternion = true;  // the paper's "every entry" (then renormalized)
      t.scenario.state_noise_reach = s.noise_reach;
      Json draws = Json::object();
      if (sm > 0) {
        std::mt19937_64 mass_rng(mass_seed);
        t.scenario.link_mass_factors = control::draw_link_mass_factors(s.nbodies, sm, mass_rng);
        double lo = 1e300, hi = -1e300;
        for (std::size_t b = 1; b < t.scenario.link_mass_factors.size(); ++b) {
          lo = std::min(lo, t.scenario.link_mass_factors[b]);
          hi = std::max(hi, t.scenario.link_mass_factors[b]);
        }
        draws["mass_factor_min"] = round_to(lo, 4);
        draws["mass_factor_max"] = round_to(hi, 4);
      }
      if (row.parameters.at("terrain").get<bool>()) {
        std::mt19937_64 terrain_rng(terrain_seed);
        control::add_terrain_spheres(t.scenario.environment, terrain_rng);
        draws["terrain_spheres"] = t.scenario.environment.spheres.size();
      }
      draws["noise_seed"] = t.scenario.seed;
      t.draws = std::move(draws);
      return t;
    };
    p.metrics = [](const Row&, const TrialSetup&, const control::RunResult& run) {
      return Json{{"distance", round_to(run.summary.distance_m, 4)}};
    };
    p.paper = [](const Row& row, const std::string& controller) -> Json {
      if (controller == "hlip") return Json{{"successes", row.parameters.at("paper_hlip")}, {"trials", 10}};
      if (controller == "proposed") return Json{{"successes", row.parameters.at("paper_proposed")}, {"trials", 10}};
      return nullptr;
    };
    out.push_back(std::move(p));
  }

  {  // the other demonstrations of the paper, as success rates
    Protocol p;
    p.name = "scenarios";
    p.description = "the walker's scenarios (docs/walker.md): terrain (seeded spheres), wall bracing (seeded push "
                    "time), heights, turning, backward walking";
    p.rows = {Row{"terrain", Json{{"scenario", "terrain"}, {"random", true}}},
              Row{"wall", Json{{"scenario", "wall"}, {"random", true}}},
              Row{"heights", Json{{"scenario", "heights"}, {"random", false}}},
              Row{"turn", Json{{"scenario", "turn"}, {"random", false}}},
              Row{"backward", Json{{"scenario", "backward"}, {"random", false}}}};
    p.default_trials = 100;
    p.quick_trials = 1;
    p.setup = [](const Row& row, int, std::mt19937_64& rng) {
      TrialSetup t;
      const unsigned seed = static_cast<unsigned>(rng() & 0xffffffffu);
      t.scenario = control::make_scenario(row.parameters.at("scenario").get<std::string>(), seed);
      if (row.parameters.at("random").get<bool>()) t.draws = Json{{"scenario_seed", seed}};
      if (!t.scenario.pushes.empty()) t.draws["push_start"] = round_to(t.scenario.pushes.front().start, 4);
      return t;
    };
    p.metrics = [](const Row&, const TrialSetup&, const control::RunResult& run) {
      const control::RunSummary& s = run.summary;
      return Json{{"distance", round_to(s.distance_m, 4)},
                  {"mean_abs_vx_error_hold", round_to(s.mean_abs_vx_error_hold, 4)},
                  {"final_heading_error_deg", round_to(s.final_heading_error_deg, 3)},
                  {"heel_first_fraction", round_to(s.heel_first_fraction, 4)},
                  {"toe_first_fraction", round_to(s.toe_first_fraction, 4)},
                  {"hand_contact", s.hand_contact}};
    };
    out.push_back(std::move(p));
  }
  return out;
}

/// Trials of a row. A protocol that draws nothing has default_trials distinct trials (one run
/// for velocity_tracking, 35 phases for push_phase_sweep), so no more are run; a row that
/// draws nothing (a deterministic scenario) has one.
inline int trials_of(const Protocol& p, const Row& row, int requested) {
  if (!p.random) return std::min(requested, p.default_trials);
  if (!row.parameters.value("random", true)) return 1;
  return requested;
}

}  // namespace cimpc_experiments
