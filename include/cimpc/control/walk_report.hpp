#pragma once

// report.html of a closed-loop walker run: the page of io/report.hpp around the replay of the
// run's log and the plots of its commands, contacts, torques and replans.

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cimpc/control/closed_loop.hpp"
#include "cimpc/io/report.hpp"

namespace cimpc::control {

/// The report data of a closed-loop walker run: the replay sampled at options.fps (nearest log
/// row per frame) and the plots: commanded vs measured base velocity (v_x, v_y in the commanded
/// heading frame) and yaw rate, base height and the z0 command, the contact schedule with
/// touchdowns, contact normal forces, joint torques over their limits, and replan time and
/// iterations; the scenario's pushes are shaded. Throws Error when the log is empty or does
/// not match the model.
inline nlohmann::json walk_report_json(const Model& model, const control::Scenario& scenario,
                                       const control::RunResult& run, const io::ReportOptions& options = {}) {
  using io::internal::report::fixed;
  using io::internal::report::plot;
  using io::internal::report::series;
  using io::internal::report::side_color;
  if (run.log.empty()) throw ConfigError("report: the run has no log rows");
  if (!(options.fps > 0) || !std::isfinite(options.fps)) throw ConfigError("report: fps must be > 0");
  const int d = options.decimals;
  const int ns = static_cast<int>(model.contact_spheres.size());
  for (const auto& row : run.log) {
    if (row.q.size() != model.nq || row.v.size() != model.nv || row.tau.size() != model.nv ||
        static_cast<int>(row.contact_force_W.size()) != ns) {
      std::ostringstream what;
      what << "report: a log row (t = " << row.t << ") has " << row.q.size() << " positions and "
           << row.contact_force_W.size() << " contact forces, the model " << model.nq << " and " << ns;
      throw DimensionError(what.str());
    }
  }

  // replay frames: the log row nearest to each frame time (rows are sorted by time)
  std::vector<double> frame_t;
  std::vector<Eigen::VectorXd> frame_q;
  std::vector<std::vector<Eigen::Vector3d>> frame_f;
  const double t0 = run.log.front().t, t_end = run.log.back().t;
  const int num_frames = static_cast<int>(std::floor((t_end - t0) * options.fps + 1e-6)) + 1;
  std::size_t row = 0;
  for (int k = 0; k < num_frames; ++k) {
    const double t = t0 + k / options.fps;
    while (row + 1 < run.log.size() && std::abs(run.log[row + 1].t - t) <= std::abs(run.log[row].t - t)) ++row;
    frame_t.push_back(run.log[row].t);
    frame_q.push_back(run.log[row].q);
    frame_f.push_back(run.log[row].contact_force_W);
  }

  nlohmann::json report;
  report["version"] = 2;
  report["kind"] = "walk";
  report["title"] = options.title;
  report["subtitle"] = options.subtitle;
  report["failed"] = run.summary.fell;
  report["replay"] = io::replay_json(model, scenario.environment, frame_t, frame_q, frame_f, options);

  const control::RunSummary& s = run.summary;
  report["summary"] = nlohmann::json::array({
      {"distance", fixed(s.distance_m, 2) + " m"},
      {"final heading error", fixed(s.final_heading_error_deg, 1) + " deg"},
      {"mean |v_x error| (hold)", fixed(s.mean_abs_vx_error_hold, 3) + " m/s"},
      {"RMS v_x error (hold)", fixed(s.rms_vx_error_hold, 3) + " m/s"},
      {"heel-first touchdowns", fixed(s.heel_first_fraction, 2) + " of " + std::to_string(s.forward_touchdowns)},
      {"toe-first touchdowns", fixed(s.toe_first_fraction, 2) + " of " + std::to_string(s.backward_touchdowns)},
      {"replan time p50 / p99", fixed(s.controller_ms_p50, 2) + " / " + fixed(s.controller_ms_p99, 2) + " ms"},
      {"real-time factor", fixed(s.real_time_factor, 1)},
  });

  const std::size_t n = run.log.size();
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = run.log[i].t;
  auto column = [&](auto value) {
    std::vector<double> c(n);
    for (std::size_t i = 0; i < n; ++i) c[i] = value(run.log[i]);
    return c;
  };
  nlohmann::json bands = nlohmann::json::array();
  for (const control::Push& p : scenario.pushes) {
    std::ostringstream label;
    label << "push (" << fixed(p.force_W.x(), 0) << ", " << fixed(p.force_W.y(), 0) << ", "
          << fixed(p.force_W.z(), 0) << ") N";
    bands.push_back({{"t0", p.start}, {"t1", p.start + p.duration}, {"label", label.str()}});
  }
  nlohmann::json plots = nlohmann::json::array();
  auto add = [&](nlohmann::json p) {
    p["bands"] = bands;
    plots.push_back(std::move(p));
  };

  {  // base velocity in the commanded heading frame (what the tracking error is scored on)
    nlohmann::json p = plot("velocity", "Base velocity (commanded heading frame)", "time [s]",
                            "velocity [m/s]", true, t, d);
    auto vx = column([](const control::LogRow& r) { return std::cos(r.heading) * r.v[3] + std::sin(r.heading) * r.v[4]; });
    auto vy = column([](const control::LogRow& r) { return -std::sin(r.heading) * r.v[3] + std::cos(r.heading) * r.v[4]; });
    nlohmann::json cmd_vx = series("v_x commanded", column([](const control::LogRow& r) { return r.command.vx; }), d, "#000000");
    cmd_vx["dash"] = {6, 4};
    nlohmann::json cmd_vy = series("v_y commanded", column([](const control::LogRow& r) { return r.command.vy; }), d, "#7f7f7f");
    cmd_vy["dash"] = {6, 4};
    p["series"] = {cmd_vx, series("v_x measured", vx, d, "#1f77b4"), cmd_vy, series("v_y measured", vy, d, "#2ca02c")};
    add(std::move(p));
  }
  {
    nlohmann::json p = plot("yaw_rate", "Yaw rate", "time [s]", "yaw rate [rad/s]", true, t, d);
    nlohmann::json cmd = series("commanded", column([](const control::LogRow& r) { return r.command.wz; }), d, "#000000");
    cmd["dash"] = {6, 4};
    p["series"] = {cmd, series("measured", column([](const control::LogRow& r) { return r.v[2]; }), d, "#9467bd")};
    add(std::move(p));
  }
  {
    nlohmann::json p = plot("height", "Base height and the z0 command", "time [s]", "height [m]", true, t, d);
    nlohmann::json cmd = series("z0 commanded", column([](const control::LogRow& r) { return r.command.z0; }), d, "#000000");
    cmd["dash"] = {6, 4};
    p["series"] = {series("base z", column([](const control::LogRow& r) { return r.q[6]; }), d, "#1f77b4"), cmd};
    add(std::move(p));
  }
  {  // contact schedule: one row per sphere, a thick line where it touches, markers at touchdowns
    nlohmann::json p = plot("contacts", "Contact schedule (markers: touchdowns)", "time [s]", "", true, t, d);
    nlohmann::json rows = nlohmann::json::array();
    std::vector<double> touchdowns(n, std::numeric_limits<double>::quiet_NaN());
    const double threshold = options.contact_force_threshold;
    for (int sph = 0; sph < ns; ++sph) {
      const std::string& name = model.contact_spheres[sph].name;
      rows.push_back(name);
      std::vector<double> on(n, std::numeric_limits<double>::quiet_NaN());
      bool was = false;
      for (std::size_t i = 0; i < n; ++i) {
        const bool now = run.log[i].contact_force_W[sph].norm() > threshold;
        if (now) on[i] = sph;
        if (now && !was && i > 0) touchdowns[i] = sph;
        was = now;
      }
      nlohmann::json bar = series(name, on, d, side_color(name));
      bar["width"] = 9;
      p["series"].push_back(std::move(bar));
    }
    nlohmann::json marks = series("touchdown", touchdowns, d, "#111111");
    marks["points_only"] = true;
    marks["point_size"] = 6;
    p["series"].push_back(std::move(marks));
    p["rows"] = std::move(rows);
    add(std::move(p));
  }
  {
    nlohmann::json p = plot("normal_forces", "Contact normal forces", "time [s]", "normal force [N]", true, t, d);
    for (int sph = 0; sph < ns; ++sph) {
      const std::string& name = model.contact_spheres[sph].name;
      auto fn = column([&](const control::LogRow& r) {
        return sph < static_cast<int>(r.contact_normal_force.size()) ? r.contact_normal_force[sph]
                                                                     : r.contact_force_W[sph].z();
      });
      p["series"].push_back(series(name, fn, 2));
    }
    add(std::move(p));
  }
  {  // joint torques over their effort limits (raw torques where a joint has no finite limit)
    const int first_joint = model.joint_type[1] == JointType::kFree ? 6 : 0;
    bool all_limited = true;
    for (int j = first_joint; j < model.nv; ++j)
      if (!(model.effort_limit[j] > 0) || !std::isfinite(model.effort_limit[j])) all_limited = false;
    nlohmann::json p = plot("torques", all_limited ? "Joint torques over their limits" : "Joint torques",
                            "time [s]", all_limited ? "tau / tau_max" : "torque [N m]", true, t, d);
    const std::vector<std::string> names = io::coordinate_names(model, false);
    for (int j = first_joint; j < model.nv; ++j) {
      const double scale = all_limited ? 1.0 / model.effort_limit[j] : 1.0;
      p["series"].push_back(series(names[static_cast<std::size_t>(j)],
                                   column([&](const control::LogRow& r) { return scale * r.tau[j]; }), d));
    }
    if (all_limited) {
      for (const double bound : {1.0, -1.0}) {
        nlohmann::json limit = series(bound > 0 ? "limit" : "-limit", std::vector<double>(n, bound), d, "#444444");
        limit["dash"] = {3, 3};
        limit["width"] = 1;
        p["series"].push_back(std::move(limit));
      }
    }
    p["height"] = 280;
    add(std::move(p));
  }
  if (!run.replans.empty()) {
    std::vector<double> rt, ms, iterations;
    for (const auto& r : run.replans) {
      rt.push_back(r.t);
      ms.push_back(r.ms);
      iterations.push_back(r.iterations);
    }
    nlohmann::json p = plot("replans", "Replans: time and Gauss-Newton iterations", "time [s]",
                            "replan time [ms] / iterations", true, rt, d);
    nlohmann::json time_series = series("replan time [ms]", ms, 3, "#1f77b4");
    nlohmann::json iteration_series = series("iterations", iterations, 0, "#ff7f0e");
    iteration_series["step"] = true;
    p["series"] = {time_series, iteration_series};
    add(std::move(p));
  }
  report["plots"] = std::move(plots);
  return report;
}

/// Writes report.html for a walker run (walk_report_json + io::make_report_html), through a
/// temporary file and a rename. Throws Error naming the path when the bundle cannot be read
/// or the file cannot be written.
inline void write_walk_report_html(const std::string& path, const Model& model, const control::Scenario& scenario,
                                   const control::RunResult& run, const io::ReportOptions& options = {}) {
  const nlohmann::json report = walk_report_json(model, scenario, run, options);
  io::write_file_atomically(path, io::make_report_html(report, options));
}

}  // namespace cimpc::control
