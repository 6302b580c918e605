#pragma once

// Test cases that need an optional part of the machine (MuJoCo, a browser, ...) start with
//
//   TEST_CASE("...", "[module][optional]") {
//     CIMPC_REQUIRE_OPTIONAL(available, "what is missing (how to install it)");
//     ...
//
// If `available` holds, nothing happens. Otherwise, with CIMPC_REQUIRE_OPTIONAL=1 in the
// environment (CI sets it), the test case fails; without it, the macro prints one line
// "CIMPC-TEST-SKIPPED: <what> ..." to stdout and returns from the test case.
//
// tests/CMakeLists.txt runs the [optional] cases of a module as their own CTest test
// <module>_optional, which CTest reports as "Skipped" when that line appears and no test case
// failed; the plain CTest test <module> runs ~[optional] and fails when the line appears, so an
// untagged case cannot skip silently. Rules:
//   - the tag [optional] is in the TEST_CASE's tag string literal (CMake counts those strings,
//     one per line, to know whether a module has optional and non-optional cases);
//   - the macro comes first in the test case, before any check (one or more in a row), so a
//     skipped case has checked nothing that a skip could hide.

#include <cstdlib>
#include <cstring>
#include <iostream>

#include <catch2/catch.hpp>

namespace cimpc::test {

/// True when CIMPC_REQUIRE_OPTIONAL=1: every optional part must be present (CI).
inline bool optional_parts_required() {
  const char* value = std::getenv("CIMPC_REQUIRE_OPTIONAL");
  return value != nullptr && std::strcmp(value, "1") == 0;
}

/// Whether this test executable was built with MuJoCo (CIMPC_HAS_MUJOCO, from cimpc::mujoco),
/// and what a skipped case says when it was not.
#ifdef CIMPC_HAS_MUJOCO
inline constexpr bool kBuiltWithMujoco = true;
#else
inline constexpr bool kBuiltWithMujoco = false;
#endif
inline constexpr const char* kMujocoMissing =
    "MuJoCo (built without it: CMake found no MuJoCo; apt-get install libmujoco-dev, then "
    "reconfigure with CIMPC_WITH_MUJOCO=ON)";

}  // namespace cimpc::test

#define CIMPC_REQUIRE_OPTIONAL(available, what)                                                   \
  do {                                                                                            \
    if (!(available)) {                                                                           \
      if (::cimpc::test::optional_parts_required()) {                                             \
        FAIL("required optional part missing: " << what << " (CIMPC_REQUIRE_OPTIONAL=1 is set)"); \
      }                                                                                           \
      /* one unwrapped line (WARN would wrap it), flushed before Catch's own output */            \
      std::cout << "CIMPC-TEST-SKIPPED: " << what << " [test case \""                             \
                << ::Catch::getResultCapture().getCurrentTestName() << "\"]" << std::endl;        \
      return;                                                                                     \
    }                                                                                             \
  } while (false)
