"""towerbench.export: plans in the MRS trajectory loader's layout and as plain CSV, read back and re-scored."""

import json
import subprocess
import sys

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from conftest import ROOT
from towerbench.contract import PlanResult, Status, Trajectory
from towerbench.export.mrs import read_mrs
from towerbench.metrics import evaluate_plan
from towerbench.harness.rundir import load_run, read_row

RUNS = ROOT / "results" / "runs"


def _run(method: str, success: bool):
    for p in sorted((RUNS / "power_tower_2d4t" / method).glob("seed*/result.json")):
        row = json.loads(p.read_text())
        if row["success"] is success and row["overrides"] == "" and "trajectory.csv" in row["files"]:
            return p.parent
    pytest.skip(f"no committed {method} run with success={success}")


def _export(*args):
    return subprocess.run([sys.executable, "-m", "towerbench.export", *map(str, args)], cwd=ROOT, capture_output=True,
                          text=True, timeout=120)


def _score(scn, t, p, v, a):
    return evaluate_plan(scn, PlanResult(Status.SOLVED, Trajectory(t, p, v, a), "exported"))[1]


def test_a_csv_export_at_ts_scores_as_the_run_did(tmp_path):
    src = _run("stl", True)
    run = load_run(src)
    proc = _export(src, "--format", "csv", "--dt", run.t[1] - run.t[0], "--out", tmp_path / "csv")
    assert proc.returncode == 0, proc.stderr
    meta = json.loads((tmp_path / "csv" / "export.json").read_text())
    assert meta["units"]["position"] == "m" and "z up" in meta["frame"]
    assert meta["source"]["row_sha256"] == read_row(src)["row_sha256"]
    arr = [np.loadtxt(tmp_path / "csv" / f"drone{d + 1}.csv", delimiter=",", skiprows=1)
           for d in range(run.scenario.n_drones)]
    t = arr[0][:, 0]
    p, v, a = (np.stack([x[:, cols] for x in arr]) for cols in (slice(1, 4), slice(4, 7), slice(7, 10)))
    np.testing.assert_allclose(t, run.t, atol=1e-9)
    m = _score(run.scenario, t, p, v, a)
    assert m["success"]
    assert m["robustness"] == pytest.approx(run.row["robustness"], abs=1e-5)


def test_an_mrs_export_read_back_still_meets_the_mission(tmp_path):
    src = _run("stl", True)
    run = load_run(src)
    proc = _export(src, "--format", "mrs", "--dt", 0.2, "--out", tmp_path / "mrs")
    assert proc.returncode == 0, proc.stderr
    files = sorted((tmp_path / "mrs").glob("uav*.txt"))
    assert [f.name for f in files] == [f"uav{d + 1}.txt" for d in range(run.scenario.n_drones)]
    rows = [read_mrs(f) for f in files]
    T = run.t[-1]
    assert all(r.shape == (round(T / 0.2) + 1, 4) for r in rows)  # x y z heading every 0.2 s, 0..T
    assert all(np.all(np.abs(r[:, 3]) <= np.pi) for r in rows)
    # what a tracker does with it: a smooth curve through the points, here on the run's Ts grid
    t_mrs = np.arange(rows[0].shape[0]) * 0.2
    splines = [CubicSpline(t_mrs, r[:, :3], axis=0) for r in rows]
    p, v, a = (np.stack([s(run.t, i) for s in splines]) for i in range(3))
    m = _score(run.scenario, run.t, p, v, a)
    assert m["stl_satisfied"] and m["collision_free"] and m["separated"] and m["in_workspace"]
    assert m["robustness"] == pytest.approx(run.row["robustness"], abs=0.02)


def test_a_run_that_is_no_solution_is_refused_unless_forced(tmp_path):
    src = _run("stl_milp", False)  # a time-limited MILP incumbent (every committed rrtstar run succeeds)
    proc = _export(src, "--format", "mrs", "--out", tmp_path / "x")
    assert proc.returncode == 2
    assert "not a checked solution" in proc.stderr and "--force" in proc.stderr
    assert not (tmp_path / "x").exists()
    proc = _export(src, "--format", "mrs", "--out", tmp_path / "x", "--force")
    assert proc.returncode == 0, proc.stderr
    assert json.loads((tmp_path / "x" / "export.json").read_text())["forced"] is True


def test_bad_options_and_foreign_folders_are_refused_with_nothing_written(tmp_path):
    src = _run("stl", True)
    proc = _export(src, "--format", "mrs", "--dt", "0", "--out", tmp_path / "x")
    assert proc.returncode == 2 and "--dt" in proc.stderr and "0.0" in proc.stderr
    assert not (tmp_path / "x").exists()
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    proc = _export(src, "--format", "csv", "--out", mine)
    assert proc.returncode == 2 and "not an export folder" in proc.stderr
    assert [p.name for p in mine.iterdir()] == ["notes.txt"]
    # an earlier export is replaced whole
    assert _export(src, "--format", "mrs", "--dt", 0.5, "--out", tmp_path / "e").returncode == 0
    assert _export(src, "--format", "csv", "--dt", 0.5, "--out", tmp_path / "e").returncode == 0
    assert sorted(p.name for p in (tmp_path / "e").iterdir()) == ["drone1.csv", "drone2.csv", "export.json"]
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []
