"""Tests of plot_run.py on a synthetic walker log (stdlib unittest only).

    /usr/bin/python3 -m unittest discover -s tools/plots -p 'test_*.py' -v
"""

import csv
import json
import math
import os
import shutil
import stat
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

sys.dont_write_bytecode = True  # keep tools/plots free of __pycache__ from this import
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_run  # noqa: E402  (for the unit test of the heading-frame rotation)

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "plot_run.py")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
FIGURES = ("velocity", "gait", "torques")
JOINTS = ("left_hip_pitch", "left_knee", "right_hip_pitch", "right_knee")
SPHERES = ("left_heel", "left_toe", "right_heel", "right_toe")


def heading_frame_velocity(t):
    """The synthetic base velocity in the commanded heading frame at time t."""
    step_period = 0.4
    cmd_vx = min(0.5, 0.25 * t)
    return (cmd_vx + 0.05 * math.sin(2 * math.pi * t / step_period),
            0.03 * math.sin(math.pi * t / step_period))


def write_synthetic_log(path, duration_s=3.0, rate_hz=100, torque_limits=False):
    """A log.csv with the walker's column layout: alternating feet, heel strike then toe,
    a slow turn so that the heading rotation matters."""
    dt = 1.0 / rate_hz
    header = ["t"]
    header += ["q_base_qw", "q_base_qx", "q_base_qy", "q_base_qz", "q_base_x", "q_base_y", "q_base_z"]
    header += [f"q_{j}" for j in JOINTS]
    base_v = ["base_wx", "base_wy", "base_wz", "base_vx", "base_vy", "base_vz"]
    header += [f"v_{n}" for n in base_v] + [f"v_{j}" for j in JOINTS]
    header += [f"tau_{n}" for n in base_v] + [f"tau_{j}" for j in JOINTS]
    header += ["cmd_vx", "cmd_vy", "cmd_wz", "cmd_z0"]
    for s in SPHERES:
        header += [f"f_{s}_x", f"f_{s}_y", f"f_{s}_z"]
    header += ["controller_ms"]
    if torque_limits:
        header += [f"tau_limit_{j}" for j in JOINTS]
    header += ["some_future_column"]  # unknown columns must be tolerated

    step_period = 0.4
    rows = []
    heading = 0.0
    for i in range(int(duration_s * rate_hz)):
        t = i * dt
        cmd_vx, cmd_vy, cmd_wz = min(0.5, 0.25 * t), 0.0, 0.2
        vx_heading, vy_heading = heading_frame_velocity(t)
        # the log stores the base velocity in world: rotate out of the heading frame
        vx_w = math.cos(heading) * vx_heading - math.sin(heading) * vy_heading
        vy_w = math.sin(heading) * vx_heading + math.cos(heading) * vy_heading
        q = [math.cos(heading / 2), 0, 0, math.sin(heading / 2), 0.25 * t * t / 2, 0, 0.9]
        q += [0.3 * math.sin(2 * math.pi * t / (2 * step_period) + k) for k in range(len(JOINTS))]
        v = [0, 0, cmd_wz + 0.02 * math.sin(7 * t), vx_w, vy_w, 0]
        v += [0.5 * math.cos(2 * math.pi * t / (2 * step_period) + k) for k in range(len(JOINTS))]
        tau = [0.0] * 6 + [40 * math.sin(2 * math.pi * t / (2 * step_period) + k) for k in range(len(JOINTS))]
        cmd = [cmd_vx, cmd_vy, cmd_wz, 0.9]
        phase = (t % (2 * step_period)) / (2 * step_period)
        forces = []
        for s in SPHERES:
            # left stance in the first half of the stride, right in the second; heel before toe
            stance = phase < 0.55 if s.startswith("left") else phase >= 0.45
            local = phase if s.startswith("left") else (phase - 0.45) % 1.0
            on = stance and (local < 0.4 if s.endswith("heel") else local > 0.1)
            forces += [2.0, -1.0, 200.0] if on else [0.01, 0.0, 0.2]
        row = [t] + q + v + tau + cmd + forces + [3.5]
        if torque_limits:
            row += [80.0] * len(JOINTS)
        row += [42]
        rows.append(row)
        heading += cmd_wz * dt
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows(rows)


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True,
                          timeout=300)


class PlotRunTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="plot_run_test.")
        self.run_dir = os.path.join(self.tmp, "run")
        os.makedirs(self.run_dir)
        self.log_path = os.path.join(self.run_dir, "log.csv")

    def tearDown(self):
        # restore permissions changed by the unwritable-folder test so rmtree works
        for root, dirs, _ in os.walk(self.tmp):
            for d in dirs:
                os.chmod(os.path.join(root, d), stat.S_IRWXU)
        shutil.rmtree(self.tmp, ignore_errors=True)

    def assert_clean_failure(self, result, must_mention):
        self.assertEqual(result.returncode, 1, result.stderr)
        self.assertIn(must_mention, result.stderr)
        self.assertNotIn("Traceback", result.stderr)

    def assert_figures_written(self, out_dir, result):
        for stem in FIGURES:
            png = os.path.join(out_dir, f"{stem}.png")
            svg = os.path.join(out_dir, f"{stem}.svg")
            self.assertTrue(os.path.isfile(png), f"{png} missing; stderr: {result.stderr}")
            with open(png, "rb") as handle:
                self.assertEqual(handle.read(len(PNG_SIGNATURE)), PNG_SIGNATURE, png)
            self.assertGreater(os.path.getsize(png), 5000, png)
            root = ET.parse(svg).getroot()  # raises if the SVG is not well-formed XML
            self.assertEqual(root.tag.rsplit("}", 1)[-1], "svg", svg)
            self.assertIn(f"plot_run.py: wrote {png}", result.stdout)
            self.assertIn(f"plot_run.py: wrote {svg}", result.stdout)
        # no temporary files left behind by the write-then-rename
        leftovers = [n for n in os.listdir(out_dir) if n.startswith(".")]
        self.assertEqual(leftovers, [])

    def test_figures_without_summary(self):
        write_synthetic_log(self.log_path)
        result = run_script(self.run_dir)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertNotIn("Traceback", result.stderr)
        self.assert_figures_written(self.run_dir, result)

    def test_summary_title_and_out_folder(self):
        write_synthetic_log(self.log_path, torque_limits=True)
        with open(os.path.join(self.run_dir, "summary.json"), "w") as handle:
            json.dump({"scenario": "walk_forward", "controller": "mpc", "fell": True,
                       "duration_s": 2.345, "distance_m": 0.8,
                       "mean_abs_vx_error_hold": 0.04}, handle)
        out_dir = os.path.join(self.tmp, "figures")  # created by the script
        result = run_script(self.run_dir, "--out", out_dir)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assert_figures_written(out_dir, result)
        with open(os.path.join(out_dir, "velocity.svg")) as handle:
            self.assertIn("walk_forward / mpc: FELL after 2.3 s", handle.read())
        # the input folder is left alone when --out is given
        self.assertEqual(sorted(os.listdir(self.run_dir)), ["log.csv", "summary.json"])

    def test_formats_option(self):
        write_synthetic_log(self.log_path)
        result = run_script(self.run_dir, "--formats", "svg")
        self.assertEqual(result.returncode, 0, result.stderr)
        names = sorted(os.listdir(self.run_dir))
        self.assertEqual(names, ["gait.svg", "log.csv", "torques.svg", "velocity.svg"])
        self.assert_clean_failure(run_script(self.run_dir, "--formats", "pdf"), "--formats")

    def test_velocity_is_rotated_into_the_heading_frame(self):
        # 3 s at 0.2 rad/s turns 34 degrees: world and heading frame differ clearly
        write_synthetic_log(self.log_path)
        log = plot_run.read_log(self.log_path)
        vx, vy = plot_run.base_velocity_in_heading_frame(log)
        for i in range(0, len(log["t"]), 37):
            expected_vx, expected_vy = heading_frame_velocity(log["t"][i])
            self.assertAlmostEqual(vx[i], expected_vx, places=6)
            self.assertAlmostEqual(vy[i], expected_vy, places=6)
        world_error = max(abs(log["v_base_vx"][i] - heading_frame_velocity(log["t"][i])[0])
                          for i in range(len(log["t"])))
        self.assertGreater(world_error, 0.05)  # the test would catch a missing rotation

    def test_non_numeric_cell(self):
        write_synthetic_log(self.log_path)
        with open(self.log_path) as handle:
            lines = handle.read().splitlines()
        cells = lines[5].split(",")
        cells[3] = "oops"
        lines[5] = ",".join(cells)
        with open(self.log_path, "w") as handle:
            handle.write("\n".join(lines) + "\n")
        result = run_script(self.run_dir)
        self.assert_clean_failure(result, self.log_path)
        self.assertIn(":6:", result.stderr)  # line 6 of the file (header is line 1)
        self.assertFalse(os.path.exists(os.path.join(self.run_dir, "velocity.png")))

    def test_missing_and_empty_log(self):
        self.assert_clean_failure(run_script(self.run_dir), self.log_path)
        open(self.log_path, "w").close()
        self.assert_clean_failure(run_script(self.run_dir), self.log_path)
        with open(self.log_path, "w") as handle:
            handle.write("t,cmd_vx\n")  # header only
        self.assert_clean_failure(run_script(self.run_dir), self.log_path)

    def test_log_without_contact_forces_writes_nothing(self):
        write_synthetic_log(self.log_path)
        with open(self.log_path, newline="") as handle:
            table = list(csv.reader(handle))
        keep = [i for i, name in enumerate(table[0]) if not name.startswith("f_")]
        with open(self.log_path, "w", newline="") as handle:
            csv.writer(handle).writerows([[row[i] for i in keep] for row in table])
        self.assert_clean_failure(run_script(self.run_dir), self.log_path)
        self.assertEqual(os.listdir(self.run_dir), ["log.csv"])

    def test_ragged_row(self):
        write_synthetic_log(self.log_path)
        with open(self.log_path, "a") as handle:
            handle.write("3.0,1.0\n")
        self.assert_clean_failure(run_script(self.run_dir), self.log_path)

    def test_unwritable_output_folder(self):
        write_synthetic_log(self.log_path)
        out_dir = os.path.join(self.tmp, "read_only")
        os.makedirs(out_dir)
        os.chmod(out_dir, stat.S_IRUSR | stat.S_IXUSR)
        if os.access(out_dir, os.W_OK) and os.geteuid() == 0:
            # root ignores permissions: a path under a regular file is unwritable for anyone
            blocker = os.path.join(self.tmp, "a_file")
            open(blocker, "w").close()
            out_dir = os.path.join(blocker, "figures")
        result = run_script(self.run_dir, "--out", out_dir)
        self.assert_clean_failure(result, out_dir)


if __name__ == "__main__":
    unittest.main()
