"""Bounded input: a config file beyond the size or alias-expansion limits is an exit 2 with one line, within
seconds; SIGTERM is honoured at every stage of a run, before its child starts too."""

import os
import signal
import subprocess
import sys
import time

import pytest

from conftest import ROOT, TEST_CONF
from forked import run_py
from towerbench.harness import limits


def _bomb(levels: int = 8, fan: int = 10) -> str:
    text = "defaults: [power_tower_2d4t_short, _self_]\nname: bomb\nlol0: &a0 [" + ", ".join(["x"] * fan) + "]\n"
    for i in range(1, levels):
        text += f"lol{i}: &a{i} [" + ", ".join([f"*a{i - 1}"] * fan) + "]\n"
    return text


def _app(conf, *args, timeout=60):
    return run_py([sys.executable, "-m", "towerbench", "--config-dir", str(conf), *args], cwd=ROOT,
                  capture_output=True, text=True, timeout=timeout)


def test_an_alias_bomb_is_refused_in_seconds_with_one_line(tmp_path):
    (tmp_path / "conf" / "scenario").mkdir(parents=True)
    (tmp_path / "conf" / "scenario" / "bomb.yaml").write_text(_bomb())
    t0 = time.monotonic()
    proc = _app(tmp_path / "conf", "scenario=bomb", f"runs_dir={tmp_path / 'runs'}")
    assert proc.returncode == 2 and time.monotonic() - t0 < 30
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "bomb.yaml: its YAML aliases expand to" in lines[0] and "200000" in lines[0]
    assert not (tmp_path / "runs").exists()


def test_a_config_file_too_large_is_refused(tmp_path):
    (tmp_path / "conf" / "scenario").mkdir(parents=True)
    big = tmp_path / "conf" / "scenario" / "big.yaml"
    with open(big, "w") as f:
        f.write("defaults: [power_tower_2d4t_short, _self_]\nname: big\n")
        f.write(("# " + "x" * 1022 + "\n") * (limits.MAX_BYTES // 1024 + 1))
    proc = _app(tmp_path / "conf", "scenario=big", f"runs_dir={tmp_path / 'runs'}")
    assert proc.returncode == 2 and f"more than the {limits.MAX_BYTES} a config file may have" in proc.stderr


def test_the_limits_raise_for_the_python_api():
    limits.install()
    from omegaconf import OmegaConf

    with pytest.raises(limits.InputTooLarge, match="expand to"):
        OmegaConf.create(_bomb().split("\n", 2)[2])
    assert OmegaConf.create(_bomb(levels=2).split("\n", 2)[2])["lol1"][0][0] == "x"  # small aliases are fine


@pytest.mark.parametrize("delay_s", [0.2, 1.0, 2.0])
def test_sigterm_is_honoured_at_any_stage(tmp_path, delay_s):
    """Imports, composition, validation, the child's start: the run stops within seconds and writes no row.

    The run is the test method that naps 8 s before it plans (tests/bad_methods.py), so the signal lands
    inside it however fast the machine: stl plans the short scene in under 2 s with the start-up here."""
    proc = subprocess.Popen([sys.executable, "-m", "towerbench", "--config-dir", str(TEST_CONF),
                             "scenario=power_tower_2d4t_short", "method=napping_hover", f"runs_dir={tmp_path}"],
                            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            env=dict(os.environ, PYTHONPATH=str(ROOT / "tests")))
    time.sleep(delay_s)
    proc.send_signal(signal.SIGTERM)
    t0 = time.monotonic()
    proc.communicate(timeout=30)
    assert time.monotonic() - t0 < 10
    assert proc.returncode in (-signal.SIGTERM, 128 + signal.SIGTERM)
    assert not list(tmp_path.rglob("result.json"))
    assert not [p for p in tmp_path.glob(".staging/*") if p.is_dir()]



def _main_with(app, tmp_path, monkeypatch):
    """towerbench's main() around ``app`` in place of the Hydra app; the SIGTERM handler it installs is undone."""
    import towerbench.__main__ as entry
    from towerbench.harness import isolate

    monkeypatch.setattr(entry, "app", app)
    monkeypatch.setattr(sys, "argv", ["towerbench", f"runs_dir={tmp_path}"])
    monkeypatch.setattr(isolate, "_REQUESTED", [])
    before = signal.getsignal(signal.SIGTERM)
    try:
        entry.main()
    finally:
        signal.signal(signal.SIGTERM, before)


def test_a_stop_that_surfaces_as_another_error_still_exits_as_stopped(tmp_path, monkeypatch):
    """SIGTERM inside OmegaConf's flag handling once came out as an AttributeError from a finally (exit 2 or 1)."""
    import os

    from towerbench.harness.isolate import Stopped

    def app():
        try:
            os.kill(os.getpid(), signal.SIGTERM)  # the handler main installed raises Stopped here
        finally:
            raise AttributeError("'NoneType' object has no attribute '_invalidate_flags_cache'")

    with pytest.raises(Stopped) as stopped:
        _main_with(app, tmp_path, monkeypatch)
    assert stopped.value.code == 128 + signal.SIGTERM


def test_an_error_without_a_stop_is_not_called_one(tmp_path, monkeypatch):
    def app():
        raise AttributeError("a real bug")

    with pytest.raises(AttributeError, match="a real bug"):
        _main_with(app, tmp_path, monkeypatch)
