#!/usr/bin/env bash
# Push recovery against the gait phase: runs the `push` scenario with the push moved across one
# gait cycle (--push-time) and prints, per start time, whether the robot recovered.
#
#   bash scripts/push_sweep.sh                         # proposed, walker.yaml, 35 pushes
#   bash scripts/push_sweep.sh --controller hlip       # extra arguments go to achilles_walk
#
# The proposed and hlip controllers walk on a clock (docs/method/hlip.md#gait-clock, lagged
# phase): a right stance starts at 7.04 s and lasts to 7.38 s, the left one to 7.74 s. The
# sweep starts pushes at 7.04 s + k * 0.02 s, k = 0..34, so "phase" is the time since that
# right-stance start; the fraction recovered is the success rate of a push at a uniformly
# random phase. Environment: WALK (binary, default build-release/...), OUT (directory,
# default push_sweep), JOBS (parallel runs, default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
WALK=${WALK:-build-release/examples/achilles/achilles_walk}
OUT=${OUT:-push_sweep}
JOBS=${JOBS:-2}
[ -x "$WALK" ] || { echo "push_sweep: $WALK not found; build it first (docs/building.md)" >&2; exit 2; }
command -v jq >/dev/null || { echo "push_sweep: needs jq (apt-get install jq)" >&2; exit 2; }
mkdir -p "$OUT"

starts=$(awk 'BEGIN { for (k = 0; k < 35; ++k) printf "%.2f\n", 7.04 + 0.02 * k }')
export WALK OUT
printf '%s\n' $starts | xargs -P "$JOBS" -I{} sh -c \
  '"$WALK" --scenario push --push-time {} --out "$OUT/t{}" --quiet "$@" >/dev/null 2>&1 || true' \
  sh "$@"

recovered=0
echo "push start [s]  phase [s]  stance at start  result"
for t in $starts; do
  phase=$(awk -v t="$t" 'BEGIN { printf "%.2f", t - 7.04 }')
  stance=$(awk -v p="$phase" 'BEGIN { print (p < 0.34 ? "right" : "left") }')
  fell=$(jq -r '.fell' "$OUT/t$t/summary.json" 2>/dev/null || echo missing)
  case "$fell" in
    false) result="recovered"; recovered=$((recovered + 1)) ;;
    true) result="fell at $(jq -r '.duration_s' "$OUT/t$t/summary.json") s" ;;
    *) result="no summary (run failed)" ;;
  esac
  printf '%-15s %-10s %-16s %s\n' "$t" "$phase" "$stance" "$result"
done
echo "recovered $recovered of 35 pushes over one gait cycle"
