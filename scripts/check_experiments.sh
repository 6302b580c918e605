#!/usr/bin/env bash
# Runs every experiment at --quick size and checks that every output is there and parses:
# per experiment trials.jsonl (one record per trial), summary.json (a cell per row and
# controller, rates inside their intervals, the simulator recorded), table.md, table.csv and the
# figures.
#
#   bash scripts/check_experiments.sh PATH/TO/cimpc-experiments OUTDIR [builtin|mujoco]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
program="$1" out="$2" simulator="${3:-builtin}"
rm -rf "$out"
start=$SECONDS
"$program" --quick --jobs 2 --quiet --simulator "$simulator" --out "$out"
echo "check_experiments: --quick run ($simulator) in $((SECONDS - start)) s"
/usr/bin/python3 "$root/tools/plots/plot_experiments.py" "$out" >/dev/null
/usr/bin/python3 - "$out" "$simulator" <<'PY'
import csv, json, sys
from pathlib import Path
out = Path(sys.argv[1])
simulator = sys.argv[2]
figures = {"velocity_tracking": ["velocity_tracking"], "random_push": ["random_push", "random_push_bins"],
           "push_schedule": ["contact_schedule"], "push_phase_sweep": ["push_phase_sweep"],
           "uncertainty": ["uncertainty"], "scenarios": ["scenarios"]}
for name, figs in figures.items():
    d = out / name
    records = [json.loads(l) for l in (d / "trials.jsonl").read_text().splitlines() if l]
    s = json.loads((d / "summary.json").read_text())
    assert s["experiment"] == name and s["trials"] == len(records) > 0, name
    assert s["simulator"] == simulator and f"Simulator: {simulator}." in (d / "table.md").read_text(), name
    assert len(s["cells"]) == len({(r["row"], r["controller"]) for r in records}), name
    for c in s["cells"]:
        lo, hi = c["ci95"]
        assert 0 <= lo <= c["rate"] <= hi <= 1 and c["trials"] > 0, c
    rows = list(csv.DictReader(open(d / "table.csv")))
    assert len(rows) == len(s["cells"]), name
    assert (d / "table.md").read_text().startswith("# " + name), name
    for f in figs:
        for ext in ("png", "svg"):
            assert (d / f"{f}.{ext}").stat().st_size > 5000, f"{name}/{f}.{ext}"
    print(f"check_experiments: {name} ({simulator}): {len(records)} trials, {len(s['cells'])} cells, tables and figures fine")
PY
