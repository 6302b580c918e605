#!/usr/bin/env bash
# Sets up the machine, builds in Release and runs the main job: the Achilles walking example.
# Until that example exists, builds and runs the test of the Achilles model dynamics instead.
#
#   bash scripts/run.sh [arguments for the example]
#
# Uses build-release/ (CIMPC_BUILD_DIR overrides), so it never fights scripts/test.sh over the
# build type of build/.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build_dir="${CIMPC_BUILD_DIR:-build-release}"
jobs="${CIMPC_JOBS:-2}"

bash scripts/setup.sh
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release

has_target() {
  cmake --build "$build_dir" --target help 2>/dev/null | grep -Eq "(^|[ .:])$1(:|$| )"
}

if has_target achilles_walk; then
  cmake --build "$build_dir" -j "$jobs" --target achilles_walk
  exec "./$build_dir/examples/achilles/achilles_walk" "$@"
elif has_target cimpc_test_multibody; then
  echo "run.sh: examples/achilles not built yet; running the multibody dynamics tests instead"
  cmake --build "$build_dir" -j "$jobs" --target cimpc_test_multibody
  ctest --test-dir "$build_dir" -R multibody --output-on-failure
else
  echo "run.sh: neither the Achilles example nor the multibody tests exist yet; running all tests"
  cmake --build "$build_dir" -j "$jobs"
  ctest --test-dir "$build_dir" --output-on-failure -j "$jobs"
fi
