#!/usr/bin/env bash
# Installs what cimpc needs to build and test, from Debian's packages. Idempotent: when every
# required package is already installed, apt is not touched, so reruns take well under a second.
set -euo pipefail

# clang: the sanitizer build of scripts/test.sh (it compiles the tests in half GCC's time) and
# the libFuzzer targets of scripts/fuzz.sh; python3: the references check; pybind11-dev,
# python3-dev, python3-numpy: the Python module (bindings/python), python3-pytest and
# python3-pandas its tests (WalkResult.to_dataframe)
required=(
  build-essential clang cmake ninja-build pkg-config python3
  libeigen3-dev libtinyxml2-dev libyaml-cpp-dev nlohmann-json3-dev libsuitesparse-dev
  libmujoco-dev catch2 libbenchmark-dev libcli11-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-pandas
)
# Optional: a check -> package. Used by the run report (node, npm: its page bundle), its browser
# test (chromium), the static figures (Debian's python3 with matplotlib) and the tuning program
# (python3 with Optuna, which brings PyYAML); a failure only warns.
optional_checks=("command -v chromium" "command -v node" "command -v npm"
                 "/usr/bin/python3 -c 'import matplotlib'" "/usr/bin/python3 -c 'import optuna, yaml'")
optional_packages=(chromium nodejs npm python3-matplotlib python3-optuna)  # optuna needs python3-yaml
# An optional install is attempted once per machine, not on every run.
optional_stamp="/var/tmp/cimpc-setup-optional-tried"
# The page bundle of report.html (npm ci of tools/report, skipped when up to date; warns and
# goes on without node/npm or the npm registry).
report_bundle() { bash "$(dirname "${BASH_SOURCE[0]}")/../tools/report/build.sh"; }

if [[ "$(id -u)" -eq 0 ]]; then
  sudo_cmd=()
elif command -v sudo >/dev/null 2>&1; then
  sudo_cmd=(sudo)
else
  echo "setup.sh: not root and no sudo; install by hand: ${required[*]}" >&2
  exit 1
fi
apt_get() {
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get -y -q \
    -o Dpkg::Options::=--force-confdef -o Dpkg::Options::=--force-confold "$@" </dev/null
}

missing=()
for pkg in "${required[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

missing_optional=()
for i in "${!optional_checks[@]}"; do
  if ! eval "${optional_checks[$i]}" >/dev/null 2>&1; then
    missing_optional+=("${optional_packages[$i]}")
  fi
done
if [[ -e "$optional_stamp" && ${#missing[@]} -eq 0 ]]; then
  missing_optional=()
fi

if [[ ${#missing[@]} -eq 0 && ${#missing_optional[@]} -eq 0 ]]; then
  echo "setup.sh: all required packages are installed"
  report_bundle
  exit 0
fi

echo "setup.sh: apt-get update"
apt_get update

if [[ ${#missing[@]} -gt 0 ]]; then
  echo "setup.sh: installing ${missing[*]}"
  apt_get install --no-install-recommends "${missing[@]}"
fi

# One at a time, so a missing optional package does not stop the others.
for pkg in "${missing_optional[@]}"; do
  echo "setup.sh: installing optional $pkg"
  if ! apt_get install --no-install-recommends "$pkg"; then
    echo "setup.sh: WARNING: optional package $pkg could not be installed;" \
         "the tests that need it will be skipped" >&2
  fi
done
if [[ ${#missing_optional[@]} -gt 0 ]]; then
  "${sudo_cmd[@]}" touch "$optional_stamp" 2>/dev/null || true
fi
report_bundle
echo "setup.sh: done"
