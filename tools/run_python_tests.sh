#!/usr/bin/env bash
# Runs the unittest files (test_*.py) of one tools/ folder with Debian's python3, for CTest:
#   bash tools/run_python_tests.sh DIR IMPORTS WHAT PACKAGE
# e.g. DIR=tools/plots IMPORTS="matplotlib, numpy" WHAT=matplotlib PACKAGE=python3-matplotlib.
# When `import IMPORTS` fails the test is a skip (exit 77), or a failure when
# CIMPC_REQUIRE_OPTIONAL=1 (CI).
set -euo pipefail
dir="$1" imports="$2" what="$3" package="$4"
cd "$dir"
python=/usr/bin/python3
if ! "$python" -c "import $imports" 2>/dev/null; then
  if [[ "${CIMPC_REQUIRE_OPTIONAL:-0}" == 1 ]]; then
    echo "required optional part missing: $python with $what (apt-get install $package)" >&2
    exit 1
  fi
  echo "CIMPC-TEST-SKIPPED: $python with $what (apt-get install $package)"
  exit 77
fi
exec env PYTHONDONTWRITEBYTECODE=1 "$python" -m unittest discover -s . -p 'test_*.py'
