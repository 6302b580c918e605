"""Tests of plot_experiments.py on a synthetic cimpc-experiments output (stdlib unittest only).

    /usr/bin/python3 -m unittest discover -s tools/plots -p 'test_*.py' -v
"""

import json
import math
import os
import random
import shutil
import stat
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

sys.dont_write_bytecode = True  # keep tools/plots free of __pycache__ from this import
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_experiments  # noqa: E402  (for the unit tests of the labels)

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "plot_experiments.py")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
CONTROLLERS = ("proposed", "mpc", "hlip")
# experiment -> figure stems written into its folder
FIGURES = {
    "velocity_tracking": ("velocity_tracking",),
    "random_push": ("random_push", "random_push_bins"),
    "push_schedule": ("contact_schedule",),
    "push_phase_sweep": ("push_phase_sweep",),
    "uncertainty": ("uncertainty",),
    "scenarios": ("scenarios",),
}
SPHERES = ("left_foot_heel", "left_foot_toe", "left_hand", "right_foot_heel", "right_foot_toe",
           "right_hand")
SETTINGS_HASH = "0123456789abcdef"
UNCERTAINTY_ROWS = (("sx=0 sm=0 terrain=yes", 1, 7), ("sx=0 sm=0.2 terrain=no", 10, 9),
                    ("sx=0.05 sm=0 terrain=no", 0, 8), ("sx=0.05 sm=0.2 terrain=no", 0, 3),
                    ("sx=0.05 sm=0.2 terrain=yes", 0, 1), ("sx=0.01 sm=0.1 terrain=yes", 0, 7))


# ---------------------------------------------------------------------------------------
# a synthetic DIR in the format of cimpc-experiments


def wilson(k, n, z=1.959963984540054):
    """(rate, [low, high]) as the C++ statistics compute them."""
    if n == 0:
        return 0.0, [0.0, 1.0]  # the C++ Proportion's defaults
    p = k / n
    denominator = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denominator
    low, high = max(0.0, centre - half), min(1.0, centre + half)
    return p, [0.0 if k == 0 else round(low, 4), 1.0 if k == n else round(high, 4)]


def proportion(records):
    k = sum(1 for r in records if r["success"])
    rate, ci = wilson(k, len(records))
    return {"successes": k, "trials": len(records), "rate": round(rate, 4), "ci95": ci}


def binned(records, draw, lo, hi, bins):
    out = []
    for b in range(bins):
        a, z = lo + (hi - lo) * b / bins, lo + (hi - lo) * (b + 1) / bins
        inside = [r for r in records
                  if a <= r["draws"][draw] and (r["draws"][draw] < z or (b == bins - 1 and r["draws"][draw] <= z))]
        out.append(dict(proportion(inside), **{"from": round(a, 4), "to": round(z, 4)}))
    return out


def record(experiment, row, controller, trial, success, draws, metrics=None, fall_time=7.3):
    return {"experiment": experiment, "row": row, "controller": controller, "trial": trial,
            "seed": f"{random.Random(hash((row, trial))).getrandbits(64):016x}", "draws": draws,
            "success": success, "fell": not success,
            "fall_time": None if success else fall_time, "cause": "" if success else "base too low",
            "metrics": metrics or {"distance": 1.0}, "settings": SETTINGS_HASH}


def write_experiment(root, name, rows, records, paper=None, row_parameters=None):
    """summary.json and trials.jsonl of one experiment, cells as the C++ aggregate makes them."""
    folder = os.path.join(root, name)
    os.makedirs(os.path.join(folder, "series"), exist_ok=True)
    cells = []
    for row in rows:
        for controller in CONTROLLERS:
            mine = [r for r in records if r["row"] == row and r["controller"] == controller]
            cell = {"row": row, "controller": controller}
            cell.update(proportion(mine))
            if paper and paper(row, controller) is not None:
                cell["paper"] = paper(row, controller)
            cell["metrics"] = {"distance": 1.0}
            if name == "random_push":
                radius = row_parameters[row]["radius_N"]
                cell["by_force"] = binned(mine, "force", 0.0, radius, 4)
                cell["by_gait_phase"] = binned(mine, "gait_phase", 0.0, 1.0, 7)
            cells.append(cell)
    summary = {
        "experiment": name, "description": f"synthetic {name}", "settings_hash": SETTINGS_HASH,
        "settings": {"rows": [{"name": r, "parameters": (row_parameters or {}).get(r, {})}
                              for r in rows]},
        "controllers": list(CONTROLLERS), "trials": len(records), "cells": cells,
        "paired": [{"row": rows[0], "a": "proposed", "b": "hlip", "only_a": 1, "only_b": 0,
                    "both": 1, "neither": 0, "p_value": 1.0}],
        "commit": "abcdef123456"}
    with open(os.path.join(folder, "summary.json"), "w") as handle:
        json.dump(summary, handle, indent=2)
    with open(os.path.join(folder, "trials.jsonl"), "w") as handle:
        for r in records:
            handle.write(json.dumps(r) + "\n")
    return folder


def write_csv(path, header, rows):
    with open(path, "w") as handle:
        handle.write(",".join(header) + "\n")
        for row in rows:
            handle.write(",".join(f"{v:.4f}" if isinstance(v, float) else str(v) for v in row) + "\n")


def velocity_command(t):
    if t < 4.0:
        return 0.5 * t / 4.0
    if t < 10.0:
        return 0.5
    if t < 14.0:
        return 0.5 * (14.0 - t) / 4.0
    return 0.0


def write_velocity_tracking(root):
    name, row = "velocity_tracking", "profile"
    fall = {"hlip": 11.3}
    records = [record(name, row, c, 0, c not in fall, {}, fall_time=fall.get(c, 0.0))
               for c in CONTROLLERS]
    folder = write_experiment(root, name, [row], records)
    for k, c in enumerate(CONTROLLERS):
        rows = []
        for i in range(int(20.0 * 50) + 1):
            t = i / 50.0
            if t > fall.get(c, math.inf):
                break
            lagged = velocity_command(max(0.0, t - 0.3 * (k + 1)))
            rows.append((t, velocity_command(t), lagged + 0.04 * (k + 1) * math.sin(2 * math.pi * t / 0.7)))
        write_csv(os.path.join(folder, "series", f"{row}_{c}.csv"), ("t", "cmd_vx", "vx"), rows)


RANDOM_PUSH_PARAMETERS = {"R=175N": {"radius_N": 175.0}, "R=200N": {"radius_N": 200.0}}


def write_random_push(root, trials=14):
    name = "random_push"
    limit = {"proposed": 150.0, "mpc": 120.0, "hlip": 95.0}
    records = []
    for row, parameters in RANDOM_PUSH_PARAMETERS.items():
        radius = parameters["radius_N"]
        rng = random.Random(row)
        for i in range(trials):
            r, theta = radius * math.sqrt(rng.random()), 2 * math.pi * rng.random()
            start = 2.0 + rng.uniform(-0.35, 0.35)
            draws = {"fx": round(r * math.cos(theta), 3), "fy": round(r * math.sin(theta), 3),
                     "force": round(r, 3), "push_start": round(start, 4),
                     "gait_phase": round((start % 0.7) / 0.7, 4)}
            for c in CONTROLLERS:
                records.append(record(name, row, c, i, r < limit[c], draws, fall_time=start + 0.8))

    def paper(row, controller):
        if row != "R=175N":
            return None
        return {"proposed": {"rate": 0.62}, "hlip": {"rate": 0.30}}.get(controller)

    write_experiment(root, name, list(RANDOM_PUSH_PARAMETERS), records, paper,
                     RANDOM_PUSH_PARAMETERS)


def write_push_schedule(root, trials=3):
    name, row = "push_schedule", "walk_0.5"
    records = [record(name, row, c, i, c != "hlip" or i > 0, {"push_start": 5.9 + 0.05 * i},
                      fall_time=7.1) for i in range(trials) for c in CONTROLLERS]
    folder = write_experiment(root, name, [row], records)
    step = 0.35
    for c in CONTROLLERS:
        rows = []
        for i in range(int(10.0 * 200) + 1):
            t = i / 200.0
            if c == "hlip" and t > 7.1:
                break
            phase = (t % (2 * step)) / (2 * step)
            flags = []
            for s in SPHERES:
                if s.endswith("hand"):
                    on = c == "proposed" and s.startswith("right") and 6.2 <= t < 6.5
                else:
                    stance = phase < 0.55 if s.startswith("left") else phase >= 0.45
                    local = phase if s.startswith("left") else (phase - 0.45) % 1.0
                    on = t < 4.0 or (stance and (local < 0.4 if s.endswith("heel") else local > 0.1))
                flags.append(1 if on else 0)
            push = (50.0, -50.0) if 5.9 <= t < 6.1 else (0.0, 0.0)
            rows.append((t, *flags, *push))
        write_csv(os.path.join(folder, "series", f"{row}_{c}.csv"),
                  ("t", *SPHERES, "push_fx", "push_fy"), rows)


def write_push_phase_sweep(root, trials=12):
    name, row = "push_phase_sweep", "walk_0.5"
    records = []
    for i in range(trials):
        fraction = round(i / trials, 4)
        draws = {"push_start": round(5.65 + 0.7 * fraction, 4), "cycle_fraction": fraction}
        outcome = {"proposed": fraction < 0.8, "mpc": 0.2 < fraction < 0.6, "hlip": i % 4 == 0}
        for c in CONTROLLERS:
            records.append(record(name, row, c, i, outcome[c], draws))
    write_experiment(root, name, [row], records)


def write_uncertainty(root, trials=4):
    name = "uncertainty"
    records = []
    for n, (row, _, _) in enumerate(UNCERTAINTY_ROWS):
        for i in range(trials):
            outcome = {"proposed": (i + n) % 3 != 0, "mpc": (i + n) % 2 == 0, "hlip": i < n % 3}
            for c in CONTROLLERS:
                records.append(record(name, row, c, i, outcome[c], {"noise_seed": 1000 + i}))
    paper_counts = {row: (hlip, proposed) for row, hlip, proposed in UNCERTAINTY_ROWS}

    def paper(row, controller):
        hlip, proposed = paper_counts[row]
        if controller == "hlip":
            return {"successes": hlip, "trials": 10}
        if controller == "proposed":
            return {"successes": proposed, "trials": 10}
        return None

    write_experiment(root, name, [r for r, _, _ in UNCERTAINTY_ROWS], records, paper)


def write_scenarios(root):
    name = "scenarios"
    counts = {"terrain": 3, "wall": 3, "heights": 1, "turn": 1, "backward": 1}
    records = []
    for n, (row, trials) in enumerate(counts.items()):
        for i in range(trials):
            metrics = {"distance": 2.0, "mean_abs_vx_error_hold": 0.05,
                       "final_heading_error_deg": 3.5, "heel_first_fraction": 0.7,
                       "toe_first_fraction": 0.3, "hand_contact": row == "wall"}
            outcome = {"proposed": True, "mpc": (i + n) % 2 == 0, "hlip": row in ("turn", "heights")}
            for c in CONTROLLERS:
                records.append(record(name, row, c, i, outcome[c], {"scenario_seed": 7 + i}, metrics))
    write_experiment(root, name, list(counts), records)


def write_all_experiments(root):
    write_velocity_tracking(root)
    write_random_push(root)
    write_push_schedule(root)
    write_push_phase_sweep(root)
    write_uncertainty(root)
    write_scenarios(root)


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True,
                          timeout=600)


# ---------------------------------------------------------------------------------------
# tests


class PlotExperimentsTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="plot_experiments_test.")
        self.root = os.path.join(self.tmp, "experiments_out")
        os.makedirs(self.root)

    def tearDown(self):
        for folder, dirs, _ in os.walk(self.tmp):
            for d in dirs:
                os.chmod(os.path.join(folder, d), stat.S_IRWXU)
        shutil.rmtree(self.tmp, ignore_errors=True)

    def figure_paths(self, experiments=FIGURES, formats=("png", "svg")):
        return [os.path.join(self.root, name, f"{stem}.{fmt}")
                for name in experiments for stem in FIGURES[name] for fmt in formats]

    def written_figures(self):
        return sorted(os.path.join(folder, n) for folder, _, names in os.walk(self.root)
                      for n in names if n.endswith((".png", ".svg")))

    def assert_figures_written(self, result, experiments=FIGURES):
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertNotIn("Traceback", result.stderr)
        for path in self.figure_paths(experiments):
            self.assertTrue(os.path.isfile(path), f"{path} missing; stderr: {result.stderr}")
            self.assertIn(f"plot_experiments.py: wrote {path}\n", result.stdout)
            if path.endswith(".png"):
                with open(path, "rb") as handle:
                    self.assertEqual(handle.read(len(PNG_SIGNATURE)), PNG_SIGNATURE, path)
                self.assertGreater(os.path.getsize(path), 5000, path)
            else:
                root = ET.parse(path).getroot()  # raises if the SVG is not well-formed XML
                self.assertEqual(root.tag.rsplit("}", 1)[-1], "svg", path)
        self.assertEqual(len(result.stdout.splitlines()), len(self.figure_paths(experiments)),
                         result.stdout)
        # nothing but the expected figures, and no temporary files left by write-then-rename
        self.assertEqual(self.written_figures(), sorted(self.figure_paths(experiments)))
        leftovers = [n for _, _, names in os.walk(self.root) for n in names if n.startswith(".")]
        self.assertEqual(leftovers, [])

    def assert_clean_failure(self, result, must_mention):
        self.assertEqual(result.returncode, 1, result.stderr)
        self.assertIn(must_mention, result.stderr)
        self.assertNotIn("Traceback", result.stderr)
        self.assertEqual(len(result.stderr.strip().splitlines()), 1, result.stderr)
        self.assertEqual(self.written_figures(), [])  # bad input writes nothing

    def svg_text(self, name, stem):
        with open(os.path.join(self.root, name, f"{stem}.svg")) as handle:
            return handle.read()

    def test_all_experiments(self):
        write_all_experiments(self.root)
        result = run_script(self.root)
        self.assert_figures_written(result)
        self.assertEqual(result.stderr, "")
        # the panel titles are the summary's cells, as the C++ tables write them
        with open(os.path.join(self.root, "random_push", "summary.json")) as handle:
            cells = json.load(handle)["cells"]
        first = next(c for c in cells if c["row"] == "R=175N" and c["controller"] == "proposed")
        lo, hi = first["ci95"]
        title = (f"proposed: {first['successes']}/{first['trials']} ({100 * first['rate']:.0f} %) "
                 f"[{100 * lo:.0f}, {100 * hi:.0f}]")
        svg = self.svg_text("random_push", "random_push")
        self.assertIn(title, svg)
        self.assertIn("R=200N", svg)  # the second row is drawn too
        self.assertIn("paper: 62 %", svg)
        bins = self.svg_text("random_push", "random_push_bins")
        self.assertIn("by gait phase", bins)
        self.assertIn("paper (of 10 trials)", self.svg_text("uncertainty", "uncertainty"))
        self.assertIn("no terrain", self.svg_text("uncertainty", "uncertainty"))
        self.assertIn("backward", self.svg_text("scenarios", "scenarios"))
        schedule = self.svg_text("push_schedule", "contact_schedule")
        self.assertIn("push (50, -50) N", schedule)
        self.assertIn("hlip: trial 0, fell at 7.1 s", schedule)
        self.assertIn("right_hand", schedule)
        self.assertIn("hlip (fell at 11.3 s)", self.svg_text("velocity_tracking", "velocity_tracking"))
        self.assertIn("recovered", self.svg_text("push_phase_sweep", "push_phase_sweep"))

    def test_svg_is_reproducible(self):
        write_scenarios(self.root)
        self.assertEqual(run_script(self.root).returncode, 0)
        first = self.svg_text("scenarios", "scenarios")
        self.assertEqual(run_script(self.root).returncode, 0)
        self.assertEqual(self.svg_text("scenarios", "scenarios"), first)

    def test_missing_experiment_folders_are_skipped(self):
        write_all_experiments(self.root)
        shutil.rmtree(os.path.join(self.root, "push_schedule"))
        shutil.rmtree(os.path.join(self.root, "uncertainty"))
        os.makedirs(os.path.join(self.root, "not_an_experiment"))  # ignored
        present = [n for n in FIGURES if n not in ("push_schedule", "uncertainty")]
        self.assert_figures_written(run_script(self.root), present)
        self.assertFalse(os.path.exists(os.path.join(self.root, "push_schedule")))

    def test_formats_option(self):
        write_push_phase_sweep(self.root)
        result = run_script(self.root, "--formats", "svg")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(self.written_figures(),
                         [os.path.join(self.root, "push_phase_sweep", "push_phase_sweep.svg")])
        os.remove(self.written_figures()[0])
        self.assert_clean_failure(run_script(self.root, "--formats", "pdf"), "--formats")

    def test_malformed_trials_line(self):
        write_all_experiments(self.root)
        path = os.path.join(self.root, "random_push", "trials.jsonl")
        with open(path) as handle:
            lines = handle.read().splitlines()
        lines[2] = lines[2][:len(lines[2]) // 2]  # a cut-off record, as after a crash
        with open(path, "w") as handle:
            handle.write("\n".join(lines) + "\n")
        self.assert_clean_failure(run_script(self.root), f"{path}:3:")

    def test_trial_record_without_a_field(self):
        write_push_phase_sweep(self.root)
        path = os.path.join(self.root, "push_phase_sweep", "trials.jsonl")
        with open(path) as handle:
            lines = handle.read().splitlines()
        broken = json.loads(lines[1])
        del broken["draws"]["cycle_fraction"]
        lines[1] = json.dumps(broken)
        with open(path, "w") as handle:
            handle.write("\n".join(lines) + "\n")
        result = run_script(self.root)
        self.assert_clean_failure(result, f"{path}:2:")
        self.assertIn("cycle_fraction", result.stderr)

    def test_records_of_other_settings_are_left_out(self):
        write_push_phase_sweep(self.root)
        path = os.path.join(self.root, "push_phase_sweep", "trials.jsonl")
        stale = record("push_phase_sweep", "walk_0.5", "mpc", 99, False, {"cycle_fraction": 0.5})
        stale["settings"] = "ffffffffffffffff"
        with open(path, "a") as handle:
            handle.write(json.dumps(stale) + "\n")
        result = run_script(self.root)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn(f"{path}: 1 records of other settings", result.stderr)

    def test_missing_and_malformed_summary(self):
        write_all_experiments(self.root)
        path = os.path.join(self.root, "uncertainty", "summary.json")
        os.remove(path)
        self.assert_clean_failure(run_script(self.root), path)
        with open(path, "w") as handle:
            handle.write('{"experiment": "uncertainty", "cells": [')
        self.assert_clean_failure(run_script(self.root), path)
        with open(path, "w") as handle:
            json.dump({"experiment": "uncertainty", "controllers": ["hlip"],
                       "cells": [{"row": "a", "controller": "hlip", "successes": 1, "trials": 2,
                                  "rate": 0.5, "ci95": [0.9, 0.1]}]}, handle)
        result = run_script(self.root)
        self.assert_clean_failure(result, f"{path}: cells[0]: 'ci95'")

    def test_missing_trials_file(self):
        write_scenarios(self.root)
        path = os.path.join(self.root, "scenarios", "trials.jsonl")
        os.remove(path)
        self.assert_clean_failure(run_script(self.root), path)

    def test_series_without_a_column(self):
        write_velocity_tracking(self.root)
        path = os.path.join(self.root, "velocity_tracking", "series", "profile_mpc.csv")
        write_csv(path, ("t", "cmd_vx"), [(0.0, 0.0), (0.02, 0.01)])
        result = run_script(self.root)
        self.assert_clean_failure(result, path)
        self.assertIn("vx", result.stderr)

    def test_missing_series_of_one_controller_warns(self):
        write_push_schedule(self.root)
        path = os.path.join(self.root, "push_schedule", "series", "walk_0.5_mpc.csv")
        os.remove(path)
        result = run_script(self.root)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn(path, result.stderr)
        self.assertNotIn("mpc: trial 0", self.svg_text("push_schedule", "contact_schedule"))
        for c in ("proposed", "hlip"):
            os.remove(os.path.join(self.root, "push_schedule", "series", f"walk_0.5_{c}.csv"))
        result = run_script(self.root)
        self.assertEqual(result.returncode, 1, result.stderr)
        self.assertIn(os.path.join(self.root, "push_schedule", "series"), result.stderr)

    def test_empty_and_missing_dir(self):
        self.assert_clean_failure(run_script(self.root), self.root)
        missing = os.path.join(self.tmp, "nowhere")
        self.assert_clean_failure(run_script(missing), missing)

    def test_unwritable_figure(self):
        # a directory where a figure goes cannot be replaced, for root as for anyone
        write_scenarios(self.root)
        target = os.path.join(self.root, "scenarios", "scenarios.png")
        os.makedirs(target)
        result = run_script(self.root)
        self.assertEqual(result.returncode, 1, result.stderr)
        self.assertIn(target, result.stderr)
        self.assertNotIn("Traceback", result.stderr)

    def test_unwritable_folder(self):
        write_scenarios(self.root)
        folder = os.path.join(self.root, "scenarios")
        os.chmod(folder, stat.S_IRUSR | stat.S_IXUSR)
        if os.access(folder, os.W_OK):
            self.skipTest("permissions are not enforced for this user (root)")
        result = run_script(self.root)
        self.assertEqual(result.returncode, 1, result.stderr)
        self.assertIn(folder, result.stderr)
        self.assertNotIn("Traceback", result.stderr)


class LabelTest(unittest.TestCase):
    def test_short_row_label(self):
        self.assertEqual(plot_experiments.short_row_label("sx=0.05 sm=0.2 terrain=no"),
                         "$\\sigma_x$ = 0.05\n$\\sigma_m$ = 0.2\nno terrain")
        self.assertEqual(plot_experiments.short_row_label("terrain"), "terrain")

    def test_cell_text_matches_the_tables(self):
        cell = {"successes": 63, "trials": 100, "rate": 0.63, "ci95": [0.5322, 0.7176]}
        self.assertEqual(plot_experiments.cell_text(cell), "63/100 (63 %) [53, 72]")

    def test_synthetic_wilson_matches_the_cpp(self):
        # the values tests/experiment/statistics_test.cpp checks (Newcombe 1998, Table I)
        self.assertEqual(wilson(5, 10), (0.5, [0.2366, 0.7634]))
        self.assertEqual(wilson(0, 10), (0.0, [0.0, 0.2775]))
        self.assertEqual(wilson(10, 10), (1.0, [0.7225, 1.0]))


if __name__ == "__main__":
    unittest.main()
