#!/usr/bin/env bash
# The unittest of plot_run.py, run by CTest (test `plots`). Needs Debian's python3 with
# matplotlib (python3-matplotlib); without it the test is a skip (exit 77), or a failure when
# CIMPC_REQUIRE_OPTIONAL=1 (CI).
here="$(dirname "${BASH_SOURCE[0]}")"
exec bash "$here/../run_python_tests.sh" "$here" "matplotlib, numpy" matplotlib python3-matplotlib
