"""Nothing trusted that the judge has not seen: an edited, resealed result.json is refused by every reader that
hands a run on (the CLI's cache, export, collect --rejudge, check_runs --rejudge), and an honest run passes."""

import json
import os
import shutil
import sys

import pytest

from conftest import ROOT
from forked import run_py
from towerbench.harness import judge, rundir

ENV = dict(os.environ, PYTHONPATH=str(ROOT / "tests"))
ARGS = ["--config-dir", str(ROOT / "tests" / "conf"), "scenario=power_tower_2d4t_short", "method=hover"]


def _app(*args):
    return run_py([sys.executable, "-m", "towerbench", *ARGS, *args], cwd=ROOT, capture_output=True,
                  text=True, timeout=300, env=ENV)


def _py(*args):
    return run_py([sys.executable, "-m", *args], cwd=ROOT, capture_output=True, text=True, timeout=300)


pytestmark = pytest.mark.xdist_group("rejudge")  # one worker plans the honest run once for the module


@pytest.fixture(scope="module")
def honest(tmp_path_factory):
    """A hover run through the CLI (held at home: not a solution), planned once; each test edits a copy."""
    runs = tmp_path_factory.mktemp("honest") / "runs"
    assert _app(f"runs_dir={runs}").returncode == 3
    return runs


def _copy(honest, tmp_path):
    runs = tmp_path / "runs"
    shutil.copytree(honest, runs)
    return runs, next(runs.glob("power_tower_2d4t_short/hover/seed0-*"))


@pytest.fixture()
def edited(honest, tmp_path):
    """The honest run's copy, its row edited to claim success and resealed with the project's own digest, as the
    attack of issue 28 did."""
    runs, run = _copy(honest, tmp_path)
    assert judge.rejudge(run) == []  # honest: the judge agrees with the row
    doc = json.loads((run / "result.json").read_text())
    doc.update(success=True, stl_satisfied=True, robustness=0.5)
    doc["row_sha256"] = rundir._row_digest(doc)
    (run / "result.json").write_text(json.dumps(doc))
    rundir.read_row(run)  # the checksums pass: only the judge can tell
    return runs, run


def test_the_judge_names_what_an_edited_row_claims(edited):
    _, run = edited
    wrong = judge.rejudge(run)
    assert any(w.startswith("success: the row says True, the judge says False") for w in wrong)
    assert any(w.startswith("robustness: the row says 0.5") for w in wrong)


def test_the_cache_runs_an_edited_run_again_instead_of_trusting_it(edited):
    runs, run = edited
    proc = _app(f"runs_dir={runs}")
    assert "cached" not in proc.stdout and "disagrees with the checks of its saved trajectory" in proc.stderr
    assert proc.returncode == 3  # planned again: held at home, not a solution
    assert rundir.read_row(run)["success"] is False and judge.rejudge(run) == []


def test_export_refuses_an_edited_run_even_with_force(edited):
    _, run = edited
    for force in ([], ["--force"]):
        proc = _py("towerbench.export", str(run), "--format", "csv", *force)
        assert proc.returncode == 2 and "edited after it was written" in proc.stderr, proc.stderr
        assert not (run / "export").exists()


def test_collect_and_check_runs_rejudge_and_name_the_edited_run(edited, tmp_path):
    runs, run = edited
    out = tmp_path / "tables"
    plain = _py("towerbench.collect", str(runs), "--out", str(out))
    assert plain.returncode == 0  # without --rejudge the checksums are all it checks
    check = _py("towerbench.check_runs", str(out / "runs.csv"), "--rejudge")
    assert check.returncode == 1 and "edited after it was written" in check.stderr
    judged = _py("towerbench.collect", str(runs), "--out", str(out), "--rejudge")
    assert judged.returncode == 1  # no run left to collect
    assert f"{run}: its row disagrees" in judged.stderr and "skipped" in judged.stderr


def test_check_runs_rejudges_on_worker_processes_as_in_one(edited, tmp_path):
    """--jobs 2 names the same problems, in the rows' order, as --jobs 1; a bad --jobs is refused by name."""
    import pandas as pd

    runs, run = edited
    out = tmp_path / "tables"
    assert _py("towerbench.collect", str(runs), "--out", str(out)).returncode == 0
    df = pd.read_csv(out / "runs.csv")
    gone = df.iloc[[0]].assign(run_dir=df["run_dir"][0] + "-gone")
    pd.concat([df, gone, df], ignore_index=True).to_csv(out / "runs.csv", index=False)
    # the folder that holds the runs.csv is the same table
    one, two = (_py("towerbench.check_runs", str(where), "--rejudge", "--jobs", j)
                for where, j in ((out / "runs.csv", "1"), (out, "2")))
    assert one.returncode == two.returncode == 1 and one.stderr == two.stderr
    lines = one.stderr.splitlines()
    assert len(lines) == 3 and "edited after it was written" in lines[0] and lines[2] == lines[0]
    assert "-gone" in lines[1]
    bad = _py("towerbench.check_runs", str(out / "runs.csv"), "--rejudge", "--jobs", "0")
    assert bad.returncode == 2 and "--jobs must be a whole number >= 1 (got '0')" in bad.stderr
    # no table, or no readable one: a named error (exit 2), not a traceback
    gone = _py("towerbench.check_runs", str(tmp_path / "nothing.csv"))
    assert gone.returncode == 2 and f"{tmp_path / 'nothing.csv'}: no such file" in gone.stderr
    (tmp_path / "empty.csv").write_text("")
    empty = _py("towerbench.check_runs", str(tmp_path / "empty.csv"))
    assert empty.returncode == 2 and "not a readable runs table (EmptyDataError" in empty.stderr
    assert "Traceback" not in gone.stderr + empty.stderr


@pytest.mark.parametrize("key, delta, caught", [("min_clearance_m", 3e-6, False), ("min_clearance_m", 2e-4, True),
                                                ("min_separation_m", 1e-4, True)])
def test_the_judge_allows_fcls_own_precision_on_clearance_and_no_more(honest, tmp_path, key, delta, caught):
    """FCL's distance is accurate to a few 1e-6 m (a 16-drone ladder run differs by 2.2e-6 from its CSV): within
    1e-5 m (relative beyond 1 m) a clearance is the same number; a larger edit is caught, as on every other number."""
    _, run = _copy(honest, tmp_path)
    assert judge.rejudge(run) == []  # the copy is honest
    doc = json.loads((run / "result.json").read_text())
    doc[key] = doc[key] + delta
    doc["row_sha256"] = rundir._row_digest(doc)
    (run / "result.json").write_text(json.dumps(doc))
    wrong = judge.rejudge(run)
    assert any(w.startswith(f"{key}: ") for w in wrong) == caught, wrong
