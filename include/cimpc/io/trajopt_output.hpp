#pragma once

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <system_error>
#include <vector>

#include <nlohmann/json.hpp>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/idto/trajectory_optimizer.hpp"
#include "cimpc/io/atomic_file.hpp"
#include "cimpc/io/csv.hpp"
#include "cimpc/multibody/model.hpp"

/// Writes a trajectory-optimization result into a folder (part of the cimpc::io target):
///
///   q.csv, v.csv     t, then one column per coordinate, N + 1 rows (knots 0..N)
///   tau.csv          t, one column per velocity coordinate, N rows (tau_t acts over [t, t+1])
///   contact_forces.csv   t, then <sphere>_fx, _fy, _fz per contact sphere (world frame),
///                        N + 1 rows; only when the solution has contact forces
///   stats.json       summary and the per-iteration history (valid JSON: non-finite -> null)
///
/// Column names come from the model's joints: a 1-DoF joint gives its name; a free joint gives
/// <joint>_qw, _qx, _qy, _qz, _x, _y, _z in q and <joint>_wx, _wy, _wz, _vx, _vy, _vz in v
/// (the angular velocity first, world frame, as multibody/configuration.hpp).

namespace cimpc::io {

/// Column names of q (q = true) or v (q = false).
inline std::vector<std::string> coordinate_names(const Model& model, bool q) {
  std::vector<std::string> names;
  for (int b = 1; b < model.nbodies; ++b) {
    const std::string& joint = model.joint_names[b];
    if (model.joint_type[b] == JointType::kFree) {
      const char* suffixes_q[] = {"qw", "qx", "qy", "qz", "x", "y", "z"};
      const char* suffixes_v[] = {"wx", "wy", "wz", "vx", "vy", "vz"};
      if (q) {
        for (const char* s : suffixes_q) names.push_back(joint + "_" + s);
      } else {
        for (const char* s : suffixes_v) names.push_back(joint + "_" + s);
      }
    } else {
      names.push_back(joint);
    }
  }
  return names;
}

}  // namespace cimpc::io

namespace cimpc::io::internal::trajopt_output {

// 17 significant digits: the CSV reads back to the same doubles
inline std::string number(double x) {
  if (!std::isfinite(x)) return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.17g", x);
  return buffer;
}

// rows[t] at times[t] (times has at least rows.size() entries)
inline std::string csv_text(const std::vector<std::string>& header, const std::vector<Eigen::VectorXd>& rows,
                            const std::vector<double>& times) {
  std::ostringstream out;
  out << "t";
  for (const auto& name : header) out << "," << ::cimpc::io::csv_field(name);
  out << "\n";
  for (std::size_t t = 0; t < rows.size(); ++t) {
    out << number(times[t]);
    for (Eigen::Index i = 0; i < rows[t].size(); ++i) out << "," << number(rows[t][i]);
    out << "\n";
  }
  return out.str();
}

}  // namespace cimpc::io::internal::trajopt_output

namespace cimpc::io {

/// Writes the files listed above into `dir` (created if needed); the time column of knot k is
/// knot_times[k] (idto::ProblemDefinition::knot_times(), N + 1 entries).
/// @throws cimpc::Error when a file cannot be written, DimensionError when knot_times does not
///         have one entry per knot
inline void write_trajopt_output(const std::string& dir, const Model& model, const std::vector<double>& knot_times,
                                 const idto::Solution& solution, const idto::SolverStats& stats) {
  namespace out = cimpc::io::internal::trajopt_output;
  CIMPC_CHECK_SIZE(knot_times.size(), solution.q.size(), "knot_times (one per knot)");
  const std::filesystem::path folder(dir);
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw IoError(dir + ": cannot create the output folder (" + error.message() + ")");

  // every file's text first; then all of them written whole, or none (docs/reliability.md)
  std::vector<std::pair<std::string, std::string>> files;
  files.emplace_back("q.csv", out::csv_text(coordinate_names(model, true), solution.q, knot_times));
  files.emplace_back("v.csv", out::csv_text(coordinate_names(model, false), solution.v, knot_times));
  files.emplace_back("tau.csv", out::csv_text(coordinate_names(model, false), solution.tau, knot_times));
  if (!solution.contact_forces.empty() && !model.contact_spheres.empty()) {
    std::vector<std::string> header;
    for (const auto& sphere : model.contact_spheres) {
      for (const char* axis : {"_fx", "_fy", "_fz"}) header.push_back(sphere.name + axis);
    }
    std::vector<Eigen::VectorXd> rows;
    for (const auto& knot : solution.contact_forces) {
      Eigen::VectorXd row(3 * knot.size());
      for (std::size_t s = 0; s < knot.size(); ++s) row.segment<3>(3 * s) = knot[s];
      rows.push_back(row);
    }
    CIMPC_CHECK_SIZE(rows.size(), knot_times.size(), "contact_forces (one row per knot)");
    files.emplace_back("contact_forces.csv", out::csv_text(header, rows, knot_times));
  }

  // stats.json through the one JSON writer (nlohmann): a non-finite number is written as null
  nlohmann::ordered_json stats_json;
  stats_json["converged"] = stats.status == idto::ExitStatus::kConverged;
  stats_json["exit_status"] = idto::to_string(stats.status);
  stats_json["reason"] = stats.reason ? stats.reason : "";
  stats_json["iterations"] = stats.num_iterations;
  stats_json["initial_cost"] = stats.initial_cost;
  stats_json["final_cost"] = stats.final_cost;
  stats_json["max_constraint_violation"] = stats.max_constraint_violation;
  stats_json["solve_ms"] = stats.solve_time_ms;
  nlohmann::ordered_json history = nlohmann::ordered_json::array();
  for (const idto::IterationStats& it : stats.iterations) {
    nlohmann::ordered_json row;
    row["iteration"] = it.iteration;
    row["cost"] = it.cost;
    row["gradient_norm"] = it.gradient_norm;
    row["trust_ratio"] = it.trust_ratio;
    row["trust_region_radius"] = it.trust_region_radius;
    row["step_norm"] = it.step_norm;
    row["constraint_violation"] = it.constraint_violation;
    row["accepted"] = it.accepted;
    row["time_ms"] = {{"derivatives", it.time_derivatives_ms}, {"assembly", it.time_assembly_ms},
                      {"factorization", it.time_factorization_ms}, {"step", it.time_step_ms},
                      {"other", it.time_other_ms}, {"total", it.time_total_ms}};
    history.push_back(std::move(row));
  }
  stats_json["history"] = std::move(history);
  files.emplace_back("stats.json", stats_json.dump(2) + "\n");

  // an earlier solve's files go first (a problem without contact leaves no contact_forces.csv
  // of another), then each is written whole; on a failure the ones written are removed
  for (const char* name : {"q.csv", "v.csv", "tau.csv", "contact_forces.csv", "stats.json"}) {
    std::filesystem::remove(folder / name, error);
    if (error) throw IoError((folder / name).string() + ": cannot remove the earlier output (" + error.message() + ")");
  }
  std::size_t written = 0;
  try {
    for (; written < files.size(); ++written)
      write_file_atomically((folder / files[written].first).string(), files[written].second);
  } catch (...) {
    std::error_code ignored;
    for (std::size_t i = 0; i < written; ++i) std::filesystem::remove(folder / files[i].first, ignored);
    throw;
  }
}

/// The same on an even grid: knot k at k time_step.
inline void write_trajopt_output(const std::string& dir, const Model& model, double time_step,
                                 const idto::Solution& solution, const idto::SolverStats& stats) {
  if (!(time_step > 0) || !std::isfinite(time_step))
    throw ConfigError("write_trajopt_output: time_step must be > 0 and finite (an uneven grid: give the knot times)");
  std::vector<double> times(solution.q.size());
  for (std::size_t k = 0; k < times.size(); ++k) times[k] = static_cast<double>(k) * time_step;
  write_trajopt_output(dir, model, times, solution, stats);
}

}  // namespace cimpc::io
