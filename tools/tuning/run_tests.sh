#!/usr/bin/env bash
# The unittest of tune.py, run by CTest (test `tuning`). Needs Debian's python3 with Optuna and
# PyYAML (python3-optuna brings both); without them the test is a skip (exit 77), or a failure
# when CIMPC_REQUIRE_OPTIONAL=1 (CI). An unclosed file is an error here.
here="$(dirname "${BASH_SOURCE[0]}")"
export PYTHONWARNINGS=error::ResourceWarning
exec bash "$here/../run_python_tests.sh" "$here" "optuna, yaml" optuna python3-optuna
