#!/usr/bin/env bash
# The layers of include/cimpc (docs/building.md#layers): each layer includes only the layers
# listed for it (and itself). Reads every #include "cimpc/<layer>/..." of every header.
#
#   bash tests/layers/check_layers.sh [INCLUDE_DIR]     default: the repository's include/cimpc
#   bash tests/layers/check_layers.sh --self-test       the check finds a planted violation
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"

declare -A allowed=(
  [core]=""
  [spatial]="core"
  [multibody]="core spatial"
  [algorithm]="core spatial multibody"
  [contact]="core spatial multibody algorithm"
  [hlip]="core spatial"
  [idto]="core spatial multibody algorithm contact"
  [sim]="core spatial multibody algorithm contact"
  [io]="core spatial multibody algorithm contact idto"
  [control]="core spatial multibody algorithm contact hlip idto sim io"
  [experiment]="core io"
)

check() {  # DIR: prints each violation, returns 1 when there is one
  local dir="$1" status=0 layer header used
  for layer_dir in "$dir"/*/; do
    layer="$(basename "$layer_dir")"
    if [[ -z "${allowed[$layer]+set}" ]]; then
      echo "layers: $layer/ is not a known layer (add it to tests/layers/check_layers.sh and docs/building.md)"
      status=1
      continue
    fi
    for header in "$layer_dir"*.hpp "$layer_dir"*.hxx; do
      [[ -e "$header" ]] || continue
      while read -r used; do
        [[ "$used" == "$layer" ]] && continue
        if [[ " ${allowed[$layer]} " != *" $used "* ]]; then
          echo "layers: ${header#"$dir"/} includes cimpc/$used/ (layer $layer may include: ${allowed[$layer]:-nothing})"
          status=1
        fi
      done < <(sed -n 's|^[[:space:]]*#[[:space:]]*include[[:space:]]*"cimpc/\([a-z_]*\)/.*|\1|p' "$header" | sort -u)
    done
  done
  return $status
}

# The library knows no robot: the example biped lives in examples/ (docs/walker.md#robot-description).
check_names() {  # DIR: prints the headers that name the example robot, returns 1 when there is one
  local named
  if named="$(grep -rli 'achilles' "$1")"; then
    echo "layers: these headers name the example robot (its facts belong in its description):"
    echo "$named"
    return 1
  fi
}

if [[ "${1:-}" == "--self-test" ]]; then
  tmp="$(mktemp -d)"
  trap 'rm -rf "$tmp"' EXIT
  mkdir -p "$tmp/sim" "$tmp/idto" "$tmp/io"
  printf '#include "cimpc/core/types.hpp"\n#include "cimpc/contact/environment.hpp"\n' > "$tmp/sim/ok.hpp"
  check "$tmp" >/dev/null || { echo "layers: self-test: a valid tree was rejected"; exit 1; }
  for planted in 'sim/bad.hpp:#include "cimpc/idto/trajectory_optimizer.hpp"' \
                 'idto/bad.hpp:  #  include "cimpc/hlip/hlip.hpp"' \
                 'io/bad.hpp:#include "cimpc/control/closed_loop.hpp"'; do
    printf '%s\n' "${planted#*:}" > "$tmp/${planted%%:*}"
    if check "$tmp" >/dev/null; then echo "layers: self-test: missed ${planted%%:*}"; exit 1; fi
    rm "$tmp/${planted%%:*}"
  done
  check_names "$tmp" >/dev/null || { echo "layers: self-test: a valid tree was named"; exit 1; }
  printf '// the Achilles leg\n' > "$tmp/sim/robot.hpp"
  if check_names "$tmp" >/dev/null; then echo "layers: self-test: missed a header naming the robot"; exit 1; fi
  echo "layers: self-test passed (3 planted violations and a robot's name found)"
  exit 0
fi

dir="${1:-$here/../../include/cimpc}"
status=0
check "$dir" || status=1
check_names "$dir" || status=1
[[ $status == 0 ]] || exit 1
echo "layers: $(find "$dir" -mindepth 2 -name '*.h??' | wc -l) headers in $(find "$dir" -mindepth 1 -type d | wc -l) layers follow the rules; none names a robot"
