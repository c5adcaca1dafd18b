"""The harness for real: Hydra sweeps with joblib and submitit_local, caching, crashes, interruption."""

import os
import shutil
import signal
import subprocess
import sys
import time

import pandas as pd
import pytest

from conftest import ROOT
from forked import run_py
from towerbench.harness.schema import readme_text, spec_of

pytestmark = pytest.mark.slow


def _app(*args, env_extra=None, timeout=600):
    env = dict(os.environ, **(env_extra or {}))
    return run_py([sys.executable, "-m", "towerbench", *args], cwd=ROOT, capture_output=True, text=True,
                  timeout=timeout, env=env)


def _rows(runs):
    """The sweep's rows as collect tables them (its main, called here: the CLI of collect is tests/report's)."""
    from towerbench.report.collect import main as collect

    assert collect([str(runs), "--out", str(runs / "tables")]) == 0
    return pd.read_csv(runs / "tables" / "runs.csv")


# the smoke sweep's methods and seeds on the tests' small scene (the sweep itself is make smoke's, in CI), rrtstar on
# the budget that scene needs (tests/conf/method/rrtstar_quick.yaml)
MINI = (f"hydra.searchpath=[file://{ROOT / 'tests' / 'conf'}]", "scenario=mini_flight")
SMOKE_METHODS = "method=stl,stl_energy,rrtstar_quick"


def test_joblib_sweep_then_cached_then_changed(tmp_path):
    runs, log = tmp_path / "runs", tmp_path / "launched.txt"
    arg, env = _logging(log)
    first = _app("experiment=smoke", *MINI, SMOKE_METHODS, f"runs_dir={runs}", "hydra/launcher=joblib",
                 "hydra.launcher.n_jobs=2", *arg, env_extra=env)
    assert first.returncode == 0, first.stderr
    assert "6 runs: 0 cached, 6 to run" in first.stdout and _launches(log) == ["0", "0", "0", "1", "1", "1"]
    assert "sweep finished: 6 runs:" in first.stdout
    df = _rows(runs)
    stl = df[df.method != "rrtstar"]
    assert len(df) == 6 and sorted(stl["seed"]) == [0, 0, 1, 1] and set(stl["status"]) == {"solved"} and stl["success"].all()
    assert set(df["scenario"]) == {"mini_flight"}
    again = _app("experiment=smoke", *MINI, SMOKE_METHODS, f"runs_dir={runs}", "hydra/launcher=joblib", *arg,
                 env_extra=env)
    assert "6 runs: 6 cached, 0 to run" in again.stdout, again.stdout
    assert "SUCCESS" not in again.stdout  # nothing planned
    assert again.stdout.count("cached (same config") == 6 and "[6/6]" in again.stdout
    assert "statuses: 6 cached:solved" in again.stdout
    assert _launches(log) == []  # towerbench's sweeper: no job, no worker, for a run on disk
    changed = _app("experiment=smoke", *MINI, f"runs_dir={runs}", "method=stl", "seed=0", "method.reg_weight=2e-4",
                   *arg, env_extra=env)
    assert "1 runs: 0 cached, 1 to run" in changed.stdout and _launches(log) == ["0"], changed.stdout
    df2 = _rows(runs)
    assert len(df2) == 7  # the changed run has a directory of its own; the others are kept
    changed_row = df2[df2["overrides"].fillna("").str.contains("reg_weight")].iloc[0]
    assert float(changed_row["p_method_reg_weight"]) == pytest.approx(2e-4) and changed_row["seed"] == 0


def test_submitit_local_sweep(tmp_path):
    runs = tmp_path / "runs"
    proc = _app("experiment=smoke", "method=stl", "seed=0", f"runs_dir={runs}", "hydra/launcher=submitit_local")
    assert proc.returncode == 0, proc.stderr
    df = _rows(runs)
    assert len(df) == 1 and df["status"].iloc[0] == "solved" and bool(df["success"].iloc[0])


def test_a_native_crash_is_a_row_and_the_rest_completes(tmp_path):
    runs = tmp_path / "runs"
    proc = _app("-m", "--config-dir", str(ROOT / "tests" / "conf"), "scenario=mini_flight",
                "method=stl,crash", "seed=0", f"runs_dir={runs}", env_extra={"PYTHONPATH": str(ROOT / "tests")})
    assert proc.returncode == 0, proc.stderr
    df = _rows(runs).set_index("method")
    assert df.loc["crash", "status"] == "crashed"
    assert "SIGSEGV" in df.loc["crash", "message"]
    assert pd.isna(df.loc["crash", "robustness"]) and not df.loc["crash", "success"]
    assert df.loc["stl", "status"] == "solved"
    assert "1 crashed" in proc.stdout and "1 solved" in proc.stdout


def test_bad_value_in_a_sweep_is_an_error_row(tmp_path):
    runs = tmp_path / "runs"
    proc = _app("-m", *MINI, "seed=0", "method.knot_dt=0.7,1.0", f"runs_dir={runs}")
    assert proc.returncode == 0, proc.stderr
    assert "sweep finished: 2 runs: 1 success, 1 not a solution (no plan 1); statuses: 1 error, 1 solved" in proc.stdout
    assert "method.knot_dt must divide the horizon T = 12.0 (got 0.7)" in proc.stderr
    # the two jobs differ only in a method option: each has its own directory and row
    rows = _rows(runs)
    assert sorted(rows["status"]) == ["error", "solved"]
    err = rows[rows.status == "error"].iloc[0]
    assert err["overrides"] == "method.knot_dt=0.7" and "must divide the horizon" in err["message"]
    assert err["run_dir"] != rows[rows.status == "solved"].iloc[0]["run_dir"]
    # an error row is not a completed run: a re-run tries it again
    again = _app("-m", *MINI, "seed=0", "method.knot_dt=0.7,1.0", f"runs_dir={runs}")
    assert "2 runs: 1 cached, 1 to run" in again.stdout


def test_interrupted_sweep_resumes_without_repeating(tmp_path):
    runs = tmp_path / "runs"
    cmd = [sys.executable, "-m", "towerbench", "experiment=smoke", "method=stl", "seed=0,1,2", f"runs_dir={runs}"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    deadline = time.time() + 300
    while not list(runs.glob("power_tower_2d4t_short/stl/seed0-*/result.json")) and time.time() < deadline \
            and proc.poll() is None:
        time.sleep(0.2)
    assert list(runs.glob("power_tower_2d4t_short/stl/seed0-*/result.json"))
    os.killpg(proc.pid, signal.SIGINT)
    proc.communicate(timeout=120)
    leftovers = [p for p in runs.rglob("*.tmp")]
    assert leftovers == []
    done_before = {p.parent.name.split("-")[0] for p in runs.rglob("result.json")}
    assert "seed0" in done_before
    again = _app("experiment=smoke", "method=stl", "seed=0,1,2", f"runs_dir={runs}")
    assert again.returncode == 0, again.stderr
    assert f"3 runs: {len(done_before)} cached, {3 - len(done_before)} to run" in again.stdout
    assert len(_rows(runs)) == 3


def _launches(log):
    """The seeds of the jobs a launcher started since the last look (tests/launch_log.py), and the log emptied."""
    seeds = sorted(line.split("seed=")[1].split()[0] for line in log.read_text().splitlines())
    log.write_text("")
    return seeds


def _logging(log):
    log.write_text("")
    return (("+hydra.callbacks.launch_log._target_=launch_log.LaunchLog",),
            {"PYTHONPATH": str(ROOT / "tests"), "TOWERBENCH_TEST_LAUNCH_LOG": str(log)})


def test_hydras_basic_sweeper_launches_every_job_and_each_finds_its_run_itself(tmp_path):
    """hydra/sweeper=basic: the jobs with a run are launched too (towerbench's sweeper does not launch them: the
    joblib test above), and each job tells it is cached, as it would with towerbench's sweeper; force=true launches
    every job."""
    runs, log = tmp_path / "runs", tmp_path / "launched.txt"
    arg, env = _logging(log)
    sweep = ("-m", *MINI, "method=hover", f"runs_dir={runs}", *arg)  # a plan in no time: the launches are the test
    first = _app(*sweep, "seed=0,1", env_extra=env)
    assert first.returncode == 0 and _launches(log) == ["0", "1"], first.stderr
    basic = _app(*sweep, "seed=0,1,2", "hydra/sweeper=basic", env_extra=env)
    assert basic.returncode == 0 and _launches(log) == ["0", "1", "2"], basic.stderr
    assert "3 runs: 2 cached, 1 to run" in basic.stdout and "statuses: 2 cached:solved, 1 solved" in basic.stdout
    forced = _app(*sweep, "seed=0,2", "force=true", env_extra=env)  # towerbench's sweeper: force launches all
    assert forced.returncode == 0 and _launches(log) == ["0", "2"], forced.stderr
    assert "2 runs: 0 cached, 2 to run" in forced.stdout and "statuses: 2 solved" in forced.stdout
    assert len(_rows(runs)) == 3


def test_a_sweep_job_that_does_not_compose_stops_the_sweep_before_any_launch(tmp_path):
    log = tmp_path / "launched.txt"
    arg, env = _logging(log)
    proc = _app("-m", *MINI, "method=stl,nosuch", f"runs_dir={tmp_path / 'runs'}", *arg, env_extra=env)
    assert proc.returncode == 2 and "method=nosuch: no such method" in proc.stderr, proc.stderr
    assert _launches(log) == []


def test_results_readme_matches_the_schema():
    assert (ROOT / "results" / "README.md").read_text() == readme_text()


def test_committed_results_follow_the_schema_and_rebuild_the_figures(tmp_path):
    df = pd.read_csv(ROOT / "results" / "runs.csv")
    assert len(df) > 0
    assert [c for c in df.columns if spec_of(c) is None] == []
    copy = tmp_path / "results"  # the paper sweep's rows and runs (the ladder and the seeded flights draw no figure)
    shutil.copytree(ROOT / "results", copy, ignore=lambda d, names: ["figures", "ladder", "disturbance_seeds"]
                    if os.path.samefile(d, ROOT / "results") else [])
    proc = run_py([sys.executable, "-m", "paper_figs.make_all", str(copy)], cwd=ROOT, capture_output=True,
                  text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert (copy / "figures" / "fig03_scene_stl.png").stat().st_size > 10_000
    assert (copy / "figures" / "fig10_states_stl.png").stat().st_size > 10_000
    assert (copy / "figures" / "fig_distributions.png").stat().st_size > 10_000  # box plots over the seeds
    gif = copy / "figures" / "fleet_2d4t.gif"
    assert gif.read_bytes()[:6] == b"GIF89a" and gif.stat().st_size > 100_000
    summary = (copy / "summary.md").read_text()
    for col in ("success_rate", "runtime_iqr_s", "robustness_iqr", "path_length_median_m", "path_length_iqr_m",
                "energy_proxy_iqr"):
        assert col in summary, col


def test_collect_warns_on_corrupt_and_partial_and_fails_when_empty(tmp_path):
    bad = tmp_path / "runs" / "a" / "stl" / "seed0"
    bad.mkdir(parents=True)
    (bad / "result.json").write_text("{not json")
    part = tmp_path / "runs" / "b" / "stl" / "seed0"
    part.mkdir(parents=True)
    (part / "trajectory.csv").write_text("t\n")
    proc = run_py([sys.executable, "-m", "towerbench.collect", str(tmp_path / "runs"), "--out",
                   str(tmp_path / "out")], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode != 0
    assert f"{bad}: result.json is not readable JSON" in proc.stderr
    assert f"{part}: no result.json" in proc.stderr
    assert not (tmp_path / "out" / "runs.csv").exists()


def test_make_all_without_results_says_what_to_run(tmp_path):
    proc = run_py([sys.executable, "-m", "paper_figs.make_all", str(tmp_path)], cwd=ROOT,
                  capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert "towerbench experiment=paper" in proc.stderr
    assert not (tmp_path / "figures").exists()


def test_seeds_that_plan_the_same_trajectory_are_one_replicate(tmp_path):
    """Issue 12: identical runs are one sample, however many seeds they carry."""
    runs = tmp_path / "runs"
    proc = _app("-m", "--config-dir", str(ROOT / "tests" / "conf"), "scenario=mini_flight",
                "method=hover", "seed=0,1,2", f"runs_dir={runs}", env_extra={"PYTHONPATH": str(ROOT / "tests")})
    assert proc.returncode == 0, proc.stderr
    stl = _app("-m", *MINI, "method=stl", "seed=0,1", f"runs_dir={runs}")
    assert stl.returncode == 0, stl.stderr
    df = _rows(runs)
    assert df.groupby("method")["trajectory_sha256"].nunique().to_dict() == {"hover": 1, "stl": 2}
    summary = (runs / "tables" / "summary.md").read_text()
    line = next(r for r in summary.splitlines() if "| hover |" in r)
    assert line.split("|")[4:6] == [" 3 ", " 1 "]  # runs 3, replicates 1
    line = next(r for r in summary.splitlines() if "| stl |" in r)
    assert line.split("|")[4:6] == [" 2 ", " 2 "]


def test_the_closing_line_counts_successes_and_names_the_failed_checks():
    from towerbench.harness.sweep import closing_line

    done = [{"status": "solved", "success": True, "failed": []},
            {"status": "solved", "success": False, "failed": ["separated", "stl_satisfied"]},
            {"status": "cached:solved", "success": False, "failed": ["stl_satisfied"]},
            {"status": "timeout", "success": False, "failed": ["no plan"]}]
    assert closing_line(done) == ("sweep finished: 4 runs: 1 success, 3 not solutions (stl_satisfied 2, no plan 1, "
                                  "separated 1); statuses: 1 cached:solved, 2 solved, 1 timeout")
    assert closing_line(done[:1]) == "sweep finished: 1 runs: 1 success; statuses: 1 solved"


def test_jobs_that_differ_in_values_share_a_compose_and_get_the_config_a_compose_gives(monkeypatch):
    """The sweep's pre-count composes each combination of group choices once and applies each job's values to a
    copy: every job gets what hydra.compose gives it, a failing job the same error."""
    import hydra
    from hydra import initialize_config_dir
    from omegaconf import OmegaConf

    from towerbench.harness.sweep import job_configs

    jobs = [["seed=0"], ["seed=3", "method.tol=1e-5"], ["method=rrtstar", "seed=1", "method.motion_checks_per_leg=300"],
            ["scenario=power_tower_2d4t_short", "+method.note=x", "seed=2"], ["scenario.params.T=45", "seed=1"],
            ["method.no_such_key=1"], ["~method.tol", "force=true"], ["scenario=no_such_tower"]]
    composed = []
    real = hydra.compose

    def counted(config_name=None, overrides=()):
        composed.append(tuple(overrides))
        return real(config_name=config_name, overrides=list(overrides))
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        master = real(config_name="config")
        monkeypatch.setattr(hydra, "compose", counted)
        got = list(job_configs(master, jobs))
        monkeypatch.setattr(hydra, "compose", real)
        assert sorted(composed) == [(), ("method=rrtstar",), ("scenario=no_such_tower",),
                                    ("scenario=power_tower_2d4t_short",)]
        for job, cfg in zip(jobs, got):
            try:
                want = real(config_name="config", overrides=job)
            except Exception as e:  # noqa: BLE001
                assert isinstance(cfg, Exception) and str(cfg) == str(e), (job, cfg, e)
                continue
            assert not isinstance(cfg, Exception), (job, cfg)
            assert OmegaConf.to_container(cfg) == OmegaConf.to_container(want), job
            assert OmegaConf.is_struct(cfg) == OmegaConf.is_struct(want)
    assert got[1].method.tol == 1e-5 and got[2].method.name == "rrtstar" and got[4].scenario.params.T == 45
