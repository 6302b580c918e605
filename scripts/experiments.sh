#!/usr/bin/env bash
# Regenerates every table and figure of docs/experiments.md: sets up, builds cimpc-experiments
# (Release, build-release/), runs every experiment at its default size and draws the figures.
#
#   bash scripts/experiments.sh [cimpc-experiments arguments]
#       e.g. --quick, --experiment random_push --trials 50, --resume, --config my.yaml
#
# Output: experiments_out/ (--out overrides). Interrupted? Run it again with --resume.
set -euo pipefail
caller_dir="$PWD"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
build_dir="${CIMPC_BUILD_DIR:-build-release}"

bash scripts/setup.sh
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Release -DCIMPC_BUILD_TESTS=OFF \
  -DCIMPC_BUILD_BENCHMARKS=OFF -DCIMPC_BUILD_EXAMPLES=ON >/dev/null
cmake --build "$build_dir" -j "${CIMPC_JOBS:-2}" --target cimpc-experiments
program="$(cd "$build_dir" && pwd)/examples/experiments/cimpc-experiments"

cd "$caller_dir"
out_dir="" jobs_given=0
args=("$@")
for ((i = 0; i < ${#args[@]}; ++i)); do
  case "${args[$i]}" in
    --out) out_dir="${args[$((i + 1))]:-}" ;;
    --out=*) out_dir="${args[$i]#--out=}" ;;
    --jobs|--jobs=*|-j) jobs_given=1 ;;
    -h|--help) exec "$program" --help ;;
  esac
done
# defaults for what the arguments do not set (the program takes each option once)
defaults=()
[[ "$jobs_given" == 1 ]] || defaults+=(--jobs "${CIMPC_JOBS:-2}")
if [[ -z "$out_dir" ]]; then
  out_dir=experiments_out
  defaults+=(--out "$out_dir")
fi
"$program" "${defaults[@]}" "$@"
/usr/bin/python3 "$root/tools/plots/plot_experiments.py" "$out_dir"
echo "tables: $out_dir/<experiment>/table.md, figures: $out_dir/<experiment>/*.png"
