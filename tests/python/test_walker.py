"""The walker and the experiment runner from Python against the C++ programs."""
import csv
import json
import os
import subprocess
import threading

import numpy as np
import pytest

import cimpc


def test_short_walk_equals_achilles_walk(tmp_path):
    result = cimpc.walk("walk", "proposed", duration=0.6, seed=3)
    summary = result.summary
    assert summary["scenario"] == "walk" and summary["controller"] == "proposed"
    assert summary["fell"] is False and summary["duration_s"] == pytest.approx(0.6)
    log = result.log
    T = len(log["t"])
    model = cimpc.load_urdf(cimpc.ACHILLES_URDF)
    assert T > 10
    assert log["q"].shape == (T, model.nq) and log["tau"].shape == (T, model.nv)
    ns = len(result.sphere_names)
    assert log["contact_force"].shape == (T, ns, 3) and log["normal_force"].shape == (T, ns)
    assert len(result.replans["t"]) > 0 and result.replans["iterations"].min() >= 1
    table = result.log_table
    assert table.shape == (T, len(result.log_columns))
    columns = result.log_columns
    np.testing.assert_array_equal(table[:, columns.index("q_base_z")], log["q"][:, 6])
    frame = result.to_dataframe()
    assert list(frame.columns) == columns and len(frame) == T

    # the same run by the C++ program writes the same log (nine digits) and summary
    program = os.environ.get("CIMPC_ACHILLES_WALK")
    assert program, "CIMPC_ACHILLES_WALK is not set: run the tests through ctest"
    out = tmp_path / "cli"
    subprocess.run([program, "--scenario", "walk", "--controller", "proposed", "--duration", "0.6", "--seed", "3",
                    "--quiet", "--out", str(out)], check=True, capture_output=True)
    with open(out / "log.csv") as f:
        rows = list(csv.reader(f))
    assert rows[0] == columns
    timing = columns.index("controller_ms")
    cli = np.array([[float(x) for x in r] for r in rows[1:]])
    np.testing.assert_allclose(np.delete(cli, timing, axis=1), np.delete(table, timing, axis=1), rtol=1e-8, atol=1e-9)
    with open(out / "summary.json") as f:
        cli_summary = json.load(f)
    untimed = [k for k in summary if "ms" not in k and k != "real_time_factor"]
    assert {k: summary[k] for k in untimed} == {k: cli_summary[k] for k in untimed}
    result.write(str(tmp_path / "py"))
    assert (tmp_path / "py" / "log.csv").read_text().splitlines()[0] == ",".join(columns)


def test_walks_run_in_parallel_threads():
    ticks = 0
    results = {}
    worker = threading.Thread(target=lambda: results.update(r=cimpc.walk("stand", "hlip", duration=0.5)))
    worker.start()
    while worker.is_alive():
        ticks += 1
    worker.join()
    assert results["r"].summary["fell"] is False
    assert ticks > 1000, f"the main thread ran only {ticks} times during the walk: the GIL was held"


def test_walker_errors(tmp_path):
    with pytest.raises(cimpc.ConfigError, match="scenario"):
        cimpc.walk("moonwalk")
    with pytest.raises(cimpc.ConfigError, match="controller"):
        cimpc.walk("walk", "telepathy", duration=0.1)
    with pytest.raises(cimpc.ConfigError, match=r"duration must be in \(0, 3600\] s, got -1"):
        cimpc.walk(duration=-1)
    with pytest.raises(cimpc.ConfigError, match="duration must be in"):
        cimpc.walk(duration=float("nan"))
    bad = tmp_path / "bad.yaml"
    bad.write_text("hlip:\n  ux_max: -1\n")
    with pytest.raises(cimpc.YamlError, match="ux_max") as error:
        cimpc.walk(configs=[cimpc.WALKER_SETTINGS, str(bad)], duration=0.1)
    assert error.value.file == str(bad) and error.value.line == 2
    with pytest.raises(cimpc.Error, match="missing.yaml"):
        cimpc.walk(robot=str(tmp_path / "missing.yaml"), duration=0.1)


def test_experiment_runs_as_the_cpp_runner(tmp_path):
    args = dict(controllers=["hlip"], trials=1)
    summaries = cimpc.run_experiment("velocity_tracking", str(tmp_path / "py"), **args)
    assert list(summaries) == ["velocity_tracking"]
    summary = summaries["velocity_tracking"]
    assert summary["controllers"] == ["hlip"]
    program = os.environ.get("CIMPC_EXPERIMENTS")
    assert program, "CIMPC_EXPERIMENTS is not set: run the tests through ctest"
    subprocess.run([program, "--experiment", "velocity_tracking", "--controllers", "hlip", "--trials", "1", "--quiet",
                    "--out", str(tmp_path / "cli")], check=True, capture_output=True)
    py_trials = (tmp_path / "py" / "velocity_tracking" / "trials.jsonl").read_text()
    cli_trials = (tmp_path / "cli" / "velocity_tracking" / "trials.jsonl").read_text()
    assert py_trials == cli_trials
    with pytest.raises(cimpc.ConfigError, match="unknown experiment 'nope'"):
        cimpc.run_experiment("nope", str(tmp_path / "x"))
