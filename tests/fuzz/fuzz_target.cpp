// libFuzzer targets for the input readers (docs/reliability.md#fuzzing). One source, one
// executable per reader, chosen by CIMPC_FUZZ_TARGET:
//   1 urdf         io::load_urdf_string              (URDF text)
//   2 yaml         io::load_yaml_string + a walk over every node and typed getter
//   3 walker       control::read_walker_parameters        (walker settings YAML)
//   4 trajopt      io::read_trajopt                  (trajectory problem YAML; URDF paths
//                                                     resolve in examples/trajopt)
//   5 environment  io::read_environment              (environment YAML)
//   6 biped        io::read_biped_description, then control::make_biped against Achilles
//                                                    (robot description YAML)
// A cimpc::Error is the expected answer to bad input; anything else (another exception, a
// crash, a hang, a sanitizer report) is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "cimpc/io/biped_yaml.hpp"
#include "cimpc/io/environment_yaml.hpp"
#include "cimpc/io/trajopt_yaml.hpp"
#include "cimpc/io/urdf.hpp"
#include "cimpc/control/biped.hpp"
#include "cimpc/control/walker_yaml.hpp"
#include "cimpc/io/yaml.hpp"

namespace {

#if CIMPC_FUZZ_TARGET == 2
// every node: as a map (no allowed keys), a list, and each scalar type
void walk(const cimpc::io::YamlNode& node, int depth) {
  if (depth > 64) return;
  if (node.is_sequence()) {
    for (const auto& child : node.as_list()) walk(child, depth + 1);
    return;
  }
  if (node.is_map()) {
    for (auto it = node.raw().begin(); it != node.raw().end(); ++it)
      walk(node.child(it->second, it->first.Scalar()), depth + 1);
    return;
  }
  try { (void)node.as<double>(); } catch (const cimpc::Error&) {}
  try { (void)node.as<int>(); } catch (const cimpc::Error&) {}
  try { (void)node.as<bool>(); } catch (const cimpc::Error&) {}
  try { (void)node.as<std::string>(); } catch (const cimpc::Error&) {}
  try { (void)node.as_vector(); } catch (const cimpc::Error&) {}
}
#endif

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
#if CIMPC_FUZZ_TARGET == 1
    (void)cimpc::io::load_urdf_string(text, cimpc::io::UrdfOptions{}, "fuzz.urdf");
#elif CIMPC_FUZZ_TARGET == 2
    walk(cimpc::io::load_yaml_string(text, "fuzz.yaml"), 0);
#elif CIMPC_FUZZ_TARGET == 3
    (void)cimpc::control::read_walker_parameters(cimpc::io::load_yaml_string(text, "fuzz.yaml"));
#elif CIMPC_FUZZ_TARGET == 4
    (void)cimpc::io::read_trajopt(cimpc::io::load_yaml_string(text, CIMPC_FUZZ_TRAJOPT_DIR "/fuzz.yaml"));
#elif CIMPC_FUZZ_TARGET == 5
    (void)cimpc::io::read_environment(cimpc::io::load_yaml_string(text, "fuzz.yaml"));
#elif CIMPC_FUZZ_TARGET == 6
    static const cimpc::Model achilles = cimpc::io::load_urdf(CIMPC_FUZZ_ACHILLES_URDF);
    const cimpc::BipedDescription description =
        cimpc::io::read_biped_description(cimpc::io::load_yaml_string(text, "fuzz.yaml"));
    (void)cimpc::control::make_biped(achilles, description);
#else
#error "CIMPC_FUZZ_TARGET must be 1..6"
#endif
  } catch (const cimpc::Error&) {
    // the expected answer to bad input
  }
  return 0;
}
