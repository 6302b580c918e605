#pragma once

// The walker's tabular outputs: log.csv (every logged step) and summary.json (the run's
// metrics). The report page is control/walk_report.hpp; the static figures are drawn from log.csv by
// tools/plots/plot_run.py.

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/io/csv.hpp"
#include "cimpc/io/report.hpp"
#include "cimpc/multibody/model.hpp"
#include "cimpc/control/closed_loop.hpp"

namespace cimpc::control {

/// One number of summary.json: its key, value, the decimals it is written with (the console
/// line prints the same), and its unit.
struct SummaryField {
  const char* key;
  double value;
  int decimals;
  const char* unit;
};

/// The numeric fields of summary.json, in order. Rounded to the stated decimals in the file, so
/// that the file and the console agree digit for digit.
inline std::vector<SummaryField> summary_fields(const control::RunSummary& s) {
  return {
      {"duration_s", s.duration_s, 3, "s"},
      {"distance_m", s.distance_m, 3, "m"},
      {"mean_abs_vx_error_hold", s.mean_abs_vx_error_hold, 4, "m/s"},
      {"rms_vx_error_hold", s.rms_vx_error_hold, 4, "m/s"},
      {"heel_first_fraction", s.heel_first_fraction, 3, ""},
      {"toe_first_fraction", s.toe_first_fraction, 3, ""},
      {"forward_touchdowns", static_cast<double>(s.forward_touchdowns), 0, ""},
      {"backward_touchdowns", static_cast<double>(s.backward_touchdowns), 0, ""},
      {"solve_ms_p50", s.controller_ms_p50, 3, "ms"},
      {"solve_ms_p99", s.controller_ms_p99, 3, "ms"},
      {"solve_ms_max", s.controller_ms_max, 3, "ms"},
      {"real_time_factor", s.real_time_factor, 2, ""},
      {"final_heading_error_deg", s.final_heading_error_deg, 2, "deg"},
      {"solver_failures", static_cast<double>(s.solver_failures), 0, ""},
      {"state_faults", static_cast<double>(s.state_faults), 0, ""},
  };
}

/// The value of a summary field as the console prints it ("%.*f" with its decimals).
inline std::string format_summary_field(const std::vector<SummaryField>& fields, const std::string& key) {
  for (const SummaryField& f : fields)
    if (key == f.key) return io::internal::report::fixed(f.value, f.decimals);
  throw LogicError("summary: no field '" + key + "'");
}

/// summary.json as a JSON object: scenario, controller, simulator, fell, failure, hand_contact and the
/// summary_fields, each rounded to its decimals (non-finite values are null).
inline nlohmann::ordered_json walk_summary_json(const std::string& scenario, const std::string& controller,
                                        const control::RunSummary& s) {
  nlohmann::ordered_json j;
  j["scenario"] = scenario;
  j["controller"] = controller;
  j["simulator"] = s.simulator;
  j["fell"] = s.fell;
  j["fall_cause"] = fall_cause_name(s.fall_cause);
  j["failure"] = s.failure;
  j["hand_contact"] = s.hand_contact;
  for (const SummaryField& f : summary_fields(s)) {
    if (f.decimals == 0 && std::isfinite(f.value)) j[f.key] = static_cast<long long>(std::llround(f.value));
    else if (std::isfinite(f.value)) j[f.key] = io::internal::report::rounded(f.value, f.decimals);
    else j[f.key] = nullptr;
  }
  return j;
}

/// Writes summary.json (through a temporary file and a rename). Throws Error naming the path.
inline void write_walk_summary_json(const std::string& path, const std::string& scenario,
                                    const std::string& controller, const control::RunSummary& s) {
  io::write_file_atomically(path, walk_summary_json(scenario, controller, s).dump(2) + "\n");
}

/// The columns of the walk log, in order: time, q, v, tau (applied), commands and the commanded
/// heading, contact force per sphere (world x, y, z), normal force per sphere and the
/// controller time. The floating base's coordinates are base_qw..base_z and base_wx..base_vz,
/// whatever its joint's name. log.csv's header and the Python module's log table.
inline std::vector<std::string> walk_log_columns(const Model& model, const control::RunResult& run) {
  std::vector<std::string> q_names = io::coordinate_names(model, true), v_names = io::coordinate_names(model, false);
  if (model.nbodies > 1 && model.joint_type[1] == JointType::kFree) {
    const std::size_t prefix = model.joint_names[1].size() + 1;
    for (int i = 0; i < 7; ++i) q_names[static_cast<std::size_t>(i)] = "base_" + q_names[static_cast<std::size_t>(i)].substr(prefix);
    for (int i = 0; i < 6; ++i) v_names[static_cast<std::size_t>(i)] = "base_" + v_names[static_cast<std::size_t>(i)].substr(prefix);
  }
  std::vector<std::string> columns{"t"};
  for (const auto& n : q_names) columns.push_back("q_" + n);
  for (const auto& n : v_names) columns.push_back("v_" + n);
  for (const auto& n : v_names) columns.push_back("tau_" + n);
  for (const char* c : {"cmd_vx", "cmd_vy", "cmd_wz", "cmd_z0", "heading"}) columns.emplace_back(c);
  for (const auto& name : run.sphere_names)
    for (const char* axis : {"_x", "_y", "_z"}) columns.push_back("f_" + name + axis);
  for (const auto& name : run.sphere_names) columns.push_back("fn_" + name);
  columns.emplace_back("controller_ms");
  return columns;
}

/// One log row as the values of walk_log_columns, appended to `out`.
inline void append_walk_log_values(const LogRow& row, std::vector<double>& out) {
  out.push_back(row.t);
  out.insert(out.end(), row.q.data(), row.q.data() + row.q.size());
  out.insert(out.end(), row.v.data(), row.v.data() + row.v.size());
  out.insert(out.end(), row.tau.data(), row.tau.data() + row.tau.size());
  for (double x : {row.command.vx, row.command.vy, row.command.wz, row.command.z0, row.heading}) out.push_back(x);
  for (const auto& f : row.contact_force_W)
    for (int k = 0; k < 3; ++k) out.push_back(f[k]);
  for (std::size_t s = 0; s < row.contact_force_W.size(); ++s)
    out.push_back(s < row.contact_normal_force.size() ? row.contact_normal_force[s] : 0.0);
  out.push_back(row.controller_ms);
}

/// CSV log of walk_log_columns, nine significant digits. Written through a temporary file and a
/// rename, so a failed write (a full disk) leaves no truncated log; throws Error naming the path.
inline void write_walk_log_csv(const std::string& path, const Model& model, const control::RunResult& run) {
  std::ostringstream out;
  out.precision(9);
  const std::vector<std::string> columns = walk_log_columns(model, run);
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << io::csv_field(columns[c]);
  out << '\n';
  std::vector<double> values;
  for (const auto& row : run.log) {
    values.clear();
    append_walk_log_values(row, values);
    for (std::size_t c = 0; c < values.size(); ++c) out << (c ? "," : "") << values[c];
    out << '\n';
  }
  io::write_file_atomically(path, out.str());
}

}  // namespace cimpc::control
