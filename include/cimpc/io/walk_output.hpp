#pragma once

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/multibody/model.hpp"
#include "cimpc/sim/closed_loop.hpp"

namespace cimpc::io {

namespace internal {
inline std::ofstream open_for_writing(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw Error("cannot write '" + path + "'");
  out << std::setprecision(9);
  return out;
}
inline std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  std::ostringstream s;
  s << std::setprecision(10) << x;
  return s.str();
}
}  // namespace internal

/// CSV log with a named header row: time, q, v, tau (applied), commands, contact force per
/// sphere (world x, y, z) and the controller time.
inline void write_walk_log_csv(const std::string& path, const Model& model, const sim::RunResult& run) {
  std::ofstream out = internal::open_for_writing(path);
  out << "t";
  static const char* base_q[7] = {"base_qw", "base_qx", "base_qy", "base_qz", "base_x", "base_y", "base_z"};
  static const char* base_v[6] = {"base_wx", "base_wy", "base_wz", "base_vx", "base_vy", "base_vz"};
  for (const char* n : base_q) out << ",q_" << n;
  for (int b = 2; b < model.nbodies; ++b) out << ",q_" << model.joint_names[b];
  for (const char* n : base_v) out << ",v_" << n;
  for (int b = 2; b < model.nbodies; ++b) out << ",v_" << model.joint_names[b];
  for (const char* n : base_v) out << ",tau_" << n;
  for (int b = 2; b < model.nbodies; ++b) out << ",tau_" << model.joint_names[b];
  out << ",cmd_vx,cmd_vy,cmd_wz,cmd_z0";
  for (const auto& name : run.sphere_names) out << ",f_" << name << "_x,f_" << name << "_y,f_" << name << "_z";
  out << ",controller_ms\n";
  for (const auto& row : run.log) {
    out << row.t;
    for (int i = 0; i < row.q.size(); ++i) out << ',' << row.q[i];
    for (int i = 0; i < row.v.size(); ++i) out << ',' << row.v[i];
    for (int i = 0; i < row.tau.size(); ++i) out << ',' << row.tau[i];
    out << ',' << row.command.vx << ',' << row.command.vy << ',' << row.command.wz << ',' << row.command.z0;
    for (const auto& f : row.contact_force_W) out << ',' << f.x() << ',' << f.y() << ',' << f.z();
    out << ',' << row.controller_ms << '\n';
  }
}

/// summary.json with the run's metrics.
inline void write_walk_summary_json(const std::string& path, const std::string& scenario,
                                    const std::string& controller, const sim::RunSummary& s) {
  using internal::json_number;
  std::ofstream out = internal::open_for_writing(path);
  auto escape = [](const std::string& text) {
    std::string e;
    for (char c : text) {
      if (c == '"' || c == '\\') e += '\\';
      if (c == '\n') { e += "\\n"; continue; }
      e += c;
    }
    return e;
  };
  out << "{\n"
      << "  \"scenario\": \"" << escape(scenario) << "\",\n"
      << "  \"controller\": \"" << escape(controller) << "\",\n"
      << "  \"fell\": " << (s.fell ? "true" : "false") << ",\n"
      << "  \"failure\": \"" << escape(s.failure) << "\",\n"
      << "  \"duration_s\": " << json_number(s.duration_s) << ",\n"
      << "  \"distance_m\": " << json_number(s.distance_m) << ",\n"
      << "  \"mean_abs_vx_error_hold\": " << json_number(s.mean_abs_vx_error_hold) << ",\n"
      << "  \"rms_vx_error_hold\": " << json_number(s.rms_vx_error_hold) << ",\n"
      << "  \"heel_first_fraction\": " << json_number(s.heel_first_fraction) << ",\n"
      << "  \"toe_first_fraction\": " << json_number(s.toe_first_fraction) << ",\n"
      << "  \"forward_touchdowns\": " << s.forward_touchdowns << ",\n"
      << "  \"backward_touchdowns\": " << s.backward_touchdowns << ",\n"
      << "  \"solve_ms_p50\": " << json_number(s.controller_ms_p50) << ",\n"
      << "  \"solve_ms_p99\": " << json_number(s.controller_ms_p99) << ",\n"
      << "  \"solve_ms_max\": " << json_number(s.controller_ms_max) << ",\n"
      << "  \"real_time_factor\": " << json_number(s.real_time_factor) << ",\n"
      << "  \"hand_contact\": " << (s.hand_contact ? "true" : "false") << ",\n"
      << "  \"final_heading_error_deg\": " << json_number(s.final_heading_error_deg) << "\n"
      << "}\n";
}

/// SVG line plot of commanded vs measured base forward velocity.
inline void write_velocity_plot_svg(const std::string& path, const sim::RunResult& run) {
  std::ofstream out = internal::open_for_writing(path);
  const double W = 800, H = 300, m = 50;
  double t_max = 1e-6, v_min = -0.1, v_max = 0.1;
  for (const auto& r : run.log) {
    t_max = std::max(t_max, r.t);
    v_min = std::min({v_min, r.v[3], r.command.vx});
    v_max = std::max({v_max, r.v[3], r.command.vx});
  }
  auto X = [&](double t) { return m + (W - 2 * m) * t / t_max; };
  auto Y = [&](double v) { return H - m - (H - 2 * m) * (v - v_min) / (v_max - v_min); };
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << m << "\" y=\"20\" font-family=\"sans-serif\" font-size=\"14\">base v_x [m/s]: "
         "commanded (black), measured (blue); t up to " << t_max << " s</text>\n"
      << "<line x1=\"" << m << "\" y1=\"" << Y(0) << "\" x2=\"" << W - m << "\" y2=\"" << Y(0)
      << "\" stroke=\"#999\"/>\n";
  auto polyline = [&](auto value, const char* color) {
    out << "<polyline fill=\"none\" stroke=\"" << color << "\" stroke-width=\"1.5\" points=\"";
    for (const auto& r : run.log) out << X(r.t) << ',' << Y(value(r)) << ' ';
    out << "\"/>\n";
  };
  polyline([](const sim::LogRow& r) { return r.command.vx; }, "black");
  polyline([](const sim::LogRow& r) { return r.v[3]; }, "#1f77b4");
  out << "<text x=\"5\" y=\"" << Y(v_max) + 4 << "\" font-size=\"11\">" << std::setprecision(2) << v_max << "</text>\n"
      << "<text x=\"5\" y=\"" << Y(v_min) + 4 << "\" font-size=\"11\">" << v_min << "</text>\n</svg>\n";
}

/// SVG gait diagram: one row per contact sphere, a bar where it touches.
inline void write_gait_diagram_svg(const std::string& path, const sim::RunResult& run) {
  std::ofstream out = internal::open_for_writing(path);
  const double W = 800, row_h = 24, m = 120;
  const int ns = static_cast<int>(run.sphere_names.size());
  const double H = 40 + row_h * ns;
  double t_max = 1e-6;
  for (const auto& r : run.log) t_max = std::max(t_max, r.t);
  auto X = [&](double t) { return m + (W - m - 20) * t / t_max; };
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"10\" y=\"18\" font-family=\"sans-serif\" font-size=\"14\">contact schedule (t up to "
      << t_max << " s)</text>\n";
  for (int s = 0; s < ns; ++s) {
    const double y = 30 + row_h * s;
    out << "<text x=\"10\" y=\"" << y + 15 << "\" font-family=\"sans-serif\" font-size=\"12\">"
        << run.sphere_names[s] << "</text>\n";
    double start = -1;
    for (std::size_t k = 0; k <= run.log.size(); ++k) {
      const bool on = k < run.log.size() && run.log[k].contact_force_W[s].norm() > 1e-6;
      const double t = k < run.log.size() ? run.log[k].t : t_max;
      if (on && start < 0) start = t;
      if (!on && start >= 0) {
        out << "<rect x=\"" << X(start) << "\" y=\"" << y << "\" width=\"" << std::max(0.5, X(t) - X(start))
            << "\" height=\"" << row_h - 6 << "\" fill=\"" << (s % 2 ? "#d62728" : "#1f77b4") << "\"/>\n";
        start = -1;
      }
    }
  }
  out << "</svg>\n";
}

}  // namespace cimpc::io
