"""A run composes its config once (towerbench.harness.cli.composed_once), and gets the config Hydra's two
composes give it."""

import contextlib
import sys

import hydra
import pytest
from hydra._internal.config_loader_impl import ConfigLoaderImpl
from hydra.core.global_hydra import GlobalHydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import OmegaConf

from conftest import TEST_CONF
from towerbench.harness import cli
from towerbench.harness.config import CONF_DIR

_LOADS = ConfigLoaderImpl._load_configuration_impl  # Hydra's compose, counted in each test


def _seen(argv: list[str], once: bool, monkeypatch) -> dict:
    """What the task function of a ``hydra.main`` app over conf/ is handed for ``argv``, and how many composes
    ran; or the error it ended with."""
    got: dict = {"composes": 0}

    def counted(self, *a, **kw):
        got["composes"] += 1
        return _LOADS(self, *a, **kw)

    monkeypatch.setattr(ConfigLoaderImpl, "_load_configuration_impl", counted)

    @hydra.main(version_base="1.3", config_path=CONF_DIR, config_name="config")
    def task(cfg):
        hc = HydraConfig.get()
        got["cfg"] = OmegaConf.to_container(cfg, resolve=False)
        got["mode"] = str(hc.mode)
        got["hydra"] = {"choices": dict(hc.runtime.choices), "task": list(hc.overrides.task),
                        "hydra": [o for o in hc.overrides.hydra if o != "hydra.mode=RUN"],
                        "override_dirname": hc.job.override_dirname, "searchpath": list(hc.searchpath)}
        if hc.mode.name == "MULTIRUN":
            got.setdefault("jobs", 0)
            got["jobs"] += 1

    monkeypatch.setattr(sys, "argv", ["towerbench", *argv])
    monkeypatch.setenv("HYDRA_FULL_ERROR", "1")
    try:
        with cli.composed_once(argv) if once else contextlib.nullcontext():
            task()
    except BaseException as e:  # noqa: BLE001 - the error is what is compared
        got["error"] = f"{type(e).__name__}: {e}"
    finally:
        GlobalHydra.instance().clear()
    return got


RUNS = [
    ["scenario=power_tower_4d8t", "method=rrtstar", "seed=3"],
    [f"hydra.searchpath=[file://{TEST_CONF}]", "scenario=mini_flight", "flight=nominal", "method.tol=1e-5"],
    ["scenario=power_tower_2d4t_short", "scenario.params.T=40", "++harness.timeout_s=99", "hydra.mode=RUN"],
]


@pytest.mark.parametrize("argv", RUNS, ids=["plain", "searchpath", "hydra.mode"])
def test_a_run_composes_once_and_gets_the_config_of_hydras_two_composes(argv, monkeypatch, tmp_path):
    argv = [*argv, f"runs_dir={tmp_path}"]
    hydras, ours = _seen(argv, False, monkeypatch), _seen(argv, True, monkeypatch)
    assert "error" not in hydras and "error" not in ours, (hydras.get("error"), ours.get("error"))
    assert (hydras["composes"], ours["composes"]) == (2, 1)
    assert ours["mode"] == hydras["mode"] == "RunMode.RUN"
    assert ours["cfg"] == hydras["cfg"]
    assert ours["hydra"] == hydras["hydra"]


def test_what_does_not_compose_as_a_run_is_hydras_own(monkeypatch, tmp_path):
    # a sweep value without -m: Hydra's error, word for word
    argv = ["seed=0,1", f"runs_dir={tmp_path}"]
    hydras, ours = _seen(argv, False, monkeypatch), _seen(argv, True, monkeypatch)
    assert "Ambiguous value for argument 'seed=0,1'" in hydras["error"]
    assert ours["error"] == hydras["error"] and "cfg" not in ours
    # an unknown group value
    argv = ["method=nosuch"]
    hydras, ours = _seen(argv, False, monkeypatch), _seen(argv, True, monkeypatch)
    assert "method/nosuch" in hydras["error"] and ours["error"] == hydras["error"]


def test_an_experiment_that_sets_multirun_still_sweeps(monkeypatch, tmp_path):
    exp = tmp_path / "conf" / "experiment"
    exp.mkdir(parents=True)
    (exp / "two_seeds.yaml").write_text("# @package _global_\nhydra:\n  mode: MULTIRUN\n  sweeper:\n"
                                        "    params:\n      seed: 0,1\n")
    argv = [f"hydra.searchpath=[file://{tmp_path / 'conf'}]", "experiment=two_seeds", "hydra/sweeper=basic",
            "hydra/launcher=basic", f"runs_dir={tmp_path / 'runs'}"]
    hydras, ours = _seen(argv, False, monkeypatch), _seen(argv, True, monkeypatch)
    assert "error" not in ours, ours.get("error")
    assert ours["mode"] == hydras["mode"] == "RunMode.MULTIRUN"
    assert ours["jobs"] == hydras["jobs"] == 2
    assert ours["composes"] == hydras["composes"]
