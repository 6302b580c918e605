#!/usr/bin/env bash
# Sets up the machine, builds everything with assertions on and runs every CTest test.
#
#   bash scripts/test.sh                    # build/ : RelWithDebInfo (-O2, asserts on)
#   CIMPC_SANITIZE=1 bash scripts/test.sh   # build-asan/ : clang, -O1, ASan + UBSan, no packaging
#
# Environment: CIMPC_WERROR=ON turns warnings into errors (CI), CIMPC_REQUIRE_OPTIONAL=1 makes
# every optional part required (MuJoCo at configure time; Chromium, node, matplotlib in the
# tests: a missing one fails instead of showing as a skip; CI sets it), CIMPC_JOBS (default 2)
# sets the build and test parallelism, CIMPC_BUILD_DIR overrides the build folder.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

jobs="${CIMPC_JOBS:-2}"
werror="${CIMPC_WERROR:-OFF}"
case "${werror,,}" in 1|on|yes|true) werror=ON ;; *) werror=OFF ;; esac
sanitize="${CIMPC_SANITIZE:-0}"
case "${sanitize,,}" in 1|on|yes|true) sanitize=1 ;; *) sanitize=0 ;; esac
require_mujoco=OFF
[[ "${CIMPC_REQUIRE_OPTIONAL:-0}" == 1 ]] && require_mujoco=ON

bash scripts/setup.sh

if [[ "$sanitize" == 1 ]]; then
  build_dir="${CIMPC_BUILD_DIR:-build-asan}"
  config_args=(
    # clang compiles the template-heavy tests in about half GCC's time under the sanitizers
    # (cimpc_test_contact: 83 s against 181 s), and a second compiler finds what one does not
    -DCMAKE_CXX_COMPILER="${CIMPC_SANITIZE_CXX:-clang++}"
    -DCMAKE_BUILD_TYPE=Debug
    # -g1: line tables are enough for sanitizer reports and cost far less than -g here.
    "-DCMAKE_CXX_FLAGS_DEBUG=-g1 -O1"
    -DCIMPC_SANITIZE=ON
    -DCIMPC_TEST_PACKAGING=OFF
    # Benchmarks and examples are built and run by the main job; under the sanitizers they
    # would only cost build time (the CI budget is 45 minutes on 2 cores).
    -DCIMPC_BUILD_BENCHMARKS=OFF
    -DCIMPC_BUILD_EXAMPLES=OFF
    # a Python extension under ASan needs the runtime preloaded into the interpreter; the main
    # job tests the module
    -DCIMPC_BUILD_PYTHON=OFF
  )
  # plots tests only Python (tools/plots), which the main job runs: nothing to sanitize
  ctest_args=(-E '^plots$')
  export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:strict_string_checks=1}"
  export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
else
  build_dir="${CIMPC_BUILD_DIR:-build}"
  ctest_args=()
  config_args=(
    -DCMAKE_BUILD_TYPE=RelWithDebInfo
    # CMake's RelWithDebInfo adds -DNDEBUG; drop it so CIMPC_ASSERT and Eigen's asserts run.
    # -g1 keeps line tables for backtraces at a fraction of the cost of full debug info.
    "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O2 -g1"
    -DCIMPC_SANITIZE=OFF
    -DCIMPC_TEST_PACKAGING=ON
    -DCIMPC_BUILD_EXAMPLES=ON
    # the Python module, for Debian's interpreter (where setup.sh installs NumPy and pytest)
    -DCIMPC_BUILD_PYTHON=ON
    -DPython_EXECUTABLE=/usr/bin/python3
  )
fi

start=$SECONDS
echo "test.sh: configure $build_dir (CIMPC_WERROR=$werror, sanitize=$sanitize)"
cmake -S . -B "$build_dir" -DCIMPC_WERROR="$werror" -DCIMPC_BUILD_TESTS=ON \
  -DCIMPC_REQUIRE_MUJOCO="$require_mujoco" "${config_args[@]}"

echo "test.sh: build $build_dir with $jobs jobs"
cmake --build "$build_dir" -j "$jobs"
built=$SECONDS

echo "test.sh: ctest $build_dir"
ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" "${ctest_args[@]}"
echo "test.sh: build $((built - start)) s, tests $((SECONDS - built)) s"
