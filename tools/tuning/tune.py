#!/usr/bin/env python3
"""Tunes walker settings with Optuna over the experiment runner, on the tuning seed set.

    /usr/bin/python3 tools/tuning/tune.py --program build-release/examples/experiments/cimpc-experiments \\
        --space tools/tuning/space.yaml --out tuning_out --candidates 40 [--jobs 2] [--resume]

A candidate is an overlay of the base settings (default examples/achilles/walker.yaml) with
the values Optuna draws from the search space. Each candidate runs the space's suite of
experiments with `--seed-set tuning --controllers proposed`: draws independent of the trials
docs/experiments.md reports, so the reported numbers stay held out. The objective is

    score = sum over the suite of weight * (mean success rate over the experiment's rows)
            - sum over violated constraints of penalty

(higher is better). Results go to OUT/: study.db (Optuna's SQLite storage; --resume goes on
with it), candidates/NNNN/ (overlay.yaml and the runner's output), candidates.csv (one row per
finished candidate, written atomically after each) and best.yaml (the best overlay so far).

The search space file (YAML):

    suite:        # experiments per candidate: name, trials per row, weight of its success rate
      - {experiment: random_push, trials: 40, weight: 1.0}
    constraints:  # a cell's metric, or its success rate ("rate"), must stay inside [min, max]
      - {experiment: velocity_tracking, row: profile, metric: mean_abs_vx_error_hold, max: 0.05}
    parameters:   # key: a walker settings path; indices: entries of a list setting to set
      - {name: base_rotation, key: mpc.Qq.base_rotation, low: 0.5, high: 5.0, log: true}
      - {name: apex, key: hlip.z_apex, low: 0.05, high: 0.1}
      - {name: horizon_dt, key: mpc.time_step, choices: [0.02, 0.03, 0.05]}

Needs Optuna (Debian python3-optuna) and PyYAML (python3-yaml).
"""

import argparse
import copy
import csv
import io
import json
import math
import os
import subprocess
import sys
import tempfile

PROG = "tune.py"
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


class TuneError(Exception):
    pass


def fail(message):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    sys.exit(2)


def write_atomically(path, text):
    """The whole file or none of it: a temporary file in the same folder, then a rename."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=".tmp-")
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def load_space(path, yaml):
    try:
        with open(path) as f:
            space = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as e:
        raise TuneError(f"{path}: {e}")
    if not isinstance(space, dict):
        raise TuneError(f"{path}: expected a mapping with suite, constraints and parameters")
    unknown = set(space) - {"suite", "constraints", "parameters"}
    if unknown:
        raise TuneError(f"{path}: unknown key(s) {sorted(unknown)}")
    suite = space.get("suite") or []
    params = space.get("parameters") or []
    if not suite or not params:
        raise TuneError(f"{path}: needs a non-empty suite and parameters")
    names = set()
    for p in params:
        if "name" not in p or "key" not in p:
            raise TuneError(f"{path}: every parameter needs a name and a key, got {p}")
        if p["name"] in names:
            raise TuneError(f"{path}: parameter '{p['name']}' appears twice")
        names.add(p["name"])
        if "choices" in p:
            if not p["choices"]:
                raise TuneError(f"{path}: parameter '{p['name']}': choices is empty")
        else:
            lo, hi = p.get("low"), p.get("high")
            if not isinstance(lo, (int, float)) or not isinstance(hi, (int, float)) or not lo < hi:
                raise TuneError(f"{path}: parameter '{p['name']}' needs numbers low < high, got {lo}, {hi}")
            if p.get("log") and lo <= 0:
                raise TuneError(f"{path}: parameter '{p['name']}' is log-scaled: low must be > 0")
    for s in suite:
        if "experiment" not in s:
            raise TuneError(f"{path}: every suite entry needs an experiment, got {s}")
    for c in space.get("constraints") or []:
        if "experiment" not in c or "row" not in c or ("min" not in c and "max" not in c):
            raise TuneError(f"{path}: a constraint needs experiment, row and min or max, got {c}")
    return space


def set_path(settings, key, value, indices):
    """settings[a][b]... = value; with indices, the entries of the list at that path."""
    parts = key.split(".")
    node = settings
    for part in parts[:-1]:
        if not isinstance(node.get(part), dict):
            raise TuneError(f"setting '{key}': '{part}' is not a section of the base settings")
        node = node[part]
    last = parts[-1]
    if indices is None:
        if last not in node:
            raise TuneError(f"setting '{key}' is not in the base settings")
        node[last] = value
        return
    if not isinstance(node.get(last), list):
        raise TuneError(f"setting '{key}' is not a list in the base settings, so it has no indices")
    for i in indices:
        if not 0 <= i < len(node[last]):
            raise TuneError(f"setting '{key}' has {len(node[last])} entries, index {i} is out of range")
        node[last][i] = value


def merge_into(a, b):
    """b over a, the walker's overlay rule: maps merge key by key, anything else replaces."""
    for key, value in b.items():
        if isinstance(value, dict) and isinstance(a.get(key), dict):
            merge_into(a[key], value)
        else:
            a[key] = copy.deepcopy(value)


def write_outputs(study, base, params, out, optuna, yaml):
    """candidates.csv and best.yaml from every finished candidate so far."""
    rows = [t for t in study.trials if t.state == optuna.trial.TrialState.COMPLETE]
    if not rows:
        return
    keys = [p["name"] for p in params]
    attrs = sorted({k for t in rows for k in t.user_attrs})
    table = io.StringIO()
    w = csv.writer(table)
    w.writerow(["candidate", "score"] + keys + attrs)
    for t in rows:
        w.writerow([t.number, round(t.value, 6)] + [t.params.get(k) for k in keys] +
                   [t.user_attrs.get(k) for k in attrs])
    write_atomically(os.path.join(out, "candidates.csv"), table.getvalue())
    best = max(rows, key=lambda t: t.value)
    header = (f"# best of {len(rows)} candidates: score {best.value:.4f} (candidate {best.number}),\n"
              f"# measured on --seed-set tuning: {json.dumps(best.user_attrs)}\n"
              f"# values: {json.dumps(best.params)}\n")
    write_atomically(os.path.join(out, "best.yaml"),
                     header + yaml.safe_dump(overlay_for(base, best.params, params), default_flow_style=None,
                                             sort_keys=False))


def overlay_for(base, values, params):
    """The overlay that sets every drawn value: only the touched top-level sections, full lists."""
    merged = copy.deepcopy(base)
    for p in params:
        set_path(merged, p["key"], values[p["name"]], p.get("indices"))
    overlay = {}
    for p in params:
        top = p["key"].split(".")[0]
        overlay[top] = merged[top]
    return overlay


def score_of(out_dir, space):
    """(score, details): the suite's weighted success rates minus the violated constraints."""
    score, details = 0.0, {}
    summaries = {}

    def summary(name):
        if name not in summaries:
            with open(os.path.join(out_dir, name, "summary.json")) as f:
                summaries[name] = json.load(f)
        return summaries[name]

    for s in space["suite"]:
        cells = [c for c in summary(s["experiment"])["cells"] if c["controller"] == "proposed"]
        rate = sum(c["rate"] for c in cells) / len(cells)
        details[s["experiment"]] = round(rate, 4)
        score += float(s.get("weight", 1.0)) * rate
    for c in space.get("constraints") or []:
        cells = [x for x in summary(c["experiment"])["cells"]
                 if x["controller"] == "proposed" and x["row"] == c["row"]]
        if not cells:
            raise TuneError(f"constraint: no cell {c['experiment']}/{c['row']} in the results")
        metric = c.get("metric", "rate")
        value = cells[0]["rate"] if metric == "rate" else cells[0]["metrics"].get(metric, math.nan)
        details[f"{c['row']}.{metric}"] = value
        ok = math.isfinite(value) and value >= c.get("min", -math.inf) and value <= c.get("max", math.inf)
        if not ok:
            score -= float(c.get("penalty", 1.0))
    return score, details


def run_candidate(args, space, overlay, folder, yaml):
    os.makedirs(folder, exist_ok=True)
    overlay_path = os.path.join(folder, "overlay.yaml")
    write_atomically(overlay_path, yaml.safe_dump(overlay, default_flow_style=None, sort_keys=False))
    by_trials = {}
    for s in space["suite"]:
        by_trials.setdefault(int(s.get("trials", 1)), []).append(s["experiment"])
    for c in space.get("constraints") or []:
        if not any(c["experiment"] in names for names in by_trials.values()):
            by_trials.setdefault(1, []).append(c["experiment"])
    for trials, names in sorted(by_trials.items()):
        cmd = [args.program, "--seed-set", "tuning", "--controllers", "proposed", "--quiet", "--resume",
               "--jobs", str(args.jobs), "--trials", str(trials), "--out", os.path.join(folder, "runs"),
               "--simulator", args.simulator]
        for name in names:
            cmd += ["--experiment", name]
        for cfg in args.base:
            cmd += ["--config", cfg]
        cmd += ["--config", overlay_path]
        done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if done.returncode != 0:
            raise TuneError(f"{' '.join(cmd)} failed ({done.returncode}): {done.stderr.strip()[-500:]}")
    return score_of(os.path.join(folder, "runs"), space)


def main():
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n")[0])
    ap.add_argument("--program", required=True, help="path to cimpc-experiments")
    ap.add_argument("--space", required=True, help="search space and suite (YAML)")
    ap.add_argument("--out", required=True, help="study folder")
    ap.add_argument("--base", action="append", default=None,
                    help="base walker settings, repeatable (default: examples/achilles/walker.yaml)")
    ap.add_argument("--candidates", type=int, default=30, help="candidates to evaluate in this call")
    ap.add_argument("--jobs", type=int, default=2, help="trials run at once per candidate")
    ap.add_argument("--seed", type=int, default=0, help="the sampler's seed")
    ap.add_argument("--simulator", default="builtin", choices=["builtin", "mujoco"])
    ap.add_argument("--enqueue", action="append", default=[],
                    help="an overlay YAML of values to evaluate first (the parameters' names as keys)")
    ap.add_argument("--resume", action="store_true", help="go on with OUT/study.db")
    args = ap.parse_args()
    if args.candidates < 1 or args.jobs < 1:
        fail("--candidates and --jobs must be >= 1")
    args.base = args.base or [os.path.join(ROOT, "examples", "achilles", "walker.yaml")]
    if not os.access(args.program, os.X_OK):
        fail(f"--program {args.program} is not an executable file")
    try:
        import optuna
        import yaml
    except ImportError as e:
        fail(f"{e.name} is missing (Debian: apt-get install python3-optuna python3-yaml)")
    try:
        space = load_space(args.space, yaml)
        base = {}
        for path in args.base:
            with open(path) as f:
                layer = yaml.safe_load(f) or {}
            merge_into(base, layer)
        params = space["parameters"]
        db = os.path.join(args.out, "study.db")
        if os.path.exists(db) and not args.resume:
            fail(f"{db} exists: pass --resume to go on with it, or choose another --out")
        os.makedirs(os.path.join(args.out, "candidates"), exist_ok=True)
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        study = optuna.create_study(study_name="cimpc", storage=f"sqlite:///{db}", direction="maximize",
                                    load_if_exists=True, sampler=optuna.samplers.TPESampler(seed=args.seed))
        for path in args.enqueue:
            with open(path) as f:
                study.enqueue_trial(yaml.safe_load(f))

        def objective(trial):
            values = {}
            for p in params:
                if "choices" in p:
                    values[p["name"]] = trial.suggest_categorical(p["name"], p["choices"])
                else:
                    values[p["name"]] = trial.suggest_float(p["name"], p["low"], p["high"], log=bool(p.get("log")))
            overlay = overlay_for(base, values, params)
            folder = os.path.join(args.out, "candidates", f"{trial.number:04d}")
            score, details = run_candidate(args, space, overlay, folder, yaml)
            for k, v in details.items():
                trial.set_user_attr(k, v)
            print(f"{PROG}: candidate {trial.number}: score {score:.4f} {json.dumps(details)}", flush=True)
            return score

        study.optimize(objective, n_trials=args.candidates, catch=(),
                       callbacks=[lambda st, _t: write_outputs(st, base, params, args.out, optuna, yaml)])
        best = study.best_trial
        print(f"{PROG}: best candidate {best.number}, score {best.value:.4f}: {args.out}/best.yaml")
    except TuneError as e:
        fail(str(e))
    except OSError as e:
        fail(f"{e.filename}: {e.strerror}")


if __name__ == "__main__":
    main()
