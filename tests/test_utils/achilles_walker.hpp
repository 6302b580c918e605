#pragma once

// Achilles as the walking controllers see it: the project's URDF and its description
// (examples/achilles/achilles.yaml), measured by control::make_biped.

#include <string>

#include "cimpc/control/biped.hpp"
#include "cimpc/io/biped_yaml.hpp"
#include "cimpc/io/urdf.hpp"

namespace cimpc::test {

inline std::string achilles_description_path() {
  return std::string(CIMPC_SOURCE_DIR) + "/examples/achilles/achilles.yaml";
}

/// Loaded once per test executable: parsing and measuring is not what the tests test.
inline const control::Biped& achilles_biped() {
  static const control::Biped biped = [] {
    const BipedDescription description = io::load_biped_description(achilles_description_path());
    return control::make_biped(io::load_urdf(description.urdf), description);
  }();
  return biped;
}

}  // namespace cimpc::test
