"""Faults through the public entry point: every failure a status, nothing lost, clear exits."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import ROOT, TEST_CONF, find_run, towerbench_cli
from forked import run_py

ENV = dict(os.environ, PYTHONPATH=str(ROOT / "tests"))


def _app(*args, timeout=600, env=None, fresh=False):
    return run_py([sys.executable, "-m", "towerbench", "--config-dir", str(TEST_CONF), *args], cwd=ROOT,
                  capture_output=True, text=True, timeout=timeout, env={**ENV, **(env or {})}, fresh=fresh)


def _cli(fresh: bool, capfd, monkeypatch, *args):
    return towerbench_cli(fresh, capfd, monkeypatch, *args, env=ENV, timeout=120)


def _row(runs, scenario, method):
    return json.loads(next((runs / scenario / method).rglob("result.json")).read_text())


def test_nan_output_is_invalid_output_with_nan_metrics(tmp_path):
    proc = _app("scenario=power_tower_2d4t_short", "method=nan_output", f"runs_dir={tmp_path}")
    assert proc.returncode == 3, proc.stderr
    row = _row(tmp_path, "power_tower_2d4t_short", "nan_output")
    assert row["status"] == "invalid_output" and row["solver_status"] == "Solve_Succeeded"
    for key in ("robustness", "min_separation_m", "min_clearance_m", "energy_J", "max_abs_vx_mps"):
        assert row[key] is None, key  # NaN (null), never 0
    assert row["success"] is False and row["stl_satisfied"] is False
    assert not list((tmp_path / "power_tower_2d4t_short" / "nan_output").glob("seed0-*/trajectory.csv"))


def test_harness_timeout_kills_a_hanging_plan(tmp_path):
    t0 = time.time()
    proc = _app("scenario=power_tower_2d4t_short", "method=sleep", "harness.timeout_s=5", f"runs_dir={tmp_path}",
                env={"TOWERBENCH_HEARTBEAT_S": "1"})
    assert time.time() - t0 < 60
    assert proc.returncode == 3
    # a sign of life while it ran (stderr is no terminal here: a line per heartbeat)
    beats = [x for x in proc.stderr.splitlines() if "power_tower_2d4t_short / sleep / seed 0 still running after" in x]
    assert 3 <= len(beats) <= 5, proc.stderr
    assert beats[-1].endswith("(timeout 5 s): asleep, as asked")  # the method's own report_progress line
    assert not list((tmp_path / ".staging").glob("*progress*"))  # the progress file goes with the run
    row = _row(tmp_path, "power_tower_2d4t_short", "sleep")
    assert row["status"] == "timeout" and "harness timeout after 5 s" in row["message"]


@pytest.mark.slow
def test_solver_limits_are_their_own_status(tmp_path):
    proc = _app("scenario=power_tower_2d4t_short", "method.max_wall_time_s=0.3", f"runs_dir={tmp_path}")
    assert proc.returncode == 3
    row = _row(tmp_path, "power_tower_2d4t_short", "stl")
    assert row["status"] == "timeout" and row["solver_status"] == "Maximum_WallTime_Exceeded"
    assert row["success"] is False
    proc = _app("scenario=power_tower_2d4t_short", "method.max_iter=3", f"runs_dir={tmp_path}")
    row = json.loads((find_run(tmp_path, "power_tower_2d4t_short", "stl", overrides="method.max_iter=3")
                      / "result.json").read_text())
    assert row["status"] == "iteration_limit" and row["success"] is False


@pytest.mark.slow
def test_a_mission_that_cannot_be_met_is_never_a_success(tmp_path):
    # 0.3 m/s per axis cannot reach a target 20 m up within its window
    proc = _app("scenario=power_tower_2d4t_short", "scenario.params.v_max=0.3", "method.max_iter=300",
                f"runs_dir={tmp_path}")
    assert proc.returncode == 3, proc.stdout + proc.stderr
    row = _row(tmp_path, "power_tower_2d4t_short", "stl")
    assert row["success"] is False and row["stl_satisfied"] is False
    assert row["robustness"] is not None and row["robustness"] <= 0  # metrics on what exists


@pytest.mark.parametrize("override, message", [
    ("scenario.obstacles.0.prism.apothem=-1", "region 'tower': prism apothem must be > 0 (got -1)"),
    ("scenario.obstacles.1.box.hi=[8.0,10.0,20.0]", "region 'camera': box needs lo < hi on every axis"),
    ("scenario.obstacles.1.box.lo=[6.0,8.0,nan]", "region 'camera': box corners must be finite"),
    ("scenario.homes.0.start=[7.0,9.0,5.0]", "home 'home1': start [7.0, 9.0, 5.0] is inside obstacle 'tower'"),
    ("scenario.homes.0.start=[20.0,2.0,1.0]", "home 'home1': start [20.0, 2.0, 1.0] is outside the workspace"),
    ("scenario.targets.0.box={lo:[6.0,8.0,10.0],hi:[8.0,10.0,12.0]}", "target 'tr1' lies inside obstacle 'tower'"),
    ("scenario.homes.0.drone=3", "scenario.homes: drone ids must be 1..2, one home each, or left out (got [2, 3])"),
    ("+scenario.mission.reach_tr1='F[0,19](G[0,1](in(tr9)))'", "scenario.mission.reach_tr1: 1:19: unknown region 'tr9'"),
    ("+scenario.mission.reach_tr1='F[0,19](G[0,1](in(tr1))'", "scenario.mission.reach_tr1: 1:24: expected ')'"),
    ("+scenario.mission.home_d1='F[36,24](in(home1))'", "scenario.mission.home_d1: 1:1: interval [36, 24] is reversed"),
    ("+scenario.mission.home_d1='F[24,40](in(home1))'", "interval [24, 40] goes past the horizon T = 36 s"),
    ("+scenario.mission.home_d1='F[24,35.01](in(home1))'", "interval [24, 35.01] is off the Ts = 0.05 s grid"),
    ("+scenario.mission.home_d1=''", "scenario.mission.home_d1: 1:1: empty mission"),
])
def test_bad_geometry_and_mission_through_the_cli(tmp_path, override, message, capfd, monkeypatch):
    fresh = override.startswith(("scenario.obstacles.0.prism", "+scenario.mission.home_d1='F[36"))  # two of them
    code, out, err = _cli(fresh, capfd, monkeypatch, "--config-dir", str(TEST_CONF), "scenario=power_tower_2d4t_short",
                          override, f"runs_dir={tmp_path}")
    assert code == 2, out + err
    assert message in err
    assert not any(p.is_file() for p in tmp_path.rglob("*"))


@pytest.mark.parametrize("spec, message", [
    ("vertices: [[0,0,0],[1,0,0],[0,1,0],[0,0,1],[0.1,0.1,0.1]]",
     "region 'pole': vertex list is not convex (vertices [4] lie inside the hull)"),
    ("{A: [[1,0,0],[-1,0,0]], b: [1,2,3]}", "region 'pole': A must have shape (m, 3) and b shape (m,) (got A (2, 3), b (3,))"),
    ("{A: [[1,0,0],[-1,0,0],[0,1,0],[0,-1,0],[0,0,1]], b: [1,1,1,1,1]}", "region 'pole' is unbounded along -z"),
    ("{A: [[1,0,0],[-1,0,0],[0,1,0],[0,-1,0],[0,0,1],[0,0,-1]], b: [1,-1,1,1,1,1]}", "region 'pole' is flat"),
    ("{A: [[1,0,0],[-1,0,0],[0,1,0],[0,-1,0],[0,0,1],[0,0,-1]], b: [1,-2,1,1,1,1]}", "region 'pole' is empty"),
    ("{A: [[1,0,0],[-1,0,0],[0,1,0],[0,-1,0],[0,0,1],[0,0,-1]], b: [1,1,.nan,1,1,1]}", "region 'pole': A and b must be finite"),
])
def test_bad_polytopes_in_a_scenario_file(tmp_path, spec, message, capfd, monkeypatch):
    conf = tmp_path / "conf" / "scenario"
    conf.mkdir(parents=True)
    body = spec if spec.startswith("vertices") else spec.strip("{}")
    (conf / "bad.yaml").write_text(
        "defaults:\n  - power_tower_2d4t_short\n  - _self_\nname: bad\nobstacles:\n"
        "  - {name: tower, prism: {center: [7.0, 9.0], apothem: 3.0, sides: 8, z: [0.0, 20.0]}}\n"
        f"  - {{name: pole, {body}}}\n")
    code, out, err = _cli(spec.startswith("vertices"), capfd, monkeypatch, "--config-dir", str(tmp_path / "conf"),
                          "scenario=bad", f"runs_dir={tmp_path / 'runs'}")  # one case as a fresh process
    assert code == 2, out + err
    assert message in err
    assert not (tmp_path / "runs").exists() or not any(p.is_file() for p in (tmp_path / "runs").rglob("*"))


@pytest.mark.parametrize("override, message", [
    ("scenario.n_drones=0", "scenario.n_drones must be an integer >= 1 (got 0)"),
    ("scenario.n_drones=1.5", "scenario.n_drones must be an integer >= 1 (got 1.5)"),
    ("scenario.n_targets=1", "scenario.n_targets = 1 is fewer than n_drones = 2"),
    ("scenario.n_drones=2.0", "scenario.n_drones must be an integer >= 1 (got 2.0)"),
])
def test_bad_fleet_sizes_through_the_cli(tmp_path, override, message, capfd, monkeypatch):
    code, out, err = _cli(override == "scenario.n_drones=0", capfd, monkeypatch, "--config-dir", str(TEST_CONF),
                          "scenario=tower_family", override, f"runs_dir={tmp_path}")  # one case as a fresh process
    assert code == 2, out + err
    assert message in err


@pytest.mark.slow
@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signals_exit_with_their_code_and_the_sweep_resumes(tmp_path, sig, code):
    runs = tmp_path / "runs"
    # the second job naps 8 s before it plans (tests/bad_methods.py), so the signal, 2 s after the first job's
    # row, lands mid-run however fast the first one is (stl on the short scenario takes about a second)
    cmd = [sys.executable, "-m", "towerbench", "--config-dir", str(TEST_CONF), "experiment=smoke",
           "method=stl,napping_hover", "seed=0", f"runs_dir={runs}"]
    # SIGINT as a terminal gives it: a shell without job control starts background jobs with SIGINT
    # ignored, and Python then keeps ignoring it (so the test does not depend on how it is launched)
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.time() + 300
    while not list(runs.glob("power_tower_2d4t_short/stl/seed0-*/result.json")) and time.time() < deadline \
            and proc.poll() is None:
        time.sleep(0.2)
    first = next(runs.glob("power_tower_2d4t_short/stl/seed0-*/result.json"))
    time.sleep(2.0)  # into the second job's planning
    assert proc.poll() is None, "the sweep ended before the signal"
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == code, (out, err)
    assert [p for p in runs.rglob("*.tmp")] == []
    assert list((runs / ".staging").iterdir()) == []  # the interrupted run's stage went with it
    assert not (runs / "power_tower_2d4t_short" / "napping_hover").exists()  # nothing half-written in place
    json.loads(first.read_text())  # whole, parseable
    # the resumed sweep plans the interrupted job again, without its nap this time (it has been interrupted)
    again = run_py(cmd, cwd=ROOT, capture_output=True, text=True, timeout=600,
                   env=dict(ENV, TOWERBENCH_TEST_NAP_S="0"))
    assert "2 runs: 1 cached, 1 to run" in again.stdout, again.stdout
    assert again.returncode == 0 and (runs / "power_tower_2d4t_short" / "napping_hover").exists(), again.stderr


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_a_child_stopped_from_outside_is_no_row_but_a_killed_one_is_crashed(tmp_path, sig):
    """SIGTERM to the run's child is someone stopping it (Slurm's scancel signals every process of a
    job): the run is abandoned with no row and exits 143. SIGKILL is what the kernel's OOM killer
    sends: that run is a row with status crashed."""
    proc = subprocess.Popen([sys.executable, "-m", "towerbench", "--config-dir", str(TEST_CONF),
                             "scenario=power_tower_2d4t_short", "method=sleep", f"runs_dir={tmp_path}"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV)
    deadline = time.time() + 120
    while not list((tmp_path / ".staging").glob("*.job.json")) and time.time() < deadline:
        time.sleep(0.1)
    time.sleep(2.0)  # the child is planning
    child = subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True,
                           text=True).stdout.split()  # this run's child, the CLI's only one (other suites may run beside)
    assert len(child) == 1, child
    os.kill(int(child[0]), sig)
    out, err = proc.communicate(timeout=60)
    assert list((tmp_path / ".staging").iterdir()) == []
    if sig == signal.SIGTERM:
        assert proc.returncode == 143, (out, err)
        assert not (tmp_path / "power_tower_2d4t_short").exists()
    else:
        assert proc.returncode == 3, (out, err)
        row = _row(tmp_path, "power_tower_2d4t_short", "sleep")
        assert row["status"] == "crashed" and "SIGKILL" in row["message"]


@pytest.mark.parametrize("method", ["stl", "rrtstar method.motion_checks_per_leg=300"])
def test_a_forked_run_child_plans_what_a_fresh_interpreter_plans(tmp_path, method):
    """The towerbench command forks each run's child from itself (TOWERBENCH_FORK_RUNS, set by the command);
    TOWERBENCH_FORK_RUNS=0 gives a fresh interpreter per run. Both make the same run: the same trajectory to the
    bit and the same row apart from times and provenance, for a method with process-wide state (OMPL's seed)
    too, over a sweep of two seeds in one parent, so no run's state reaches the next."""
    rows = {}
    for fork in ("1", "0"):
        runs = tmp_path / f"fork{fork}"
        proc = _app("scenario=mini_flight", *f"method={method}".split(), "seed=2,1", f"runs_dir={runs}", "-m",
                    env={"TOWERBENCH_FORK_RUNS": fork}, fresh=True)  # the parent plans nothing: a fresh one
        assert proc.returncode == 0, proc.stderr
        for seed in (1, 2):
            run = find_run(runs, "mini_flight", method.split()[0], seed, " ".join(method.split()[1:]))
            row = json.loads((run / "result.json").read_text())
            rows[fork, seed] = ((run / "trajectory.csv").read_bytes(),
                                {k: v for k, v in row.items() if not any(w in k for w in (
                                    "time", "runtime", "timestamp", "host", "pid", "git", "row_sha", "_s", "files"))})
    for seed in (1, 2):
        assert rows["1", seed][0] == rows["0", seed][0] and len(rows["1", seed][0]) > 1000
        assert rows["1", seed][1] == rows["0", seed][1]
    assert rows["1", 1][0] != rows["1", 2][0]  # the seeds are different runs
