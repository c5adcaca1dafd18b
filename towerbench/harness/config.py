"""A composed config checked and built: the scenario, the method and the flight of one run, its hash and its place.

Everything here runs before anything is written: bad input raises ``ConfigError`` (or the
scenario's and method's own ``ValueError``) naming the key and the value.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import json
import os
from pathlib import Path

from omegaconf import DictConfig, ListConfig, OmegaConf

from towerbench.harness import rundir
from towerbench.options import check_fields, check_instance, option
from towerbench.scenarios import Scenario



def _conf_dir() -> str:
    """The configs: ``towerbench/conf`` in an installed wheel, else the checkout's top-level ``conf/``."""
    package = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    installed = os.path.join(package, "conf")
    return installed if os.path.isfile(os.path.join(installed, "config.yaml")) else \
        os.path.join(os.path.dirname(package), "conf")


CONF_DIR = _conf_dir()

SEED_MAX = 2**32 - 1  # OMPL's and numpy's seeds are 32-bit


class ConfigError(ValueError):
    """A config value that cannot be used; the message names the key and the value."""


@dataclasses.dataclass(frozen=True)
class Harness:
    """``harness.*``: how a run is executed (not part of what is planned, so not in the config hash)."""

    isolate: bool = True  # plan, fly and check in a child process (needed for the timeout)
    timeout_s: float = option(3600.0, gt=0, le=1e6)  # the child is killed past this (plan, flight and checks together)

    def __post_init__(self):
        check_instance(self, "harness", ConfigError)


@dataclasses.dataclass(frozen=True)
class Top:
    """The keys of config.yaml itself (``runs_dir`` is checked as a path)."""

    seed: int = option(0, ge=0, le=SEED_MAX)
    force: bool = False


def harness_of(cfg: DictConfig) -> Harness:
    node = cfg.get("harness")
    spec = OmegaConf.to_container(node, resolve=True) if node is not None else {}
    return Harness(**check_fields(Harness, dict(spec), "harness", ConfigError))


def check_top(cfg: DictConfig) -> None:
    """seed, force and runs_dir: the keys of config.yaml itself."""
    check_fields(Top, {"seed": cfg.get("seed"), "force": cfg.get("force", False)}, "", ConfigError)
    runs = cfg.get("runs_dir")
    if not isinstance(runs, str) or not runs.strip():
        raise ConfigError(f"runs_dir must be a directory path (got {runs!r})")


_ENVIRONMENT = ("${oc.env:", "${oc.decode:")


def _no_environment(prefix: str, node) -> None:
    """What is planned never comes from the environment: its values are recorded in every row and hashed.

    A value of ``prefix`` (scenario, method, flight) that interpolates an environment variable,
    quoted or not, is refused, naming the key; ``runs_dir`` may (a cluster's scratch folder).
    """
    raw = OmegaConf.to_container(node, resolve=False) if isinstance(node, (DictConfig, ListConfig)) else node

    def walk(key: str, v) -> None:
        if isinstance(v, dict):
            for k, x in v.items():
                walk(f"{key}.{k}", x)
        elif isinstance(v, list):
            for i, x in enumerate(v):
                walk(f"{key}.{i}", x)
        elif isinstance(v, str) and any(e in v.replace(" ", "") for e in _ENVIRONMENT):
            raise ConfigError(f"{key} may not read the environment (got {v!r}): what is planned is recorded in "
                              f"every row; give the value itself")
    walk(prefix, raw)


def _import(target: str):
    import importlib

    mod, _, attr = target.rpartition(".")
    try:
        return getattr(importlib.import_module(mod), attr)
    except (ImportError, AttributeError, ValueError):
        raise ConfigError(f"_target_ {target!r} cannot be imported") from None


def _scenario_builder(target: str):
    """The scenario ``_target_``: a function annotated to return a Scenario (never any importable callable)."""
    import typing

    fn = _import(target)
    try:
        returns = typing.get_type_hints(fn).get("return") if callable(fn) else None
    except Exception:  # annotations that do not resolve
        returns = None
    if returns is not Scenario:
        raise ConfigError(f"scenario._target_ {target!r} is no scenario builder (a function annotated to return "
                          f"towerbench.scenarios.Scenario, such as towerbench.scenarios.build_scenario)")
    return fn


def _method_class(target: str):
    """The method ``_target_``: a class with ``validate`` and ``plan`` (the Method protocol), nothing else."""
    import inspect

    cls = _import(target)
    if not (inspect.isclass(cls) and callable(getattr(cls, "plan", None)) and callable(getattr(cls, "validate", None))):
        raise ConfigError(f"method._target_ {target!r} is no method (a class with validate and plan, see "
                          f"towerbench.contract.Method)")
    return cls


def build_scenario_from_cfg(node: DictConfig) -> Scenario:
    _no_environment("scenario", node)
    kw = OmegaConf.to_container(node, resolve=True)
    target = kw.pop("_target_", "towerbench.scenarios.build_scenario")
    kw.pop("suite", None)  # a suite instance's name and variation: columns of its rows (rows.suite_columns)
    try:
        return _scenario_builder(target)(**kw)
    except TypeError as e:
        raise ConfigError(f"scenario: {e}") from None


def build_method_from_cfg(node: DictConfig):
    """The method, its options checked against the class's typed fields (a string is no bool)."""
    _no_environment("method", node)
    kw = OmegaConf.to_container(node, resolve=True)
    target = kw.pop("_target_", None)
    if target is None:
        raise ConfigError("method._target_ is missing")
    cls = _method_class(target)
    if dataclasses.is_dataclass(cls):
        kw = check_fields(cls, kw, "method", ConfigError)
    try:
        return cls(**kw)
    except TypeError as e:
        raise ConfigError(f"method: {e}") from None


def config_hash(cfg: DictConfig, scn: Scenario | None = None) -> str:
    """Hash of the resolved scenario, method and seed (and flight, when flown): what makes two runs the same run.

    The scenario's mission is generated from its config by code, so the hash covers the
    mission text the scenario states too: a change of that code is a new run, not a cached one.
    ``scn``, when given, is that config's scenario, already built.
    """
    data = {k: OmegaConf.to_container(cfg[k], resolve=True) for k in ("scenario", "method")}
    data["mission"] = (dict(scn.mission_text) if scn is not None
                       else _mission_text(json.dumps(data["scenario"], sort_keys=True)))
    data["seed"] = int(cfg.seed)
    flight = cfg.get("flight")
    if flight is not None and flight.get("enabled"):  # unflown runs keep the hash they always had
        data["flight"] = OmegaConf.to_container(flight, resolve=True)
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:16]


@functools.lru_cache(maxsize=64)
def _mission_text(scenario_json: str) -> dict:
    node = OmegaConf.create(json.loads(scenario_json))
    return dict(build_scenario_from_cfg(node).mission_text)


def run_dir_of(cfg: DictConfig, chash: str | None = None) -> Path:
    """``runs_dir/<scenario>/<method>/seed<seed>-<config hash>``: the hash decides, the names are for people."""
    return rundir.run_path(cfg.runs_dir, cfg.scenario.name, cfg.method.name, int(cfg.seed),
                           chash or config_hash(cfg))


def _select(cfg: DictConfig, key: str, default: str = "?") -> str:
    """A config value as text for an error row, whatever state the config is in."""
    try:
        return str(OmegaConf.select(cfg, key, default=default, throw_on_resolution_failure=False))
    except Exception:
        return default


def _error_hash(cfg: DictConfig) -> str:
    """The config hash, or (when the config cannot even be hashed: its values do not resolve or do not
    build) a hash of its unresolved text, marked with a leading x."""
    try:
        return config_hash(cfg)
    except Exception:
        raw = {k: OmegaConf.to_container(cfg[k], resolve=False) for k in ("scenario", "method") if k in cfg}
        raw["seed"] = str(cfg.get("seed")) if "seed" in cfg else None
        return "x" + hashlib.sha256(json.dumps(raw, sort_keys=True, default=str).encode()).hexdigest()[:15]


def flight_of(cfg: DictConfig, scn: Scenario):
    """The run's FlightConfig (validated against the scenario), or None when the run is not flown."""
    from towerbench.sim import FlightConfig

    node = cfg.get("flight")
    if node is not None:
        _no_environment("flight", node)
    spec = OmegaConf.to_container(node, resolve=True) if node is not None else None
    fc = FlightConfig.from_config(spec, scn, int(cfg.seed))
    return fc if fc.enabled else None


def _same_as_suite(cfg: DictConfig, scn: Scenario) -> None:
    """A suite instance must build the scenario its manifest recorded (else the code that builds it changed)."""
    from towerbench.suite import scenario_sha256

    want = OmegaConf.select(cfg, "scenario.suite.scenario_json_sha256", default=None)
    if want is not None and scenario_sha256(scn) != want:
        raise ConfigError(f"scenario.suite.scenario_json_sha256: instance {scn.name!r} builds a scenario.json other "
                          f"than its suite recorded ({str(want)[:12]}...): the code that builds scenarios changed "
                          f"since the suite was made; make the suite again")


def validate(cfg: DictConfig):
    """Check every value of the config and build scenario, method and flight (None: not flown).

    Raises ``ConfigError`` / ``ScenarioError`` / ``ValueError`` naming the key, before anything
    is written or run; a method's ``validate(scenario)`` checks what needs the scenario
    (grids, an IPOPT linear solver that this build has).
    """
    check_top(cfg)
    harness_of(cfg)
    scn = build_scenario_from_cfg(cfg.scenario)
    _same_as_suite(cfg, scn)
    method = build_method_from_cfg(cfg.method)
    method.validate(scn)  # the Method protocol (towerbench.contract)
    return scn, method, flight_of(cfg, scn)
