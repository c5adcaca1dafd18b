import copy
import functools
import os
from pathlib import Path

import numpy as np
import pytest
from omegaconf import OmegaConf

os.environ.setdefault("OMP_NUM_THREADS", "1")

ROOT = Path(__file__).resolve().parents[1]
CONF = ROOT / "conf"
TEST_CONF = ROOT / "tests" / "conf"  # the tests' own configs: scenario mini_flight, the broken methods


def box(lo, hi):
    """(A, b) of an axis-aligned box."""
    return np.vstack([np.eye(3), -np.eye(3)]), np.concatenate([np.asarray(hi, float), -np.asarray(lo, float)])


def scenario_cfg(name: str, conf: Path = CONF) -> dict:
    """A scenario config of ``conf`` as plain values, with Hydra-style defaults (one level) merged.

    Each caller gets its own copy to change; the file is read and merged once per process and (path, mtime)
    (about 0.23 s a read with OmegaConf, which the fuzzed scenario values paid 200 times)."""
    path = conf / "scenario" / f"{name}.yaml"
    return copy.deepcopy(_scenario_cfg(path, path.stat().st_mtime_ns))


@functools.lru_cache(maxsize=None)
def _scenario_cfg(path: Path, mtime_ns: int) -> dict:
    raw = OmegaConf.load(path)
    base = OmegaConf.create()
    for d in raw.get("defaults", []):
        if d != "_self_":
            base = OmegaConf.merge(base, OmegaConf.create(scenario_cfg(d, path.parents[1])))
    raw.pop("defaults", None)
    return OmegaConf.to_container(OmegaConf.merge(base, raw), resolve=True)


def load_scenario(name: str, conf: Path = CONF):
    from towerbench.scenarios import build_scenario

    cfg = scenario_cfg(name, conf)
    cfg.pop("_target_", None)
    return build_scenario(**cfg)


@pytest.fixture(scope="session")
def tower():
    return load_scenario("power_tower_2d4t")


def find_run(runs, scenario: str, method: str, seed: int = 0, overrides: str = "") -> Path:
    """The one run directory of (scenario, method, seed) made with exactly ``overrides``."""
    import json

    hits = [p.parent for p in (Path(runs) / scenario / method).glob(f"seed{seed}-*/result.json")
            if json.loads(p.read_text()).get("overrides", "") == overrides]
    assert len(hits) == 1, f"{len(hits)} runs of {scenario}/{method}/seed{seed} with overrides {overrides!r}: {hits}"
    return hits[0]


def main_in_process(capfd, monkeypatch, *args):
    """(exit code, stdout, stderr) of ``towerbench ARGS``, called as towerbench.__main__.main() in this process.

    The same entry point, parsing, checks, messages and exit code as a fresh ``python -m towerbench`` (which costs
    about 2 s of start-up and imports a call); the SIGTERM handler, stop record, YAML limits' exit code,
    HYDRA_FULL_ERROR and logging set-up (Hydra's job_logging) it leaves are undone."""
    import logging
    import signal
    import sys

    import towerbench.__main__ as entry
    from towerbench.harness import isolate, limits

    monkeypatch.setattr(limits, "_EXIT", limits._EXIT)  # main makes a refused YAML file end the process (exit 2)
    monkeypatch.setattr(sys, "argv", ["towerbench", *args])
    if "HYDRA_FULL_ERROR" not in os.environ:  # main sets it; the test's later subprocesses get what they had
        monkeypatch.delenv("HYDRA_FULL_ERROR", raising=False)
    monkeypatch.setattr(isolate, "_REQUESTED", [])
    monkeypatch.chdir(ROOT)
    before = signal.getsignal(signal.SIGTERM)
    root = logging.getLogger()
    handlers, level = list(root.handlers), root.level
    capfd.readouterr()
    try:
        entry.main()
        code = 0
    except SystemExit as e:
        code = e.code if isinstance(e.code, int) else 1
    finally:
        signal.signal(signal.SIGTERM, before)
        root.handlers[:], root.level = handlers, level
    out, err = capfd.readouterr()
    return code, out, err


def tool_in_process(capsys, name: str, *args):
    """(exit code, stderr) of ``python -m NAME ARGS``'s ``main(argv)`` called in this process: the module users type
    (a package's ``__main__``), the same parsing, checks and messages, without a fresh interpreter's start-up."""
    import importlib

    module = importlib.import_module(name)
    if not hasattr(module, "main"):
        module = importlib.import_module(f"{name}.__main__")
    capsys.readouterr()
    code = module.main([str(a) for a in args])
    return code, capsys.readouterr().err


def towerbench_cli(fresh: bool, capfd, monkeypatch, *args, env=None, timeout: float = 300):
    """(exit code, stdout, stderr) of ``towerbench ARGS``: as a fresh ``python -m towerbench`` (run in ROOT, with
    ``env`` when given, killed past ``timeout``), or through the same entry point in this process (``main_in_process``)."""
    import subprocess
    import sys

    if not fresh:
        return main_in_process(capfd, monkeypatch, *args)
    proc = subprocess.run([sys.executable, "-m", "towerbench", *map(str, args)], cwd=ROOT, capture_output=True,
                          text=True, timeout=timeout, env=env)
    return proc.returncode, proc.stdout, proc.stderr
