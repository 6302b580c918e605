#pragma once

// The physics engine SimulatorParameters::engine names. MuJoCo is there when the including
// target links cimpc::mujoco (which defines CIMPC_HAS_MUJOCO); otherwise asking for it is a
// ConfigError that says how to get it.

#include <memory>

#include "cimpc/sim/simulator.hpp"
#include "cimpc/sim/simulator_interface.hpp"

#ifdef CIMPC_HAS_MUJOCO
#include "cimpc/sim/mujoco_simulator.hpp"
#endif

namespace cimpc::sim {

/// Whether this build can simulate with MuJoCo.
constexpr bool mujoco_available() {
#ifdef CIMPC_HAS_MUJOCO
  return true;
#else
  return false;
#endif
}

inline std::unique_ptr<SimulatorInterface> make_simulator(const Model& model, const Environment& environment,
                                                          const SimulatorParameters& params) {
  if (params.engine == SimulatorEngine::kBuiltin)
    return std::make_unique<Simulator>(model, environment, params);
#ifdef CIMPC_HAS_MUJOCO
  return std::make_unique<MujocoSimulator>(model, environment, params);
#else
  throw ConfigError(
      "simulator 'mujoco': this program was built without MuJoCo (apt-get install libmujoco-dev, "
      "then reconfigure; the target must link cimpc::mujoco)");
#endif
}

}  // namespace cimpc::sim
