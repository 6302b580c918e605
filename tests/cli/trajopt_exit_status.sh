#!/usr/bin/env bash
# cimpc-trajopt's exit codes (docs/trajopt.md): 0 a solve that converged or used its budget,
# 1 bad input, 2 no sufficient decrease, 3 a numerical failure named on stderr. On 2 and 3 the
# best iterate is still written, with the status in stats.json.
#
#   bash tests/cli/trajopt_exit_status.sh PATH/TO/cimpc-trajopt
set -uo pipefail
trajopt="$1"
examples="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../examples/trajopt" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cp "$examples"/pendulum.urdf "$work/"
# a weight of 1e308 makes the initial cost overflow: non_finite
sed 's/^  Qf_q: .*/  Qf_q: 1.0e308/' "$examples/pendulum.yaml" > "$work/overflow.yaml"
# an Armijo constant of 0.999 with one trial step: no sufficient decrease
sed 's/^solver:/solver:\n  method: linesearch\n  max_linesearch_iterations: 1\n  armijo_c: 0.999/' \
  "$examples/pendulum.yaml" > "$work/no_decrease.yaml"
printf 'urdf: pendulum.urdf\nproblem: {N: 0}\n' > "$work/bad.yaml"
grep -q 'Qf_q: 1.0e308' "$work/overflow.yaml" && grep -q 'armijo_c: 0.999' "$work/no_decrease.yaml" ||
  { echo "FAIL: the test's problem files were not made"; exit 1; }

# file | exit code | stderr (grep -F; empty: nothing) | exit_status in stats.json (empty: no file)
cases=(
  "$examples/pendulum.yaml|0||max_iterations"
  "$work/no_decrease.yaml|2|solver stopped: Armijo line search found no sufficient decrease|linesearch_failed"
  "$work/overflow.yaml|3|numerical failure (non_finite) after 0 iterations: the cost of the initial guess is not finite|non_finite"
  "$work/bad.yaml|1|bad.yaml|"
)
failures=0
for entry in "${cases[@]}"; do
  IFS='|' read -r file code expected status <<<"$entry"
  out="$work/out_$(basename "$file" .yaml)"
  stderr=$(timeout 120 "$trajopt" "$file" --quiet --out "$out" 2>&1 >/dev/null)
  rc=$?
  problem=""
  [[ $rc == "$code" ]] || problem="exit $rc, expected $code"
  if [[ -n "$expected" ]]; then
    grep -qF -- "$expected" <<<"$stderr" || problem="${problem:+$problem; }stderr '$stderr' lacks '$expected'"
  elif [[ -n "$stderr" ]]; then
    problem="${problem:+$problem; }unexpected stderr '$stderr'"
  fi
  if [[ -n "$status" ]]; then
    grep -qF "\"exit_status\": \"$status\"" "$out/stats.json" 2>/dev/null ||
      problem="${problem:+$problem; }stats.json lacks exit_status $status"
    [[ -s "$out/q.csv" ]] || problem="${problem:+$problem; }no q.csv (the best iterate)"
  elif [[ -e "$out" && -n "$(ls -A "$out")" ]]; then
    problem="${problem:+$problem; }bad input wrote $(ls "$out")"
  fi
  if [[ -n "$problem" ]]; then
    echo "FAIL $(basename "$file"): $problem"
    failures=$((failures + 1))
  else
    echo "ok   $(basename "$file"): exit $rc"
  fi
done
echo "$failures of ${#cases[@]} cases failed"
[[ $failures == 0 ]]
