"""Issue 14 through the public entry points: run directories that cannot be overwritten,
half-written, or trusted when damaged."""

import json
import os
import resource
import signal
import subprocess
import sys
import time

import numpy as np
import pandas as pd
import pytest

from conftest import ROOT, TEST_CONF, find_run, towerbench_cli
from forked import run_py

ENV = dict(os.environ, PYTHONPATH=str(ROOT / "tests"))
SHORT = "scenario=power_tower_2d4t_short"
CACHED = "cached (same config"


def _app(*args, conf=None, timeout=600, preexec=None):
    extra = ["--config-dir", str(conf)] if conf else []
    return run_py([sys.executable, "-m", "towerbench", *extra, *args], cwd=ROOT, capture_output=True,
                  text=True, timeout=timeout, env=ENV, preexec_fn=preexec)


def _collect(*roots, out):
    return run_py([sys.executable, "-m", "towerbench.collect", *map(str, roots), "--out", str(out)],
                  cwd=ROOT, capture_output=True, text=True, timeout=120)


def _snapshot(run):
    return {p.name: p.read_bytes() for p in run.iterdir() if p.is_file()}


def _scenario_file(tmp_path, name, body):
    conf = tmp_path / "conf" / "scenario"
    conf.mkdir(parents=True, exist_ok=True)
    (conf / f"{name}.yaml").write_text("defaults:\n  - power_tower_2d4t_short\n  - _self_\n" + body)
    return tmp_path / "conf"


@pytest.fixture(scope="module")
def good(tmp_path_factory):
    """One finished, successful run of the short scenario (copied per test)."""
    runs = tmp_path_factory.mktemp("good") / "runs"
    proc = _app(SHORT, f"runs_dir={runs}")
    assert proc.returncode == 0, proc.stderr
    return runs


@pytest.fixture()
def runs(good, tmp_path):
    import shutil

    dst = tmp_path / "runs"
    shutil.copytree(good, dst)
    return dst


def test_a_bad_sweep_job_never_touches_a_finished_run(runs, tmp_path):
    """Found 1: a scenario file with a bad value, swept into the runs_dir, turned the good run into its error row."""
    run = find_run(runs, "power_tower_2d4t_short", "stl")
    before = _snapshot(run)
    conf = _scenario_file(tmp_path, "typo", "params:\n  v_max: 0.0\n")
    proc = _app("-m", "scenario=typo", f"runs_dir={runs}", conf=conf)
    assert proc.returncode == 0 and "scenario.params.v_max must be a finite number > 0 (got 0.0)" in proc.stderr
    assert _snapshot(run) == before
    rows = pd.read_csv(tmp_path / "t" / "runs.csv") if _collect(runs, out=tmp_path / "t").returncode == 0 else None
    assert sorted(rows["status"]) == ["error", "solved"]
    assert rows["run_dir"].nunique() == 2


def test_a_different_config_with_the_same_name_gets_its_own_directory(runs, tmp_path):
    """Found 2: a file inheriting the scenario's name (v_max 2.5) wrote into the default run's directory."""
    run = find_run(runs, "power_tower_2d4t_short", "stl")
    before = _snapshot(run)
    conf = _scenario_file(tmp_path, "slower", "params:\n  v_max: 2.5\n")
    proc = _app("scenario=slower", f"runs_dir={runs}", conf=conf)
    assert proc.returncode in (0, 3), proc.stderr
    assert _snapshot(run) == before
    dirs = sorted((runs / "power_tower_2d4t_short" / "stl").iterdir())
    assert len(dirs) == 2
    rows = [json.loads((d / "result.json").read_text()) for d in dirs]
    assert sorted(r["p_scenario_v_max"] for r in rows) == [2.5, 3.0]
    assert all(d.name == f"seed0-{r['config_hash']}" for d, r in zip(dirs, rows))


def test_a_cached_non_solution_exits_as_it_did(tmp_path):
    """Found 3: the second run of a non-solution said "cached" and exited 0."""
    for _ in range(2):
        proc = _app(SHORT, "method.max_iter=3", "method.polish=false", "method.fallback=false",
                    f"runs_dir={tmp_path}")
        assert proc.returncode == 3, (proc.stdout, proc.stderr)
    assert CACHED in proc.stdout and "not a checked solution" in proc.stdout


def test_a_timeout_row_is_cached_only_for_the_same_or_a_shorter_timeout(tmp_path):
    args = (SHORT, "method=sleep", f"runs_dir={tmp_path}")
    assert _app(*args, "harness.timeout_s=2", conf=TEST_CONF).returncode == 3
    again = _app(*args, "harness.timeout_s=2", conf=TEST_CONF)
    assert again.returncode == 3 and CACHED in again.stdout
    longer = _app(*args, "harness.timeout_s=3", conf=TEST_CONF)
    assert longer.returncode == 3 and CACHED not in longer.stdout
    row = json.loads((find_run(tmp_path, "power_tower_2d4t_short", "sleep") / "result.json").read_text())
    assert row["status"] == "timeout" and row["p_harness_timeout_s"] == 3.0


def _limit_file_size():  # files beyond 16 kB cannot be written: a full disk for everything bigger
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (16_000, 16_000))


def test_a_failed_rewrite_leaves_the_old_run_whole(runs, tmp_path):
    """Found 4: on a full disk the new config.yaml landed beside the old result.json, and collect took the mix."""
    run = find_run(runs, "power_tower_2d4t_short", "stl")
    before = _snapshot(run)
    proc = _app(SHORT, "force=true", f"runs_dir={runs}", preexec=_limit_file_size)
    assert proc.returncode == 1  # the run could not be written (issue 28: it was a crashed row, exit 3)
    assert "File too large" in proc.stderr and "Traceback" not in proc.stderr
    assert "could not be written" in proc.stderr and "runs already on disk are unchanged" in proc.stderr
    assert _snapshot(run) == before
    assert [p for p in (runs / ".staging").iterdir()] == []
    rows = pd.read_csv(tmp_path / "t" / "runs.csv") if _collect(runs, out=tmp_path / "t").returncode == 0 else None
    assert len(rows) == 1 and rows["p_scenario_v_max"].iloc[0] == 3.0


@pytest.mark.parametrize("override", ["scenario.name='../../escaped'", "method.name='../../../m'",
                                      "scenario.name=/tmp/abs"])
def test_names_never_make_a_path(tmp_path, override):
    """Found 5: scenario.name or method.name wrote outside runs_dir."""
    runs = tmp_path / "inner" / "runs"
    proc = _app(SHORT, override, f"runs_dir={runs}", "method.max_iter=1", "method.fallback=false",
                "method.polish=false")
    assert proc.returncode == 3, proc.stderr
    made = [p for p in tmp_path.rglob("result.json")]
    assert len(made) == 1 and runs in made[0].parents
    assert not os.path.exists("/tmp/abs/stl")


def test_the_timeout_covers_the_flight(tmp_path):
    """Found 7: the flight ran in the parent, past the harness timeout."""
    t0 = time.time()
    proc = _app("scenario=mini_flight", "method=stl", "flight=nominal", "flight.rate_hz=2000", "harness.timeout_s=4",
                f"runs_dir={tmp_path}", conf=TEST_CONF)
    assert time.time() - t0 < 60
    assert proc.returncode == 3, proc.stderr
    row = json.loads(next(tmp_path.rglob("result.json")).read_text())
    assert row["status"] == "timeout" and "plan, flight and checks" in row["message"]
    assert row["flight_status"] == "not_flown"


def test_damaged_files_are_never_trusted(runs, tmp_path):
    """Found 8: a truncated trajectory.csv was counted solved, reported cached and drawn."""
    run = find_run(runs, "power_tower_2d4t_short", "stl")
    traj = run / "trajectory.csv"
    traj.write_bytes(traj.read_bytes()[:3000])
    out = _collect(runs, out=tmp_path / "t")
    assert out.returncode == 1 and "trajectory.csv differs from what result.json vouches for" in out.stderr
    figs = run_py([sys.executable, "-m", "paper_figs.make_run_figs", str(run), str(tmp_path / "f")],
                  cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert figs.returncode == 2 and "trajectory.csv differs" in figs.stderr and not (tmp_path / "f").exists()
    again = _app(SHORT, f"runs_dir={runs}")
    assert again.returncode == 0 and CACHED not in again.stdout and "running it again" in again.stderr
    assert len(traj.read_text().splitlines()) == 1 + 2 * 721  # whole again


def test_an_edited_result_is_never_trusted(runs, tmp_path):
    run = find_run(runs, "power_tower_2d4t_short", "stl")
    doc = json.loads((run / "result.json").read_text())
    doc["success"] = "False"
    (run / "result.json").write_text(json.dumps(doc))
    out = _collect(runs, out=tmp_path / "t")
    assert out.returncode == 1 and "result.json was changed after it was written" in out.stderr


def test_one_bad_run_does_not_stop_make_all(runs, tmp_path):
    """Found 9: one corrupt result.json aborted make_all before the tables."""
    assert _collect(runs, out=runs.parent).returncode == 0
    run = find_run(runs, "power_tower_2d4t_short", "stl")
    (run / "result.json").write_text("{corrupt")
    proc = run_py([sys.executable, "-m", "paper_figs.make_all", str(runs.parent)], cwd=ROOT,
                  capture_output=True, text=True, timeout=300)
    # the sweep's own figures are drawn from the rows and need no run directory: exit 0 (documented: 1 only
    # when a figure that needs a run could not read it), and the tables are written
    assert proc.returncode == 0 and "Traceback" not in proc.stderr, proc.stderr
    assert (runs.parent / "summary.md").is_file() and (runs.parent / "figures" / "sweep_success.png").is_file()


def test_long_overrides_are_no_file_name(tmp_path):
    """Found 10: overrides longer than 255 characters crashed with "File name too long"."""
    desc = "x" * 300
    proc = _app(SHORT, f"scenario.description={desc}", "method.max_iter=1", "method.fallback=false",
                "method.polish=false", f"runs_dir={tmp_path}")
    assert proc.returncode == 3, proc.stderr
    row = json.loads(next(tmp_path.rglob("result.json")).read_text())
    assert row["overrides"].endswith(f"scenario.description={desc}") and len(row["overrides"]) > 300


def test_an_unflown_run_takes_any_ts(tmp_path):
    """Found 11: Ts = 0.025 was rejected by a flight check although the run is not flown."""
    proc = _app(SHORT, "scenario.params.Ts=0.025", "method.max_iter=1", "method.fallback=false",
                "method.polish=false", f"runs_dir={tmp_path}")
    assert proc.returncode == 3 and "Ts" not in proc.stderr, proc.stderr


def test_an_unusable_runs_dir_is_a_clear_error(tmp_path, capfd, monkeypatch):
    (tmp_path / "file").write_text("x")
    code, _, err = towerbench_cli(False, capfd, monkeypatch, SHORT, f"runs_dir={tmp_path / 'file' / 'runs'}")
    assert code == 2 and "runs_dir" in err and "Traceback" not in err  # the sweep's case below is a fresh process
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        if os.access(ro, os.W_OK):
            pytest.skip("running as a user who can write anywhere (root): a read-only directory is writable")
        proc = _app(SHORT, f"runs_dir={ro}")
        assert proc.returncode == 2 and f"runs_dir = '{ro}' cannot hold runs" in proc.stderr
    finally:
        ro.chmod(0o700)


def test_a_sweep_into_an_unusable_runs_dir_is_a_clear_error(tmp_path):
    (tmp_path / "file").write_text("x")
    proc = _app("-m", SHORT, "seed=0,1", f"runs_dir={tmp_path / 'file' / 'runs'}")
    assert proc.returncode == 2 and "runs_dir" in proc.stderr and "Traceback" not in proc.stderr


def test_header_only_csv_and_empty_tables_are_clear_errors(runs, tmp_path):
    from towerbench.harness import rundir

    run = find_run(runs, "power_tower_2d4t_short", "stl")
    (run / "trajectory.csv").write_text(",".join(rundir.TRAJECTORY_COLUMNS) + "\n")
    doc = json.loads((run / "result.json").read_text())
    for k in ("files", "row_sha256", "solver_info"):
        doc.pop(k)
    rundir.seal(run, doc)  # vouched for, and still no data
    figs = run_py([sys.executable, "-m", "paper_figs.make_run_figs", str(run)], cwd=ROOT,
                  capture_output=True, text=True, timeout=120)
    assert figs.returncode == 2 and "trajectory.csv has a header and no rows" in figs.stderr
    (tmp_path / "empty").mkdir()
    (tmp_path / "empty" / "runs.csv").write_text("")
    proc = run_py([sys.executable, "-m", "paper_figs.make_all", str(tmp_path / "empty")], cwd=ROOT,
                  capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "is not a runs table" in proc.stderr and "Traceback" not in proc.stderr


def test_kill_9_takes_the_worker_along_and_the_next_run_cleans_up(tmp_path):
    """Found 14: after kill -9 the worker planned on and its temporary directory stayed."""
    proc = subprocess.Popen([sys.executable, "-m", "towerbench", "--config-dir", str(TEST_CONF), SHORT,
                             "method=sleep", f"runs_dir={tmp_path}"], cwd=ROOT, env=ENV,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 60
    child = None
    while child is None and time.time() < deadline:
        out = subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True)
        child = int(out.stdout.split()[0]) if out.stdout.strip() else None
        time.sleep(0.2)
    assert child is not None
    proc.kill()
    proc.wait()
    deadline = time.time() + 10
    while time.time() < deadline and os.path.exists(f"/proc/{child}") and \
            "zombie" not in open(f"/proc/{child}/status").read():
        time.sleep(0.1)
    assert not os.path.exists(f"/proc/{child}") or "zombie" in open(f"/proc/{child}/status").read()
    assert list((tmp_path / ".staging").iterdir())  # the killed parent could not clean up
    _app(SHORT, "method.max_iter=1", "method.fallback=false", "method.polish=false", f"runs_dir={tmp_path}")
    assert list((tmp_path / ".staging").iterdir()) == []


def test_overlapping_collect_roots_give_each_run_once(runs, tmp_path):
    out = _collect(runs, runs / "power_tower_2d4t_short", out=tmp_path / "t")
    assert out.returncode == 0, out.stderr
    assert len(pd.read_csv(tmp_path / "t" / "runs.csv")) == 1


def test_an_empty_mission_is_an_error_not_the_default(tmp_path, capfd, monkeypatch):
    """Found 15: ``mission: {}`` in a scenario file planned the default mission."""
    conf = tmp_path / "conf" / "scenario"
    conf.mkdir(parents=True)
    text = (ROOT / "conf" / "scenario" / "power_tower_2d4t.yaml").read_text().split("\nmission:")[0]
    (conf / "nomission.yaml").write_text(text.replace("name: power_tower_2d4t", "name: nomission") + "\nmission: {}\n")
    code, out, err = towerbench_cli(False, capfd, monkeypatch, "--config-dir", str(tmp_path / "conf"),
                                    "scenario=nomission", f"runs_dir={tmp_path / 'runs'}")
    assert code == 2, (out, err)
    assert "scenario.mission must be a non-empty mapping" in err


def test_concurrent_sweeps_count_their_own_jobs(tmp_path):
    cmd = [sys.executable, "-m", "towerbench", "-m", SHORT, "method.max_iter=1", "method.fallback=false",
           "method.polish=false", f"runs_dir={tmp_path}"]
    a = subprocess.Popen(cmd + ["seed=0,1,2"], cwd=ROOT, stdout=subprocess.PIPE, text=True)
    b = subprocess.Popen(cmd + ["seed=3,4"], cwd=ROOT, stdout=subprocess.PIPE, text=True)
    out_a, out_b = a.communicate(timeout=300)[0], b.communicate(timeout=300)[0]
    assert "sweep finished: 3 runs" in out_a and "sweep finished: 2 runs" in out_b
    for out, total in ((out_a, 3), (out_b, 2)):
        counts = [line.split("]")[0].lstrip("[") for line in out.splitlines() if line.startswith("[")]
        assert counts == [f"{k}/{total}" for k in range(1, total + 1)], out


@pytest.mark.parametrize("body, said", [
    ("", "trajectory.csv is not readable (no columns to parse from file)"),
    ("t,drone,x\n0,1,2\n", "trajectory.csv lacks columns y, z, vx, vy, vz, ax, ay, az"),
    ("{h}\n", "trajectory.csv has a header and no rows"),
    ("{h}\n0.0,1,a,2,3,4,5,6,7,8,9\n", "trajectory.csv is not readable (could not convert string 'a'"),
    ("{h}\n0.0,1,2,3\n", "trajectory.csv is not readable (invalid column index"),
    ("{h}\n0.0,1.5,1,2,3,4,5,6,7,8,9\n", "trajectory.csv has drone numbers that are not whole"),
    ("{h}\n0.0,1,1,2,3,4,5,6,7,8,9\n", "trajectory.csv has drones [1], the scenario has 2"),
    ("{h}\n0.0,1,1,2,3,4,5,6,7,8,9\n0.05,1,1,2,3,4,5,6,7,8,9\n0.0,2,1,2,3,4,5,6,7,8,9\n",
     "trajectory.csv has a different number of samples per drone"),
])
def test_a_states_file_that_is_no_plan_says_what_is_wrong_with_it(tmp_path, body, said):
    """A saved trajectory is read by numpy (rundir._states): each way it can be wrong is one plain message."""
    from towerbench.harness.rundir import TRAJECTORY_COLUMNS, DamagedRunError, _states

    (tmp_path / "trajectory.csv").write_text(body.format(h=",".join(TRAJECTORY_COLUMNS)))
    with pytest.raises(DamagedRunError) as e:
        _states(tmp_path, tmp_path, "trajectory.csv", TRAJECTORY_COLUMNS, 2)
    assert str(e.value).startswith(f"{tmp_path}: {said}"), str(e.value)


def test_a_states_file_is_read_per_drone_in_time_order(tmp_path):
    from towerbench.harness.rundir import TRAJECTORY_COLUMNS, _states

    rows = ["0.05,2,5,0,0,0,0,0,0,0,0", "0.0,2,4,0,0,0,0,0,0,0,0", "0.0,1,1,0,0,0,0,0,0,0,0", "0.05,1,2,0,0,0,0,0,0,0,0"]
    (tmp_path / "trajectory.csv").write_text("\n".join([",".join(TRAJECTORY_COLUMNS), *rows]) + "\n")
    t, cols = _states(tmp_path, tmp_path, "trajectory.csv", TRAJECTORY_COLUMNS, 2)
    assert t.tolist() == [0.0, 0.05] and cols["x"].tolist() == [[1.0, 2.0], [4.0, 5.0]]
    assert cols["drone"].dtype == np.int64


def test_a_rows_commit_and_dirty_flag_are_what_git_says():
    """provenance's one ``git status`` gives what ``git rev-parse HEAD`` and ``git status --porcelain`` give."""
    from towerbench.harness.provenance import _commit_and_dirty, provenance

    def git(*args):
        return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()

    sha, dirty = _commit_and_dirty()
    assert sha == git("rev-parse", "HEAD") and len(sha) == 40
    assert dirty is bool(git("status", "--porcelain", "--untracked-files=no"))
    row = provenance()
    assert (row["git_sha"], row["git_dirty"]) == (sha, dirty)
    from towerbench import __version__

    assert row["v_towerbench"] == __version__


def test_an_install_inside_a_git_repository_of_ones_own_names_no_commit(tmp_path):
    """towerbench installed into a project's .venv: git, asked from site-packages, would find the project's repo."""
    import importlib.util
    import shutil

    repo = tmp_path / "project"
    site = repo / ".venv" / "lib" / "python3" / "site-packages"
    shutil.copytree(ROOT / "towerbench", site / "towerbench", ignore=shutil.ignore_patterns("__pycache__"))

    def git(*args):
        return subprocess.run(["git", "-c", "user.name=t", "-c", "user.email=t@t", *args], cwd=repo,
                              capture_output=True, text=True, check=True).stdout.strip()

    git("init", "-q")
    git("add", "-A")
    git("commit", "-qm", "a project of one's own, its venv included")
    assert len(git("rev-parse", "HEAD")) == 40  # git itself, asked in site-packages, would name this commit
    assert subprocess.run(["git", "rev-parse", "HEAD"], cwd=site / "towerbench" / "harness", capture_output=True,
                          text=True).stdout.strip() == git("rev-parse", "HEAD")
    spec = importlib.util.spec_from_file_location("installed_provenance",
                                                  site / "towerbench" / "harness" / "provenance.py")
    installed = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(installed)
    assert installed.CHECKOUT == site
    assert installed._commit_and_dirty() == ("unknown", None)
