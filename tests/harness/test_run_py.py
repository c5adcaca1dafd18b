"""tests/forked.run_py: a fork of the test's process stands in for a fresh ``python -m``/``-c`` (the suite's CLI runs
go through it), so both must give the same exit code, output, cwd, environment, argv, warnings and logging."""

import os
import subprocess
import sys
import warnings

import pytest

from conftest import ROOT
from forked import forkable, run_py

PROBE = """
import logging, os, sys, warnings
print(__name__, sys.argv, os.getcwd(), os.environ.get("PROBE"), sys.path[0] == "", sys.stdin.read() or "-")
print("first on the path:", os.environ.get("PYTHONPATH", "").split(os.pathsep)[0] in sys.path[:3])
warnings.warn("a user warning")           # a fresh interpreter prints it to stderr
warnings.warn("shown", DeprecationWarning)  # this too: -c code is __main__, where they are shown
logging.warning("a log line")
import atexit; atexit.register(lambda: print("at exit"))
sys.exit(3)
"""


def _both(cmd, **kw):
    return run_py(cmd, **kw), run_py(cmd, fresh=True, **kw)


def test_a_fork_gives_what_a_fresh_interpreter_gives(tmp_path, monkeypatch):
    if os.environ.get("TOWERBENCH_TEST_FRESH"):
        pytest.skip("TOWERBENCH_TEST_FRESH: every run_py call is a fresh interpreter, and there is no fork to compare")
    assert forkable([sys.executable, "-c", "1"])  # the suite's worker runs one thread: the fork is taken
    warnings.simplefilter("error")  # the test's own filters never reach the child
    env = {"PROBE": "yes", "PATH": "/usr/bin:/bin", "PYTHONPATH": str(tmp_path)}
    forked, fresh = _both([sys.executable, "-c", PROBE, "x", "--y"], cwd=tmp_path, env=env, capture_output=True,
                          text=True, input="from stdin")
    assert forked.returncode == fresh.returncode == 3
    assert forked.stdout == fresh.stdout
    assert "__main__ ['-c', 'x', '--y']" in forked.stdout and "yes True from stdin" in forked.stdout
    assert "first on the path: True" in forked.stdout and forked.stdout.endswith("at exit\n")
    assert forked.stderr == fresh.stderr
    assert "UserWarning: a user warning" in forked.stderr and "WARNING:root:a log line" in forked.stderr


def test_a_module_runs_as_main_with_the_clis_exit_code_and_words():
    cmd = [sys.executable, "-m", "towerbench", "scenario=no_such_tower"]
    forked, fresh = _both(cmd, cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert forked.returncode == fresh.returncode == 2
    assert (forked.stdout, forked.stderr) == (fresh.stdout, fresh.stderr)
    assert "scenario=no_such_tower: no such scenario" in forked.stderr
    raised, _ = _both([sys.executable, "-c", "raise ValueError('boom')"], capture_output=True)
    assert raised.returncode == 1 and raised.stderr.endswith(b"ValueError: boom\n")  # bytes without text=True


def test_a_child_past_its_timeout_is_killed_and_raises_as_subprocess_does():
    with pytest.raises(subprocess.TimeoutExpired):
        run_py([sys.executable, "-c", "import time; time.sleep(30)"], timeout=0.5)
    with pytest.raises(subprocess.CalledProcessError):
        run_py([sys.executable, "-c", "import sys; sys.exit(5)"], check=True)


def test_a_child_with_process_workers_ends_when_its_work_does():
    """joblib's loky workers are told to stop when the interpreter ends its threads, before the atexit functions
    that wait for them: a fork that skipped that step would wait for ever (the joblib sweep did)."""
    code = ("from joblib import Parallel, delayed; "
            "print(Parallel(n_jobs=2, backend='loky')(delayed(abs)(-i) for i in range(4)))")
    forked = run_py([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert forked.returncode == 0 and forked.stdout == "[0, 1, 2, 3]\n", forked
