"""The contract's claim fields: any method may state a robustness, a gap and anytime progress; the harness
records them as the method's words, from these fields only, and judges the plan by its own checks."""

import json
import os
import subprocess
import sys

import pandas as pd

from conftest import ROOT

ENV = dict(os.environ, PYTHONPATH=str(ROOT / "tests"))


def test_claims_are_recorded_as_the_methods_words_and_never_trusted(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "towerbench", "--config-dir", str(ROOT / "tests" / "conf"),
                           "scenario=power_tower_2d4t_short", "method=claiming_hover", f"runs_dir={tmp_path}"],
                          cwd=ROOT, capture_output=True, text=True, timeout=300, env=ENV)
    assert proc.returncode == 3, proc.stderr  # held at home: not a solution, whatever it claims
    run = next(tmp_path.glob("power_tower_2d4t_short/claiming_hover/seed0-*"))
    row = json.loads((run / "result.json").read_text())
    assert row["solver_robustness"] == 0.75 and row["mip_gap"] == 0.125
    assert row["robustness"] < 0 and row["success"] is False  # the harness's exact robustness decides
    assert "progress.csv" in row["files"]  # vouched for like the trajectory
    progress = pd.read_csv(run / "progress.csv")
    assert list(progress.columns) == ["time_s", "claimed_robustness"]
    assert progress.values.tolist() == [[0.5, 0.25], [1.0, 0.75]]


def test_a_method_that_claims_nothing_has_nan_claims_and_no_progress(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "towerbench", "--config-dir", str(ROOT / "tests" / "conf"),
                           "scenario=power_tower_2d4t_short", "method=hover", f"runs_dir={tmp_path}"],
                          cwd=ROOT, capture_output=True, text=True, timeout=300, env=ENV)
    assert proc.returncode == 3, proc.stderr
    run = next(tmp_path.glob("power_tower_2d4t_short/hover/seed0-*"))
    row = json.loads((run / "result.json").read_text())
    assert row["solver_robustness"] is None and row["mip_gap"] is None  # NaN in the row, null in JSON
    assert not (run / "progress.csv").exists() and "progress.csv" not in row["files"]
