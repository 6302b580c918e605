#!/usr/bin/env bash
# Bad input to achilles_walk: each case must exit 1 with a message naming the problem, write
# none of the run's outputs, and leave no output of an earlier run behind (docs/reliability.md).
#
#   bash tests/cli/achilles_walk_bad_inputs.sh PATH/TO/achilles_walk
set -uo pipefail
walker="$1"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
printf 'walker:\n  fall_height: -1e9\n' > "$work/fall.yaml"
printf 'hlip:\n  ux_max: -1\n' > "$work/ux.yaml"
printf 'hlip:\n  z_apex: -0.1\n' > "$work/apex.yaml"
printf 'hlip:\n  blend_rho1: -1e300\n' > "$work/rho.yaml"
printf 'mpc:\n  iterations: 1000000\n' > "$work/iterations.yaml"
printf 'mpc:\n  num_steps: 100000\n' > "$work/steps.yaml"
printf 'mpc:\n  solver:\n    max_iterations: 4\n' > "$work/max_iterations.yaml"
printf 'simulator:\n  time_step: 1\n' > "$work/dt.yaml"
printf 'simulator:\n  engine: drake\n' > "$work/engine.yaml"
mkdir -p "$work/a_directory"
# a robot that does not match its description (docs/walker.md#robot-description)
achilles="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../examples/achilles" && pwd)"
sed 's/type="revolute"/type="prismatic"/; /left_elbow_pitch_joint" type=/!{s/type="prismatic"/type="revolute"/}' \
  "$achilles/achilles.urdf" > "$work/prismatic.urdf"
sed -e "s|^urdf: .*|urdf: $achilles/achilles.urdf|" \
  -e 's/\[left_hip_yaw_joint, left_hip_roll_joint,/[left_hip_roll_joint, left_hip_yaw_joint,/' \
  "$achilles/achilles.yaml" > "$work/reordered.yaml"
# a standing configuration under the floor
sed -e "s|^urdf: .*|urdf: $achilles/achilles.urdf|" -e 's/base_position: \[0.0, 0.0, 0.9501\]/base_position: [0.0, 0.0, -0.5]/' \
  "$achilles/achilles.yaml" > "$work/under_floor.yaml"
grep -q 'left_elbow_pitch_joint" type="prismatic"' "$work/prismatic.urdf" &&
  [[ $(grep -c 'type="prismatic"' "$work/prismatic.urdf") == 1 ]] &&
  grep -q '\[left_hip_roll_joint, left_hip_yaw_joint,' "$work/reordered.yaml" &&
  grep -q 'base_position: \[0.0, 0.0, -0.5\]' "$work/under_floor.yaml" ||
  { echo "FAIL: the test's robot files were not made"; exit 1; }

# args | expected message (grep -F)
cases=(
  "--duration -1|--duration must be in (0, 3600] s, got -1"
  "--duration 0|--duration must be in (0, 3600] s, got 0"
  "--duration nan|--duration must be in (0, 3600] s, got nan"
  "--duration inf|--duration must be in (0, 3600] s, got inf"
  "--duration 1e9|--duration must be in (0, 3600] s, got 1e+09"
  "--duration 1e-9|is 0 steps; a run needs 1 to"
  "--push-time -1|--push-time must be a finite time >= 0 s, got -1"
  "--simulator drake|unknown simulator 'drake' (expected builtin or mujoco)"
  "--config $work/a_directory|a_directory: is a directory, not a YAML file"
  "--config $work/missing.yaml|missing.yaml: cannot open YAML file: no such file"
  "--urdf $work/a_directory|a_directory: is a directory, not a URDF file"
  "--robot $work/a_directory|a_directory: is a directory, not a YAML file"
  "--urdf $work/prismatic.urdf|left arm: joint 'left_elbow_pitch_joint' is prismatic, expected revolute"
  "--robot $work/reordered.yaml|left leg: hip yaw joint 'left_hip_roll_joint' turns about (1.000000, 0.000000, 0.000000)"
  "--config $work/fall.yaml|'walker.fall_height' must be in [0, 10], got -1e+09"
  "--config $work/ux.yaml|'hlip.ux_max' must be in (0, 5], got -1"
  "--config $work/apex.yaml|'hlip.z_apex' must be in [0, 0.5], got -0.1"
  "--config $work/rho.yaml|'hlip.blend_rho1' must be in (0, 1000], got -1e+300"
  "--config $work/iterations.yaml|'mpc.iterations' must be in [1, 50], got 1000000"
  "--config $work/steps.yaml|'mpc.num_steps' must be in [1, 200], got 100000"
  "--config $work/max_iterations.yaml|'mpc.solver.max_iterations' is set by mpc.iterations"
  "--config $work/dt.yaml|'simulator.time_step' must be in (0, 0.01], got 1"
  "--config $work/engine.yaml|'simulator.engine' unknown simulator 'drake'"
  "--robot $work/under_floor.yaml|the run stopped in its first step: simulator: sphere"
)
failures=0
for entry in "${cases[@]}"; do
  args=${entry%%|*}
  expected=${entry#*|}
  out="$work/out"
  mkdir -p "$out"
  echo stale > "$out/summary.json"  # an earlier run's output: a failed run leaves it as it was
  # shellcheck disable=SC2086
  stderr=$(timeout 60 "$walker" $args --quiet --out "$out" 2>&1 >/dev/null)
  status=$?
  problem=""
  [[ $status == 1 ]] || problem="exit $status, expected 1"
  grep -qF -- "$expected" <<<"$stderr" || problem="${problem:+$problem; }message '$stderr' lacks '$expected'"
  if [[ -e "$out/log.csv" || -e "$out/report.html" || "$(cat "$out/summary.json")" != stale ]]; then
    problem="${problem:+$problem; }the output folder changed"
  fi
  rm -rf "$out"
  if [[ -n "$problem" ]]; then
    echo "FAIL: achilles_walk $args: $problem"
    failures=$((failures + 1))
  else
    echo "ok: achilles_walk $args"
  fi
done
# a write that fails midway (a full disk, here a file-size limit): exit 1 naming the file, none of
# the run's files left, the earlier run's removed (the folder never mixes two runs)
out="$work/out"
mkdir -p "$out"
echo stale > "$out/summary.json"
stderr=$( (trap '' XFSZ; ulimit -f 100; "$walker" --scenario stand --duration 2 --quiet --out "$out") 2>&1 >/dev/null)
status=$?
if [[ $status == 1 && "$stderr" == *"cannot write '$out/log.csv'"* && -z "$(ls -A "$out")" ]]; then
  echo "ok: achilles_walk with a failing write"
else
  echo "FAIL: achilles_walk with a failing write: exit $status, '$stderr', left: $(ls -A "$out")"
  failures=$((failures + 1))
fi
cases+=("failing write")
echo "achilles_walk bad inputs: $((${#cases[@]} - failures)) of ${#cases[@]} as expected"
[[ $failures == 0 ]]
