"""One run in a child process (``towerbench.harness.worker``) under the whole-run timeout.

A crash or a timeout of the child becomes a row with its status, made from the scenario and
flight the parent validated; a signal from outside abandons the attempt with no row.
"""

from __future__ import annotations

import ctypes
import io
import json
import logging
import os
import selectors
import signal
import subprocess
import sys
import shutil
import threading
import time
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from towerbench.contract import PROGRESS_ENV, PlanResult, Status
from towerbench.harness import rundir, worker
from towerbench.harness.execute import fly_and_check, planned_in_this_process, write_stage
from towerbench.harness.worker import CANNOT_WRITE
from towerbench.metrics.checks import evaluate_plan
from towerbench.scenarios import Scenario


def _die_with_parent() -> None:  # pragma: no cover - runs in the child between fork and exec
    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _failed_stage(child_stage: Path, cfg: DictConfig, scn: Scenario, fc, runs_dir: Path, status: Status, message: str,
                  elapsed: float, overrides: str) -> tuple[Path, dict]:
    """A fresh stage, in place of the child's (``child_stage``), holding the row of a run that did not finish."""
    rundir.discard(child_stage)
    result = PlanResult(status, None, "", message=message)
    st, metrics = evaluate_plan(scn, result)
    if fc is not None:
        cols, _ = fly_and_check(cfg, scn, fc, result, st)
        metrics = {**metrics, **cols}
    with rundir.staged(runs_dir) as stage:  # a full disk: no half-written stage stays behind
        return stage, write_stage(cfg, stage, scn, result, st, metrics, elapsed, None, overrides)


# A child ended by one of these was stopped from outside (scancel, kill, a shutdown), not by its method: the
# attempt is abandoned, with no row, like the parent it belongs to.
STOPPED_FROM_OUTSIDE = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)


class Stopped(SystemExit):
    """The run was stopped from outside (a signal to it or to its child); nothing of it was written."""


_REQUESTED: list[int] = []  # the exit codes of the stop signals received


def _stop(signum, frame):
    """A stop signal: remembered, then raised. A raise that lands in a finaliser (``__del__``, a weakref
    callback) is swallowed by Python, so ``check_stopped`` raises it again at the run's next step."""
    _REQUESTED.append(128 + signum)
    raise Stopped(128 + signum)


def stop_requested() -> int | None:
    """The exit code of the first stop signal received, or None."""
    return _REQUESTED[0] if _REQUESTED else None


def check_stopped() -> None:
    """Raise ``Stopped`` if a stop signal arrived (and its first raise was lost)."""
    if _REQUESTED:
        raise Stopped(_REQUESTED[0])


# "1" (set by ``enable_forked_runs``, from towerbench's own command line) in a process that only hands runs to
# children, and inherited by the launchers' job processes: each run's child is then a fork of that process,
# which has imported what the worker needs, instead of a fresh interpreter that imports it all again.
# TOWERBENCH_FORK_RUNS=0 in the environment keeps a fresh interpreter per run.
FORK_ENV = "TOWERBENCH_FORK_RUNS"


def enable_forked_runs() -> None:
    """Make this process's runs (and its launcher jobs' runs) forked children; for a process that plans nothing itself."""
    os.environ.setdefault(FORK_ENV, "1")


def _may_fork() -> bool:
    """Whether a run's child may be a fork of this process: asked for; nothing planned here (``plan_and_check``:
    harness.isolate=false, ``towerbench.plan``), whose state (OMPL's seed, solver caches) would be no clean
    start; one thread only (a fork copies the calling thread alone, and a lock another holds stays held)."""
    return (os.environ.get(FORK_ENV) == "1" and not planned_in_this_process() and hasattr(os, "fork")
            and threading.active_count() == 1)


class _Forked:
    """The worker in a fork of this process, with the parts of ``subprocess.Popen`` the harness uses: ``pid``,
    ``communicate(timeout)``, ``wait()`` and ``returncode`` (minus the signal's number when a signal ended it).

    The child starts a session of its own, dies with its parent, has the signal dispositions of a fresh
    interpreter and the stdout and stderr pipes of a Popen child, and leaves by ``os._exit`` with the worker's
    exit code: none of this process's exit handlers run there."""

    def __init__(self, job: Path, progress: Path):
        pipes = [os.pipe(), os.pipe()]  # (read, write) for stdout and stderr
        for stream in (sys.stdout, sys.stderr):  # what this process wrote is not written again by the child
            try:
                stream.flush()
            except (AttributeError, OSError, ValueError):
                pass
        try:
            pid = os.fork()
        except OSError:  # no process to be had (EAGAIN, ENOMEM): nothing of this attempt stays open
            for fd in (fd for pair in pipes for fd in pair):
                os.close(fd)
            raise
        if pid == 0:  # pragma: no cover - the child; its exit code and files are what the tests see
            _child(job, progress, pipes)
        self.pid, self.returncode = pid, None
        for r, w in pipes:
            os.close(w)
        self._sel = selectors.DefaultSelector()
        self._bufs = {r: [] for r, _ in pipes}
        self._fds = [r for r, _ in pipes]
        for r in self._fds:
            self._sel.register(r, selectors.EVENT_READ)

    def communicate(self, timeout: float | None = None) -> tuple[str, str]:
        """(stdout, stderr) once the child closed both and ended; TimeoutExpired past ``timeout`` (call again to go on)."""
        end = None if timeout is None else time.monotonic() + timeout

        def left() -> float | None:
            """Seconds to ``end`` (None: no end); TimeoutExpired once it has passed."""
            if end is None:
                return None
            if (rest := end - time.monotonic()) <= 0:
                raise subprocess.TimeoutExpired(f"fork of {self.pid}", timeout)
            return rest

        while self._sel.get_map():
            for key, _ in self._sel.select(left()):
                data = os.read(key.fd, 65536)
                if data:
                    self._bufs[key.fd].append(data)
                else:
                    self._sel.unregister(key.fd)
                    os.close(key.fd)
        while self.returncode is None:  # the pipes closed: the child is ending
            rest = left()
            if not self._reap(block=False):
                time.sleep(0.01 if rest is None else min(0.01, rest))
        out, err = (b"".join(self._bufs[fd]).decode(errors="replace") for fd in self._fds)
        return out, err

    def _reap(self, block: bool) -> bool:
        pid, status = os.waitpid(self.pid, 0 if block else os.WNOHANG)
        if pid == 0:
            return False
        self.returncode = os.waitstatus_to_exitcode(status)
        return True

    def wait(self) -> int:
        if self.returncode is None:
            self._reap(block=True)
        for fd in list(self._sel.get_map()):
            self._sel.unregister(fd)
            os.close(fd)
        return self.returncode


def _child(job: Path, progress: Path, pipes) -> None:  # pragma: no cover - runs in the forked child
    """The forked child: a session and streams of its own, a fresh interpreter's signal handling, the worker, exit."""
    code = 1
    try:
        os.setsid()
        _die_with_parent()
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        signal.signal(signal.SIGHUP, signal.SIG_DFL)
        signal.signal(signal.SIGINT, signal.default_int_handler)
        _REQUESTED.clear()
        (out_r, out_w), (err_r, err_w) = pipes
        os.dup2(out_w, 1)
        os.dup2(err_w, 2)
        for fd in (out_r, out_w, err_r, err_w):
            os.close(fd)
        sys.stdout = io.TextIOWrapper(io.FileIO(1, "w", closefd=False), line_buffering=True)
        sys.stderr = io.TextIOWrapper(io.FileIO(2, "w", closefd=False), write_through=True, errors="backslashreplace")
        root = logging.getLogger()  # the parent's log handlers (Hydra's file and console) are not the child's
        root.handlers[:] = []
        root.setLevel(logging.WARNING)
        os.environ[PROGRESS_ENV] = str(progress)
        code = worker.main([str(job)])
    except SystemExit as e:
        code = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
    except KeyboardInterrupt:  # as a fresh interpreter does: end by the signal itself
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        os.kill(os.getpid(), signal.SIGINT)
    except BaseException:
        import traceback

        traceback.print_exc()
        code = 1
    finally:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except (OSError, ValueError):
                pass
        os._exit(code)


def execute_in_child(cfg: DictConfig, scn: Scenario, fc, runs_dir: Path, timeout_s: float,
                     overrides: str = "", timeout_why: str = "") -> tuple[Path, dict]:
    """``execute`` in a child process (``towerbench.harness.worker``), killed past ``timeout_s`` or with its parent.

    ``scn`` and ``fc`` are the config's scenario and flight as the parent validated them: the
    row of a run that did not finish is made from them.

    A process of its own rather than multiprocessing, so it works the same under every launcher
    (joblib's loky workers cannot spawn multiprocessing children), and a new process per run gives
    methods with process-wide state (OMPL's seed) a clean start: a fork of this process when it
    may (``_may_fork``: the towerbench command, which plans nothing itself), else a fresh interpreter.

    SIGTERM to this process while the child runs (Slurm's scancel; submitit's job process
    would otherwise ignore it), or a child killed by SIGTERM, SIGINT or SIGHUP, raises
    ``Stopped``: the child goes, its stage is removed, and no row is written.
    """
    main = threading.current_thread() is threading.main_thread()
    before = signal.signal(signal.SIGTERM, _stop) if main else None
    try:
        return _execute_in_child(cfg, scn, fc, runs_dir, timeout_s, overrides, timeout_why)
    finally:
        if main:
            signal.signal(signal.SIGTERM, before if before is not None else signal.SIG_DFL)


def _execute_in_child(cfg: DictConfig, scn: Scenario, fc, runs_dir: Path, timeout_s: float, overrides: str,
                      timeout_why: str) -> tuple[Path, dict]:
    with rundir.staged(runs_dir) as stage:  # a signal at any point below: the stage goes with the attempt
        return _run_child(stage, cfg, scn, fc, runs_dir, timeout_s, overrides, timeout_why)


def _run_child(stage: Path, cfg: DictConfig, scn: Scenario, fc, runs_dir: Path, timeout_s: float, overrides: str,
               timeout_why: str) -> tuple[Path, dict]:
    check_stopped()
    job = stage.with_name(stage.name + ".job.json")
    job.write_text(json.dumps({"config": OmegaConf.to_container(cfg, resolve=True), "stage": str(stage),
                               "overrides": overrides}))
    t0 = time.perf_counter()
    progress = job.with_name(job.name + ".progress")  # the method's last report_progress line
    try:
        if _may_fork():
            proc = _Forked(job, progress)
        else:
            proc = subprocess.Popen([sys.executable, "-m", "towerbench.harness.worker", str(job)],
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                                    preexec_fn=_die_with_parent, env={**os.environ, PROGRESS_ENV: str(progress)})
        try:
            check_stopped()
            err = _wait_with_heartbeat(proc, timeout_s, f"{cfg.scenario.get('name', '?')} / "
                                       f"{cfg.method.get('name', '?')} / seed {cfg.seed}", progress)
        except subprocess.TimeoutExpired:
            _kill(proc)
            elapsed = time.perf_counter() - t0
            return _failed_stage(stage, cfg, scn, fc, runs_dir, Status.TIMEOUT,
                                 f"harness timeout after {timeout_s:g} s (plan, flight and checks)"
                                 + (f", set by {timeout_why}" if timeout_why else ""), elapsed, overrides)
        except BaseException:  # Ctrl-C, SIGTERM, submitit's requeue: the child goes too, and its half-written stage
            _kill(proc)
            rundir.discard(stage)
            raise
    finally:
        job.unlink(missing_ok=True)
        progress.unlink(missing_ok=True)
        progress.with_name(progress.name + ".tmp").unlink(missing_ok=True)
    elapsed = time.perf_counter() - t0
    if proc.returncode == 0:
        try:
            return stage, rundir.read_row(stage)
        except (rundir.MissingRunError, rundir.DamagedRunError) as e:
            err = f"{err}\n{e}"
    code = proc.returncode
    if code == CANNOT_WRITE:  # a full disk: like the parent's own write failing, no row and exit 1
        rundir.discard(stage)
        tail = " | ".join((err or "").strip().splitlines()[-2:])
        raise OSError(f"the run process could not write its files ({tail})")
    if code < 0 and -code in STOPPED_FROM_OUTSIDE:
        rundir.discard(stage)
        raise Stopped(128 - code)
    why = f"killed by signal {signal.Signals(-code).name}" if code < 0 else f"exited with code {code}"
    tail = " | ".join((err or "").strip().splitlines()[-3:])
    return _failed_stage(stage, cfg, scn, fc, runs_dir, Status.CRASHED,
                         f"run process {why}" + (f": {tail}" if tail else ""), elapsed, overrides)


def heartbeat_s() -> float:
    """Seconds between "still running" lines (TOWERBENCH_HEARTBEAT_S, default 10; a terminal's line updates each second)."""
    try:
        return max(0.05, float(os.environ.get("TOWERBENCH_HEARTBEAT_S", "10")))
    except ValueError:
        return 10.0


def _wait_with_heartbeat(proc: "subprocess.Popen | _Forked", timeout_s: float, label: str, progress: Path) -> str:
    """The child's stderr once it ends; meanwhile a sign of life on stderr: on a terminal one line that counts the
    seconds, otherwise a line every ``heartbeat_s()``, each with the run's last ``report_progress`` line (the
    method's while it plans, then the harness's own: checking the plan, how far its flight is). Raises
    TimeoutExpired past ``timeout_s``."""
    tty = sys.stderr.isatty()
    step = 1.0 if tty else heartbeat_s()
    t0 = time.perf_counter()
    shown = False
    while True:
        left = timeout_s - (time.perf_counter() - t0)
        try:
            _, err = proc.communicate(timeout=max(0.0, min(step, left)))
            break
        except subprocess.TimeoutExpired:
            if time.perf_counter() - t0 >= timeout_s:
                raise
            elapsed = time.perf_counter() - t0
            try:
                said = ": " + progress.read_text()[:200]
            except OSError:
                said = ""
            if tty:
                line = f"  {label}: running {elapsed:.0f} s (timeout {timeout_s:g} s){said}"
                print(f"\r\033[K{line[:shutil.get_terminal_size().columns - 1]}", end="", file=sys.stderr, flush=True)
                shown = True
            else:
                print(f"towerbench: {label} still running after {elapsed:.0f} s (timeout {timeout_s:g} s){said}",
                      file=sys.stderr, flush=True)
    if shown:
        print("\r\033[K", end="", file=sys.stderr, flush=True)
    return err


def _kill(proc: "subprocess.Popen | _Forked") -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait()
