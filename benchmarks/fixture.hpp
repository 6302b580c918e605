#pragma once

// Loads Achilles once per benchmark program, with a few fixed random states that every
// benchmark cycles through (so no single lucky configuration decides a number).

#include "cimpc/cimpc.hpp"
#include "cimpc/io/urdf.hpp"

#include <random>
#include <string>
#include <vector>

namespace cimpc::bench {

/// One state of the robot in the cimpc layout; v in [-3, 3], a in [-1, 1], tau in [-20, 20].
struct State {
  Eigen::VectorXd q, v, a, tau;
};

struct Achilles {
  Model model;
  std::vector<State> states;  // size kStates, a power of two
  static constexpr int kStates = 8;

  const State& state(std::size_t i) const { return states[i & (kStates - 1)]; }
};

inline std::string achilles_urdf_path() {
  return std::string(CIMPC_SOURCE_DIR) + "/examples/achilles/achilles.urdf";
}

/// The model and states, built on first use.
inline const Achilles& achilles() {
  static const Achilles instance = [] {
    Achilles a{io::load_urdf(achilles_urdf_path()), {}};
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int k = 0; k < Achilles::kStates; ++k) {
      State s;
      s.q = random_configuration(a.model, rng);
      s.v.resize(a.model.nv);
      s.a.resize(a.model.nv);
      s.tau.resize(a.model.nv);
      for (int i = 0; i < a.model.nv; ++i) {
        s.v[i] = 3.0 * unit(rng);
        s.a[i] = unit(rng);
        s.tau[i] = 20.0 * unit(rng);
      }
      a.states.push_back(s);
    }
    return a;
  }();
  return instance;
}

}  // namespace cimpc::bench
