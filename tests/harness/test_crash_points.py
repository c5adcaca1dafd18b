"""The run store survives every crash point (SQLite's crash testing, applied to a run directory).

A run of one config is replaced (force=true) in a forked process that is killed with SIGKILL at
every file-system call it makes on the runs folder, before and after the call. After each crash a
reader finds exactly one whole run of that config, and after the next plain run too. Concurrent
commits of one config all end in a whole run, and a reader never finds none.
"""

import copy
import json
import multiprocessing as mp
import os
import shutil
import signal
import time

import pytest
from omegaconf import OmegaConf, open_dict

from conftest import TEST_CONF
from forked import run_py
from towerbench.harness import rundir
from towerbench.harness.config import run_dir_of
from towerbench.harness.run import cached_row, run

HOOKED = ("rename", "replace", "mkdir", "rmdir", "unlink", "remove", "open")


_TEMPLATE = []


def _cfg(runs):
    """The config of the replaced run (composed once: Hydra's compose costs more than the run), in ``runs``: the
    tests' small scene (12 s, a third of power_tower_2d4t_short's samples to check and write), as the crash
    points are the run directory's, whatever the plan."""
    if not _TEMPLATE:
        import towerbench.api as tb

        cfg = tb._compose([f"hydra.searchpath=[file://{TEST_CONF}]", "scenario=mini_flight", "harness.isolate=false",
                           "force=true"])
        with open_dict(cfg):
            cfg.method = OmegaConf.create({"_target_": "bad_methods.HoverMethod", "name": "hover"})
        _TEMPLATE.append(cfg)
    cfg = copy.deepcopy(_TEMPLATE[0])
    cfg.runs_dir = str(runs)
    return cfg


def _hook(runs: str, kill_at: int, phase: str, counter: list):
    """Count (and at ``kill_at``, die at) every os call on the runs folder; rmtree's calls carry a dir_fd."""
    def wrap(name, fn):
        def hooked(*args, **kw):
            path = args[0] if args else kw.get("path")
            ours = kw.get("dir_fd") is not None or (isinstance(path, (str, os.PathLike))
                                                    and os.path.abspath(os.fspath(path)).startswith(runs))
            if not ours:
                return fn(*args, **kw)
            counter[0] += 1
            me = counter[0]
            if me == kill_at and phase == "before":
                os.kill(os.getpid(), signal.SIGKILL)
            try:
                return fn(*args, **kw)
            finally:  # after the call, whether it returned or raised
                if me == kill_at and phase == "after":
                    os.kill(os.getpid(), signal.SIGKILL)
        return hooked
    for name in HOOKED:
        setattr(os, name, wrap(name, getattr(os, name)))
    swap = rundir._swap

    def hooked_swap(stage, dest):  # renameat2 goes through ctypes, not os: one call of its own
        counter[0] += 1
        me = counter[0]
        if me == kill_at and phase == "before":
            os.kill(os.getpid(), signal.SIGKILL)
        try:
            return swap(stage, dest)
        finally:
            if me == kill_at and phase == "after":
                os.kill(os.getpid(), signal.SIGKILL)
    rundir._swap = hooked_swap


def _no_exchange():
    """renameat2 unavailable: commit falls back to two renames."""
    import ctypes

    real = ctypes.CDLL

    class NoRenameat2:
        def __init__(self, *a, **kw):
            self._lib = real(*a, **kw)

        def __getattr__(self, name):
            if name == "renameat2":
                raise AttributeError(name)
            return getattr(self._lib, name)
    ctypes.CDLL = NoRenameat2


def _in_child(fn) -> int:
    """Run ``fn`` in a forked process; its exit status (negative: killed by that signal)."""
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child
        code = 0
        try:
            fn()
        except BaseException:
            code = 1
        finally:
            os._exit(code)
    _, status = os.waitpid(pid, 0)
    return -os.WTERMSIG(status) if os.WIFSIGNALED(status) else os.WEXITSTATUS(status)


def _runs_of(runs, dest):
    """Whole runs of the config: the run directory (the hash decides where) and nothing else of it."""
    siblings = [p for p in dest.parent.iterdir()] if dest.parent.is_dir() else []
    assert siblings in ([], [dest]), siblings
    return rundir.read_row(dest)


@pytest.mark.parametrize("mode", ["exchange", "fallback"])
def test_a_replaced_run_survives_a_kill_at_every_file_system_call(tmp_path, mode):
    base = tmp_path / "base"
    cfg = _cfg(base)
    assert run(cfg).kept
    dest0 = run_dir_of(cfg)
    first = rundir.read_row(dest0)
    (dest0 / "figures").mkdir()  # a tool's output in the run directory: it must survive the replacement
    (dest0 / "figures" / "fig.png").write_bytes(b"png")

    def replace(runs, kill_at, phase, counter):
        def go():
            if mode == "fallback":
                _no_exchange()
            _hook(os.path.abspath(runs), kill_at, phase, counter)
            run(_cfg(runs))
        return go

    n = _count_calls(tmp_path, base, mode)  # the calls of one whole replacement
    assert n >= 10, n
    for kill_at in range(1, n + 1):
        for phase in ("before", "after"):
            runs = tmp_path / f"r{kill_at}{phase}"
            shutil.copytree(base, runs)
            dest = run_dir_of(_cfg(runs))
            status = _in_child(replace(runs, kill_at, phase, [0]))
            assert status == -signal.SIGKILL, (kill_at, phase, status)
            where = f"killed {phase} call {kill_at} of {n} ({mode})"
            if mode == "exchange":  # a reader right after the crash: the old run or the new one, whole
                row = _runs_of(runs, dest)
                assert row["status"] == "solved" and row["config_hash"] == first["config_hash"], where
            assert _in_child(lambda: run(_cfg(runs))) == 0, where  # the next plain run (force=true)
            row = _runs_of(runs, dest)
            assert row["status"] == "solved", where
            assert (dest / "figures" / "fig.png").read_bytes() == b"png", where  # carried over, never lost
            left = sorted(p.name for p in (runs / rundir.STAGING).iterdir())
            assert left == [], (where, left)
            assert cached_row(dest, first["config_hash"]) is not None, where
            shutil.rmtree(runs)


def _count_calls(tmp_path, base, mode) -> int:
    runs = tmp_path / "counted"
    shutil.copytree(base, runs)
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child
        counter = [0]
        try:
            if mode == "fallback":
                _no_exchange()
            _hook(os.path.abspath(runs), 0, "count", counter)
            run(_cfg(runs))
            os.write(w, json.dumps(counter[0]).encode())
        finally:
            os._exit(0)
    os.close(w)
    os.waitpid(pid, 0)
    data = os.read(r, 100)
    os.close(r)
    shutil.rmtree(runs)
    return int(data)


def _sealed(runs, i: int, status: str = "solved"):
    stage = rundir.new_stage(runs)
    rundir.write_file(stage, "config.yaml", f"attempt: {i}\n")
    rundir.seal(stage, {"scenario": "s", "method": "m", "seed": 0, "status": status, "config_hash": "h",
                        "attempt": i})
    return stage


def _committer(runs, dest, n, k, errors):
    try:
        for i in range(n):
            rundir.commit(_sealed(runs, k * 1000 + i), dest)
    except BaseException as e:  # pragma: no cover - what the test must not see
        errors.put(f"{type(e).__name__}: {e}")


def test_concurrent_commits_of_one_config_all_end_whole_and_a_reader_always_finds_one(tmp_path):
    runs = tmp_path / "runs"
    dest = rundir.run_path(runs, "s", "m", 0, "h")
    rundir.commit(_sealed(runs, 0), dest)
    ctx = mp.get_context("fork")
    errors = ctx.Queue()
    procs = [ctx.Process(target=_committer, args=(runs, dest, 60, k + 1, errors)) for k in range(3)]
    for p in procs:
        p.start()
    reads = missing = 0
    while any(p.is_alive() for p in procs):
        try:
            rundir.read_row(dest)
        except (rundir.MissingRunError, rundir.DamagedRunError):
            missing += 1
        reads += 1
        time.sleep(0.001)
    for p in procs:
        p.join()
        assert p.exitcode == 0
    assert errors.empty(), errors.get()
    assert reads > 20 and missing == 0, (reads, missing)
    assert rundir.read_row(dest)["attempt"] >= 1000
    assert sorted(p.name for p in (runs / rundir.STAGING).iterdir()) == []


def test_a_read_across_a_swap_and_back_reads_one_run(tmp_path, monkeypatch):
    """commit swaps a failed row back out when a completed run arrived meanwhile (A, then B, then A at one path):
    a reader that read A's result.json and, in between, B's files must not take them for A's damage. The read
    holds the directory it began in; a device-and-inode check of the path cannot see this (A is A again), nor a
    run swapped in under an inode number the removed one freed, which the concurrent test above met under load."""
    if not os.path.isdir("/proc/self/fd"):
        pytest.skip("the held directory is read through /proc/self/fd (Linux)")
    runs = tmp_path / "runs"
    dest = rundir.run_path(runs, "s", "m", 0, "h")
    rundir.commit(_sealed(runs, 1), dest)
    other = _sealed(runs, 2)
    real, swapped = rundir.sha256_file, []

    def swap_during(f):
        if swapped:
            return real(f)
        swapped.append(f)
        rundir._swap(other, dest)  # B at dest while the first vouched file is checked ...
        try:
            return real(f)
        finally:
            rundir._swap(other, dest)  # ... and A back
    monkeypatch.setattr(rundir, "sha256_file", swap_during)
    row = rundir.read_row(dest)
    assert swapped and row["attempt"] == 1
    assert (dest / "config.yaml").read_text() == "attempt: 1\n"


def test_cleanup_keeps_a_stage_whose_owner_lives_whatever_its_pid_says(tmp_path):
    """A stage of a live process in another PID namespace carries a pid that is dead here: its lock decides."""
    runs = tmp_path / "runs"
    ctx = mp.get_context("fork")
    ready, done = ctx.Event(), ctx.Event()

    def owner():
        stage = rundir.new_stage(runs)
        (stage / "config.yaml").write_text("x\n")
        os.rename(stage, stage.with_name(f"{rundir._host()}-999999-{stage.name.rsplit('-', 1)[1]}"))
        os.rename(stage.with_name(stage.name + ".lock"),
                  stage.with_name(f"{rundir._host()}-999999-{stage.name.rsplit('-', 1)[1]}.lock"))
        ready.set()
        done.wait(30)

    p = ctx.Process(target=owner)
    p.start()
    assert ready.wait(30)
    # a run into the same runs_dir cleans stale stages first: pid 999999 is dead here, but the owner holds the lock
    import sys

    from conftest import ROOT

    proc = run_py([sys.executable, "-m", "towerbench", "--config-dir", str(ROOT / "tests" / "conf"),
                   "scenario=power_tower_2d4t_short", "method=hover", f"runs_dir={runs}"], cwd=ROOT,
                  capture_output=True, text=True, timeout=300,
                  env=dict(os.environ, PYTHONPATH=str(ROOT / "tests")))
    assert proc.returncode == 3, proc.stderr
    assert len([d for d in (runs / rundir.STAGING).iterdir() if d.is_dir()]) == 1
    done.set()
    p.join()
    removed = rundir.clean_stale(runs)  # the owner is gone: now it is stale
    assert len(removed) == 1 and sorted((runs / rundir.STAGING).iterdir()) == []


def test_the_automatic_rerun_of_a_damaged_run_keeps_what_tools_wrote_into_it(tmp_path):
    import sys

    from conftest import ROOT

    args = [sys.executable, "-m", "towerbench", "--config-dir", str(ROOT / "tests" / "conf"),
            "scenario=power_tower_2d4t_short", "method=hover", f"runs_dir={tmp_path}"]
    env = dict(os.environ, PYTHONPATH=str(ROOT / "tests"))
    assert run_py(args, cwd=ROOT, capture_output=True, env=env, timeout=300).returncode == 3
    run_dir = next(tmp_path.glob("power_tower_2d4t_short/hover/seed0-*"))
    (run_dir / "figures").mkdir()
    (run_dir / "figures" / "view.html").write_text("<html></html>")
    with open(run_dir / "trajectory.csv", "a") as f:
        f.write("damage\n")
    proc = run_py(args, cwd=ROOT, capture_output=True, text=True, env=env, timeout=300)
    assert proc.returncode == 3 and "running it again" in proc.stderr
    assert "figures/ carried over from the run it replaced" in proc.stderr
    assert rundir.read_row(run_dir)["status"] == "solved"
    assert (run_dir / "figures" / "view.html").read_text() == "<html></html>"
