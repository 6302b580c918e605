// hlip_plan: plans one HLIP horizon from the Achilles standing pose for a command and writes an
// SVG with a top view (COM path, footholds, swing-foot paths) and a time view (swing-foot
// heights, stance intervals, COM offsets). All planning is cimpc::hlip; this file only draws.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#ifdef CIMPC_HAS_CLI11
#include <CLI/CLI.hpp>
#endif

#include "cimpc/hlip/hlip3d.hpp"

namespace {

using namespace cimpc::hlip;
using Vec3 = cimpc::Vector3<double>;

struct Options {
  double vx = 0.4, vy = 0.0, wz = 0.0, z0 = 0.62;
  double phase = 0.12;  // [s] phase of knot 0
  int num_intervals = 20;
  double dt = 0.05;
  std::string out = "hlip_plan.svg";
  bool quiet = false;
};

// minimal SVG writer: a panel maps data coordinates into a pixel box
struct Panel {
  double x0, y0, w, h;          // pixels
  double xmin, xmax, ymin, ymax;  // data
  double px(double x) const { return x0 + (x - xmin) / (xmax - xmin) * w; }
  double py(double y) const { return y0 + h - (y - ymin) / (ymax - ymin) * h; }
};

std::string polyline(const Panel& p, const std::vector<double>& xs, const std::vector<double>& ys,
                     const char* color, double width, const char* dash = "") {
  std::ostringstream s;
  s << "<polyline fill='none' stroke='" << color << "' stroke-width='" << width << "'"
    << (dash[0] ? std::string(" stroke-dasharray='") + dash + "'" : std::string()) << " points='";
  for (std::size_t i = 0; i < xs.size(); ++i) s << p.px(xs[i]) << ',' << p.py(ys[i]) << ' ';
  s << "'/>\n";
  return s.str();
}

std::string text(double x, double y, const std::string& label, int size = 12,
                 const char* anchor = "start") {
  std::ostringstream s;
  s << "<text x='" << x << "' y='" << y << "' font-family='sans-serif' font-size='" << size
    << "' text-anchor='" << anchor << "'>" << label << "</text>\n";
  return s.str();
}

std::string axes(const Panel& p, const std::string& xlabel, const std::string& ylabel,
                 double xtick, double ytick) {
  std::ostringstream s;
  s << "<rect x='" << p.x0 << "' y='" << p.y0 << "' width='" << p.w << "' height='" << p.h
    << "' fill='none' stroke='#444'/>\n";
  for (double x = std::ceil(p.xmin / xtick) * xtick; x <= p.xmax + 1e-9; x += xtick) {
    s << "<line x1='" << p.px(x) << "' y1='" << p.y0 << "' x2='" << p.px(x) << "' y2='"
      << p.y0 + p.h << "' stroke='#ddd'/>\n";
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.2f", x);
    s << text(p.px(x), p.y0 + p.h + 14, buf, 10, "middle");
  }
  for (double y = std::ceil(p.ymin / ytick) * ytick; y <= p.ymax + 1e-9; y += ytick) {
    s << "<line x1='" << p.x0 << "' y1='" << p.py(y) << "' x2='" << p.x0 + p.w << "' y2='"
      << p.py(y) << "' stroke='#ddd'/>\n";
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.2f", y);
    s << text(p.x0 - 4, p.py(y) + 3, buf, 10, "end");
  }
  s << text(p.x0 + p.w / 2, p.y0 + p.h + 30, xlabel, 12, "middle");
  s << "<text transform='translate(" << p.x0 - 42 << ',' << p.y0 + p.h / 2
    << ") rotate(-90)' font-family='sans-serif' font-size='12' text-anchor='middle'>" << ylabel
    << "</text>\n";
  return s.str();
}

const char* foot_color(Foot f) { return f == Foot::kLeft ? "#1f77b4" : "#d62728"; }

}  // namespace

int main(int argc, char** argv) {
  Options opt;
#ifdef CIMPC_HAS_CLI11
  CLI::App app{"Plan one HLIP horizon for Achilles and write it as an SVG plot"};
  app.add_option("--vx", opt.vx, "forward velocity command [m/s]")->capture_default_str();
  app.add_option("--vy", opt.vy, "lateral velocity command [m/s]")->capture_default_str();
  app.add_option("--wz", opt.wz, "yaw-rate command [rad/s] (base reference only)")->capture_default_str();
  app.add_option("--z0", opt.z0, "COM height command [m]")->capture_default_str();
  app.add_option("--phase", opt.phase, "phase of knot 0 in the current step [s]")->capture_default_str();
  app.add_option("--horizon", opt.num_intervals, "number of knot intervals N")->capture_default_str();
  app.add_option("--dt", opt.dt, "knot spacing [s]")->capture_default_str();
  app.add_option("--out", opt.out, "output SVG file")->capture_default_str();
  app.add_flag("--quiet", opt.quiet, "print nothing");
  CLI11_PARSE(app, argc, argv);
#else
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const std::string value = argv[i + 1];
    if (key == "--vx") opt.vx = std::stod(value);
    else if (key == "--vy") opt.vy = std::stod(value);
    else if (key == "--wz") opt.wz = std::stod(value);
    else if (key == "--z0") opt.z0 = std::stod(value);
    else if (key == "--phase") opt.phase = std::stod(value);
    else if (key == "--out") opt.out = value;
    else { std::cerr << "unknown flag " << key << "\n"; return 2; }
  }
#endif

  // gait clock from the feet of Achilles' standing pose (examples/achilles/achilles.yaml), with
  // the requested phase
  const FootPose left{Vec3(-0.0178, 0.0899, 0.0508), 0.0}, right{Vec3(-0.0178, -0.0899, 0.0508), 0.0};
  GaitClock clock = tick_gait_clock(GaitClock{}, 0.0, left, right, GaitParameters{});
  clock.phase = opt.phase;

  // COM of q0 moving at the commanded velocity, so the plot shows a walking state
  const Vec3 p_com(0.0064, 0.0, 0.6707);
  const Vec3 v_com(opt.vx, opt.vy, 0.0);
  const HlipCommand command{opt.vx, opt.vy, opt.wz, opt.z0};
  const Hlip3dParameters params;
  const HybridSolution plan =
      plan_horizon(clock, p_com, v_com, command, opt.num_intervals, opt.dt, params);
  // the same continuous solution on a fine grid for smooth curves
  const int fine_n = static_cast<int>(std::lround(opt.num_intervals * opt.dt / 0.005));
  const HybridSolution fine = plan_horizon(clock, p_com, v_com, command, fine_n, 0.005, params);

  // ranges of the top view
  double xmin = 1e9, xmax = -1e9, ymin = 1e9, ymax = -1e9;
  for (const auto& s : plan.steps) {
    for (const Vec3& p : {s.p_stance_W, s.p_swing_start_W, s.p_swing_target_W}) {
      xmin = std::min(xmin, p.x()); xmax = std::max(xmax, p.x());
      ymin = std::min(ymin, p.y()); ymax = std::max(ymax, p.y());
    }
  }
  for (const auto& k : fine.knots) {
    xmin = std::min(xmin, k.p_com_W.x()); xmax = std::max(xmax, k.p_com_W.x());
  }
  const double pad = 0.08;
  xmin -= pad; xmax += pad; ymin -= pad; ymax += pad;
  const double top_w = 760.0;
  const double top_h = std::max(120.0, std::min(360.0, top_w * (ymax - ymin) / (xmax - xmin)));
  const Panel top{70, 50, top_w, top_h, xmin, xmax, ymin, ymax};
  const double horizon = opt.num_intervals * opt.dt;
  const Panel heights{70, top.y0 + top_h + 90, top_w, 160, 0.0, horizon, -0.01,
                      params.swing.apex_height * 1.25};
  const Panel offsets{70, heights.y0 + heights.h + 80, top_w, 140, 0.0, horizon, -0.35, 0.35};
  const double stance_bar_y = heights.y0 + heights.h + 22;

  std::ostringstream svg;
  const double total_h = offsets.y0 + offsets.h + 60;
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='900' height='" << total_h << "'>\n"
      << "<rect width='100%' height='100%' fill='white'/>\n";
  char title[256];
  std::snprintf(title, sizeof(title),
                "HLIP plan: vx=%.2f m/s, vy=%.2f m/s, wz=%.2f rad/s, z0=%.2f m, t_ph=%.2f s, "
                "N=%d, dt=%.2f s",
                command.vx, command.vy, command.wz, plan.command.command.z0, opt.phase,
                opt.num_intervals, opt.dt);
  svg << text(450, 24, title, 14, "middle");

  // top view: COM path, swing paths, footholds
  svg << axes(top, "x [m]", "y [m]", 0.1, 0.1);
  {
    std::vector<double> xs, ys;
    for (const auto& k : fine.knots) { xs.push_back(k.p_com_W.x()); ys.push_back(k.p_com_W.y()); }
    svg << polyline(top, xs, ys, "#2ca02c", 2.0);
    for (std::size_t j = 0; j < fine.steps.size(); ++j) {
      std::vector<double> sx, sy;
      for (const auto& k : fine.knots) {
        if (k.step_index == static_cast<int>(j)) { sx.push_back(k.p_swing_W.x()); sy.push_back(k.p_swing_W.y()); }
      }
      svg << polyline(top, sx, sy, foot_color(fine.steps[j].swing), 1.2, "4,3");
    }
    for (const auto& k : plan.knots) {
      svg << "<circle cx='" << top.px(k.p_com_W.x()) << "' cy='" << top.py(k.p_com_W.y())
          << "' r='2.5' fill='#2ca02c'/>\n";
    }
    for (const auto& s : plan.steps) {
      const Vec3& f = s.p_stance_W;
      svg << "<rect x='" << top.px(f.x()) - 6 << "' y='" << top.py(f.y()) - 6
          << "' width='12' height='12' fill='" << foot_color(s.stance) << "'/>\n";
      const Vec3& g = s.p_swing_target_W;
      svg << "<rect x='" << top.px(g.x()) - 6 << "' y='" << top.py(g.y()) - 6
          << "' width='12' height='12' fill='none' stroke='" << foot_color(s.swing)
          << "' stroke-width='2'/>\n";
    }
    svg << text(top.x0 + 8, top.y0 + 16,
                "green: COM path (dots: knots); filled: stance footholds; open: planned "
                "touchdowns; dashed: swing paths (blue left, red right)", 11);
  }

  // time view: swing-foot heights and stance intervals
  svg << axes(heights, "time in horizon [s]", "swing foot z [m]", 0.1, 0.02);
  {
    for (Foot foot : {Foot::kLeft, Foot::kRight}) {
      std::vector<double> ts, zs;
      for (std::size_t i = 0; i < fine.knots.size(); ++i) {
        const auto& k = fine.knots[i];
        ts.push_back(0.005 * static_cast<double>(i));
        zs.push_back(k.stance == foot ? k.p_stance_W.z() : k.p_swing_W.z());
      }
      svg << polyline(heights, ts, zs, foot_color(foot), 1.8);
    }
    for (std::size_t i = 0; i < plan.knots.size(); ++i) {
      const auto& k = plan.knots[i];
      svg << "<circle cx='" << heights.px(opt.dt * static_cast<double>(i)) << "' cy='"
          << heights.py(k.p_swing_W.z()) << "' r='2.5' fill='" << foot_color(other_foot(k.stance))
          << "'/>\n";
    }
    // stance bars: one interval per planned step, colored by the stance foot
    for (const auto& s : plan.steps) {
      const double t_begin = opt.dt * s.first_knot;
      const double t_end = std::min(horizon, opt.dt * (s.first_knot + s.num_knots()));
      svg << "<rect x='" << heights.px(t_begin) << "' y='" << stance_bar_y << "' width='"
          << heights.px(t_end) - heights.px(t_begin) << "' height='10' fill='"
          << foot_color(s.stance) << "' opacity='0.7'/>\n";
      char label[64];
      std::snprintf(label, sizeof(label), "%s stance", foot_name(s.stance));
      svg << text((heights.px(t_begin) + heights.px(t_end)) / 2, stance_bar_y + 24, label, 10,
                  "middle");
    }
    svg << text(heights.x0 + 8, heights.y0 + 14,
                "foot-frame heights (blue left, red right; dots: knots); bars: stance intervals", 11);
  }

  // COM offsets from the stance foot (the LIP states)
  svg << axes(offsets, "time in horizon [s]", "COM - stance [m]", 0.1, 0.1);
  {
    std::vector<double> ts, px, py;
    for (std::size_t i = 0; i < fine.knots.size(); ++i) {
      ts.push_back(0.005 * static_cast<double>(i));
      px.push_back(fine.knots[i].state.sagittal(0));
      py.push_back(fine.knots[i].state.lateral(0));
    }
    svg << polyline(offsets, ts, px, "#9467bd", 1.8);
    svg << polyline(offsets, ts, py, "#ff7f0e", 1.8);
    svg << text(offsets.x0 + 8, offsets.y0 + 14,
                "LIP offsets in the stance-yaw frame: p_x (purple), p_y (orange)", 11);
  }
  svg << "</svg>\n";

  std::ofstream file(opt.out);
  if (!file) {
    std::cerr << "hlip_plan: cannot write " << opt.out << "\n";
    return 1;
  }
  file << svg.str();
  if (!opt.quiet) {
    std::cout << "wrote " << opt.out << ": " << plan.steps.size() << " steps, "
              << plan.knots.size() << " knots";
    if (plan.command.any_clipped()) std::cout << " (command clipped)";
    if (plan.any_step_clipped()) std::cout << " (a step was clipped)";
    std::cout << "\n";
    for (const auto& s : plan.steps) {
      std::printf("  step %d: %s swings, u = (%+.3f, %+.3f) m, touchdown (%.3f, %.3f)\n", s.step,
                  foot_name(s.swing), s.decision.ux.value, s.decision.uy.value,
                  s.p_swing_target_W.x(), s.p_swing_target_W.y());
    }
  }
  return 0;
}
