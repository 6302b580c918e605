#pragma once

// From trial records to results: success rates with Wilson intervals per (row, controller),
// paired McNemar tests between controllers, metric means, and the protocol-specific bins.
// A pure function of the records in canonical order and the settings, so a run split into
// shards and merged gives the same summary, byte for byte, as one run.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "cimpc/experiment/statistics.hpp"
#include "protocols.hpp"

namespace cimpc_experiments {

namespace ex = cimpc::experiment;

inline std::string percent(double rate) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%.0f %%", 100.0 * rate);
  return buf;
}

/// "63/100 (63 %) [53, 72]" (the interval in percent).
inline std::string cell_text(const ex::Proportion& p) {
  char buf[96];
  std::snprintf(buf, sizeof(buf), "%zu/%zu (%.0f %%) [%.0f, %.0f]", p.successes, p.trials, 100.0 * p.rate,
                100.0 * p.low, 100.0 * p.high);
  return buf;
}

/// x to `digits` significant digits (p-values span many decades: 0.17, 3.2e-12).
inline double significant(double x, int digits) {
  if (!(x > 0) || !std::isfinite(x)) return x;
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*g", digits, x);
  return std::strtod(buf, nullptr);
}

inline Json proportion_json(const ex::Proportion& p) {
  return Json{{"successes", p.successes}, {"trials", p.trials}, {"rate", round_to(p.rate, 4)},
              {"ci95", {round_to(p.low, 4), round_to(p.high, 4)}}};
}

/// Means of the numeric (and boolean, as a fraction) metrics of some records; nulls skipped.
inline Json metric_means(const std::vector<const Json*>& records) {
  std::map<std::string, std::pair<double, int>> sums;
  std::vector<std::string> order;
  for (const Json* r : records) {
    if (!r->contains("metrics")) continue;
    for (const auto& [name, value] : (*r)["metrics"].items()) {
      if (!sums.count(name)) order.push_back(name);
      auto& [sum, n] = sums[name];
      if (value.is_boolean()) {
        sum += value.get<bool>() ? 1.0 : 0.0;
        ++n;
      } else if (value.is_number()) {
        sum += value.get<double>();
        ++n;
      }
    }
  }
  Json out = Json::object();
  for (const std::string& name : order) {
    const auto& [sum, n] = sums[name];
    out[name] = n ? Json(round_to(sum / n, 4)) : Json(nullptr);
  }
  return out;
}

/// Success against the bins of a drawn value (e.g. |f| or the gait phase) per controller.
inline Json binned_success(const std::vector<const Json*>& records, const std::string& draw, double lo, double hi,
                           int bins) {
  Json out = Json::array();
  for (int b = 0; b < bins; ++b) {
    const double a = lo + (hi - lo) * b / bins, z = lo + (hi - lo) * (b + 1) / bins;
    std::size_t k = 0, n = 0;
    for (const Json* r : records) {
      const double x = (*r)["draws"].value(draw, std::nan(""));
      if (!(x >= a && (x < z || (b == bins - 1 && x <= z)))) continue;
      ++n;
      k += (*r)["success"].get<bool>() ? 1 : 0;
    }
    Json cell = proportion_json(ex::wilson_interval(k, n));
    cell["from"] = round_to(a, 4);
    cell["to"] = round_to(z, 4);
    out.push_back(std::move(cell));
  }
  return out;
}

struct Aggregate {
  Json summary;        ///< summary.json
  std::string table_md;
  std::string table_csv;
};

/// The results of one protocol from its records (canonical order), for the rows and controllers
/// that were run. `settings` is recorded whole.
inline Aggregate aggregate(const Protocol& protocol, const std::vector<std::string>& controllers,
                           const std::vector<Json>& records, const Json& settings, const std::string& settings_hash) {
  Aggregate a;
  Json& s = a.summary;
  s["experiment"] = protocol.name;
  s["description"] = protocol.description;
  s["settings_hash"] = settings_hash;
  s["settings"] = settings;
  s["controllers"] = controllers;
  s["trials"] = records.size();

  // records by (row, controller) and by (row, index, controller)
  std::map<std::pair<std::string, std::string>, std::vector<const Json*>> by_cell;
  std::map<std::string, std::map<int, std::map<std::string, bool>>> paired;
  for (const Json& r : records) {
    const std::string row = r["row"], controller = r["controller"];
    by_cell[{row, controller}].push_back(&r);
    paired[row][r["trial"].get<int>()][controller] = r["success"].get<bool>();
  }

  Json cells = Json::array(), pairs = Json::array();
  std::string md = "# " + protocol.name + "\n\n" + protocol.description + ".\n\n";
  const std::string simulator = settings.contains("protocol") && settings["protocol"].contains("simulator")
                                    ? settings["protocol"]["simulator"].get<std::string>()
                                    : std::string("builtin");
  s["simulator"] = simulator;
  md += "Simulator: " + simulator + ". ";
  md += "Successes / trials (rate) [Wilson 95 % interval, %]";
  const bool has_paper = static_cast<bool>(protocol.paper);
  md += has_paper ? "; the paper's result where it reports one.\n\n" : ".\n\n";
  md += "| row |";
  for (const auto& c : controllers) md += " " + c + " |";
  if (has_paper) md += " paper |";
  md += "\n|---|";
  for (std::size_t i = 0; i < controllers.size(); ++i) md += "---|";
  if (has_paper) md += "---|";
  md += "\n";
  std::string csv = "row,controller,successes,trials,rate,ci95_low,ci95_high,paper_successes,paper_trials,paper_rate\n";

  for (const Row& row : protocol.rows) {
    if (!paired.count(row.name)) continue;
    md += "| " + row.name + " |";
    std::string paper_text;
    for (const std::string& c : controllers) {
      const auto& rs = by_cell[{row.name, c}];
      std::size_t k = 0;
      for (const Json* r : rs) k += (*r)["success"].get<bool>() ? 1 : 0;
      const ex::Proportion p = ex::wilson_interval(k, rs.size());
      Json cell{{"row", row.name}, {"controller", c}};
      const Json proportion = proportion_json(p);  // named: items() of a temporary would dangle
      for (const auto& [key, value] : proportion.items()) cell[key] = value;
      Json paper = has_paper ? protocol.paper(row, c) : Json(nullptr);
      if (!paper.is_null()) {
        cell["paper"] = paper;
        if (!paper_text.empty()) paper_text += ", ";
        paper_text += c + " " + (paper.contains("successes")
                                     ? std::to_string(paper["successes"].get<int>()) + "/" + std::to_string(paper["trials"].get<int>())
                                     : percent(paper["rate"].get<double>()));
      }
      cell["metrics"] = metric_means(rs);
      if (protocol.name == "random_push") {
        const double R = row.parameters.at("radius_N").get<double>();
        cell["by_force"] = binned_success(rs, "force", 0.0, R, 4);
        cell["by_gait_phase"] = binned_success(rs, "gait_phase", 0.0, 1.0, 7);
      }
      md += " " + (rs.empty() ? std::string("-") : cell_text(p)) + " |";
      char line[256];
      std::snprintf(line, sizeof(line), "%s,%s,%zu,%zu,%.4f,%.4f,%.4f", row.name.c_str(), c.c_str(), p.successes,
                    p.trials, p.rate, p.low, p.high);
      csv += line;
      if (paper.is_null()) {
        csv += ",,,\n";
      } else if (paper.contains("successes")) {
        const int pk = paper["successes"].get<int>(), pn = paper["trials"].get<int>();
        std::snprintf(line, sizeof(line), ",%d,%d,%.4f\n", pk, pn, static_cast<double>(pk) / pn);
        csv += line;
      } else {
        std::snprintf(line, sizeof(line), ",,,%.4f\n", paper["rate"].get<double>());
        csv += line;
      }
      cells.push_back(std::move(cell));
    }
    if (has_paper) md += " " + (paper_text.empty() ? std::string("-") : paper_text) + " |";
    md += "\n";
    // paired comparisons: every pair of controllers on the trials both ran
    for (std::size_t i = 0; i < controllers.size(); ++i) {
      for (std::size_t j = i + 1; j < controllers.size(); ++j) {
        std::size_t only_a = 0, only_b = 0, both = 0, neither = 0;
        for (const auto& [index, outcome] : paired[row.name]) {
          const auto a_it = outcome.find(controllers[i]), b_it = outcome.find(controllers[j]);
          if (a_it == outcome.end() || b_it == outcome.end()) continue;
          if (a_it->second && b_it->second) ++both;
          else if (a_it->second) ++only_a;
          else if (b_it->second) ++only_b;
          else ++neither;
        }
        const ex::McNemar m = ex::mcnemar_exact(only_a, only_b);
        pairs.push_back(Json{{"row", row.name}, {"a", controllers[i]}, {"b", controllers[j]}, {"only_a", only_a},
                             {"only_b", only_b}, {"both", both}, {"neither", neither},
                             {"p_value", significant(m.p_value, 3)}});
      }
    }
  }
  s["cells"] = std::move(cells);
  s["paired"] = pairs;

  md += "\nPaired trials (same draws for every controller), exact McNemar test on the discordant pairs:\n\n"
        "| row | A vs B | only A | only B | both | neither | p |\n|---|---|---|---|---|---|---|\n";
  for (const Json& p : pairs) {
    char line[256];
    std::snprintf(line, sizeof(line), "| %s | %s vs %s | %zu | %zu | %zu | %zu | %.3g |\n",
                  p["row"].get<std::string>().c_str(), p["a"].get<std::string>().c_str(),
                  p["b"].get<std::string>().c_str(), p["only_a"].get<std::size_t>(), p["only_b"].get<std::size_t>(),
                  p["both"].get<std::size_t>(), p["neither"].get<std::size_t>(), p["p_value"].get<double>());
    md += line;
  }
  // the metric means per cell
  bool any_metrics = false;
  for (const Json& c : s["cells"]) any_metrics = any_metrics || !c["metrics"].empty();
  if (any_metrics) {
    md += "\nMetric means per cell:\n\n";
    for (const Json& c : s["cells"]) {
      md += "- " + c["row"].get<std::string>() + " / " + c["controller"].get<std::string>() + ":";
      for (const auto& [name, value] : c["metrics"].items()) md += " " + name + " " + value.dump() + ";";
      md += "\n";
    }
  }
  a.table_md = md;
  a.table_csv = csv;
  return a;
}

}  // namespace cimpc_experiments
