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

# the tuning seed set draws other pushes than the report set, under its own settings hash
"$program" --quiet --experiment random_push --trials 2 --controllers proposed --seed-set tuning \
  --simulator "$simulator" --out "$out/tuning_set" >/dev/null
/usr/bin/python3 - "$out" <<'PY'
import json, sys
from pathlib import Path
out = Path(sys.argv[1])
report = {(r["row"], r["trial"]): r for r in map(json.loads, (out / "random_push/trials.jsonl").read_text().splitlines())}
tuning = [json.loads(l) for l in (out / "tuning_set/random_push/trials.jsonl").read_text().splitlines()]
assert len(tuning) == 4
for t in tuning:
    r = report[(t["row"], t["trial"])]
    assert t["seed"] != r["seed"] and t["draws"] != r["draws"] and t["settings"] != r["settings"], t
print("check_experiments: --seed-set tuning draws independently of the report set")
PY
