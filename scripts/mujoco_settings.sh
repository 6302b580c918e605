#!/usr/bin/env bash
# The evidence behind the MuJoCo contact and actuation defaults (docs/simulator.md#mujoco):
# each setting below as a --config overlay, the stand and walk scenarios with every controller
# and the walking push on seeds 0-9 with the proposed controller, one line per run.
#
#   bash scripts/mujoco_settings.sh [WALKER] [OUT]
#
# WALKER defaults to build-release/examples/achilles/achilles_walk (bash scripts/run.sh builds
# it); OUT (default mujoco_settings_out/) gets one folder per run and results.tsv.
set -euo pipefail
walker=${1:-build-release/examples/achilles/achilles_walk}
out=${2:-mujoco_settings_out}
[[ -x "$walker" ]] || { echo "mujoco_settings.sh: no walker at $walker" >&2; exit 1; }
mkdir -p "$out"

# name | overlay (simulator.mujoco keys)
settings=(
  "default_soft|{substeps: 1, contact_time_constant: 0.02}"
  "tc5ms|{substeps: 1, contact_time_constant: 0.005}"
  "tc2ms|{substeps: 1, contact_time_constant: 0.002}"
  "tc2ms_sub2|{substeps: 2, contact_time_constant: 0.002}"
  "tc1ms_sub2|{substeps: 2, contact_time_constant: 0.001}"
  "tc2ms_sub2_limits|{substeps: 2, contact_time_constant: 0.002, joint_limits: true}"
)

results="$out/results.tsv"
printf 'setting\tscenario\tcontroller\tseed\tfell\tdistance_m\tmean_abs_vx_error_hold\theel_first\tforward_touchdowns\treal_time_factor\n' > "$results"
run() {  # setting overlay scenario controller seed
  local name=$1 overlay=$2 scenario=$3 controller=$4 seed=$5
  local dir="$out/$name/$scenario-$controller-$seed"
  mkdir -p "$dir"
  printf 'simulator:\n  engine: mujoco\n  mujoco: %s\n' "$overlay" > "$dir/overlay.yaml"
  "$walker" --scenario "$scenario" --controller "$controller" --seed "$seed" --quiet \
    --config examples/achilles/walker.yaml --config "$dir/overlay.yaml" --out "$dir" > "$dir/stdout.txt" 2>&1 || true
  /usr/bin/python3 - "$dir/summary.json" "$name" "$scenario" "$controller" "$seed" >> "$results" <<'EOF'
import json, sys
path, name, scenario, controller, seed = sys.argv[1:]
try:
    s = json.load(open(path))
except OSError:
    print(f"{name}\t{scenario}\t{controller}\t{seed}\terror\t\t\t\t\t"); sys.exit()
print("\t".join(str(x) for x in [name, scenario, controller, seed, s["fell"], s["distance_m"],
      s["mean_abs_vx_error_hold"], s["heel_first_fraction"], s["forward_touchdowns"], s["real_time_factor"]]))
EOF
  tail -1 "$results"
}

for entry in "${settings[@]}"; do
  name=${entry%%|*}
  overlay=${entry#*|}
  run "$name" "$overlay" stand proposed 0
  for controller in proposed mpc hlip; do run "$name" "$overlay" walk "$controller" 0; done
  for seed in 0 1 2 3 4 5 6 7 8 9; do run "$name" "$overlay" push proposed "$seed"; done
done
echo "wrote $results"
