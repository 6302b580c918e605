#!/usr/bin/env bash
# Builds the benchmarks for this machine (Release, -march=native) and runs one of them pinned
# to one core, writing Google Benchmark JSON next to the console table.
#
#   bash scripts/bench.sh idto                 # cimpc_bench_idto -> bench-idto.json
#   bash scripts/bench.sh dynamics --benchmark_filter=Rnea
#   bash scripts/bench.sh python               # Python call overhead -> bench-python.json
#   CIMPC_NATIVE=OFF bash scripts/bench.sh idto   # portable x86-64 build (build-bench-portable/)
#
# Extra arguments go to the benchmark. Run it on a quiet machine: the numbers in
# docs/benchmarks.md were taken with nothing else running.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
if [[ $# -lt 1 ]]; then
  echo "usage: bash scripts/bench.sh <module> [benchmark flags]; modules:" \
    "$(ls benchmarks/*_bench.cpp benchmarks/*_bench.py | sed -E 's#benchmarks/(.*)_bench\.(cpp|py)#\1#' | tr '\n' ' ')" >&2
  exit 2
fi
module="$1"
shift
if [[ ! -f "benchmarks/${module}_bench.cpp" && ! -f "benchmarks/${module}_bench.py" ]]; then
  echo "bench.sh: no benchmarks/${module}_bench.cpp or .py" >&2
  exit 2
fi
native="${CIMPC_NATIVE:-ON}"
case "${native,,}" in 1|on|yes|true) native=ON; default_dir=build-bench ;;
  *) native=OFF; default_dir=build-bench-portable ;; esac
build_dir="${CIMPC_BUILD_DIR:-$default_dir}"

bash scripts/setup.sh
python=OFF
[[ -f "benchmarks/${module}_bench.py" ]] && python=ON
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DCIMPC_NATIVE="$native" \
  -DCIMPC_BUILD_BENCHMARKS=ON -DCIMPC_BUILD_TESTS=OFF -DCIMPC_BUILD_EXAMPLES=OFF \
  -DCIMPC_TEST_PACKAGING=OFF -DCIMPC_BUILD_PYTHON="$python" -DPython_EXECUTABLE=/usr/bin/python3
if [[ "$python" == ON ]]; then
  # the module and the C++ benchmark from one build: same compiler, flags and rnea
  cmake --build "$build_dir" -j "${CIMPC_JOBS:-2}" --target cimpc_python cimpc_bench_dynamics
  PYTHONPATH="$build_dir/python" exec taskset -c 0 /usr/bin/python3 "benchmarks/${module}_bench.py" \
    --cpp-benchmark "./$build_dir/benchmarks/cimpc_bench_dynamics" --out "bench-${module}.json" "$@"
fi
cmake --build "$build_dir" -j "${CIMPC_JOBS:-2}" --target "cimpc_bench_${module}"
exec taskset -c 0 "./$build_dir/benchmarks/cimpc_bench_${module}" \
  --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="bench-${module}.json" --benchmark_out_format=json "$@"
