#!/usr/bin/env python3
"""Paper-style figures of the batch experiments (cimpc-experiments --out DIR).

For each experiment folder DIR/<name>/ that is present (summary.json, trials.jsonl and, for
velocity_tracking and push_schedule, series/<row>_<controller>.csv), writes its figures into
that folder as PNG (200 dpi) and SVG:

    python3 tools/plots/plot_experiments.py DIR [--formats png,svg]

| experiment        | figures                                              |
|-------------------|------------------------------------------------------|
| velocity_tracking | velocity_tracking                                    |
| random_push       | random_push (f_x, f_y of every trial), random_push_bins |
| push_schedule     | contact_schedule                                     |
| push_phase_sweep  | push_phase_sweep                                     |
| uncertainty       | uncertainty (success rates with the paper's)         |
| scenarios         | scenarios                                            |

Every input is read and every figure built before any is written, so a bad input writes
nothing. Only numpy, matplotlib and the standard library are used; the paper style and a few
helpers come from plot_run.py next to this script.
"""

import argparse
import json
import math
import os
import re
import sys
import tempfile

sys.dont_write_bytecode = True  # importing plot_run must not leave __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_run import (  # noqa: E402  (after the sys.path line on purpose)
    DPI, FIG_WIDTH_IN, LEFT_COLOR, OTHER_COLOR, RIGHT_COLOR, PlotError, check_output_folder,
    contact_intervals, paper_style, parse_formats, read_log)

PROG = "plot_experiments.py"
EXPERIMENTS = ("velocity_tracking", "random_push", "push_schedule", "push_phase_sweep",
               "uncertainty", "scenarios")
# the paper's velocity-tracking figure shows the ramp up, the hold and the ramp down
VELOCITY_T_MAX = 16.0

# one color and marker per controller, the same in every figure
CONTROLLER_COLORS = {"proposed": "#1f77b4", "mpc": "#ff7f0e", "hlip": "#d62728"}
CONTROLLER_MARKERS = {"proposed": "o", "mpc": "s", "hlip": "^"}
EXTRA_COLORS = ("#9467bd", "#8c564b", "#e377c2", "#17becf")
RECOVERED_COLOR = "#2ca02c"
FELL_COLOR = "#d62728"
PUSH_COLOR = "#f0b429"
PAPER_LABEL = "paper"


def fail(message):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    sys.exit(1)


def warn(message):
    print(f"{PROG}: warning: {message}", file=sys.stderr)


def controller_color(controller, controllers=()):
    if controller in CONTROLLER_COLORS:
        return CONTROLLER_COLORS[controller]
    others = [c for c in controllers if c not in CONTROLLER_COLORS]
    index = others.index(controller) if controller in others else 0
    return EXTRA_COLORS[index % len(EXTRA_COLORS)]


def controller_marker(controller):
    return CONTROLLER_MARKERS.get(controller, "D")


# ---------------------------------------------------------------------------------------
# input checks


def _is_number(value):
    return (isinstance(value, (int, float)) and not isinstance(value, bool)
            and math.isfinite(value))


def _is_int(value):
    return isinstance(value, int) and not isinstance(value, bool)


def require(obj, key, kind, where, optional=False):
    """obj[key] when it has the kind ('str', 'int', 'number', 'bool', 'list', 'dict',
    'interval', 'number_or_null'); a PlotError naming `where` and the key otherwise."""
    if key not in obj:
        if optional:
            return None
        raise PlotError(f"{where}: missing '{key}'")
    value = obj[key]
    ok = {
        "str": lambda v: isinstance(v, str),
        "int": lambda v: _is_int(v) and v >= 0,
        "number": _is_number,
        "number_or_null": lambda v: v is None or _is_number(v),
        "bool": lambda v: isinstance(v, bool),
        "list": lambda v: isinstance(v, list),
        "dict": lambda v: isinstance(v, dict),
        "interval": lambda v: (isinstance(v, list) and len(v) == 2
                               and all(_is_number(x) for x in v) and v[0] <= v[1]),
    }[kind](value)
    if not ok:
        expected = {"str": "a string", "int": "a non-negative integer", "number": "a number",
                    "number_or_null": "a number or null", "bool": "true or false",
                    "list": "a list", "dict": "an object",
                    "interval": "[low, high] numbers with low <= high"}[kind]
        raise PlotError(f"{where}: '{key}' must be {expected}, got {json.dumps(value)[:60]}")
    return value


def check_proportion(cell, where):
    """successes, trials, rate and ci95 of a cell or a bin."""
    successes = require(cell, "successes", "int", where)
    trials = require(cell, "trials", "int", where)
    if successes > trials:
        raise PlotError(f"{where}: {successes} successes in {trials} trials")
    require(cell, "rate", "number", where)
    require(cell, "ci95", "interval", where)


def check_bins(cell, key, where):
    bins = require(cell, key, "list", where)
    for i, b in enumerate(bins):
        bin_where = f"{where}: {key}[{i}]"
        if not isinstance(b, dict):
            raise PlotError(f"{bin_where}: not an object")
        require(b, "from", "number", bin_where)
        require(b, "to", "number", bin_where)
        check_proportion(b, bin_where)
    return bins


class Experiment:
    """One experiment folder: its summary (checked), trial records (checked) and paths."""

    def __init__(self, name, folder, summary, records):
        self.name = name
        self.folder = folder
        self.summary = summary
        self.records = records
        self.controllers = list(summary["controllers"])
        self.cells = {}
        self.rows = []
        for cell in summary["cells"]:
            self.cells[(cell["row"], cell["controller"])] = cell
            if cell["row"] not in self.rows:
                self.rows.append(cell["row"])

    def cell(self, row, controller):
        return self.cells.get((row, controller))

    def trials_of(self, row, controller):
        return [r for r in self.records if r["row"] == row and r["controller"] == controller]

    def record(self, row, controller, trial):
        for r in self.records:
            if r["row"] == row and r["controller"] == controller and r["trial"] == trial:
                return r
        return None

    def row_parameters(self, row):
        settings = self.summary.get("settings")
        rows = settings.get("rows") if isinstance(settings, dict) else None
        for r in rows if isinstance(rows, list) else []:
            if isinstance(r, dict) and r.get("name") == row and isinstance(r.get("parameters"), dict):
                return r["parameters"]
        return {}

    def series_path(self, row, controller):
        return os.path.join(self.folder, "series", f"{row}_{controller}.csv")


def read_summary(path, experiment):
    try:
        with open(path, encoding="utf-8") as handle:
            text = handle.read()
    except FileNotFoundError:
        raise PlotError(f"{path}: no such file (the experiment is unfinished, or the folder is "
                        "not from cimpc-experiments)") from None
    except UnicodeDecodeError:
        raise PlotError(f"{path}: not a text file") from None
    except OSError as e:
        raise PlotError(f"{path}: cannot read: {e.strerror}") from None
    try:
        summary = json.loads(text)
    except ValueError as e:
        raise PlotError(f"{path}: not valid JSON: {e}") from None
    if not isinstance(summary, dict):
        raise PlotError(f"{path}: not a JSON object")
    name = require(summary, "experiment", "str", path)
    if name != experiment:
        raise PlotError(f"{path}: experiment is '{name}', but the folder is {experiment}/")
    controllers = require(summary, "controllers", "list", path)
    if not controllers or not all(isinstance(c, str) for c in controllers):
        raise PlotError(f"{path}: 'controllers' must be a non-empty list of names")
    cells = require(summary, "cells", "list", path)
    if not cells:
        raise PlotError(f"{path}: 'cells' is empty (no trials were run)")
    for i, cell in enumerate(cells):
        where = f"{path}: cells[{i}]"
        if not isinstance(cell, dict):
            raise PlotError(f"{where}: not an object")
        require(cell, "row", "str", where)
        controller = require(cell, "controller", "str", where)
        if controller not in controllers:
            raise PlotError(f"{where}: controller '{controller}' is not in 'controllers'")
        check_proportion(cell, where)
        paper = require(cell, "paper", "dict", where, optional=True)
        if paper is not None:
            if "rate" in paper:
                require(paper, "rate", "number", f"{where}: paper")
            else:
                check_proportion(dict(paper, rate=0.0, ci95=[0.0, 0.0]), f"{where}: paper")
                if paper["trials"] == 0:
                    raise PlotError(f"{where}: paper: 0 trials")
        if experiment == "random_push":
            check_bins(cell, "by_force", where)
            check_bins(cell, "by_gait_phase", where)
    require(summary, "settings_hash", "str", path, optional=True)
    return summary


# draws each figure needs from every trial record
REQUIRED_DRAWS = {"random_push": ("fx", "fy"), "push_phase_sweep": ("cycle_fraction",)}


def read_trials(path, experiment, settings_hash):
    """The records of trials.jsonl; records of other settings than the summary's are left out
    (a resumed or merged folder can hold them), with a warning."""
    try:
        handle = open(path, encoding="utf-8")
    except FileNotFoundError:
        raise PlotError(f"{path}: no such file (the experiment is unfinished, or the folder is "
                        "not from cimpc-experiments)") from None
    except OSError as e:
        raise PlotError(f"{path}: cannot read: {e.strerror}") from None
    records = []
    other_settings = 0
    with handle:
        try:
            lines = list(handle)
        except UnicodeDecodeError:
            raise PlotError(f"{path}: not a text file") from None
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        where = f"{path}:{number}"
        try:
            record = json.loads(line)
        except ValueError as e:
            raise PlotError(f"{where}: not a JSON object: {e}") from None
        if not isinstance(record, dict):
            raise PlotError(f"{where}: not a JSON object")
        require(record, "row", "str", where)
        require(record, "controller", "str", where)
        require(record, "trial", "int", where)
        require(record, "success", "bool", where)
        require(record, "fall_time", "number_or_null", where, optional=True)
        draws = require(record, "draws", "dict", where)
        for key in REQUIRED_DRAWS.get(experiment, ()):
            require(draws, key, "number", f"{where}: draws")
        if settings_hash is not None and record.get("settings", settings_hash) != settings_hash:
            other_settings += 1
            continue
        records.append(record)
    if other_settings:
        warn(f"{path}: {other_settings} records of other settings than summary.json left out")
    return records


def load_experiment(root, name):
    folder = os.path.join(root, name)
    summary = read_summary(os.path.join(folder, "summary.json"), name)
    records = read_trials(os.path.join(folder, "trials.jsonl"), name, summary.get("settings_hash"))
    return Experiment(name, folder, summary, records)


def read_series(experiment, row, columns):
    """{controller: RunLog} of the controllers with a series/<row>_<controller>.csv; at least
    one, each with the given columns."""
    series = {}
    for controller in experiment.controllers:
        path = experiment.series_path(row, controller)
        if not os.path.exists(path):
            warn(f"{path}: no such file, {controller} left out of the {experiment.name} figure")
            continue
        log = read_log(path)
        for column in columns:
            log[column]  # raises PlotError naming the file and the column
        series[controller] = log
    if not series:
        names = ", ".join(f"{row}_{c}.csv" for c in experiment.controllers)
        raise PlotError(f"{os.path.join(experiment.folder, 'series')}: none of {names}")
    return series


# ---------------------------------------------------------------------------------------
# labels


def percent_text(rate):
    return f"{100.0 * rate:.0f} %"


def cell_text(cell):
    """'63/100 (63 %) [53, 72]' as the C++ tables write it (the interval in percent)."""
    lo, hi = cell["ci95"]
    return (f"{cell['successes']}/{cell['trials']} ({100.0 * cell['rate']:.0f} %) "
            f"[{100.0 * lo:.0f}, {100.0 * hi:.0f}]")


def cell_title(controller, cell):
    return f"{controller}: {cell_text(cell)}" if cell is not None else f"{controller}: no trials"


def paper_rate(cell):
    """The paper's success rate of a cell, or None."""
    paper = cell.get("paper") if cell is not None else None
    if not paper:
        return None
    if "rate" in paper:
        return float(paper["rate"])
    return paper["successes"] / paper["trials"]


def paper_text(cell):
    paper = cell["paper"]
    if "rate" in paper:
        return percent_text(paper["rate"])
    return f"{paper['successes']}/{paper['trials']}"


SYMBOLS = {"sx": r"$\sigma_x$", "sm": r"$\sigma_m$"}


def short_row_label(row):
    """'sx=0.05 sm=0.2 terrain=no' -> three short lines; other names unchanged."""
    tokens = row.split()
    if len(tokens) < 2 or not all("=" in t for t in tokens):
        return row
    lines = []
    for token in tokens:
        key, value = token.split("=", 1)
        if key == "terrain" and value in ("yes", "no"):
            lines.append("terrain" if value == "yes" else "no terrain")
        else:
            lines.append(f"{SYMBOLS.get(key, key)} = {value}")
    return "\n".join(lines)


def count_text(cells):
    """'n = 100' or 'n = 1-50' over the trials of some cells."""
    counts = sorted({c["trials"] for c in cells})
    if not counts:
        return "n = 0"
    return f"n = {counts[0]}" if len(counts) == 1 else f"n = {counts[0]}\u2013{counts[-1]}"


def error_bars(rates, intervals):
    """matplotlib yerr (2, N) in percent from rates and [lo, hi]; never negative."""
    import numpy as np

    rates = np.asarray(rates, dtype=float)
    lo = np.array([i[0] for i in intervals], dtype=float)
    hi = np.array([i[1] for i in intervals], dtype=float)
    return 100.0 * np.vstack([np.maximum(rates - lo, 0.0), np.maximum(hi - rates, 0.0)])


def fall_text(record):
    if record is None:
        return ""
    if record["success"]:
        return "recovered"
    fall_time = record.get("fall_time")
    return f"fell at {fall_time:.1f} s" if _is_number(fall_time) else "fell"


def top_legend(fig, handles, ncol, rect_top):
    """A legend centred above the panels; the panels are laid out below rect_top."""
    fig.tight_layout(rect=(0.0, 0.0, 1.0, rect_top))
    fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 1.0), ncol=ncol,
               borderaxespad=0.3)


# ---------------------------------------------------------------------------------------
# figures


def velocity_figure(exp):
    import matplotlib.pyplot as plt

    row = exp.rows[0]
    series = read_series(exp, row, ("t", "cmd_vx", "vx"))
    fig, ax = plt.subplots(figsize=(FIG_WIDTH_IN, 2.9))
    t_end = 0.0
    for controller, log in series.items():
        status = fall_text(exp.record(row, controller, 0))
        label = controller if status in ("", "recovered") else f"{controller} ({status})"
        ax.plot(log["t"], log["vx"], color=controller_color(controller, exp.controllers),
                linewidth=1.1, label=label)
        if status.startswith("fell"):
            ax.plot(log["t"][-1], log["vx"][-1], marker="x", markersize=6, linestyle="none",
                    color=controller_color(controller, exp.controllers))
        t_end = max(t_end, float(log["t"][-1]))
    # the command of every controller's run is the same profile; the longest run shows most
    longest = max(series.values(), key=lambda log: log["t"][-1])
    ax.plot(longest["t"], longest["cmd_vx"], color="black", linestyle="--", linewidth=1.2,
            label="command", zorder=5)
    t_start = min(float(log["t"][0]) for log in series.values())
    t_stop = min(VELOCITY_T_MAX, t_end) if t_end > t_start else t_start + 1.0
    ax.set_xlim(t_start, t_stop)
    ax.set_xlabel("time [s]")
    ax.set_ylabel(r"base $v_x$ [m/s]")
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.01), ncol=len(series) + 1,
              borderaxespad=0.0)
    fig.tight_layout()
    return fig


def push_radius(exp, row):
    """R of a random_push row: its parameters, else the force bins' end, else the name."""
    radius = exp.row_parameters(row).get("radius_N")
    if _is_number(radius) and radius > 0:
        return float(radius)
    for controller in exp.controllers:
        cell = exp.cell(row, controller)
        if cell is not None and cell["by_force"] and cell["by_force"][-1]["to"] > 0:
            return float(cell["by_force"][-1]["to"])
    match = re.search(r"R\s*=\s*([0-9]+(?:\.[0-9]*)?)", row)
    if match and float(match.group(1)) > 0:
        return float(match.group(1))
    forces = [math.hypot(r["draws"]["fx"], r["draws"]["fy"]) for r in exp.records
              if r["row"] == row]
    return max(forces + [1.0])


def random_push_figure(exp):
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle

    rows, controllers = exp.rows, exp.controllers
    panel = min(2.45, FIG_WIDTH_IN / len(controllers))
    fig, axes = plt.subplots(len(rows), len(controllers), squeeze=False,
                             figsize=(max(panel * len(controllers), 4.5),
                                      panel * len(rows) + 0.55))
    for i, row in enumerate(rows):
        radius = push_radius(exp, row)
        limit = 1.1 * radius
        for j, controller in enumerate(controllers):
            ax = axes[i][j]
            trials = exp.trials_of(row, controller)
            ok = [(r["draws"]["fx"], r["draws"]["fy"]) for r in trials if r["success"]]
            fell = [(r["draws"]["fx"], r["draws"]["fy"]) for r in trials if not r["success"]]
            ax.add_patch(Circle((0.0, 0.0), radius, fill=False, edgecolor="black",
                                linewidth=0.8, linestyle="--", zorder=1))
            if ok:
                ax.scatter(*zip(*ok), s=11, marker="o", color=RECOVERED_COLOR, linewidths=0,
                           alpha=0.85, zorder=3)
            if fell:
                ax.scatter(*zip(*fell), s=14, marker="x", color=FELL_COLOR, linewidths=0.9,
                           zorder=3)
            ax.axhline(0.0, color="#b0b0b0", linewidth=0.5, zorder=0)
            ax.axvline(0.0, color="#b0b0b0", linewidth=0.5, zorder=0)
            ax.set_xlim(-limit, limit)
            ax.set_ylim(-limit, limit)
            ax.set_aspect("equal")
            ax.set_title(cell_title(controller, exp.cell(row, controller)), fontsize=8)
            cell = exp.cell(row, controller)
            if paper_rate(cell) is not None:
                ax.text(0.02, 0.98, f"paper: {paper_text(cell)}", transform=ax.transAxes,
                        fontsize=7, ha="left", va="top", zorder=4,
                        bbox={"boxstyle": "square,pad=0.15", "facecolor": "white",
                              "edgecolor": "none", "alpha": 0.85})
            if j == 0:
                ax.set_ylabel(f"{row}\n" + r"$f_y$ [N]" if len(rows) > 1 else r"$f_y$ [N]")
            else:
                ax.tick_params(labelleft=False)
            if i == len(rows) - 1:
                ax.set_xlabel(r"$f_x$ [N]")
    handles = [
        Line2D([], [], marker="o", linestyle="none", color=RECOVERED_COLOR, markersize=4.5,
               label="recovered"),
        Line2D([], [], marker="x", linestyle="none", color=FELL_COLOR, markersize=5,
               label="fell"),
        Line2D([], [], color="black", linestyle="--", linewidth=0.8, label=r"$|f| = R$"),
    ]
    top_legend(fig, handles, ncol=3, rect_top=1.0 - 0.3 / fig.get_figheight())
    return fig


def random_push_bins_figure(exp):
    import matplotlib.pyplot as plt
    import numpy as np

    rows, controllers = exp.rows, exp.controllers
    fig, axes = plt.subplots(len(rows), 2, squeeze=False,
                             figsize=(FIG_WIDTH_IN, 2.3 * len(rows) + 0.5))
    kinds = (("by_force", "push magnitude $|f|$ [N]", "by push magnitude"),
             ("by_gait_phase", "gait phase at the push [cycle fraction]", "by gait phase"))
    for i, row in enumerate(rows):
        for k, (key, xlabel, title) in enumerate(kinds):
            ax = axes[i][k]
            edges = None
            for n, controller in enumerate(controllers):
                cell = exp.cell(row, controller)
                if cell is None or not cell[key]:
                    continue
                bins = cell[key]
                edges = edges or [bins[0]["from"]] + [b["to"] for b in bins]
                if not any(b["trials"] > 0 for b in bins):
                    continue
                width = min(b["to"] - b["from"] for b in bins)
                dodge = (n - (len(controllers) - 1) / 2.0) * 0.09 * width
                centers = np.array([(b["from"] + b["to"]) / 2.0 for b in bins]) + dodge
                # an empty bin has no rate: NaN leaves a gap in the line
                rates = np.array([b["rate"] if b["trials"] > 0 else np.nan for b in bins])
                intervals = [b["ci95"] if b["trials"] > 0 else [0.0, 0.0] for b in bins]
                ax.errorbar(centers, 100.0 * rates, yerr=error_bars(rates, intervals),
                            color=controller_color(controller, controllers),
                            marker=controller_marker(controller), markersize=4, linewidth=1.0,
                            capsize=2, elinewidth=0.8, label=controller)
            if edges:
                # the bin edges as thin lines; the tick labels stay round numbers
                ax.set_xticks(edges, minor=True)
                ax.grid(axis="x", which="major", visible=False)
                ax.grid(axis="x", which="minor", visible=True)
                ax.tick_params(axis="x", which="minor", length=0)
                ax.set_xlim(edges[0], edges[-1])
            ax.set_ylim(-4, 104)
            ax.set_yticks([0, 25, 50, 75, 100])
            if i == 0:
                ax.set_title(title, fontsize=9)
            if i == len(rows) - 1:
                ax.set_xlabel(xlabel)
            if k == 0:
                ax.set_ylabel(f"{row}\nsuccess rate [%]" if len(rows) > 1 else "success rate [%]")
            else:
                ax.tick_params(labelleft=False)
    handles = [h for h in axes[0][0].get_legend_handles_labels()[0]]
    if not handles:
        handles = [h for ax in axes.flat for h in ax.get_legend_handles_labels()[0]][:len(controllers)]
    top_legend(fig, handles, ncol=max(len(handles), 1),
               rect_top=1.0 - 0.28 / fig.get_figheight())
    return fig


def sphere_color(sphere):
    lower = sphere.lower()
    if "hand" in lower:
        return OTHER_COLOR
    if lower.startswith("left") or lower.startswith("l_"):
        return LEFT_COLOR
    if lower.startswith("right") or lower.startswith("r_"):
        return RIGHT_COLOR
    return OTHER_COLOR


def contact_schedule_figure(exp):
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.patches import Patch

    row = exp.rows[0]
    series = read_series(exp, row, ("t", "push_fx", "push_fy"))
    spheres_of = {}
    for controller, log in series.items():
        spheres = [n for n in log.names if n not in ("t", "push_fx", "push_fy")]
        if not spheres:
            raise PlotError(f"{log.path}:1: no contact sphere columns between t and push_fx")
        spheres_of[controller] = spheres
    heights = [0.45 + 0.28 * len(s) for s in spheres_of.values()]
    fig, axes = plt.subplots(len(series), 1, sharex=True, squeeze=False,
                             figsize=(FIG_WIDTH_IN, sum(heights) + 0.9),
                             gridspec_kw={"height_ratios": heights})
    push_label = None
    t_lo, t_hi = math.inf, -math.inf
    bar = 0.62
    for ax, (controller, log) in zip(axes[:, 0], series.items()):
        t = log["t"]
        t_lo, t_hi = min(t_lo, float(t[0])), max(t_hi, float(t[-1]))
        pushing = (np.abs(log["push_fx"]) > 0) | (np.abs(log["push_fy"]) > 0)
        for start, width in contact_intervals(t, pushing):
            ax.axvspan(start, start + width, color=PUSH_COLOR, alpha=0.35, linewidth=0,
                       zorder=0)
        if pushing.any() and push_label is None:
            first = int(np.argmax(pushing))
            push_label = (f"push ({log['push_fx'][first]:g}, {log['push_fy'][first]:g}) N")
        spheres = spheres_of[controller]
        for k, sphere in enumerate(spheres):
            y = len(spheres) - 1 - k  # first sphere on top
            on = np.nan_to_num(log[sphere]) > 0.5
            ax.broken_barh(contact_intervals(t, on), (y - bar / 2, bar),
                           facecolors=sphere_color(sphere), edgecolor="none", alpha=0.9,
                           zorder=2)
        ax.set_yticks(range(len(spheres)))
        ax.set_yticklabels(list(reversed(spheres)), fontsize=7)
        ax.set_ylim(-0.6, len(spheres) - 0.4)
        ax.grid(axis="y", visible=False)
        trial = exp.record(row, controller, 0)
        status = fall_text(trial)
        ax.set_title(f"{controller}" + (f": trial 0, {status}" if status else ""), loc="left",
                     fontsize=9)
        if trial is not None and not trial["success"] and _is_number(trial.get("fall_time")):
            ax.axvline(trial["fall_time"], color="black", linestyle=":", linewidth=0.9, zorder=3)
    axes[-1][0].set_xlabel("time [s]")
    axes[-1][0].set_xlim(t_lo, t_hi if t_hi > t_lo else t_lo + 1.0)
    handles = [Patch(color=LEFT_COLOR, label="left"), Patch(color=RIGHT_COLOR, label="right"),
               Patch(color=OTHER_COLOR, label="hand")]
    if push_label:
        handles.append(Patch(color=PUSH_COLOR, alpha=0.35, label=push_label))
    top_legend(fig, handles, ncol=len(handles), rect_top=1.0 - 0.28 / fig.get_figheight())
    return fig


def phase_sweep_figure(exp):
    import matplotlib.pyplot as plt

    panels = [(row, c) for row in exp.rows for c in exp.controllers
              if exp.cell(row, c) is not None]
    fig, axes = plt.subplots(len(panels), 1, sharex=True, squeeze=False,
                             figsize=(FIG_WIDTH_IN, 0.95 * len(panels) + 0.75))
    for ax, (row, controller) in zip(axes[:, 0], panels):
        trials = exp.trials_of(row, controller)
        ok = [r["draws"]["cycle_fraction"] for r in trials if r["success"]]
        fell = [r["draws"]["cycle_fraction"] for r in trials if not r["success"]]
        if ok:
            ax.plot(ok, [1] * len(ok), linestyle="none", marker="o", markersize=4.5,
                    color=RECOVERED_COLOR, markeredgewidth=0)
        if fell:
            ax.plot(fell, [0] * len(fell), linestyle="none", marker="x", markersize=5,
                    color=FELL_COLOR, markeredgewidth=1.0)
        ax.set_yticks([0, 1])
        ax.set_yticklabels(["fell", "recovered"])
        ax.set_ylim(-0.6, 1.6)
        ax.grid(axis="y", visible=False)
        name = controller if len(exp.rows) == 1 else f"{row} / {controller}"
        ax.set_title(cell_title(name, exp.cell(row, controller)), loc="left", fontsize=9)
    axes[-1][0].set_xlim(-0.02, 1.0)
    axes[-1][0].set_xlabel("push start [fraction of the gait cycle]")
    fig.tight_layout()
    return fig


def success_bars_figure(exp, label_of_row, xlabel):
    """Grouped bars: one group per row, one bar per controller, Wilson 95 % error bars, k/n
    above each bar and the paper's rate as a black diamond where the summary has one."""
    import matplotlib.pyplot as plt
    import numpy as np
    from matplotlib.lines import Line2D

    rows, controllers = exp.rows, exp.controllers
    width = 0.8 / len(controllers)
    multiline = any("\n" in label_of_row(r) for r in rows)
    fig, ax = plt.subplots(figsize=(FIG_WIDTH_IN, 3.3 if multiline else 2.9))
    x = np.arange(len(rows), dtype=float)
    paper_used = []
    interval = None
    for n, controller in enumerate(controllers):
        cells = [exp.cell(r, controller) for r in rows]
        where = [i for i, c in enumerate(cells) if c is not None]
        if not where:
            continue
        xs = x[where] + (n - (len(controllers) - 1) / 2.0) * width
        rates = np.array([cells[i]["rate"] for i in where])
        color = controller_color(controller, controllers)
        ax.bar(xs, 100.0 * rates, width * 0.92, color=color, edgecolor="black", linewidth=0.4,
               label=controller, zorder=2)
        interval = ax.errorbar(xs, 100.0 * rates,
                               yerr=error_bars(rates, [cells[i]["ci95"] for i in where]),
                               fmt="none", ecolor="black", elinewidth=0.8, capsize=2, zorder=3,
                               label="Wilson 95 % interval")
        for xi, i in zip(xs, where):
            cell = cells[i]
            ax.text(xi, 100.0 * cell["ci95"][1] + 3.0, f"{cell['successes']}/{cell['trials']}",
                    rotation=90, fontsize=5.5, ha="center", va="bottom", zorder=4)
            rate = paper_rate(cell)
            if rate is not None:
                ax.plot(xi, 100.0 * rate, marker="D", markersize=4.5, color="black",
                        markeredgecolor="white", markeredgewidth=0.5, linestyle="none",
                        zorder=5, clip_on=False)
                paper_used.append(cell["paper"])
    ax.set_xticks(x)
    ax.set_xticklabels([label_of_row(r) for r in rows], fontsize=7.5 if multiline else 8)
    ax.set_xlim(-0.5, len(rows) - 0.5)
    ax.set_ylim(0, 124)
    ax.set_yticks([0, 20, 40, 60, 80, 100])
    ax.set_ylabel("success rate [%]")
    ax.grid(axis="x", visible=False)
    ax.set_xlabel(f"{xlabel} ({count_text(exp.summary['cells'])} trials per bar)")
    # the controllers' bars, then one entry for the (identical) interval markers
    handles = [h for h in ax.get_legend_handles_labels()[0] if h.get_label() in controllers]
    handles.append(interval)
    if paper_used:
        counts = sorted({p["trials"] for p in paper_used if "trials" in p})
        label = PAPER_LABEL + (f" (of {counts[0]} trials)" if len(counts) == 1 else "")
        handles.append(Line2D([], [], marker="D", markersize=4.5, color="black",
                              markeredgecolor="white", markeredgewidth=0.5, linestyle="none",
                              label=label))
    ax.legend(handles=handles, loc="lower left", bbox_to_anchor=(0.0, 1.01), ncol=len(handles),
              borderaxespad=0.0)
    fig.tight_layout()
    return fig


def figures_of(exp):
    """[(stem, figure builder)] of an experiment."""
    if exp.name == "velocity_tracking":
        return [("velocity_tracking", lambda: velocity_figure(exp))]
    if exp.name == "random_push":
        return [("random_push", lambda: random_push_figure(exp)),
                ("random_push_bins", lambda: random_push_bins_figure(exp))]
    if exp.name == "push_schedule":
        return [("contact_schedule", lambda: contact_schedule_figure(exp))]
    if exp.name == "push_phase_sweep":
        return [("push_phase_sweep", lambda: phase_sweep_figure(exp))]
    if exp.name == "uncertainty":
        return [("uncertainty", lambda: success_bars_figure(exp, short_row_label, "condition"))]
    if exp.name == "scenarios":
        return [("scenarios", lambda: success_bars_figure(exp, lambda r: r, "scenario"))]
    raise AssertionError(exp.name)


# ---------------------------------------------------------------------------------------
# output


def save_atomically(fig, out_dir, stem, fmt):
    """Saves to a temporary file next to the target, then renames it into place."""
    target = os.path.join(out_dir, f"{stem}.{fmt}")
    tmp_path = None
    try:
        fd, tmp_path = tempfile.mkstemp(prefix=f".{stem}.", suffix=f".{fmt}.tmp", dir=out_dir)
        with os.fdopen(fd, "wb") as handle:
            # no timestamp in the SVG: the same results give the same file
            metadata = {"Date": None} if fmt == "svg" else None
            fig.savefig(handle, format=fmt, dpi=DPI, bbox_inches="tight", metadata=metadata)
        os.chmod(tmp_path, 0o644)  # mkstemp makes 0600 files; figures are for sharing
        os.replace(tmp_path, target)
    except OSError as e:
        raise PlotError(f"{target}: cannot write: {e.strerror or e}") from None
    finally:
        if tmp_path is not None and os.path.exists(tmp_path):
            os.remove(tmp_path)
    print(f"{PROG}: wrote {target}")


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog=PROG, description="Draw the figures of the batch experiments of cimpc-experiments.")
    parser.add_argument("out_dir", metavar="DIR",
                        help="the --out folder of cimpc-experiments (one folder per experiment)")
    parser.add_argument("--formats", default="png,svg", help="comma list of png,svg")
    args = parser.parse_args(argv)

    try:
        import matplotlib
        matplotlib.use("Agg")  # no display, no GUI toolkit
        import matplotlib.pyplot as plt
        import numpy  # noqa: F401  (fail early with a clear message)
    except ImportError as e:
        fail(f"{e.name or e} is not installed for {sys.executable} (Debian: apt-get install "
             "python3-matplotlib python3-numpy, then run with /usr/bin/python3)")

    try:
        formats = parse_formats(args.formats)
        root = args.out_dir
        if not os.path.isdir(root):
            raise PlotError(f"{root}: no such folder")
        present = [n for n in EXPERIMENTS if os.path.isdir(os.path.join(root, n))]
        if not present:
            raise PlotError(f"{root}: no experiment folder ({', '.join(EXPERIMENTS)}); is it the "
                            "--out folder of cimpc-experiments?")
        experiments = [load_experiment(root, name) for name in present]
        for exp in experiments:
            check_output_folder(exp.folder)
        paper_style()
        # build every figure before writing any, so that bad input writes nothing
        figures = []
        try:
            for exp in experiments:
                for stem, build in figures_of(exp):
                    figures.append((exp.folder, stem, build()))
            for folder, stem, fig in figures:
                for fmt in formats:
                    save_atomically(fig, folder, stem, fmt)
        finally:
            for _, _, fig in figures:
                plt.close(fig)
    except PlotError as e:
        fail(str(e))
    return 0


if __name__ == "__main__":
    sys.exit(main())
