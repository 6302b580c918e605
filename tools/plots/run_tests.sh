#!/usr/bin/env bash
# The unittest of plot_run.py, run by CTest (test `plots`). Needs Debian's python3 with
# matplotlib (python3-matplotlib); without it the test is a skip (exit 77), or a failure when
# CIMPC_REQUIRE_OPTIONAL=1 (CI).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
python=/usr/bin/python3
if ! "$python" -c 'import matplotlib, numpy' 2>/dev/null; then
  if [[ "${CIMPC_REQUIRE_OPTIONAL:-0}" == 1 ]]; then
    echo "required optional part missing: $python with matplotlib (apt-get install python3-matplotlib)" >&2
    exit 1
  fi
  echo "CIMPC-TEST-SKIPPED: $python with matplotlib (apt-get install python3-matplotlib)"
  exit 77
fi
exec env PYTHONDONTWRITEBYTECODE=1 "$python" -m unittest discover -s . -p 'test_*.py'
