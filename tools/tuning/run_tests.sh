#!/usr/bin/env bash
# The unittest of tune.py, run by CTest (test `tuning`). Needs Debian's python3 with Optuna and
# PyYAML (python3-optuna, python3-yaml); without them the test is a skip (exit 77), or a failure
# when CIMPC_REQUIRE_OPTIONAL=1 (CI).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
python=/usr/bin/python3
if ! "$python" -c 'import optuna, yaml' 2>/dev/null; then
  if [[ "${CIMPC_REQUIRE_OPTIONAL:-0}" == 1 ]]; then
    echo "required optional part missing: $python with optuna (apt-get install python3-optuna)" >&2
    exit 1
  fi
  echo "CIMPC-TEST-SKIPPED: $python with optuna (apt-get install python3-optuna)"
  exit 77
fi
exec env PYTHONDONTWRITEBYTECODE=1 "$python" -W error::ResourceWarning -m unittest discover -s . -p 'test_*.py'
