"""``python -m MODULE ARGS`` and ``python -c CODE ARGS`` as forks of the test's process: ``run_py`` takes what
``subprocess.run`` takes and gives what it gives.

A fresh interpreter spends about 1.5 s of CPU on start-up and imports (SciPy, Hydra, pandas) before it does
anything, and the suite starts well over a hundred. A fork of the test's process has them already. The child is made
to look like a fresh ``python``: its own cwd, environment, ``sys.argv``, ``sys.path`` (cwd and PYTHONPATH first),
standard streams on the given files, default SIGINT and SIGTERM, no fault handler (unless PYTHONFAULTHANDLER), the
warning filters and logging of a fresh start, no Hydra instance, its own atexit functions; the module runs as
``__main__`` (``runpy``), as ``-m`` runs it, and at its end the threads are shut down and then the atexit functions
run, as the interpreter does (a joblib sweep's loky workers are told to stop there, or its end waits on them for
ever). What it keeps is what a fork keeps: modules already imported and their caches. Tests of a process as such
(its signals, a fresh interpreter's imports, the plugins found from another folder) call ``subprocess`` themselves.
``TOWERBENCH_TEST_FRESH=1`` makes ``run_py`` start fresh interpreters throughout, and so does a process that runs
other threads (a fork copies the calling thread alone).
"""

from __future__ import annotations

import atexit
import faulthandler
import logging
import os
import select
import signal
import subprocess
import sys
import tempfile
import threading
import time
import warnings
from pathlib import Path


def forkable(cmd) -> bool:
    """Whether ``run_py`` forks for ``cmd`` (the rest go to ``subprocess.run``)."""
    return (not os.environ.get("TOWERBENCH_TEST_FRESH") and hasattr(os, "fork") and threading.active_count() == 1
            and len(cmd) >= 3 and cmd[0] == sys.executable and cmd[1] in ("-m", "-c"))


def run_py(cmd, *, cwd=None, env=None, timeout=None, capture_output=False, text=False, input=None, check=False,
           preexec_fn=None, fresh=False):
    """``subprocess.run(cmd, ...)`` for ``cmd = [sys.executable, "-m" | "-c", ...]``, the interpreter a fork of this
    one (a fresh one with ``fresh``, where this process cannot fork or runs other threads, or where
    TOWERBENCH_TEST_FRESH is set)."""
    cmd = [os.fspath(c) for c in cmd]
    if fresh or not forkable(cmd):
        return subprocess.run(cmd, cwd=cwd, env=env, timeout=timeout, capture_output=capture_output, text=text,
                              input=input, check=check, preexec_fn=preexec_fn)
    with tempfile.TemporaryDirectory(prefix="run_py-") as tmp:
        out, err, inp = (Path(tmp) / n for n in ("stdout", "stderr", "stdin"))
        if input is not None:
            inp.write_bytes(input.encode() if isinstance(input, str) else input)
        for f in (sys.stdout, sys.stderr):
            f.flush()
        pid = os.fork()
        if pid == 0:  # pragma: no cover - the child
            _child(cmd, cwd, env, out if capture_output else None, err if capture_output else None,
                   inp if input is not None else None, preexec_fn)
        code = _wait(pid, timeout)
        stdout = stderr = None
        if capture_output:
            stdout, stderr = out.read_bytes(), err.read_bytes()
            if text or input is not None and isinstance(input, str):
                stdout, stderr = _text(stdout), _text(stderr)
    if code is None:
        raise subprocess.TimeoutExpired(cmd, timeout, output=stdout, stderr=stderr)
    done = subprocess.CompletedProcess(cmd, code, stdout, stderr)
    if check:
        done.check_returncode()
    return done


def _text(data: bytes) -> str:
    """As ``subprocess`` decodes in text mode: the locale's encoding, universal newlines."""
    import locale

    return data.decode(locale.getpreferredencoding(False)).replace("\r\n", "\n").replace("\r", "\n")


def _wait(pid: int, timeout: float | None) -> int | None:
    """The child's exit code (negative: the signal that ended it), or None when it was killed past ``timeout``."""
    try:
        fd = os.pidfd_open(pid)
    except (AttributeError, OSError):
        fd = None
    deadline = None if timeout is None else time.monotonic() + timeout
    try:
        while True:
            done, status = os.waitpid(pid, os.WNOHANG)
            if done:
                return os.waitstatus_to_exitcode(status)
            left = None if deadline is None else deadline - time.monotonic()
            if left is not None and left <= 0:
                os.kill(pid, signal.SIGKILL)
                os.waitpid(pid, 0)
                return None
            if fd is not None:
                select.select([fd], [], [], left)
            else:
                time.sleep(0.01 if left is None else min(0.01, left))
    finally:
        if fd is not None:
            os.close(fd)


def _fresh_warnings():  # pragma: no cover - runs in the fork
    """The warning filters and printing of a fresh interpreter (CPython's defaults, then PYTHONWARNINGS), whatever
    the test's process had (pytest records warnings, and a test may make them errors)."""
    warnings.resetwarnings()  # also forgets which warnings were shown already
    warnings.filterwarnings("default", category=DeprecationWarning, module="__main__", append=True)
    for category in (DeprecationWarning, PendingDeprecationWarning, ImportWarning, ResourceWarning):
        warnings.filterwarnings("ignore", category=category, append=True)
    warnings._processoptions([o for o in os.environ.get("PYTHONWARNINGS", "").split(",") if o])

    def show(msg):  # the standard library's _showwarnmsg_impl: to the message's file or stderr
        try:
            (msg.file or sys.stderr).write(warnings._formatwarnmsg(msg))
        except OSError:
            pass
    warnings.showwarning = warnings._showwarning_orig
    warnings._showwarnmsg_impl = show


def _child(cmd, cwd, env, out, err, inp, preexec_fn):  # pragma: no cover - runs in the fork
    code = 1
    try:
        os.dup2(os.open(inp or os.devnull, os.O_RDONLY), 0)
        if out is not None:
            os.dup2(os.open(out, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600), 1)
            os.dup2(os.open(err, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600), 2)
        sys.stdin = sys.__stdin__ = open(0, closefd=False)
        sys.stdout = sys.__stdout__ = open(1, "w", closefd=False)
        sys.stderr = sys.__stderr__ = open(2, "w", buffering=1, closefd=False, errors="backslashreplace")
        if cwd is not None:
            os.chdir(cwd)
        if env is not None:
            os.environ.clear()
            os.environ.update(env)
        extra = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
        sys.path[:0] = [os.getcwd() if cmd[1] == "-m" else "", *extra]
        signal.signal(signal.SIGINT, signal.default_int_handler)
        if os.environ.get("PYTHONFAULTHANDLER"):  # pytest's handler writes to a copy of its own stderr
            faulthandler.enable()
        else:
            faulthandler.disable()
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        _fresh_warnings()
        root = logging.getLogger()
        root.handlers[:] = []
        root.setLevel(logging.WARNING)
        if "hydra" in sys.modules:
            from hydra.core.global_hydra import GlobalHydra

            GlobalHydra.instance().clear()
        if preexec_fn is not None:  # where subprocess calls it: after the streams, cwd and signals, before the program
            preexec_fn()
        atexit._clear()
        try:
            if cmd[1] == "-m":
                import importlib.util
                import runpy

                name = cmd[2]
                spec = importlib.util.find_spec(name)
                sys.modules.pop(f"{name}.__main__" if spec and spec.submodule_search_locations else name, None)
                sys.argv = [name, *cmd[3:]]
                runpy.run_module(name, run_name="__main__", alter_sys=True)
            else:
                import types

                main = types.ModuleType("__main__")
                sys.modules["__main__"] = main
                sys.argv = ["-c", *cmd[3:]]
                exec(compile(cmd[2], "<string>", "exec"), main.__dict__)
            code = 0
        except SystemExit as e:
            if e.code is None or isinstance(e.code, int):
                code = e.code or 0
            else:
                print(e.code, file=sys.stderr)
                code = 1
        except BaseException:
            import traceback

            traceback.print_exc()
            code = 1
        threading._shutdown()  # as the interpreter ends: executors told to stop, threads joined
        atexit._run_exitfuncs()
    except BaseException:
        import traceback

        traceback.print_exc()
    finally:
        for f in (sys.stdout, sys.stderr):
            try:
                f.flush()
            except Exception:
                pass
        os._exit(code)
