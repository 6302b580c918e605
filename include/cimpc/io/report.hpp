#pragma once

// report.html: one standalone page per run that opens from file:// with no server and no
// network: a 3-D replay beside time-synchronized plots (uPlot), for a closed-loop walker run
// (control/walk_report.hpp: control::write_walk_report_html) or a solved trajectory
// (write_trajopt_report_html).
//
// The page holds two things inline:
//   1. the data, as JSON (<script type="application/json" id="cimpc-report-data">): the
//      replay (world positions of every body origin and contact-sphere centre per frame, the
//      base orientation, which spheres touch, the environment; computed here by forward
//      kinematics, so the page does no kinematics) and the plot specifications (series,
//      labels with units, bands);
//   2. one classic script, tools/report/dist/cimpc-report.js: three.js, uPlot and the page's
//      code (tools/report/src/), bundled by tools/report/build.sh from the npm packages pinned
//      in tools/report/package-lock.json. The programs get its path as the compile definition
//      CIMPC_REPORT_JS.
//
// Data layout (version 2): {"version", "kind": "walk"|"trajopt", "title", "subtitle", "failed",
// "summary": [[label, value], ...], "replay": {...}, "plots": [...]}.
// replay: {"link_radius", "bodies": [{name, parent}], "spheres": [{name, body, radius}],
// "points": names, "links": index pairs, "torso": {centre, half}, "env": {half_spaces, boxes,
// spheres}, "frames": [{"t", "q": base quaternion [x, y, z, w] (three.js order), "p": [x, y, z]
// of every point, "c": indices of the spheres in contact}]}; points are the origins of bodies
// 1..nbodies-1 followed by the contact-sphere centres; links join parent and child origins and
// a body origin to each of its spheres.
// plots[i]: {"id", "title", "x_label", "y_label", "time_axis" (x is the replay's time: the
// page draws its cursor there and seeks on a click), "log_y", "rows" (a contact schedule: one
// row per name), "y_range", "xs", "series": [{"label", "values" (null: no value), "color",
// "dash", "width", "points_only"}], "bands": [{"t0", "t1", "label"}]}.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "cimpc/algorithm/kinematics.hpp"
#include "cimpc/contact/environment.hpp"
#include "cimpc/core/exceptions.hpp"
#include "cimpc/io/atomic_file.hpp"
#include "cimpc/idto/trajectory_optimizer.hpp"
#include "cimpc/io/trajopt_output.hpp"
#include "cimpc/multibody/data.hpp"
#include "cimpc/multibody/model.hpp"

namespace cimpc::io {

struct ReportOptions {
  /// The page bundle (tools/report/dist/cimpc-report.js). Read only when bundle_source is empty.
  std::string bundle_path;
  /// The bundle's text itself, used instead of bundle_path when non-empty.
  std::string bundle_source;
  std::string title = "cimpc report";    ///< page title and heading
  std::string subtitle;                  ///< the outcome line under the title
  double fps = 50.0;                     ///< replay frames per second of simulated time (walk)
  double contact_force_threshold = 1.0;  ///< [N] a sphere is in contact above this force
  int decimals = 4;                      ///< of positions [m], quaternions and plotted values
};

namespace internal::report {

/// x rounded to `decimals` places; the JSON writer prints the shortest text that reads back to
/// the rounded double, so 0.1235 stays "0.1235". NaN stays NaN (written as null).
inline double rounded(double x, int decimals) {
  if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
  const double scale = std::pow(10.0, decimals);
  const double r = std::round(x * scale) / scale;
  return r == 0.0 ? 0.0 : r;  // no "-0"
}

inline nlohmann::json vec3(const Eigen::Vector3d& v, int decimals) {
  return nlohmann::json::array({rounded(v.x(), decimals), rounded(v.y(), decimals), rounded(v.z(), decimals)});
}

/// [x, y, z, w], the order of THREE.Quaternion.
inline nlohmann::json quaternion(const Eigen::Matrix3d& R, int decimals) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  nlohmann::json out = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) out.push_back(rounded(q.coeffs()[i], decimals));
  return out;
}

/// The values of a series; a non-finite value is null (a gap in the plot).
inline nlohmann::json values(const std::vector<double>& xs, int decimals) {
  nlohmann::json out = nlohmann::json::array();
  for (const double x : xs) {
    if (std::isfinite(x)) out.push_back(rounded(x, decimals));
    else out.push_back(nullptr);
  }
  return out;
}

inline nlohmann::json series(const std::string& label, const std::vector<double>& ys, int decimals,
                             const std::string& color = "") {
  nlohmann::json s = {{"label", label}, {"values", values(ys, decimals)}};
  if (!color.empty()) s["color"] = color;
  return s;
}

inline nlohmann::json plot(const std::string& id, const std::string& title, const std::string& x_label,
                           const std::string& y_label, bool time_axis, const std::vector<double>& xs,
                           int decimals) {
  return {{"id", id},           {"title", title},         {"x_label", x_label}, {"y_label", y_label},
          {"time_axis", time_axis}, {"xs", values(xs, decimals)}, {"series", nlohmann::json::array()}};
}

/// A sphere's colour by side: left blue, right red, others (hands) grey.
inline std::string side_color(const std::string& name) {
  if (name.rfind("left", 0) == 0) return "#1f77b4";
  if (name.rfind("right", 0) == 0) return "#d62728";
  return "#7f7f7f";
}

/// The JSON text safe inside <script>: '<' only occurs inside JSON strings, where \u003c means
/// the same, so no "</script" or "<!--" can end or confuse the data block.
inline std::string script_safe_json(const nlohmann::json& j) {
  const std::string text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size() + 64);
  for (const char c : text) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

/// A classic script may not contain "</script" (ends the element) nor "<!--" (switches the
/// HTML tokenizer into its escaped state). Both can only stand inside JavaScript strings,
/// regular expressions or comments, where "<\/" and "<\!" mean the same.
inline std::string script_safe_js(const std::string& js) {
  std::string out;
  out.reserve(js.size() + 64);
  for (std::size_t i = 0; i < js.size(); ++i) {
    out += js[i];
    if (js[i] != '<' || i + 1 >= js.size()) continue;
    if (js.compare(i + 1, 3, "!--") == 0) {
      out += '\\';
    } else if (js[i + 1] == '/' && i + 7 < js.size()) {
      std::string tag = js.substr(i + 2, 6);
      std::transform(tag.begin(), tag.end(), tag.begin(),
                     [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); });
      if (tag == "script") out += '\\';
    }
  }
  return out;
}

inline std::string html_escape(const std::string& text) {
  std::string e;
  for (const char c : text) {
    if (c == '&') e += "&amp;";
    else if (c == '<') e += "&lt;";
    else if (c == '>') e += "&gt;";
    else if (c == '"') e += "&quot;";
    else e += c;
  }
  return e;
}

inline std::string fixed(double x, int decimals) {
  if (!std::isfinite(x)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, x);
  return buf;
}

inline std::string read_bundle(const ReportOptions& options) {
  if (!options.bundle_source.empty()) return options.bundle_source;
  if (options.bundle_path.empty())
    throw ConfigError("report: no page bundle given (ReportOptions::bundle_path or bundle_source)");
  std::error_code ec;
  if (std::filesystem::is_directory(options.bundle_path, ec))
    throw IoError("report: the page bundle '" + options.bundle_path + "' is a directory");
  std::ifstream in(options.bundle_path, std::ios::binary);
  if (!in) {
    throw IoError("report: cannot read the page bundle '" + options.bundle_path +
                "' (built by tools/report/build.sh, run by scripts/setup.sh; needs node and npm)");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().empty()) throw IoError("report: the page bundle '" + options.bundle_path + "' is empty");
  return text.str();
}

}  // namespace internal::report

/// The replay block of the report data (layout at the top of this file): one frame per entry
/// of t, with the configuration q[k] and the per-sphere contact forces forces[k] (a sphere is
/// in contact when |f| > options.contact_force_threshold). Throws Error when the sizes do not
/// match the model or there is no frame.
inline nlohmann::json replay_json(const Model& model, const Environment& environment,
                                  const std::vector<double>& t, const std::vector<Eigen::VectorXd>& q,
                                  const std::vector<std::vector<Eigen::Vector3d>>& forces,
                                  const ReportOptions& options = {}) {
  using internal::report::quaternion;
  using internal::report::rounded;
  using internal::report::vec3;
  if (t.empty()) throw ConfigError("report: the replay has no frames");
  if (q.size() != t.size() || forces.size() != t.size())
    throw DimensionError("report: " + std::to_string(t.size()) + " frame times, " + std::to_string(q.size()) +
                " configurations and " + std::to_string(forces.size()) + " force rows");
  if (model.nbodies < 2) throw ConfigError("report: the model has no bodies");
  const int ns = static_cast<int>(model.contact_spheres.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (q[k].size() != model.nq || static_cast<int>(forces[k].size()) != ns) {
      std::ostringstream what;
      what << "report: frame " << k << " (t = " << t[k] << ") has " << q[k].size() << " positions and "
           << forces[k].size() << " contact forces, the model " << model.nq << " and " << ns;
      throw DimensionError(what.str());
    }
  }
  const int nb = model.nbodies - 1;  // bodies 1..nbodies-1 are points 0..nb-1
  const int d = options.decimals;
  nlohmann::json R;
  R["link_radius"] = 0.018;
  nlohmann::json bodies = nlohmann::json::array(), spheres = nlohmann::json::array(),
                 points = nlohmann::json::array(), links = nlohmann::json::array();
  for (int b = 1; b < model.nbodies; ++b) {
    bodies.push_back({{"name", model.body_names[b]}, {"parent", model.parent[b] - 1}});
    points.push_back(model.body_names[b]);
  }
  for (int s = 0; s < ns; ++s) {
    const auto& sphere = model.contact_spheres[s];
    spheres.push_back({{"name", sphere.name}, {"body", sphere.body - 1}, {"radius", rounded(sphere.radius, 6)}});
    points.push_back(sphere.name);
  }
  // segments: parent -> child origins, body origin -> its contact spheres (none of length 0)
  for (int b = 2; b < model.nbodies; ++b)
    if (model.parent[b] >= 1 && model.X_PJ[b].p.norm() > 1e-6) links.push_back({model.parent[b] - 1, b - 1});
  for (int s = 0; s < ns; ++s) {
    const auto& sphere = model.contact_spheres[s];
    if (sphere.body >= 1 && sphere.p_BC.norm() > 1e-6) links.push_back({sphere.body - 1, nb + s});
  }
  R["bodies"] = std::move(bodies);
  R["spheres"] = std::move(spheres);
  R["points"] = std::move(points);
  R["links"] = std::move(links);
  // torso: the box around the base origin and the joint origins of its children (base frame)
  if (!model.children[1].empty()) {
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    for (const int c : model.children[1]) {
      lo = lo.cwiseMin(model.X_PJ[c].p);
      hi = hi.cwiseMax(model.X_PJ[c].p);
    }
    R["torso"] = {{"centre", vec3(0.5 * (lo + hi), d)}, {"half", vec3((0.5 * (hi - lo)).cwiseMax(0.05), d)}};
  }
  nlohmann::json half_spaces = nlohmann::json::array(), boxes = nlohmann::json::array(),
                 env_spheres = nlohmann::json::array();
  for (const auto& h : environment.half_spaces)
    half_spaces.push_back({{"name", h.name}, {"n", vec3(h.n, 6)}, {"h", rounded(h.h, 6)}});
  for (const auto& b : environment.boxes)
    boxes.push_back({{"name", b.name}, {"p", vec3(b.p_WO, 6)}, {"q", quaternion(b.R_WO, 6)},
                     {"half", vec3(b.half_extents, 6)}});
  for (const auto& s : environment.spheres)
    env_spheres.push_back({{"name", s.name}, {"p", vec3(s.p_WO, 6)}, {"r", rounded(s.radius, 6)}});
  R["env"] = {{"half_spaces", std::move(half_spaces)}, {"boxes", std::move(boxes)}, {"spheres", std::move(env_spheres)}};

  Data data(model);
  nlohmann::json frames = nlohmann::json::array();
  const double threshold_sq = options.contact_force_threshold * options.contact_force_threshold;
  for (std::size_t k = 0; k < t.size(); ++k) {
    Eigen::VectorXd qk = q[k];
    if (model.joint_type[1] == JointType::kFree && qk.head<4>().norm() > 0) qk.head<4>().normalize();
    forward_kinematics(model, data, qk);
    nlohmann::json p = nlohmann::json::array();
    for (int b = 1; b < model.nbodies; ++b)
      for (int i = 0; i < 3; ++i) p.push_back(rounded(data.X_WB[b].p[i], d));
    for (int s = 0; s < ns; ++s) {
      const auto& sphere = model.contact_spheres[s];
      const Eigen::Vector3d c = data.X_WB[sphere.body].act_point(sphere.p_BC);
      for (int i = 0; i < 3; ++i) p.push_back(rounded(c[i], d));
    }
    nlohmann::json in_contact = nlohmann::json::array();
    for (int s = 0; s < ns; ++s)
      if (forces[k][s].squaredNorm() > threshold_sq) in_contact.push_back(s);
    frames.push_back({{"t", rounded(t[k], 4)}, {"q", quaternion(data.X_WB[1].R, d)}, {"p", std::move(p)},
                      {"c", std::move(in_contact)}});
  }
  R["frames"] = std::move(frames);
  // the camera frames the robot of the first frame: aimed at the centre of its points, at a
  // distance that scales with their spread (3.4 m for a 1.1 m tall biped)
  {
    Eigen::VectorXd q0 = q.front();
    if (model.joint_type[1] == JointType::kFree && q0.head<4>().norm() > 0) q0.head<4>().normalize();
    forward_kinematics(model, data, q0);
    std::vector<Eigen::Vector3d> pts;
    for (int b = 1; b < model.nbodies; ++b) pts.push_back(data.X_WB[b].p);
    for (const auto& sphere : model.contact_spheres) pts.push_back(data.X_WB[sphere.body].act_point(sphere.p_BC));
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const auto& p : pts) centre += p;
    centre /= static_cast<double>(pts.size());
    double spread = 0;
    for (const auto& p : pts) spread = std::max(spread, (p - centre).norm());
    R["camera_aim_z"] = rounded(centre.z() - pts.front().z(), 3);
    R["camera_distance"] = rounded(std::max(0.5, 6.2 * spread), 3);
  }
  return R;
}

/// The whole page around a report data object (control::write_walk_report_html, write_trajopt_report_html).
inline std::string make_report_html(const nlohmann::json& report, const ReportOptions& options) {
  const std::string bundle = internal::report::read_bundle(options);
  const std::string data = internal::report::script_safe_json(report);
  std::string html;
  html.reserve(data.size() + bundle.size() + 1024);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>";
  html += internal::report::html_escape(options.title);
  html += "</title>\n</head>\n<body data-ready=\"false\">\n"
          "<noscript>This report needs JavaScript: it draws the replay and the plots.</noscript>\n"
          "<script type=\"application/json\" id=\"cimpc-report-data\">\n";
  html += data;
  html += "\n</script>\n<script>\n";
  html += internal::report::script_safe_js(bundle);
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

/// The report data of a solved trajectory: the knots as replay frames at their times
/// t = knot_times (idto::ProblemDefinition::knot_times()) and the plots: cost, gradient norm,
/// constraint violation and trust-region radius per iteration, and per knot the contact force
/// on each sphere and the joint torques.
inline nlohmann::json trajopt_report_json(const Model& model, const Environment& environment,
                                          const std::vector<double>& knot_times, const idto::Solution& solution,
                                          const idto::SolverStats& stats, const ReportOptions& options = {}) {
  using internal::report::fixed;
  using internal::report::plot;
  using internal::report::series;
  if (solution.q.empty()) throw ConfigError("report: the solution has no knots");
  const int d = options.decimals;
  const int ns = static_cast<int>(model.contact_spheres.size());
  const std::size_t knots = solution.q.size();
  CIMPC_CHECK_SIZE(knot_times.size(), knots, "report: knot_times (one per knot)");
  for (std::size_t k = 0; k < knots; ++k) {
    if (!std::isfinite(knot_times[k]) || (k > 0 && !(knot_times[k] > knot_times[k - 1])))
      throw ConfigError("report: knot_times must be finite and increasing (entry " + std::to_string(k) + ")");
  }
  const std::vector<double>& t = knot_times;
  // "26 at 0.020 s" on an even grid, "26 over 1.280 s" otherwise
  bool even = true;
  const double h1 = knots > 1 ? t[1] - t[0] : 0.0;
  for (std::size_t k = 1; k < knots; ++k)
    if (std::abs(t[k] - t[k - 1] - h1) > 1e-9 * std::max(1.0, std::abs(h1))) even = false;
  const std::string knots_text = std::to_string(knots) +
                                 (even && knots > 1 ? " at " + fixed(t[1] - t[0], 3) + " s"
                                                    : " over " + fixed(t.back() - t.front(), 3) + " s");
  std::vector<std::vector<Eigen::Vector3d>> forces(knots, std::vector<Eigen::Vector3d>(ns, Eigen::Vector3d::Zero()));
  if (!solution.contact_forces.empty()) {
    if (solution.contact_forces.size() != knots)
      throw DimensionError("report: the solution has " + std::to_string(solution.contact_forces.size()) +
                  " rows of contact forces for " + std::to_string(knots) + " knots");
    forces = solution.contact_forces;
  }

  nlohmann::json report;
  report["version"] = 2;
  report["kind"] = "trajopt";
  report["title"] = options.title;
  report["subtitle"] = options.subtitle;
  report["failed"] = !(stats.status == idto::ExitStatus::kConverged || stats.status == idto::ExitStatus::kMaxIterations);
  report["replay"] = replay_json(model, environment, t, solution.q, forces, options);
  report["summary"] = nlohmann::json::array({
      {"status", idto::to_string(stats.status)},
      {"iterations", std::to_string(stats.num_iterations)},
      {"cost", fixed(stats.initial_cost, 4) + " -> " + fixed(stats.final_cost, 4)},
      {"max constraint violation", fixed(stats.max_constraint_violation, 6)},
      {"solve time", fixed(stats.solve_time_ms, 1) + " ms"},
      {"knots", knots_text},
  });

  nlohmann::json plots = nlohmann::json::array();
  std::vector<double> it, cost, gradient, violation, radius;
  for (const auto& s : stats.iterations) {
    it.push_back(s.iteration);
    cost.push_back(s.cost);
    gradient.push_back(s.gradient_norm);
    violation.push_back(s.constraint_violation > 0 ? s.constraint_violation : std::numeric_limits<double>::quiet_NaN());
    radius.push_back(s.trust_region_radius > 0 ? s.trust_region_radius : std::numeric_limits<double>::quiet_NaN());
  }
  if (!it.empty()) {
    nlohmann::json p = plot("cost", "Cost per iteration", "iteration", "cost", false, it, 12);
    p["series"] = nlohmann::json::array({series("cost", cost, 12, "#1f77b4")});  // one element: an array, not the element
    p["log_y"] = std::all_of(cost.begin(), cost.end(), [](double c) { return c > 0; });
    plots.push_back(std::move(p));
    nlohmann::json q = plot("convergence", "Gradient norm, constraint violation and trust region", "iteration",
                            "value (log scale)", false, it, 12);
    q["series"] = {series("|g|", gradient, 12, "#d62728"), series("max |tau_u|", violation, 12, "#2ca02c"),
                   series("trust region radius", radius, 12, "#7f7f7f")};
    q["log_y"] = true;
    plots.push_back(std::move(q));
  }
  if (ns > 0) {
    nlohmann::json p = plot("contact_forces", "Contact force magnitude per knot", "time [s]", "|f| [N]", true, t, d);
    for (int s = 0; s < ns; ++s) {
      std::vector<double> f(knots);
      for (std::size_t k = 0; k < knots; ++k) f[k] = forces[k][s].norm();
      p["series"].push_back(series(model.contact_spheres[s].name, f, 3));
    }
    plots.push_back(std::move(p));
  }
  if (!solution.tau.empty()) {
    // tau_k acts over [t_k, t_k+1]: plotted at t_k, the last knot has none
    nlohmann::json p = plot("tau", "Generalized forces per knot", "time [s]", "tau [N m or N]", true, t, d);
    const std::vector<std::string> names = coordinate_names(model, false);
    for (int j = 0; j < model.nv; ++j) {
      std::vector<double> tau(knots, std::numeric_limits<double>::quiet_NaN());
      for (std::size_t k = 0; k < solution.tau.size() && k < knots; ++k)
        if (solution.tau[k].size() == model.nv) tau[k] = solution.tau[k][j];
      nlohmann::json s = series(names[static_cast<std::size_t>(j)], tau, d);
      s["step"] = true;
      p["series"].push_back(std::move(s));
    }
    p["height"] = 260;
    plots.push_back(std::move(p));
  }
  report["plots"] = std::move(plots);
  return report;
}

/// The same on an even grid: knot k at k time_step.
inline nlohmann::json trajopt_report_json(const Model& model, const Environment& environment, double time_step,
                                          const idto::Solution& solution, const idto::SolverStats& stats,
                                          const ReportOptions& options = {}) {
  if (!(time_step > 0) || !std::isfinite(time_step)) throw ConfigError("report: time_step must be > 0");
  std::vector<double> t(solution.q.size());
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = static_cast<double>(k) * time_step;
  return trajopt_report_json(model, environment, t, solution, stats, options);
}

/// Writes report.html for a solved trajectory (trajopt_report_json + make_report_html).
inline void write_trajopt_report_html(const std::string& path, const Model& model, const Environment& environment,
                                      const std::vector<double>& knot_times, const idto::Solution& solution,
                                      const idto::SolverStats& stats, const ReportOptions& options = {}) {
  const nlohmann::json report = trajopt_report_json(model, environment, knot_times, solution, stats, options);
  io::write_file_atomically(path, make_report_html(report, options));
}

}  // namespace cimpc::io
