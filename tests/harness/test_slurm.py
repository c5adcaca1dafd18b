"""Sweeps through submitit_slurm on a real Slurm cluster: cancellation, the time limit, preemption.

These run against the single-node cluster of ``scripts/slurm_cluster.sh`` (``make slurm-check``
brings it up, runs them, and takes it down) or any cluster that ``SLURM_CONF`` names. Without
one they are skipped. Each sweep goes through the public entry point, as a user's would.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time

import pytest

from conftest import ROOT, TEST_CONF, find_run

pytestmark = pytest.mark.slurm

SHORT = "scenario=power_tower_2d4t_short"
# a nap of 10 s (slow_hover's default is 20): interrupted within a few seconds of its start, and slept again in full
# by the job that Slurm or submitit requeues from its batch script
NAP = "method.nap_s=10"


def _cluster_reason() -> str:
    if not os.environ.get("SLURM_CONF"):
        return "no Slurm cluster: SLURM_CONF is not set (make slurm-check starts one and runs these tests)"
    if shutil.which("sinfo") is None:
        return "no Slurm cluster: sinfo is not installed (make slurm-deps)"
    out = subprocess.run(["sinfo", "-h", "-o", "%a"], capture_output=True, text=True)
    if out.returncode != 0 or "up" not in out.stdout:
        return f"no Slurm cluster answers at SLURM_CONF={os.environ['SLURM_CONF']}: {out.stderr.strip()}"
    return ""


@pytest.fixture(scope="module", autouse=True)
def cluster():
    reason = _cluster_reason()
    if reason:
        pytest.skip(reason)


def _env(**extra):
    return dict(os.environ, PYTHONPATH=str(ROOT / "tests"), **extra)


def _sweep_cmd(runs, *overrides):
    return [sys.executable, "-m", "towerbench", "--config-dir", str(TEST_CONF), "-m", SHORT, "seed=0",
            "hydra/launcher=slurm", f"runs_dir={runs}", *overrides]


def _sweep(runs, *overrides, timeout=600, env=None):
    return subprocess.run(_sweep_cmd(runs, *overrides), cwd=ROOT, env=env or _env(), capture_output=True, text=True,
                          timeout=timeout)


def _start(runs, *overrides):
    return subprocess.Popen(_sweep_cmd(runs, *overrides), cwd=ROOT, env=_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


def _until(what, cond, timeout=120.0, proc=None):
    t0 = time.time()
    while not cond():
        assert time.time() - t0 < timeout, f"waited {timeout:g} s for {what}"
        if proc is not None and proc.poll() is not None:
            raise AssertionError(f"the sweep ended (exit {proc.returncode}) before {what}: {proc.stderr.read()}")
        time.sleep(0.25)


def _planning(runs) -> bool:
    """A run's child is planning: its job file is in runs_dir/.staging."""
    return any((runs / ".staging").glob("*.job.json"))


def _jobs(runs) -> list[str]:
    """The Slurm job ids of a sweep: submitit keeps one folder per job in runs_dir/.submitit."""
    return sorted(p.name for p in (runs / ".submitit").iterdir() if any(p.glob("*_log.*")))


def _running(runs) -> list[str]:
    ours = set(_jobs(runs)) if (runs / ".submitit").is_dir() else set()
    out = subprocess.run(["squeue", "-h", "-t", "R", "-o", "%i"], capture_output=True, text=True, check=True)
    return [j for j in out.stdout.split() if j in ours]


def _states(job: str) -> list[str]:
    """Every state the job went through, oldest first (sacct -D lists each requeued instance)."""
    out = subprocess.run(["sacct", "-D", "-X", "-n", "-P", "-j", job, "-o", "State"], capture_output=True, text=True,
                         check=True)
    return [s.split()[0] for s in out.stdout.split("\n") if s.strip()]


FINAL = ("COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "PREEMPTED", "NODE_FAIL", "OUT_OF_MEMORY")


def _final_states(job: str) -> list[str]:
    """The job's states once Slurm's accounting has its end (it lags the job's result file by a moment)."""
    _until(f"job {job} to end in sacct", lambda: (_states(job) or ["?"])[-1] in FINAL, timeout=60)
    return _states(job)


def _row(run_dir):
    return json.loads((run_dir / "result.json").read_text())


def _stages(runs):
    return [p.name for p in (runs / ".staging").iterdir()] if (runs / ".staging").is_dir() else []


def test_a_cancelled_job_leaves_no_run_and_the_rerun_makes_only_it(tmp_path):
    runs = tmp_path / "runs"
    args = ("method=slow_hover,hover", "hydra.launcher.array_parallelism=2")
    proc = _start(runs, *args)
    _until("the hover run", lambda: (runs / "power_tower_2d4t_short" / "hover").is_dir(), proc=proc)
    _until("slow_hover mid-plan, alone", lambda: _planning(runs) and len(_running(runs)) == 1, proc=proc)
    (cancelled,) = _running(runs)
    subprocess.run(["scancel", cancelled], check=True)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 4, err  # the sweep says that a job ended without its result
    assert f"1 of 2 jobs ended without their result:\n  {cancelled} CANCELLED" in err
    assert "method=slow_hover" in err and "Traceback" not in err
    assert "sacct" not in err  # accounting answers: submitit's polling does not warn
    assert not (runs / "power_tower_2d4t_short" / "slow_hover").exists()  # no partial run directory
    assert _stages(runs) == []  # the child's stage went with it
    assert _final_states(cancelled)[-1] == "CANCELLED"

    hover = find_run(runs, "power_tower_2d4t_short", "hover")
    before = (hover / "result.json").stat()
    again = _sweep(runs, *args, env=_env(TOWERBENCH_TEST_NAP_S="0"))  # the same config; its nap is over at once
    assert again.returncode == 0, again.stderr
    assert "1 cached, 1 to run" in again.stdout
    after = (hover / "result.json").stat()
    assert (after.st_ino, after.st_mtime_ns) == (before.st_ino, before.st_mtime_ns)  # not made again
    assert _row(find_run(runs, "power_tower_2d4t_short", "slow_hover"))["status"] == "solved"


def test_a_run_that_would_outlast_its_job_is_a_timeout_row(tmp_path):
    runs = tmp_path / "runs"
    t0 = time.time()
    proc = _sweep(runs, "method=sleep", "hydra.launcher.timeout_min=2", "hydra.launcher.signal_delay_s=10")
    assert proc.returncode == 0, proc.stderr
    assert time.time() - t0 < 120
    row = _row(find_run(runs, "power_tower_2d4t_short", "sleep"))
    assert row["status"] == "timeout" and row["success"] is False
    assert "Slurm job's time limit" in row["message"]
    # 120 s less the signal lead (10 s), the minute by which Slurm may send it early, and a margin
    assert 20 <= row["p_harness_timeout_s"] <= 120 - 10 - 60
    (job,) = _jobs(runs)
    assert _final_states(job) == ["COMPLETED"]  # the row was written before Slurm would have ended the job


def test_a_preempted_job_is_requeued_and_its_run_made_whole(tmp_path):
    runs = tmp_path / "runs"
    proc = _start(runs, "method=slow_hover", NAP, "hydra.launcher.cpus_per_task=2",
                  "hydra.launcher.timeout_min=20")
    _until("slow_hover mid-plan", lambda: _planning(runs) and _running(runs), proc=proc)
    (job,) = _running(runs)
    # a job in the partition that preempts the default one, needing every CPU of the node
    subprocess.run(["sbatch", "-p", "urgent", "-c", "2", "-o", "/dev/null", "--wrap", "sleep 2"], check=True,
                   capture_output=True)
    _until("the preemption", lambda: not _planning(runs) or "PREEMPTED" in _states(job), timeout=60)
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert _final_states(job) == ["PREEMPTED", "COMPLETED"]
    assert _row(find_run(runs, "power_tower_2d4t_short", "slow_hover", overrides=NAP))["status"] == "solved"
    assert _stages(runs) == []
    assert "1 solved" in out


def test_submitit_requeues_a_job_on_its_warning_signal(tmp_path):
    """What a cluster that signals before preempting (or an operator's scancel --signal) does."""
    runs = tmp_path / "runs"
    proc = _start(runs, "method=slow_hover", NAP, "hydra.launcher.timeout_min=20")
    _until("slow_hover mid-plan", lambda: _planning(runs) and _running(runs), proc=proc)
    (job,) = _running(runs)
    subprocess.run(["scancel", "--signal=USR2", job], check=True)
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert _final_states(job) == ["REQUEUED", "COMPLETED"]
    log = "".join(p.read_text() for p in (runs / ".submitit" / job).glob("*_log.err"))
    assert "this job is preempted" in log
    assert _row(find_run(runs, "power_tower_2d4t_short", "slow_hover", overrides=NAP))["status"] == "solved"
    assert _stages(runs) == []
