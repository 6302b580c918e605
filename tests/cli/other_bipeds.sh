#!/usr/bin/env bash
# Robots other than Achilles walk through the same program with only their URDF and description
# (docs/walker.md#robots-of-other-sizes): uniformly scaled copies x0.8 and x1.3 walk the default
# scenario, the second example biped (examples/strider) strolls, and so does its six-joint-leg
# variant through the numeric leg IK, each on target: no fall and a mean |v_x error| in the hold
# window of at most 0.1 m/s; the HLIP-only controller drives Strider too.
#
#   bash tests/cli/other_bipeds.sh PATH/TO/achilles_walk
set -uo pipefail
walk="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
python=python3
[[ -x /usr/bin/python3 ]] && python=/usr/bin/python3   # Debian's, with python3-yaml

failures=0
# robot-description scenario controller max-hold-error
check() {
  local robot="$1" scenario="$2" controller="$3" max_error="$4" out="$work/$(basename "$1" .yaml)-$2-$3"
  if ! "$walk" --robot "$robot" --scenario "$scenario" --controller "$controller" --quiet --out "$out" \
      >"$out.log" 2>&1; then
    echo "FAIL: $robot $scenario/$controller exited non-zero:"; cat "$out.log"; failures=$((failures + 1)); return
  fi
  if "$python" - "$out/summary.json" "$max_error" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
ok = not s["fell"] and s["mean_abs_vx_error_hold"] <= float(sys.argv[2])
print(("ok  " if ok else "FAIL") + f": fell {s['fell']}, {s['duration_s']} s, hold error {s['mean_abs_vx_error_hold']} m/s, "
      f"distance {s['distance_m']} m")
sys.exit(0 if ok else 1)
PY
  then :; else echo "  ($robot $scenario/$controller)"; failures=$((failures + 1)); fi
}

for k in 0.8 1.3; do
  "$python" "$root/tools/robots/scale_biped.py" "$root/examples/achilles/achilles.yaml" "$k" --out "$work" >/dev/null ||
    { echo "FAIL: scale_biped.py $k"; exit 1; }
  echo "achilles x$k, walk/proposed:"
  check "$work/achilles_x$k.yaml" walk proposed 0.1
done
echo "strider, stroll/proposed:"
check "$root/examples/strider/strider.yaml" stroll proposed 0.1
echo "strider, stroll/hlip:"
check "$root/examples/strider/strider.yaml" stroll hlip 0.2
echo "strider with ankle roll (six-joint legs, numeric leg IK), stroll/proposed:"
check "$root/examples/strider/strider_roll.yaml" stroll proposed 0.1
[[ $failures == 0 ]] || { echo "other bipeds: $failures failures"; exit 1; }
echo "other bipeds: every run on target"
