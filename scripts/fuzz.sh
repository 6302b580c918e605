#!/usr/bin/env bash
# Builds the libFuzzer targets (Clang, ASan + UBSan, build-fuzz/) and fuzzes each for SECONDS,
# starting from its seed corpus: the examples the reader is meant for plus
# tests/fuzz/corpus/<target>/ (where every finding goes as a regression input).
#
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]      TARGET: urdf yaml walker trajopt environment biped
#   bash scripts/fuzz.sh --runs N [TARGET...]       N executions per target instead (a campaign)
#
# Exits non-zero on a crash, a hang (-timeout, 10 s), a leak or a sanitizer report; libFuzzer
# then leaves the input as build-fuzz/findings/<target>/crash-* (or timeout-*, leak-*).
# Runs of every target give a line "fuzz: TARGET: N executions in S s, ...". CI runs 10 s each.
# CIMPC_FUZZ_MAX_LEN (default 65536) bounds an input's size in bytes: a YAML parse under ASan
# costs about 2 ms at 6 kB, so a long campaign of a YAML target runs with a smaller bound.
# CIMPC_FUZZ_TIMEOUT (default 10) is libFuzzer's -timeout in wall-clock seconds per input: a
# campaign at nice 19 beside builds can be starved that long by an input that takes 6 ms.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs=0
if [[ "${1:-}" == "--runs" ]]; then
  runs="${2:?fuzz.sh: --runs needs a count}"
  [[ "$runs" =~ ^[0-9]+$ && "$runs" -gt 0 ]] || { echo "fuzz.sh: --runs: '$runs' is not a positive integer" >&2; exit 2; }
  seconds=0
  shift 2
else
  seconds="${1:-60}"
  shift || true
fi
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(urdf yaml walker trajopt environment biped)
build="${CIMPC_FUZZ_BUILD_DIR:-$root/build-fuzz}"
# Debian's clang ships libFuzzer and the sanitizer runtimes
if ! command -v clang++ >/dev/null; then
  sudo_cmd=()
  [[ "$(id -u)" -ne 0 ]] && sudo_cmd=(sudo)
  echo "fuzz.sh: installing clang"
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get -y -q update </dev/null >/dev/null
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get -y -q install --no-install-recommends clang </dev/null >/dev/null
fi
CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCIMPC_BUILD_FUZZERS=ON \
  -DCIMPC_BUILD_TESTS=OFF -DCIMPC_BUILD_BENCHMARKS=OFF -DCIMPC_BUILD_EXAMPLES=OFF -DCIMPC_WITH_MUJOCO=OFF \
  -DCIMPC_WITH_SUITESPARSE=OFF -DCIMPC_BUILD_PYTHON=OFF >/dev/null
cmake --build "$build" -j "${CIMPC_JOBS:-2}" --target "${targets[@]/#/cimpc_fuzz_}"

seeds() {  # the examples each reader is meant for
  case "$1" in
    urdf) echo "$root"/examples/achilles/achilles.urdf "$root"/examples/trajopt/*.urdf ;;
    yaml) echo "$root"/examples/achilles/*.yaml ;;
    walker) echo "$root"/examples/achilles/walker.yaml "$root"/examples/achilles/paper.yaml "$root"/examples/achilles/long_horizon.yaml ;;
    biped) echo "$root"/examples/achilles/achilles.yaml ;;
    trajopt) echo "$root"/examples/trajopt/*.yaml ;;
    environment) ;;
  esac
}
dict() { case "$1" in urdf) echo "$root/tests/fuzz/urdf.dict" ;; *) echo "$root/tests/fuzz/yaml.dict" ;; esac; }

status=0
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t" findings="$build/findings/$t"
  mkdir -p "$corpus" "$findings"
  # shellcheck disable=SC2046
  cp $(seeds "$t") "$root/tests/fuzz/corpus/$t/"* "$corpus/" 2>/dev/null || true
  log="$build/fuzz_$t.log"
  # -rss_limit_mb: the readers' limits keep memory small; 2 GB means a limit is missing
  start=$SECONDS
  if "$build/tests/fuzz/cimpc_fuzz_$t" -max_total_time="$seconds" -runs="$((runs > 0 ? runs : -1))" -timeout="${CIMPC_FUZZ_TIMEOUT:-10}" -rss_limit_mb=2048 \
      -max_len="${CIMPC_FUZZ_MAX_LEN:-65536}" -dict="$(dict "$t")" -artifact_prefix="$findings/" -print_final_stats=1 \
      "$corpus" >"$log" 2>&1; then
    execs=$(grep -m1 -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 || true)
    echo "fuzz: $t: $execs executions in $((SECONDS - start)) s, $cov, corpus $(ls "$corpus" | wc -l) inputs, no finding"
  else
    echo "fuzz: $t: FINDING (see $log and $findings/)" >&2
    tail -30 "$log" >&2
    status=1
  fi
done
exit $status
