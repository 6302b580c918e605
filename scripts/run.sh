#!/usr/bin/env bash
# The main job: sets up the machine, builds the Achilles walking example (and nothing else) in
# Release, runs it and draws its static figures.
#
#   bash scripts/run.sh [achilles_walk arguments]      e.g. --scenario turn --out turn_out
#
# Uses build-release/ (CIMPC_BUILD_DIR overrides), so it never fights scripts/test.sh over the
# build type of build/. CIMPC_JOBS (default 2) sets the build parallelism.
set -euo pipefail

caller_dir="$PWD"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build_dir="${CIMPC_BUILD_DIR:-build-release}"
jobs="${CIMPC_JOBS:-2}"

bash scripts/setup.sh
# Only what the walker needs: no tests, no benchmarks.
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DCIMPC_BUILD_TESTS=OFF \
  -DCIMPC_BUILD_BENCHMARKS=OFF -DCIMPC_BUILD_EXAMPLES=ON
cmake --build "$build_dir" -j "$jobs" --target achilles_walk

walker="$(cd "$build_dir" && pwd)/examples/achilles/achilles_walk"
# Relative paths in the arguments (--out, --config, --robot, --urdf) are the caller's.
cd "$caller_dir"
# The output folder, as achilles_walk will see it (its default is achilles_out).
out_dir=achilles_out
args=("$@")
for ((i = 0; i < ${#args[@]}; ++i)); do
  case "${args[$i]}" in
    --out) out_dir="${args[$((i + 1))]:-$out_dir}" ;;
    --out=*) out_dir="${args[$i]#--out=}" ;;
    -h|--help) exec "$walker" --help ;;
  esac
done

"$walker" "$@"

# Static figures for papers (matplotlib); the run's outputs stand without them. Debian's
# python3 first: a pyenv or venv python3 on PATH often lacks matplotlib.
python=""
for candidate in /usr/bin/python3 python3; do
  if "$candidate" -c 'import matplotlib, numpy' >/dev/null 2>&1; then python="$candidate"; break; fi
done
if [[ -n "$python" ]]; then
  "$python" "$root/tools/plots/plot_run.py" "$out_dir" ||
    echo "run.sh: WARNING: the static figures could not be drawn; log.csv and report.html are written" >&2
else
  echo "run.sh: WARNING: python3 with matplotlib not found (apt-get install python3-matplotlib);" \
       "no static figures, log.csv and report.html are written" >&2
fi

report="$(cd "$out_dir" && pwd)/report.html"
if [[ -f "$report" ]]; then
  echo
  echo "Open the run report (3-D replay and plots, works offline):"
  echo "  xdg-open $report"
  echo "or paste into a browser: file://$report"
fi
