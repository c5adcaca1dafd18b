"""towerbench.export.ompl: sweeps in OMPL's benchmark log format, read by OMPL's own tool into Planner Arena's database."""

import sqlite3
import sys
from pathlib import Path

import pandas as pd
import pytest

from conftest import ROOT
from forked import run_py
from towerbench.report.frame import replicates, variants

TOOL = Path(sys.executable).parent / "ompl_benchmark_statistics"  # shipped in the ompl wheel


def _export(*args):
    return run_py([sys.executable, "-m", "towerbench.export_ompl", *map(str, args)], cwd=ROOT,
                  capture_output=True, text=True, timeout=300)


def test_ompls_tool_reads_the_export_into_the_database_planner_arena_loads(tmp_path):
    if not TOOL.exists():
        pytest.skip(f"{TOOL} is not installed")
    proc = _export(ROOT / "results" / "runs.csv", "--out", tmp_path / "tb.log")
    assert proc.returncode == 0, proc.stderr
    logs = sorted(tmp_path.glob("tb.*.log"))
    df = pd.read_csv(ROOT / "results" / "runs.csv")
    assert [p.name for p in logs] == [f"tb.{s}.log" for s in sorted(df["scenario"].unique())]
    db = tmp_path / "tb.db"
    tool = run_py([sys.executable, str(TOOL), *map(str, logs), "-d", str(db)], capture_output=True,
                  text=True, timeout=300)
    assert tool.returncode == 0, tool.stderr
    con = sqlite3.connect(db)
    got = pd.read_sql_query(
        "SELECT e.name AS scenario, p.name AS planner, r.time, r.solved, r.correct_solution, r.cost, r.seed, "
        "r.robustness FROM runs r JOIN experiments e ON e.id = r.experimentid "
        "JOIN plannerConfigs p ON p.id = r.plannerid", con)
    assert set(got["scenario"]) == set(df["scenario"])
    for method in ("stl", "rrtstar"):
        want = replicates(df[(df["scenario"] == "power_tower_2d4t") & (df["method"] == method)
                             & (variants(df) == "")]).sort_values("seed")
        mine = got[(got["scenario"] == "power_tower_2d4t") & (got["planner"] == method)].sort_values("seed")
        assert len(mine) == len(want) > 0
        assert list(mine["seed"]) == list(want["seed"])
        assert mine["time"].tolist() == pytest.approx(want["runtime_s"].tolist())
        assert mine["cost"].tolist() == pytest.approx(want["path_length_m"].tolist())
        assert mine["robustness"].tolist() == pytest.approx(want["robustness"].tolist())
        assert mine["correct_solution"].tolist() == want["success"].astype(str).str.lower().eq("true").astype(int).tolist()
    # the views Planner Arena reads were made
    views = {r[0] for r in con.execute("SELECT name FROM sqlite_master WHERE type = 'view'")}
    assert "bestPlannerConfigsPerExperiment" in views
    # a variant is its own planner
    assert any(p.startswith("stl [flight=") for p in got["planner"])


def test_bad_input_is_an_error_with_nothing_written(tmp_path):
    empty = tmp_path / "runs.csv"
    empty.write_text("scenario,method\n")
    proc = _export(empty, "--out", tmp_path / "x.log")
    assert proc.returncode == 2 and "lacks columns" in proc.stderr
    proc = _export(tmp_path / "nothing", "--out", tmp_path / "x.log")
    assert proc.returncode == 2 and "no such" in proc.stderr
    assert not list(tmp_path.glob("x*.log"))


def test_anytime_data_fills_the_progress_table(tmp_path):
    """A method's PlanResult.progress (saved as progress.csv) is OMPL's progress block, read into the database."""
    import os

    if not TOOL.exists():
        pytest.skip(f"{TOOL} is not installed")
    runs = tmp_path / "runs"
    env = dict(os.environ, PYTHONPATH=str(ROOT / "tests"))
    for method in ("claiming_hover", "hover"):
        proc = run_py([sys.executable, "-m", "towerbench", "-m", "--config-dir", str(ROOT / "tests" / "conf"),
                       "scenario=power_tower_2d4t_short", f"method={method}", "seed=0,1",
                       f"runs_dir={runs}"], cwd=ROOT, capture_output=True, text=True, timeout=300, env=env)
        assert proc.returncode == 0, proc.stderr
    proc = _export(runs, "--out", tmp_path / "tb.log")
    assert proc.returncode == 0, proc.stderr
    log = (tmp_path / "tb.log").read_text()
    # claiming_hover's block only, with each property one of its runs gave
    assert log.count("progress properties for each run") == 1
    assert "5 progress properties for each run\ntime REAL\nclaimed robustness REAL\nbest cost REAL\nbound REAL\n" \
        "infeasibility REAL\n" in log
    db = tmp_path / "tb.db"
    tool = run_py([sys.executable, str(TOOL), str(tmp_path / "tb.log"), "-d", str(db)], capture_output=True,
                  text=True, timeout=300)
    assert tool.returncode == 0, tool.stderr
    got = pd.read_sql_query("SELECT p.name AS planner, g.time, g.claimed_robustness, g.best_cost, g.bound "
                            "FROM progress g JOIN runs r ON r.id = g.runid JOIN plannerConfigs p ON p.id = r.plannerid "
                            "ORDER BY g.time", sqlite3.connect(db))
    # the hover seeds are one replicate (the same trajectory) and so are claiming_hover's: one run each;
    # a property a point did not give is NULL, never 0
    assert got["planner"].eq("claiming_hover").all() and len(got) == 4
    rec = got.drop(columns=["planner", "time"]).astype(object).where(got.notna().drop(columns=["planner", "time"]),
                                                                     None).values.tolist()
    assert rec == [[0.5, None, 1.0], [None, 2.0, None], [0.25, None, None], [0.75, None, None]]
    assert got["time"].tolist()[2:] == [0.5, 1.0]
