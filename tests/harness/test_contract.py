"""The contract's claim fields: any method may state a robustness, a gap and anytime progress; the harness
records them as the method's words, from these fields only, and judges the plan by its own checks."""

import json
import os
import sys

import pandas as pd

from conftest import ROOT
from forked import run_py

ENV = dict(os.environ, PYTHONPATH=str(ROOT / "tests"))


def test_claims_are_recorded_as_the_methods_words_and_never_trusted(tmp_path):
    proc = run_py([sys.executable, "-m", "towerbench", "--config-dir", str(ROOT / "tests" / "conf"),
                   "scenario=power_tower_2d4t_short", "method=claiming_hover", f"runs_dir={tmp_path}"],
                  cwd=ROOT, capture_output=True, text=True, timeout=300, env=ENV)
    assert proc.returncode == 3, proc.stderr  # held at home: not a solution, whatever it claims
    run = next(tmp_path.glob("power_tower_2d4t_short/claiming_hover/seed0-*"))
    row = json.loads((run / "result.json").read_text())
    assert row["solver_robustness"] == 0.75 and row["mip_gap"] == 0.125
    assert row["robustness"] < 0 and row["success"] is False  # the harness's exact robustness decides
    assert "progress.csv" in row["files"]  # vouched for like the trajectory
    progress = pd.read_csv(run / "progress.csv", keep_default_na=False)
    assert list(progress.columns) == ["time_s", "claimed_robustness", "best_cost", "bound", "infeasibility", "phase"]
    # report_anytime's points (timed by the harness: at once) and PlanResult.progress's pairs, by time;
    # a value not given is an empty cell, never 0; the point of only NaN and text is dropped
    assert progress.drop(columns="time_s").values.tolist() == [
        ["0.5", "", "1", "", "start, then hover"], ["", "2", "", "0", "done"],
        ["0.25", "", "", "", "progress"], ["0.75", "", "", "", "progress"]]
    t = progress["time_s"].astype(float).tolist()
    assert 0 <= t[0] <= t[1] < 0.5 and t[2:] == [0.5, 1.0]


def test_a_method_that_claims_nothing_has_nan_claims_and_no_progress(tmp_path):
    proc = run_py([sys.executable, "-m", "towerbench", "--config-dir", str(ROOT / "tests" / "conf"),
                   "scenario=power_tower_2d4t_short", "method=hover", f"runs_dir={tmp_path}"],
                  cwd=ROOT, capture_output=True, text=True, timeout=300, env=ENV)
    assert proc.returncode == 3, proc.stderr
    run = next(tmp_path.glob("power_tower_2d4t_short/hover/seed0-*"))
    row = json.loads((run / "result.json").read_text())
    assert row["solver_robustness"] is None and row["mip_gap"] is None  # NaN in the row, null in JSON
    assert not (run / "progress.csv").exists() and "progress.csv" not in row["files"]


def test_report_anytime_records_only_inside_a_plan_and_recorders_do_not_nest():
    import pytest

    from towerbench.contract import anytime_active, recording_anytime, report_anytime

    report_anytime(robustness=1.0)  # outside a recorder: nothing, and no error
    assert not anytime_active()
    with recording_anytime() as rec:
        assert anytime_active()
        report_anytime(robustness=1.0, phase="a")
        report_anytime(bound=float("inf"))  # not finite: no point
        with pytest.raises(RuntimeError, match="already being recorded"):
            with recording_anytime():
                pass
        report_anytime(cost=3, phase="b")
    assert not anytime_active()
    assert [(p.claimed_robustness, p.best_cost, p.phase) for p in rec.points] == [(1.0, None, "a"), (None, 3.0, "b")]
    assert 0 <= rec.points[0].time_s <= rec.points[1].time_s
