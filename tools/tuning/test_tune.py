"""Tests of tune.py: overlays, scores, the space's checks, and a whole study against a fake runner.

    /usr/bin/python3 -m unittest discover -s tools/tuning -p 'test_*.py'

Needs PyYAML and Optuna (python3-yaml, python3-optuna; run_tests.sh skips without them). The runner is a small script that writes the
summary.json files cimpc-experiments would, with success rates that depend on the overlay, so
the study's score, candidates.csv and best.yaml can be checked exactly and fast.
"""

import json
import os
import subprocess
import sys
import tempfile
import textwrap
import unittest

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import tune  # noqa: E402

import yaml  # noqa: E402

BASE = {"mpc": {"time_step": 0.05, "Qq": [1.0, 1.0, 1.0, 0.5], "solver": {"contact": {"smoothing": 0.008}}},
        "hlip": {"z_apex": 0.08}}


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def read(path):
    with open(path) as f:
        return f.read()


class OverlayTest(unittest.TestCase):
    def test_sets_scalars_list_entries_and_nested_keys(self):
        params = [{"name": "dt", "key": "mpc.time_step"}, {"name": "rot", "key": "mpc.Qq", "indices": [0, 2]},
                  {"name": "s", "key": "mpc.solver.contact.smoothing"}]
        overlay = tune.overlay_for(BASE, {"dt": 0.02, "rot": 2.5, "s": 0.005}, params)
        self.assertEqual(overlay["mpc"]["time_step"], 0.02)
        self.assertEqual(overlay["mpc"]["Qq"], [2.5, 1.0, 2.5, 0.5])
        self.assertEqual(overlay["mpc"]["solver"]["contact"]["smoothing"], 0.005)
        self.assertNotIn("hlip", overlay)  # only the touched sections
        self.assertEqual(BASE["mpc"]["Qq"], [1.0, 1.0, 1.0, 0.5])  # the base is not changed

    def test_unknown_keys_and_bad_indices_are_named(self):
        with self.assertRaisesRegex(tune.TuneError, "'mpc.horizon' is not in the base settings"):
            tune.overlay_for(BASE, {"x": 1}, [{"name": "x", "key": "mpc.horizon"}])
        with self.assertRaisesRegex(tune.TuneError, "has 4 entries, index 7 is out of range"):
            tune.overlay_for(BASE, {"x": 1}, [{"name": "x", "key": "mpc.Qq", "indices": [7]}])
        with self.assertRaisesRegex(tune.TuneError, "not a list"):
            tune.overlay_for(BASE, {"x": 1}, [{"name": "x", "key": "mpc.time_step", "indices": [0]}])
        with self.assertRaisesRegex(tune.TuneError, "'solver' is not a section"):
            tune.overlay_for(BASE, {"x": 1}, [{"name": "x", "key": "hlip.solver.k"}])

    def test_merge_is_the_walkers_overlay_rule(self):
        a = {"mpc": {"time_step": 0.05, "solver": {"contact": {"smoothing": 0.008, "stiffness": 2000}}}}
        tune.merge_into(a, {"mpc": {"solver": {"contact": {"smoothing": 0.005}}}, "hlip": {"z_apex": 0.06}})
        self.assertEqual(a["mpc"]["solver"]["contact"], {"smoothing": 0.005, "stiffness": 2000})
        self.assertEqual(a["mpc"]["time_step"], 0.05)
        self.assertEqual(a["hlip"], {"z_apex": 0.06})


class SpaceTest(unittest.TestCase):
    def load(self, text):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "space.yaml")
            write(path, textwrap.dedent(text))
            return tune.load_space(path, yaml)

    def test_a_good_space_loads(self):
        space = self.load("""
            suite: [{experiment: random_push, trials: 3}]
            parameters: [{name: a, key: hlip.z_apex, low: 0.05, high: 0.1}]
            """)
        self.assertEqual(space["suite"][0]["experiment"], "random_push")

    def test_bad_spaces_are_named(self):
        cases = [
            ("suite: []\nparameters: []\n", "non-empty suite and parameters"),
            ("suite: [{experiment: e}]\nparameters: [{name: a, key: k, low: 1, high: 1}]\n", "low < high"),
            ("suite: [{experiment: e}]\nparameters: [{name: a, key: k, low: 0, high: 1, log: true}]\n",
             "log-scaled: low must be > 0"),
            ("suite: [{experiment: e}]\nparameters: [{name: a, key: k, choices: []}]\n", "choices is empty"),
            ("suite: [{experiment: e}]\nparameters: [{name: a, key: k, low: 0, high: 1}, "
             "{name: a, key: j, low: 0, high: 1}]\n", "appears twice"),
            ("suite: [{experiment: e}]\nparameters: [{name: a, key: k, low: 0, high: 1}]\n"
             "constraints: [{experiment: e, row: r}]\n", "min or max"),
            ("suite: [{experiment: e}]\nparameters: [{name: a, key: k, low: 0, high: 1}]\nextra: 1\n",
             "unknown key"),
            ("[1, 2]\n", "expected a mapping"),
        ]
        for text, message in cases:
            with self.subTest(message=message):
                with self.assertRaisesRegex(tune.TuneError, message):
                    self.load(text)


class ScoreTest(unittest.TestCase):
    def test_weighted_rates_minus_violated_constraints(self):
        with tempfile.TemporaryDirectory() as d:
            for name, cells in {
                "random_push": [("R=175N", "proposed", 0.9, {}), ("R=200N", "proposed", 0.7, {}),
                                ("R=175N", "mpc", 0.1, {})],
                "velocity_tracking": [("profile", "proposed", 1.0, {"mean_abs_vx_error_hold": 0.06})],
            }.items():
                os.makedirs(os.path.join(d, name))
                summary = {"cells": [{"row": r, "controller": c, "rate": rate, "metrics": m}
                                     for r, c, rate, m in cells]}
                write(os.path.join(d, name, "summary.json"), json.dumps(summary))
            space = {"suite": [{"experiment": "random_push", "weight": 2.0}],
                     "constraints": [{"experiment": "velocity_tracking", "row": "profile",
                                      "metric": "mean_abs_vx_error_hold", "max": 0.05},
                                     {"experiment": "random_push", "row": "R=175N", "min": 0.8}]}
            score, details = tune.score_of(d, space)
            self.assertAlmostEqual(score, 2.0 * 0.8 - 1.0)  # the mpc cell does not count
            self.assertEqual(details["random_push"], 0.8)
            self.assertEqual(details["profile.mean_abs_vx_error_hold"], 0.06)
            self.assertEqual(details["R=175N.rate"], 0.9)


FAKE_RUNNER = r'''#!/usr/bin/env python3
# cimpc-experiments' interface, enough for tune.py: the rate of every cell is 1 - |z_apex - 0.07| * 10
import json, os, sys, yaml
args = sys.argv[1:]
assert args[args.index("--seed-set") + 1] == "tuning" and "--resume" in args
out = args[args.index("--out") + 1]
names = [args[i + 1] for i, a in enumerate(args) if a == "--experiment"]
settings = {}
for i, a in enumerate(args):
    if a == "--config":
        settings.update(yaml.safe_load(open(args[i + 1])) or {})
rate = 1.0 - abs(settings["hlip"]["z_apex"] - 0.07) * 10
for name in names:
    os.makedirs(os.path.join(out, name), exist_ok=True)
    cells = [{"row": "r", "controller": "proposed", "rate": rate, "metrics": {"m": rate}}]
    json.dump({"cells": cells}, open(os.path.join(out, name, "summary.json"), "w"))
'''


class StudyTest(unittest.TestCase):
    def test_a_study_runs_writes_its_table_and_best_overlay_and_resumes(self):
        with tempfile.TemporaryDirectory() as d:
            runner = os.path.join(d, "runner.py")
            write(runner, FAKE_RUNNER)
            os.chmod(runner, 0o755)
            base = os.path.join(d, "base.yaml")
            write(base, yaml.safe_dump({"hlip": {"z_apex": 0.08, "t_ssp": 0.35}}))
            space = os.path.join(d, "space.yaml")
            write(space, textwrap.dedent("""
                suite: [{experiment: random_push, trials: 3}]
                constraints: [{experiment: scenarios, row: r, metric: m, min: 0.95}]
                parameters: [{name: apex, key: hlip.z_apex, low: 0.05, high: 0.1}]
                """))
            enqueued = os.path.join(d, "first.yaml")
            write(enqueued, "{apex: 0.07}\n")
            out = os.path.join(d, "study")
            cmd = [sys.executable, tune.__file__, "--program", runner, "--space", space, "--out", out,
                   "--base", base, "--candidates", "2", "--enqueue", enqueued]
            done = subprocess.run(cmd, capture_output=True, text=True)
            self.assertEqual(done.returncode, 0, done.stderr)
            rows = read(os.path.join(out, "candidates.csv")).splitlines()
            self.assertEqual(rows[0].split(",")[:3], ["candidate", "score", "apex"])
            self.assertEqual(len(rows), 3)
            self.assertEqual(rows[1].split(",")[:3], ["0", "1.0", "0.07"])  # the enqueued values first
            best = yaml.safe_load(read(os.path.join(out, "best.yaml")))
            self.assertEqual(best, {"hlip": {"z_apex": 0.07, "t_ssp": 0.35}})
            overlay = yaml.safe_load(read(os.path.join(out, "candidates", "0000", "overlay.yaml")))
            self.assertEqual(overlay["hlip"]["z_apex"], 0.07)
            # a second call without --resume refuses the existing study; with it, goes on
            again = subprocess.run(cmd[:-2], capture_output=True, text=True)
            self.assertEqual(again.returncode, 2)
            self.assertIn("pass --resume", again.stderr)
            more = subprocess.run(cmd[:-2] + ["--resume", "--candidates", "1"], capture_output=True, text=True)
            self.assertEqual(more.returncode, 0, more.stderr)
            self.assertEqual(len(read(os.path.join(out, "candidates.csv")).splitlines()), 4)

    def test_a_failing_runner_stops_the_study_with_its_message(self):
        with tempfile.TemporaryDirectory() as d:
            runner = os.path.join(d, "runner.sh")
            write(runner, "#!/bin/sh\necho 'cimpc-experiments: error: bad key' >&2\nexit 1\n")
            os.chmod(runner, 0o755)
            space = os.path.join(d, "space.yaml")
            write(space, "suite: [{experiment: e}]\nparameters: [{name: apex, key: hlip.z_apex, low: 0.05, high: 0.1}]\n")
            base = os.path.join(d, "base.yaml")
            write(base, "hlip: {z_apex: 0.08}\n")
            done = subprocess.run([sys.executable, tune.__file__, "--program", runner, "--space", space,
                                   "--out", os.path.join(d, "s"), "--base", base, "--candidates", "1"],
                                  capture_output=True, text=True)
            self.assertEqual(done.returncode, 2)
            self.assertIn("bad key", done.stderr)


if __name__ == "__main__":
    unittest.main()
