"""Every config in every group composes through Hydra and instantiates."""

from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir

from conftest import CONF
from towerbench.harness.config import build_method_from_cfg, build_scenario_from_cfg


def _options(group):
    return sorted(p.stem for p in (CONF / group).glob("*.yaml"))


@pytest.mark.parametrize("scenario", _options("scenario"))
def test_every_scenario_composes_and_validates(scenario):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", overrides=[f"scenario={scenario}"])
    scn = build_scenario_from_cfg(cfg.scenario)
    assert scn.name == cfg.scenario.name
    scn.mission.check(scn.params.Ts, scn.params.T)


@pytest.mark.parametrize("method", _options("method"))
def test_every_method_composes_and_instantiates(method):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", overrides=[f"method={method}"])
    m = build_method_from_cfg(cfg.method)
    assert m.name == cfg.method.name
    assert callable(m.plan)
    # every option is in its YAML, so every row records it as a p_method_ column (guess_jitter_m makes
    # stl's seeds differ: a replicate's difference must be in its row)
    import dataclasses

    if dataclasses.is_dataclass(m):
        missing = sorted(f.name for f in dataclasses.fields(m) if f.init and f.name not in cfg.method)
        assert not missing, f"conf/method/{method}.yaml lacks {missing}"


def test_groups_are_not_empty():
    assert _options("scenario") and _options("method")
    assert Path(CONF / "config.yaml").is_file()


@pytest.mark.parametrize("flight", _options("flight"))
def test_every_flight_config_composes_and_validates(flight, tower):
    from towerbench.harness.config import flight_of

    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", overrides=[f"flight={flight}"])
    fc = flight_of(cfg, tower)
    assert (fc is None) == (flight == "none")
    if fc is not None:
        assert fc.name == flight and fc.rate_hz >= 100


@pytest.mark.parametrize("experiment", _options("experiment"))
def test_every_experiment_sweeps_existing_options(experiment):
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", overrides=[f"experiment={experiment}"], return_hydra_config=True)
    params = cfg.hydra.sweeper.params
    assert params, experiment
    for group in ("scenario", "method", "flight"):
        if group in params:
            for opt in str(params[group]).split(","):
                assert opt.strip() in _options(group), f"{experiment}: {group}={opt} does not exist"


def test_the_slurm_launcher_is_found_from_outside_the_checkout(tmp_path):
    """hydra/launcher=slurm needs Hydra to find hydra_plugins.towerbench_launcher in the installed package (a
    namespace package, which setup.py must list itself): from an empty folder, with nothing on PYTHONPATH."""
    import os
    import subprocess
    import sys

    code = ("from hydra.core.plugins import Plugins; from hydra.plugins.launcher import Launcher; "
            "print(*(f'{p.__module__}.{p.__name__}' for p in Plugins.instance().discover(Launcher)))")
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=120,
                          env={k: v for k, v in os.environ.items() if k != "PYTHONPATH"})
    assert proc.returncode == 0, proc.stderr
    assert "hydra_plugins.towerbench_launcher.slurm.SlurmLauncher" in proc.stdout.split(), proc.stdout
