"""The Python API, for notebooks and scripts: the CLI's code paths, without a shell.

    import towerbench.api as tb

    res = tb.plan("power_tower_2d4t", method="stl", seed=0, scenario_overrides={"params.T": 60})
    res.status, res.success, res.metrics["robustness"]
    res.trajectory                    # pandas DataFrame, the layout of trajectory.csv
    flown = res.fly("nominal")        # the same plan, flown (towerbench/sim); flown.flight_metrics
    flown.save("runs")                # a run directory, as the CLI writes it

Every call composes the same Hydra config as ``towerbench scenario=... method=... seed=...``
(conf/config.yaml, with ``scenario.<key>=...`` and ``method.<key>=...`` overrides), checks it
with the CLI's ``validate`` (the same errors, naming the key and the value), plans in this
process, and judges the plan with the harness's checks. ``save`` writes the directory the CLI
would (same config hash, files and checksums), atomically.
"""

from __future__ import annotations

import dataclasses
import io
import os
from pathlib import Path
from typing import Any

import pandas as pd
from omegaconf import DictConfig

from towerbench.harness import limits, rundir
from towerbench.contract import PlanResult, Status
from towerbench.harness.config import CONF_DIR, ConfigError, config_hash, run_dir_of, validate
from towerbench.harness.execute import fly_and_check, plan_and_check, write_stage
from towerbench.harness.run import prepare_runs_dir
from towerbench.scenarios import Scenario

# the keys Hydra leaves out of a run's `overrides` column (conf/config.yaml, override_dirname)
_NOT_A_VARIANT = ("scenario=", "method=", "seed=", "runs_dir=", "force=", "harness.", "hydra.")


def _value(v: Any) -> str:
    """A Python value as a Hydra override value."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if v is None:
        return "null"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return "'" + v.replace("\\", "\\\\").replace("'", "\\'") + "'"
    if isinstance(v, (list, tuple)):
        return "[" + ",".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ",".join(f"{k}:{_value(x)}" for k, x in v.items()) + "}"
    raise ConfigError(f"{v!r} ({type(v).__name__}) cannot be a config value")


def _flat(prefix: str, d: dict) -> list[str]:
    out = []
    for k, v in d.items():
        key = f"{prefix}.{k}"
        out += _flat(key, v) if isinstance(v, dict) and v else [f"{key}={_value(v)}"]
    return out


def _compose(args: list[str]) -> DictConfig:
    """conf/config.yaml with Hydra overrides ``args``, as the CLI composes it."""
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    limits.install()  # config files beyond the size and alias-expansion limits raise InputTooLarge
    if GlobalHydra.instance().is_initialized():  # inside a Hydra app, or after an earlier compose
        GlobalHydra.instance().clear()
    try:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            return hydra_compose(config_name="config", overrides=args)
    except (HydraException, OmegaConfBaseException) as e:  # the CLI's one line: the value, the nearest names
        from towerbench.harness.cli import explain

        raise ConfigError(f"{explain(e, args)} (overrides: {' '.join(args)})") from None


def _search_path(conf) -> list[str]:
    """``hydra.searchpath=[file://...]`` for ``conf``: folders of one's own, each with ``scenario/``, ``method/``
    or ``flight/`` YAMLs (a suite folder is one), searched after the package's own configs."""
    if conf is None:
        return []
    folders = list(conf) if isinstance(conf, (list, tuple)) else [conf]
    out = []
    for f in folders:
        if not isinstance(f, (str, os.PathLike)) or not Path(f).is_dir():
            raise ConfigError(f"conf must be a folder or a list of folders of configs (got {f!r}: no such folder)")
        out.append(f"file://{Path(f).resolve()}")
    return [f"hydra.searchpath=[{','.join(out)}]"] if out else []


def overrides_of(scenario: str, method: str = "stl", seed: int = 0, *, flight: str | None = None,
                 scenario_overrides: dict | None = None, method_options: dict | None = None,
                 flight_options: dict | None = None, conf=None) -> list[str]:
    """The CLI's arguments for these choices: ``towerbench <these>`` runs the same config. ``conf``: folders of
    configs of one's own (``hydra.searchpath``), such as a planner's ``conf/method/NAME.yaml``."""
    for key, v in (("scenario_overrides", scenario_overrides), ("method_options", method_options),
                   ("flight_options", flight_options)):
        if v is not None and not isinstance(v, dict):
            raise ConfigError(f"{key} must be a mapping of dotted keys to values, such as {{'params.T': 45}} "
                              f"(got {v!r})")
    args = _search_path(conf) + [f"scenario={scenario}", f"method={method}", f"seed={_value(seed)}"]
    if flight is not None:
        args.append(f"flight={flight}")
    return (args + _flat("scenario", scenario_overrides or {}) + _flat("method", method_options or {})
            + _flat("flight", flight_options or {}))


def scenario(name: str, *, conf=None, **overrides) -> Scenario:
    """The scenario ``conf/scenario/<name>.yaml`` with dotted-key overrides, validated as the CLI does; ``conf``:
    folders of one's own to find it in (``DIR/scenario/<name>.yaml``; a suite folder).

    ``scenario("power_tower_2d4t", **{"params.T": 45})``
    """
    scn, _, _ = validate(_compose(overrides_of(name, scenario_overrides=overrides, conf=conf)))
    return scn


_named_scenario = scenario  # for functions whose argument is called scenario


@dataclasses.dataclass
class Result:
    """One checked plan (and its flight, once flown): what a run directory holds, in memory."""

    args: list[str]  # the CLI's overrides for this run (towerbench ARGS makes the same run directory)
    cfg: DictConfig
    scenario: Scenario
    plan: PlanResult
    status: Status
    checks: dict  # the harness's checks and metrics of the plan (the row's metric columns)
    runtime_s: float
    flight: Any = None  # towerbench.sim FlightResult, after fly()
    flight_metrics: dict | None = None  # the row's flight columns, after fly()

    @property
    def metrics(self) -> dict:
        """Every column of the row the CLI would write for this run: keys, parameters, status, runtime_s,
        the checks and metrics, the flight's columns once flown, and the provenance."""
        from towerbench.harness.rows import result_row

        row = result_row(self.cfg, self.scenario, self.plan, self.status, self.checks, self.runtime_s, self.variant)
        row.update(self.flight_metrics or {})
        return row

    @property
    def success(self) -> bool:
        """The plan passed every harness check (and the solver claimed a plan)."""
        return bool(self.checks.get("success"))

    @property
    def variant(self) -> str:
        """The row's ``overrides`` column: the overrides beyond scenario, method and seed, sorted."""
        return ",".join(sorted(a for a in self.args if not a.startswith(_NOT_A_VARIANT)))

    @property
    def trajectory(self) -> pd.DataFrame | None:
        """The plan in the layout of trajectory.csv (t, drone, x, y, z, vx, ..., az; drone 1-based)."""
        if self.plan.trajectory is None or self.status is Status.INVALID_OUTPUT:
            return None
        return pd.read_csv(io.StringIO(rundir.trajectory_csv(self.plan.trajectory)))

    def fly(self, flight: str = "nominal", **options) -> "Result":
        """The same plan flown with ``conf/flight/<flight>.yaml`` (dotted-key ``options`` under ``flight``)."""
        args = [a for a in self.args if not a.startswith(("flight=", "flight."))]
        args += [f"flight={flight}"] + _flat("flight", options)
        cfg = _compose(args)
        _, _, fc = validate(cfg)
        if fc is None:
            raise ConfigError(f"flight={flight} does not fly (flight.enabled is false)")
        cols, flown = fly_and_check(cfg, self.scenario, fc, self.plan, self.status)
        return dataclasses.replace(self, args=args, cfg=cfg, flight=flown, flight_metrics=cols)

    def save(self, runs_dir: str | os.PathLike = "runs") -> Path:
        """Write the run directory the CLI would write for this run into ``runs_dir``, and return its path.

        A completed run already at that path is kept when this one did not complete (as the CLI does).
        """
        from omegaconf import open_dict

        cfg = self.cfg.copy()
        with open_dict(cfg):
            cfg.runs_dir = str(runs_dir)
        metrics = {**self.checks, **(self.flight_metrics or {})}
        with rundir.staged(prepare_runs_dir(cfg)) as stage:
            write_stage(cfg, stage, self.scenario, self.plan, self.status, metrics, self.runtime_s, self.flight,
                        self.variant)
        dest = run_dir_of(cfg, config_hash(cfg, self.scenario))
        rundir.commit(stage, dest)
        return dest

    def __repr__(self) -> str:
        r = self.checks.get("robustness")
        rob = f", robustness={r:+.3f}" if isinstance(r, float) else ""
        return (f"Result({self.scenario.name} / {self.cfg.method.name} / seed {self.cfg.seed}: {self.status.value}, "
                f"success={self.success}{rob}" + (", flown" if self.flight is not None else "") + ")")


def plan(scenario: str, method: str = "stl", seed: int = 0, *, scenario_overrides: dict | None = None,
         mission: dict | str | None = None, conf=None, **method_options) -> Result:
    """Plan ``conf/scenario/<scenario>.yaml`` with ``conf/method/<method>.yaml`` and judge it with the harness.

    ``scenario_overrides``: dotted keys under ``scenario`` (``{"params.T": 45}``); ``mission``: the
    mission to plan for instead of the scenario's, as ``{name: formula}`` in the mission language
    (or one formula; ``tb.scenario(name).mission_text`` shows the stated one); ``conf``: folders of
    configs of one's own, searched after the package's (a planner's ``conf/method/NAME.yaml``, whose
    module must be importable; a suite folder's scenarios); keyword arguments are method options
    (``max_iter=500``). Raises ``ConfigError`` / ``ScenarioError`` (ValueErrors naming the key and the
    value) before anything runs.
    """
    args = overrides_of(scenario, method, seed, scenario_overrides=scenario_overrides, method_options=method_options,
                        conf=conf)
    args += _mission_override(mission)
    cfg = _compose(args)
    scn, m, _ = validate(cfg)
    result, status, checks, runtime = plan_and_check(scn, m, int(cfg.seed))
    return Result(args, cfg, scn, result, status, checks, runtime)


def _mission_override(mission: dict | str | None) -> list[str]:
    """``++scenario.mission={name:'formula',...}``: the CLI's way to state a mission (``[]`` for the scenario's)."""
    if mission is None:
        return []
    if isinstance(mission, str):
        mission = {"mission": mission}
    if not isinstance(mission, dict) or not mission or not all(
            isinstance(k, str) and isinstance(v, str) for k, v in mission.items()):
        raise ConfigError(f"mission must be a formula or a mapping of names to formulas, such as "
                          f"{{'reach': 'F[0,10](in(tr1, d1))'}} (got {mission!r})")
    return ["++scenario.mission=" + _value(dict(mission))]


def scenarios() -> dict[str, str]:
    """{name: description} of every scenario ``plan`` and the CLI take (``conf/scenario``)."""
    from towerbench.harness.cli import options

    return options("scenario")


def methods() -> dict[str, str]:
    """{name: description} of every method (``conf/method``)."""
    from towerbench.harness.cli import options

    return options("method")


def flights() -> dict[str, str]:
    """{name: description} of every flight ``Result.fly`` takes (``conf/flight``)."""
    from towerbench.harness.cli import options

    return options("flight")


def load(path: str | os.PathLike, *, rejudge: bool = False) -> pd.DataFrame:
    """The rows of a sweep (a runs.csv, a results folder or run directories) as a DataFrame, checked as
    ``collect`` checks them: see ``towerbench.report.collect.load_rows``."""
    from towerbench.report.collect import load_rows

    return load_rows(path, rejudge=rejudge)


@dataclasses.dataclass(frozen=True)
class Score:
    """The exact robustness of one signal against a mission, and of each of its named parts."""

    robustness: float
    parts: dict  # {part name: exact robustness}, the mission's named conjuncts and sub-formulas

    @property
    def satisfied(self) -> bool:
        return self.robustness > 0

    def __repr__(self) -> str:
        worst = min(self.parts.items(), key=lambda kv: kv[1]) if self.parts else None
        return (f"Score(robustness={self.robustness:+.4f}, satisfied={self.satisfied}"
                + (f", worst part {worst[0]} {worst[1]:+.4f}" if worst else "") + ")")


def robustness(scenario: "str | Scenario", trajectory, *, mission: dict | str | None = None) -> Score:
    """The exact robustness (Def. 1, as the harness scores plans) of any positions against a scenario's mission.

    ``scenario``: a name (``conf/scenario``) or a Scenario. ``trajectory``: a DataFrame or CSV path
    with columns t, drone, x, y, z (the layout of trajectory.csv and flown.csv, drones 1-based;
    other columns are ignored), a ``Result``, or an array (drones, samples, 3) on the scenario's
    Ts grid. A log sampled otherwise (a flight log at 100 Hz) is interpolated onto the Ts grid of
    [0, T]; it must cover [0, T]. ``mission``: score against this mission instead (``{name:
    formula}`` or one formula). This is the monitor for a flight log of your own.
    """
    import numpy as np

    from towerbench.stl.formula import Signal

    scn = scenario if isinstance(scenario, Scenario) else _named_scenario(scenario)
    if mission is not None:
        if isinstance(mission, str):
            mission = {"mission": mission}
        scn = dataclasses.replace(scn, mission_text=dict(mission))
    p = _positions(scn, trajectory)
    named = scn.mission.named_robustness(Signal(p, scn.params.Ts))
    total = float(named.pop("mission"))
    return Score(total, {k: float(v) for k, v in named.items()})


def _positions(scn: Scenario, trajectory) -> "np.ndarray":
    """(drones, samples, 3) positions on the scenario's Ts grid, from any of ``robustness``'s inputs."""
    import numpy as np

    prm = scn.params
    if isinstance(trajectory, Result):  # the plan itself, not its CSV's 9 digits
        if trajectory.trajectory is None:
            raise ValueError("the result has no plan to score")
        trajectory = np.asarray(trajectory.plan.trajectory.p, float)
    if isinstance(trajectory, (str, os.PathLike)):
        trajectory = pd.read_csv(trajectory)
    if isinstance(trajectory, np.ndarray):
        p = np.asarray(trajectory, float)
        if p.shape != (scn.n_drones, prm.n_steps, 3):
            raise ValueError(f"positions must be (drones, samples, 3) = ({scn.n_drones}, {prm.n_steps}, 3) for "
                             f"{scn.name} (got {p.shape})")
        return p
    if not isinstance(trajectory, pd.DataFrame):
        raise ValueError(f"trajectory must be a DataFrame, a CSV path, a Result or an array (got "
                         f"{type(trajectory).__name__})")
    missing = [c for c in ("t", "drone", "x", "y", "z") if c not in trajectory.columns]
    if missing:
        raise ValueError(f"trajectory lacks the columns {', '.join(missing)} (the layout of trajectory.csv: "
                         f"t, drone, x, y, z, ...)")
    drones = sorted(int(d) for d in trajectory["drone"].unique())
    if drones != list(range(1, scn.n_drones + 1)):
        raise ValueError(f"trajectory has drones {drones}; {scn.name} has drones 1..{scn.n_drones}")
    grid = np.arange(prm.n_steps) * prm.Ts
    out = np.empty((scn.n_drones, grid.size, 3))
    for d in drones:
        g = trajectory[trajectory["drone"] == d].sort_values("t")
        t = g["t"].to_numpy(float)
        xyz = g[["x", "y", "z"]].to_numpy(float)
        if not (np.isfinite(t).all() and np.isfinite(xyz).all()):
            raise ValueError(f"trajectory of drone {d} has values that are not finite")
        if t[0] > 1e-6 or t[-1] < grid[-1] - 1e-6:
            raise ValueError(f"trajectory of drone {d} covers t in [{t[0]:g}, {t[-1]:g}] s; the mission needs "
                             f"[0, {grid[-1]:g}] s")
        out[d - 1] = np.column_stack([np.interp(grid, t, xyz[:, k]) for k in range(3)])
    return out
