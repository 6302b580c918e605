#!/usr/bin/env bash
# Checks what `scripts/run.sh` wrote into DIR: summary.json parses and says the run lasted
# DURATION seconds without a fall, log.csv has a header and rows, the static figures exist, and
# report.html passes the browser test (ready, every plot drawn, click-to-seek).
#
#   bash scripts/check_run_outputs.sh DIR DURATION
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dir="$1" duration="$2"

/usr/bin/python3 - "$dir" "$duration" <<'PY'
import csv, json, math, sys
from pathlib import Path
d, duration = Path(sys.argv[1]), float(sys.argv[2])
s = json.loads((d / "summary.json").read_text())
assert s["scenario"] == "walk" and s["controller"] == "proposed", s
assert not s["fell"], f"the default walk fell: {s['failure']}"
assert math.isclose(s["duration_s"], duration, abs_tol=2e-3), s["duration_s"]
with open(d / "log.csv", newline="") as f:
    rows = list(csv.reader(f))
assert rows[0][0] == "t" and len(rows) > 100 * duration - 5, len(rows)
assert all(len(r) == len(rows[0]) for r in rows), "ragged log.csv"
for name in ("velocity", "gait", "torques"):
    for ext in ("png", "svg"):
        assert (d / f"{name}.{ext}").stat().st_size > 5000, f"{name}.{ext}"
print(f"check_run_outputs: {d}: summary.json, log.csv ({len(rows) - 1} rows) and the figures are fine")
PY
# the browser test needs playwright-core from this checkout's npm packages (npm ci, idempotent)
bash "$root/tools/report/build.sh"
node "$root/tools/report/test/report_browser_test.mjs" "$dir/report.html"
