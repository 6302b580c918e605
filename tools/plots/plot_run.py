#!/usr/bin/env python3
"""Static figures of one walker run (achilles_walk --out DIR).

Reads DIR/log.csv (and DIR/summary.json when present) and writes velocity, gait and
torques figures as PNG (200 dpi) and SVG:

    python3 tools/plots/plot_run.py DIR [--out OUTDIR] [--formats png,svg]

Only numpy, matplotlib and the standard library are used, so Debian's python3-matplotlib
and python3-numpy are enough.
"""

import argparse
import csv
import json
import math
import os
import sys
import tempfile

PROG = "plot_run.py"
FORMATS = ("png", "svg")
DPI = 200
FIG_WIDTH_IN = 7.0
# a sphere is "in contact" above this force magnitude [N]; below it is solver noise
CONTACT_THRESHOLD_N = 1.0

LEFT_COLOR = "#1f77b4"
RIGHT_COLOR = "#d62728"
OTHER_COLOR = "#7f7f7f"


class PlotError(Exception):
    """A problem the user can fix (bad input, unwritable output); printed without traceback."""


def fail(message):
    print(f"{PROG}: error: {message}", file=sys.stderr)
    sys.exit(1)


# ---------------------------------------------------------------------------------------
# input


class RunLog:
    """The columns of log.csv by name, each a float numpy array."""

    def __init__(self, path, names, columns):
        self.path = path
        self.names = names
        self._columns = columns

    def __contains__(self, name):
        return name in self._columns

    def __getitem__(self, name):
        try:
            return self._columns[name]
        except KeyError:
            raise PlotError(f"{self.path}: missing column '{name}'") from None

    def get(self, name):
        return self._columns.get(name)


def read_log(path):
    """Parses log.csv; every problem becomes a PlotError naming the file and line."""
    import numpy as np

    try:
        handle = open(path, newline="")
    except FileNotFoundError:
        raise PlotError(f"{path}: no such file (is DIR the --out folder of achilles_walk?)")
    except OSError as e:
        raise PlotError(f"{path}: cannot read: {e.strerror}")
    with handle:
        try:
            reader = csv.reader(handle)
            header = next(reader, None)
            if header is None:
                raise PlotError(f"{path}: empty file (no header row)")
            names = [name.strip() for name in header]
            if "t" not in names:
                raise PlotError(f"{path}:1: header has no 't' column (not a walker log?)")
            duplicates = sorted({n for n in names if names.count(n) > 1})
            if duplicates:
                raise PlotError(f"{path}:1: duplicate columns {', '.join(duplicates)}")
            rows = []
            for row in reader:
                line = reader.line_num
                if not row or all(not cell.strip() for cell in row):
                    continue  # a trailing blank line is harmless
                if len(row) != len(names):
                    raise PlotError(
                        f"{path}:{line}: {len(row)} cells, header has {len(names)} columns")
                values = []
                for name, cell in zip(names, row):
                    try:
                        values.append(float(cell))
                    except ValueError:
                        raise PlotError(
                            f"{path}:{line}: column '{name}': not a number: {cell.strip()!r}"
                        ) from None
                rows.append(values)
        except csv.Error as e:
            raise PlotError(f"{path}:{reader.line_num}: malformed CSV: {e}") from None
        except UnicodeDecodeError:
            raise PlotError(f"{path}: not a text file") from None
    if not rows:
        raise PlotError(f"{path}: no data rows (the run logged nothing)")
    table = np.array(rows, dtype=float)
    columns = {name: table[:, i] for i, name in enumerate(names)}
    return RunLog(path, names, columns)


def read_summary(path):
    """summary.json as a dict, or None when absent; a broken one only warns."""
    if not os.path.exists(path):
        return None
    try:
        with open(path) as handle:
            summary = json.load(handle)
    except (OSError, ValueError) as e:
        print(f"{PROG}: warning: {path}: ignored, cannot parse: {e}", file=sys.stderr)
        return None
    if not isinstance(summary, dict):
        print(f"{PROG}: warning: {path}: ignored, not a JSON object", file=sys.stderr)
        return None
    return summary


def summary_title(summary):
    """'scenario / controller: ok' or '... : FELL after X.X s'."""
    scenario = summary.get("scenario", "?")
    controller = summary.get("controller", "?")
    if summary.get("fell"):
        duration = summary.get("duration_s")
        if isinstance(duration, (int, float)) and math.isfinite(duration):
            status = f"FELL after {duration:.1f} s"
        else:
            status = "FELL"
    else:
        status = "ok"
    return f"{scenario} / {controller}: {status}"


def joint_names(log):
    """Names of the actuated joints, from the tau_<joint> columns (base excluded)."""
    return [n[len("tau_"):] for n in log.names
            if n.startswith("tau_") and not n.startswith("tau_base_")
            and not n.startswith("tau_limit_")]


def sphere_names(log):
    """Contact sphere names, from the f_<sphere>_x columns that have _y and _z siblings."""
    spheres = []
    for n in log.names:
        if n.startswith("f_") and n.endswith("_x"):
            sphere = n[len("f_"):-len("_x")]
            if f"f_{sphere}_y" in log and f"f_{sphere}_z" in log:
                spheres.append(sphere)
    return spheres


def commanded_heading(t, wz):
    """Integral of the commanded yaw rate, as the C++ metric computes it (rectangle rule:
    the command of a row holds until the next row)."""
    import numpy as np

    heading = np.zeros_like(t)
    if len(t) > 1:
        heading[1:] = np.cumsum(wz[:-1] * np.diff(t))
    return heading


def base_velocity_in_heading_frame(log):
    """(v_x, v_y) of the base in the commanded heading frame, where the command lives; the
    log's v_base_vx/vy are in world (as the C++ hold-window metric rotates them)."""
    import numpy as np

    # the walker logs the heading it scores against; older logs only have the yaw-rate command
    heading = log["heading"] if "heading" in log else commanded_heading(log["t"], log["cmd_wz"])
    vx_world, vy_world = log["v_base_vx"], log["v_base_vy"]
    cos_h, sin_h = np.cos(heading), np.sin(heading)
    return cos_h * vx_world + sin_h * vy_world, -sin_h * vx_world + cos_h * vy_world


# ---------------------------------------------------------------------------------------
# figures


def paper_style():
    """A clean, paper-like matplotlib style without depending on installed style sheets."""
    import matplotlib as mpl

    mpl.rcParams.update({
        "font.family": "serif",
        "font.size": 9,
        "axes.labelsize": 9,
        "axes.titlesize": 10,
        "legend.fontsize": 8,
        "xtick.labelsize": 8,
        "ytick.labelsize": 8,
        "axes.grid": True,
        "grid.color": "#d0d0d0",
        "grid.linewidth": 0.5,
        "axes.linewidth": 0.8,
        "axes.spines.top": False,
        "axes.spines.right": False,
        "lines.linewidth": 1.2,
        "legend.frameon": True,
        "legend.framealpha": 0.9,
        "legend.edgecolor": "#b0b0b0",
        "svg.fonttype": "none",  # keep text as text in SVG so it stays editable
        "svg.hashsalt": "cimpc",  # fixed element ids: same log, same SVG bytes
        "savefig.dpi": DPI,
    })


def velocity_figure(log, summary):
    import matplotlib.pyplot as plt

    t = log["t"]
    vx_heading, vy_heading = base_velocity_in_heading_frame(log)

    fig, (ax_v, ax_w) = plt.subplots(2, 1, sharex=True, figsize=(FIG_WIDTH_IN, 4.2),
                                     gridspec_kw={"height_ratios": [3, 2]})
    ax_v.plot(t, log["cmd_vx"], color="black", linestyle="--", label=r"$v_x$ commanded")
    ax_v.plot(t, vx_heading, color=LEFT_COLOR, label=r"$v_x$ measured")
    ax_v.plot(t, log["cmd_vy"], color="#888888", linestyle="--", linewidth=0.9,
              label=r"$v_y$ commanded")
    ax_v.plot(t, vy_heading, color="#9ecae1", linewidth=0.9, label=r"$v_y$ measured")
    ax_v.set_ylabel("base velocity [m/s]")
    ax_v.legend(loc="best", ncol=2)

    ax_w.plot(t, log["cmd_wz"], color="black", linestyle="--", label=r"$\omega_z$ commanded")
    ax_w.plot(t, log["v_base_wz"], color=LEFT_COLOR, label=r"$\omega_z$ measured")
    ax_w.set_ylabel("yaw rate [rad/s]")
    ax_w.set_xlabel("time [s]")
    ax_w.legend(loc="best", ncol=2)
    ax_w.set_xlim(t[0], t[-1] if t[-1] > t[0] else t[0] + 1.0)

    if summary is not None:
        ax_v.set_title(summary_title(summary))
    fig.tight_layout()
    return fig


def sphere_color(sphere):
    lower = sphere.lower()
    if lower.startswith("left") or lower.startswith("l_"):
        return LEFT_COLOR
    if lower.startswith("right") or lower.startswith("r_"):
        return RIGHT_COLOR
    return OTHER_COLOR


def contact_intervals(t, in_contact):
    """(start, width) spans where in_contact holds; a sample covers until the next one."""
    import numpy as np

    step = float(np.median(np.diff(t))) if len(t) > 1 else 1.0
    sample_ends = np.append(t[1:], t[-1] + step)
    spans = []
    start = None
    for i, on in enumerate(in_contact):
        if on and start is None:
            start = t[i]
        if start is not None and (not on or i == len(t) - 1):
            end = t[i] if not on else sample_ends[i]
            spans.append((start, end - start))
            start = None
    return spans


def gait_figure(log):
    import matplotlib.pyplot as plt
    import numpy as np

    t = log["t"]
    spheres = sphere_names(log)
    if not spheres:
        raise PlotError(f"{log.path}: no f_<sphere>_x/_y/_z columns, cannot draw the gait")
    row_height = 0.6
    fig, ax = plt.subplots(figsize=(FIG_WIDTH_IN, 0.9 + 0.35 * len(spheres)))
    touchdown_label_used = False
    # first sphere on top, as a reader scans a table
    for row, sphere in enumerate(spheres):
        y = len(spheres) - 1 - row
        force = np.sqrt(log[f"f_{sphere}_x"] ** 2 + log[f"f_{sphere}_y"] ** 2
                        + log[f"f_{sphere}_z"] ** 2)
        in_contact = np.nan_to_num(force) > CONTACT_THRESHOLD_N
        ax.broken_barh(contact_intervals(t, in_contact), (y - row_height / 2, row_height),
                       facecolors=sphere_color(sphere), edgecolor="none", alpha=0.85)
        # touchdowns: off -> on; a sphere already on at the first sample did not touch down
        touchdowns = t[1:][in_contact[1:] & ~in_contact[:-1]]
        ax.plot(touchdowns, np.full(len(touchdowns), y + row_height / 2), linestyle="none",
                marker="v", markersize=3.5, color="black",
                label=None if touchdown_label_used else "touchdown")
        touchdown_label_used = touchdown_label_used or len(touchdowns) > 0
    ax.set_yticks(range(len(spheres)))
    ax.set_yticklabels(list(reversed(spheres)))
    ax.set_ylim(-0.7, len(spheres) - 0.3)
    ax.grid(axis="y", visible=False)
    ax.set_xlabel("time [s]")
    ax.set_xlim(t[0], t[-1] if t[-1] > t[0] else t[0] + 1.0)
    ax.set_title(f"contact schedule (|f| > {CONTACT_THRESHOLD_N:g} N)", loc="left")
    if touchdown_label_used:
        ax.legend(loc="lower right", bbox_to_anchor=(1.0, 1.0), borderaxespad=0.2)
    fig.tight_layout()
    return fig


def joint_side_and_kind(joint):
    """('left', 'knee_pitch_joint') for 'left_knee_pitch_joint'; side None if unsided."""
    for side in ("left", "right"):
        if joint.startswith(side + "_"):
            return side, joint[len(side) + 1:]
    return None, joint


def legend_label(joint):
    # every Achilles joint ends in _joint; the suffix only widens the legend
    return joint[:-len("_joint")] if joint.endswith("_joint") else joint


def torques_figure(log):
    import matplotlib.pyplot as plt
    import numpy as np

    t = log["t"]
    joints = joint_names(log)
    if not joints:
        raise PlotError(f"{log.path}: no tau_<joint> columns, cannot draw the torques")
    # normalize only when every joint has a limit, so that all lines share one unit
    limits = {j: log.get(f"tau_limit_{j}") for j in joints}
    normalized = all(limit is not None for limit in limits.values())

    fig, ax = plt.subplots(figsize=(FIG_WIDTH_IN, 3.6))
    # the same joint of both legs shares a color; the side sets the line style
    palette = plt.get_cmap("tab10" if len(joints) <= 20 else "tab20")
    color_of_kind = {}
    for joint in joints:
        side, kind = joint_side_and_kind(joint)
        color = color_of_kind.setdefault(kind, palette(len(color_of_kind) % palette.N))
        tau = log[f"tau_{joint}"]
        if normalized:
            limit = np.abs(limits[joint])
            with np.errstate(divide="ignore", invalid="ignore"):
                tau = np.where(limit > 0, tau / limit, np.nan)
        ax.plot(t, tau, linewidth=0.7, color=color,
                linestyle="--" if side == "right" else "-", label=legend_label(joint))
    if normalized:
        ax.axhline(1.0, color="black", linewidth=0.6, linestyle=":")
        ax.axhline(-1.0, color="black", linewidth=0.6, linestyle=":")
        ax.set_ylabel(r"torque / limit [-]")
    else:
        ax.set_ylabel(r"joint torque [N m]")
    ax.set_xlabel("time [s]")
    ax.set_xlim(t[0], t[-1] if t[-1] > t[0] else t[0] + 1.0)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=6,
              ncol=1 if len(joints) <= 20 else 2, borderaxespad=0.0)
    fig.tight_layout()
    return fig


# ---------------------------------------------------------------------------------------
# output


def check_output_folder(out_dir):
    if not os.path.isdir(out_dir):
        try:
            os.makedirs(out_dir, exist_ok=True)
        except OSError as e:
            raise PlotError(f"{out_dir}: cannot create output folder: {e.strerror}")
    # os.access can be wrong (root, ACLs); trying to create a file is the real check
    try:
        probe_fd, probe_path = tempfile.mkstemp(prefix=".plot_run.", dir=out_dir)
    except OSError as e:
        raise PlotError(f"{out_dir}: output folder is not writable: {e.strerror}")
    os.close(probe_fd)
    os.remove(probe_path)


def save_atomically(fig, out_dir, stem, fmt):
    """Saves to a temporary file next to the target, then renames it into place, so that a
    crash or a reader never sees a half-written figure."""
    target = os.path.join(out_dir, f"{stem}.{fmt}")
    fd, tmp_path = tempfile.mkstemp(prefix=f".{stem}.", suffix=f".{fmt}.tmp", dir=out_dir)
    try:
        with os.fdopen(fd, "wb") as handle:
            # no timestamp in the SVG, so that re-plotting the same log gives the same file
            metadata = {"Date": None} if fmt == "svg" else None
            fig.savefig(handle, format=fmt, dpi=DPI, bbox_inches="tight", metadata=metadata)
        os.chmod(tmp_path, 0o644)  # mkstemp makes 0600 files; figures are for sharing
        os.replace(tmp_path, target)
    except OSError as e:
        raise PlotError(f"{target}: cannot write: {e.strerror or e}") from None
    finally:
        if os.path.exists(tmp_path):
            os.remove(tmp_path)
    print(f"{PROG}: wrote {target}")


def parse_formats(text):
    formats = [f.strip().lower() for f in text.split(",") if f.strip()]
    unknown = [f for f in formats if f not in FORMATS]
    if not formats or unknown:
        raise PlotError(f"--formats: expected a comma list of {','.join(FORMATS)}, got '{text}'")
    return list(dict.fromkeys(formats))  # keep order, drop repeats


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog=PROG, description="Draw velocity, gait and torque figures of one walker run.")
    parser.add_argument("run_dir", metavar="DIR", help="folder with log.csv (and summary.json)")
    parser.add_argument("--out", metavar="OUTDIR", help="output folder (default: DIR)")
    parser.add_argument("--formats", default="png,svg", help="comma list of png,svg")
    args = parser.parse_args(argv)

    try:
        import matplotlib
        matplotlib.use("Agg")  # no display, no GUI toolkit
        import matplotlib.pyplot as plt
        import numpy  # noqa: F401  (fail early with a clear message)
    except ImportError as e:
        # a pyenv/venv python3 on PATH often lacks them while /usr/bin/python3 has them
        fail(f"{e.name or e} is not installed for {sys.executable} (Debian: apt-get install "
             "python3-matplotlib python3-numpy, then run with /usr/bin/python3)")

    try:
        formats = parse_formats(args.formats)
        log = read_log(os.path.join(args.run_dir, "log.csv"))
        summary = read_summary(os.path.join(args.run_dir, "summary.json"))
        out_dir = args.out if args.out else args.run_dir
        check_output_folder(out_dir)
        paper_style()
        # build every figure before writing any, so a log unfit for one figure writes none
        figures = []
        try:
            figures.append(("velocity", velocity_figure(log, summary)))
            figures.append(("gait", gait_figure(log)))
            figures.append(("torques", torques_figure(log)))
            for stem, fig in figures:
                for fmt in formats:
                    save_atomically(fig, out_dir, stem, fmt)
        finally:
            for _, fig in figures:
                plt.close(fig)
    except PlotError as e:
        fail(str(e))
    return 0


if __name__ == "__main__":
    sys.exit(main())
