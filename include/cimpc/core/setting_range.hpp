#pragma once

// The allowed interval of a numeric setting. A parameters struct lists its settings with their
// ranges once (a static for_each_range visitor); its validate() and the YAML reader both walk
// that list, so the file and the code can never disagree on a bound (docs/reliability.md).

#include <cmath>
#include <sstream>
#include <string>

#include "cimpc/core/exceptions.hpp"

namespace cimpc {

/// [lo, hi], or (lo, hi] when lo_open. NaN is in no range. The bounds keep a value physically
/// meaningful and a run's time and memory bounded.
struct SettingRange {
  double lo = 0.0, hi = 0.0;
  bool lo_open = false;

  bool contains(double x) const { return (lo_open ? x > lo : x >= lo) && x <= hi; }
  std::string text() const {
    std::ostringstream s;
    s << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
    return s.str();
  }
  /// "must be in [lo, hi], got x": the end of an error message that names the setting first.
  std::string violation(double x) const {
    std::ostringstream s;
    s << "must be in " << text() << ", got " << x;
    return s.str();
  }
  std::string violation(int x) const { return "must be in " + text() + ", got " + std::to_string(x); }
  /// @throws ConfigError "NAME must be in [lo, hi], got x" unless x is in the range
  void check(const std::string& name, double x) const {
    if (!contains(x)) throw ConfigError(name + " " + violation(x));
  }
  void check(const std::string& name, int x) const {
    if (!contains(x)) throw ConfigError(name + " " + violation(x));
  }
};

}  // namespace cimpc
