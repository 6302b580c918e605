// Downstream link test: compiles against the installed headers and checks a few values, so a
// broken include path, missing dependency or wrong target fails the CTest test `packaging`.
#include <cstdio>
#include <string>

#include "cimpc/core/exceptions.hpp"
#include "cimpc/core/types.hpp"
#include "cimpc/version.hpp"

#ifdef CIMPC_PACKAGING_WITH_IO
#include <tinyxml2.h>
#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>
#endif
#ifdef CIMPC_PACKAGING_WITH_SUITESPARSE
#include <cholmod.h>
#endif
#ifdef CIMPC_PACKAGING_WITH_MUJOCO
#ifndef CIMPC_HAS_MUJOCO
#error "cimpc::mujoco must define CIMPC_HAS_MUJOCO (cimpc/sim/make_simulator.hpp reads it)"
#endif
#include <mujoco/mujoco.h>
#endif

int main() {
  static_assert(CIMPC_VERSION_AT_LEAST(0, 1, 0), "installed cimpc is older than 0.1.0");

  const cimpc::Vector3<double> a(1.0, 2.0, 3.0);
  const cimpc::Vector3<double> b(-2.0, 1.0, 0.5);
  // a x b = (2*0.5 - 3*1, 3*(-2) - 1*0.5, 1*1 - 2*(-2)) = (-2, -6.5, 5).
  const cimpc::Vector3<double> c = a.cross(b);
  if (c.x() != -2.0 || c.y() != -6.5 || c.z() != 5.0) {
    std::fprintf(stderr, "unexpected cross product\n");
    return 1;
  }

  try {
    throw cimpc::DimensionError("q has the wrong size");
  } catch (const cimpc::Error& e) {
    std::printf("caught cimpc::Error: %s\n", e.what());
  }

#ifdef CIMPC_PACKAGING_WITH_IO
  tinyxml2::XMLDocument doc;
  if (doc.Parse("<robot name=\"r\"/>") != tinyxml2::XML_SUCCESS ||
      std::string(doc.RootElement()->Attribute("name")) != "r") {
    std::fprintf(stderr, "tinyxml2 parse failed\n");
    return 1;
  }
  if (nlohmann::json::parse(R"({"dt": 0.05})")["dt"].get<double>() != 0.05) {
    std::fprintf(stderr, "nlohmann_json parse failed\n");
    return 1;
  }
  if (YAML::Load("dt: 0.05")["dt"].as<double>() != 0.05) {
    std::fprintf(stderr, "yaml-cpp parse failed\n");
    return 1;
  }
  std::printf("io component: tinyxml2 and yaml-cpp linked\n");
#endif

#ifdef CIMPC_PACKAGING_WITH_SUITESPARSE
  cholmod_common common;
  if (!cholmod_start(&common)) {
    std::fprintf(stderr, "cholmod_start failed\n");
    return 1;
  }
  cholmod_finish(&common);
  std::printf("suitesparse component: CHOLMOD linked\n");
#endif

#ifdef CIMPC_PACKAGING_WITH_MUJOCO
  if (mj_version() < 220) {
    std::fprintf(stderr, "MuJoCo %d is older than 2.2\n", mj_version());
    return 1;
  }
  std::printf("mujoco component: MuJoCo %d linked\n", mj_version());
#endif

  std::printf("cimpc %d.%d.%d downstream build ok\n", CIMPC_VERSION_MAJOR, CIMPC_VERSION_MINOR,
              CIMPC_VERSION_PATCH);
  return 0;
}
