"""towerbench.export: plans in the MRS trajectory loader's layout and as plain CSV, read back and re-scored."""

import json
import sys

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from conftest import ROOT, tool_in_process
from forked import run_py
from towerbench.contract import PlanResult, Status, Trajectory
from towerbench.export.mrs import read_mrs
from towerbench.metrics import evaluate_plan
from towerbench.harness.rundir import load_run, read_row

RUNS = ROOT / "results" / "runs"


def _run(method: str, success: bool, scenario: str = "power_tower_2d4t"):
    for p in sorted((RUNS / scenario / method).glob("seed*/result.json")):
        row = json.loads(p.read_text())
        if row["success"] is success and row["overrides"] == "" and "trajectory.csv" in row["files"]:
            return p.parent
    pytest.skip(f"no committed {method} run with success={success}")


def _export(*args):
    return run_py([sys.executable, "-m", "towerbench.export", *map(str, args)], cwd=ROOT, capture_output=True,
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
    assert all(np.abs(np.diff(r[:, 3])).max() <= 0.2 + 1e-6 for r in rows)  # unwrapped, rate-limited: continuous
    # what a tracker does with it: a smooth curve through the points, here on the run's Ts grid
    t_mrs = np.arange(rows[0].shape[0]) * 0.2
    splines = [CubicSpline(t_mrs, r[:, :3], axis=0) for r in rows]
    p, v, a = (np.stack([s(run.t, i) for s in splines]) for i in range(3))
    m = _score(run.scenario, run.t, p, v, a)
    assert m["stl_satisfied"] and m["collision_free"] and m["separated"] and m["in_workspace"]
    assert m["robustness"] == pytest.approx(run.row["robustness"], abs=0.02)


def test_a_run_that_is_no_solution_is_refused_unless_forced(tmp_path):
    # a time-limited MILP row (every committed rrtstar run succeeds)
    src = _run("stl_milp", False, "power_tower_4d8t")
    proc = _export(src, "--format", "mrs", "--out", tmp_path / "x")
    assert proc.returncode == 2
    assert "not a checked solution" in proc.stderr and "--force" in proc.stderr
    assert not (tmp_path / "x").exists()
    proc = _export(src, "--format", "mrs", "--out", tmp_path / "x", "--force")
    assert proc.returncode == 0, proc.stderr
    assert json.loads((tmp_path / "x" / "export.json").read_text())["forced"] is True


def test_bad_options_and_foreign_folders_are_refused_with_nothing_written(tmp_path, capsys):
    src = _run("stl", True)
    proc = _export(src, "--format", "mrs", "--dt", "0", "--out", tmp_path / "x")  # one case as a fresh process
    assert proc.returncode == 2 and "--dt" in proc.stderr and "0.0" in proc.stderr
    assert not (tmp_path / "x").exists()
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    code, err = tool_in_process(capsys, "towerbench.export", src, "--format", "csv", "--out", mine)
    assert code == 2 and "not an export folder" in err
    assert [p.name for p in mine.iterdir()] == ["notes.txt"]
    # an earlier export is replaced whole
    assert tool_in_process(capsys, "towerbench.export", src, "--format", "mrs", "--dt", 0.5, "--out", tmp_path / "e")[0] == 0
    assert tool_in_process(capsys, "towerbench.export", src, "--format", "csv", "--dt", 0.5, "--out", tmp_path / "e")[0] == 0
    assert sorted(p.name for p in (tmp_path / "e").iterdir()) == ["drone1.csv", "drone2.csv", "export.json"]
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


def test_an_mrs_export_is_read_by_the_loaders_rules_and_names_one_frame(tmp_path):
    import yaml

    src = _run("rrtstar", True)  # RRT* legs reverse at targets: the case whose heading jumped
    run = load_run(src)
    proc = _export(src, "--format", "mrs", "--dt", 0.2, "--out", tmp_path / "mrs")
    assert proc.returncode == 0, proc.stderr
    out = tmp_path / "mrs"
    meta = json.loads((out / "export.json").read_text())
    assert meta["frame_id"] == "world_origin" and "frame world_origin" in proc.stdout
    cfg = yaml.safe_load((out / "trajectory_loader.yaml").read_text())["trajectory"]
    n = run.scenario.n_drones
    assert cfg["frame_id"] == "world_origin" and cfg["dt"] == 0.2 and cfg["loop"] is False and cfg["use_heading"]
    assert cfg["uavs"] == {f"uav{d}": {"filename": f"uav{d}.txt"} for d in range(1, n + 1)}
    for d in range(1, n + 1):
        text = (out / f"uav{d}.txt").read_text()
        assert all(len(line.split(" ")) == 4 for line in text.splitlines()) and "," not in text
        h = read_mrs(out / f"uav{d}.txt")[:, 3]
        # continuous: no jump beyond the rate limit between two samples 0.2 s apart
        assert np.abs(np.diff(h)).max() <= 1.0 * 0.2 + 1e-6
    # the loader's rules: exactly 4 numbers per line, spaces, no header
    good = "1.000000 2.000000 3.000000 0.500000\n"
    (tmp_path / "ok.txt").write_text(good * 2)
    assert read_mrs(tmp_path / "ok.txt").shape == (2, 4)
    for bad, why in (("x y z heading\n" + good, "line 1"), ("1.0,2.0,3.0,0.5\n", "line 1"),
                     (good + "1.0 2.0 3.0 0.5 9.0\n", "line 2"), (good + "1.0 2.0 3.0\n", "line 2"),
                     ("1.0\t2.0\t3.0\t0.5\n", "line 1"), ("", "empty")):
        (tmp_path / "bad.txt").write_text(bad)
        with pytest.raises(ValueError, match=why):
            read_mrs(tmp_path / "bad.txt")
    refused = _export(src, "--format", "mrs", "--frame-id", "my frame", "--out", tmp_path / "other")
    assert refused.returncode == 2 and "--frame-id must be a ROS frame name" in refused.stderr
    assert not (tmp_path / "other").exists()


def test_the_heading_turns_through_a_reversal_instead_of_jumping():
    from towerbench.export.mrs import headings

    dt = 0.2
    v = np.array([[1.0, 0.0, 0.0]] * 5 + [[-1.0, 0.001, 0.0]] * 30)  # straight back: atan2 jumps by ~pi
    h = headings(v, dt)
    assert np.abs(np.diff(h)).max() <= 1.0 * dt + 1e-12
    assert h[-1] == pytest.approx(np.pi, abs=1e-2)  # it got there, turning
    circle = np.array([[np.cos(a), np.sin(a), 0.0] for a in np.linspace(0, 6 * np.pi, 400)])
    hc = headings(circle, 0.05)
    assert np.abs(np.diff(hc)).max() < 0.1 and hc[-1] > 5 * np.pi  # three turns, unwrapped
