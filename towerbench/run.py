"""One run: build the scenario and method from a composed config, plan, check, write the run directory.

The run directory holds ``config.yaml`` (the composed config), ``result.json`` (one tidy row),
``trajectory.csv`` and ``scenario.json``. Every file is written atomically, and only after the
config has been validated, so bad input never touches what is already on disk.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import pickle
import signal
import subprocess
import sys
import tempfile
import time
import traceback
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from towerbench.io import atomic_write_json, atomic_write_text
from towerbench.methods.base import PlanResult, Status
from towerbench.metrics.checks import evaluate_plan
from towerbench.provenance import provenance
from towerbench.scenarios import Scenario

TRAJECTORY_COLUMNS = ["t", "drone", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"]


class ConfigError(ValueError):
    """A config value that cannot be used; the message names the key and the value."""


def _import(target: str):
    import importlib

    mod, _, attr = target.rpartition(".")
    try:
        return getattr(importlib.import_module(mod), attr)
    except (ImportError, AttributeError):
        raise ConfigError(f"_target_ {target!r} cannot be imported") from None


def build_scenario_from_cfg(node: DictConfig) -> Scenario:
    kw = OmegaConf.to_container(node, resolve=True)
    target = kw.pop("_target_", "towerbench.scenarios.build_scenario")
    try:
        return _import(target)(**kw)
    except TypeError as e:
        raise ConfigError(f"scenario: {e}") from None


def build_method_from_cfg(node: DictConfig):
    kw = OmegaConf.to_container(node, resolve=True)
    target = kw.pop("_target_", None)
    if target is None:
        raise ConfigError("method._target_ is missing")
    cls = _import(target)
    if dataclasses.is_dataclass(cls):
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(kw) - known)
        if unknown:
            raise ConfigError(f"method.{unknown[0]} is not an option of {cls.__name__} (got {kw[unknown[0]]!r})")
    return cls(**kw)


def config_hash(cfg: DictConfig) -> str:
    """Hash of the resolved scenario, method and seed: what makes two runs the same run."""
    data = {k: OmegaConf.to_container(cfg[k], resolve=True) for k in ("scenario", "method")}
    data["seed"] = int(cfg.seed)
    flight = cfg.get("flight")
    if flight is not None and flight.get("enabled"):  # unflown runs keep the hash they always had
        data["flight"] = OmegaConf.to_container(flight, resolve=True)
    return hashlib.sha256(json.dumps(data, sort_keys=True).encode()).hexdigest()[:16]


def _params(prefix: str, d: dict) -> dict:
    return {f"{prefix}{k}": v for k, v in d.items() if k not in ("_target_", "name") and (
        v is None or isinstance(v, (int, float, str, bool)))}


def result_row(cfg: DictConfig, scn: Scenario, result: PlanResult, status: Status, metrics: dict,
               runtime_s: float) -> dict[str, Any]:
    """One tidy row: keys, parameters, outcome, metrics, provenance. Missing is NaN (null in JSON)."""
    sp = dataclasses.asdict(scn.params)
    sp.update(n_drones=scn.n_drones, n_targets=len(scn.targets), n_obstacles=len(scn.obstacles))
    nan = math.nan
    row: dict[str, Any] = {
        "scenario": scn.name,
        "method": str(cfg.method.name),
        "seed": int(cfg.seed),
        "config_hash": config_hash(cfg),
        **_params("p_scenario_", sp),
        **_params("p_method_", OmegaConf.to_container(cfg.method, resolve=True)),
        "status": status.value,
        "solver_status": result.solver_status,
        "message": result.message,
        "iterations": result.iterations if result.iterations is not None else nan,
        "runtime_s": runtime_s,
        "build_time_s": result.build_time_s if result.build_time_s is not None else nan,
        "solve_time_s": result.solve_time_s if result.solve_time_s is not None else nan,
    }
    row.update(metrics)
    row.update(provenance())
    return row


def flight_of(cfg: DictConfig, scn: Scenario):
    """The run's FlightConfig (validated against the scenario), or None when the run is not flown."""
    from towerbench.sim import FlightConfig

    node = cfg.get("flight")
    spec = OmegaConf.to_container(node, resolve=True) if node is not None else None
    fc = FlightConfig.from_config(spec, scn, int(cfg.seed))
    return fc if fc.enabled else None


def _flat(prefix: str, d: dict) -> dict:
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(f"{prefix}{k}_", v))
        elif k != "name" and (v is None or isinstance(v, (int, float, str, bool))):
            out[f"{prefix}{k}"] = v
    return out


def fly_and_check(cfg: DictConfig, scn: Scenario, fc, result: PlanResult, status: Status):
    """Fly the plan (when there is one) and measure the flight: (row columns, FlightResult or None)."""
    from towerbench.sim import fly, flight_metrics
    from towerbench.sim.flight import nan_flight_metrics

    node = OmegaConf.to_container(cfg.flight, resolve=True)
    cols = {"flight": fc.name, **_flat("p_flight_", {k: v for k, v in node.items() if k != "disturbances"}),
            "p_flight_disturbances": json.dumps(fc.disturbances.to_json(), sort_keys=True)}
    traj = result.trajectory
    if traj is None or status is Status.INVALID_OUTPUT:
        return {**cols, "flight_status": "not_flown", "flight_message": "no trajectory to fly",
                **nan_flight_metrics(scn)}, None
    try:
        res = fly(scn, traj, fc)
        metrics = flight_metrics(scn, traj, res)
    except Exception as e:  # a failed flight is a row with its status, never a lost run
        return {**cols, "flight_status": "error", "flight_message": f"{type(e).__name__}: {e}",
                **nan_flight_metrics(scn)}, None
    return {**cols, "flight_status": "flown", "flight_message": "", **metrics}, res


def trajectory_csv(result: PlanResult) -> str:
    tr = result.trajectory
    lines = [",".join(TRAJECTORY_COLUMNS)]
    for d in range(tr.n_drones):
        block = np.column_stack([tr.t, np.full(tr.t.size, d + 1), tr.p[d], tr.v[d], tr.a[d]])
        for r in block:
            lines.append(f"{r[0]:.4f},{int(r[1])}," + ",".join(f"{x:.9g}" for x in r[2:]))
    return "\n".join(lines) + "\n"


FLOWN_COLUMNS = ["t", "drone", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az", "ref_x", "ref_y", "ref_z"]


def flown_csv(flight) -> str:
    """Flown states on the Ts grid beside the reference tracked (plan with replanned segments)."""
    fl, rf = flight.flown, flight.reference
    lines = [",".join(FLOWN_COLUMNS)]
    for d in range(fl.n_drones):
        block = np.column_stack([fl.p[d], fl.v[d], fl.a[d], rf.p[d]])
        for t, r in zip(fl.t, block):
            lines.append(f"{t:.4f},{d + 1}," + ",".join(f"{x:.9g}" for x in r))
    return "\n".join(lines) + "\n"


def flight_json(flight, row: dict) -> dict:
    """Disturbances, triggers and the replanned segments (knots), for the figures."""
    ref = flight.reference_ref
    segs = [{"drone": d + 1, "knot_t": s.knot_t.tolist(), "knots": s.knots.tolist()}
            for d in range(len(ref.segments)) for s in ref.segments[d] if s.knots is not None]
    return {"flight": row.get("flight"), "disturbances": json.loads(row["p_flight_disturbances"]),
            "triggers": [tr.to_json() for tr in flight.triggers], "segments": segs}


def plan_and_check(scn: Scenario, method, seed: int) -> tuple[PlanResult, Status, dict, float]:
    """Time ``method.plan`` the same way for every method, then run the harness checks (in-process)."""
    result, runtime = _timed_plan(scn, method, seed)
    status, metrics = evaluate_plan(scn, result)
    return result, status, metrics, runtime


def _timed_plan(scn: Scenario, method, seed: int) -> tuple[PlanResult, float]:
    t0 = time.perf_counter()
    try:
        result = method.plan(scn, seed=seed)
    except Exception as e:  # a method bug is an ``error`` row, not a lost run
        result = PlanResult(Status.ERROR, None, "", message=f"{type(e).__name__}: {e}",
                            info={"traceback": traceback.format_exc()[-2000:]})
    return result, time.perf_counter() - t0


def plan_in_child(cfg: DictConfig, seed: int, timeout_s: float) -> tuple[PlanResult, float]:
    """Plan in a fresh interpreter (``towerbench.worker``): a native crash or a hang becomes a status.

    A subprocess rather than multiprocessing, so it works the same under every launcher
    (joblib's loky workers cannot spawn multiprocessing children), and a fresh process per
    plan gives methods with process-wide state (OMPL's seed) a clean start.
    """
    job = {"scenario": OmegaConf.to_container(cfg.scenario, resolve=True),
           "method": OmegaConf.to_container(cfg.method, resolve=True), "seed": seed}
    with tempfile.TemporaryDirectory(prefix="towerbench-job-") as tmp:
        jpath, out = Path(tmp) / "job.json", Path(tmp) / "out.pkl"
        jpath.write_text(json.dumps(job))
        t0 = time.perf_counter()
        try:
            proc = subprocess.run([sys.executable, "-m", "towerbench.worker", str(jpath), str(out)],
                                  capture_output=True, text=True, timeout=timeout_s)
        except subprocess.TimeoutExpired:
            return (PlanResult(Status.TIMEOUT, None, "", message=f"harness timeout after {timeout_s:g} s"),
                    time.perf_counter() - t0)
        elapsed = time.perf_counter() - t0
        if proc.returncode == 0 and out.is_file():
            return pickle.loads(out.read_bytes())
    code = proc.returncode
    why = f"killed by signal {signal.Signals(-code).name}" if code < 0 else f"exited with code {code}"
    tail = " | ".join(proc.stderr.strip().splitlines()[-3:])
    return PlanResult(Status.CRASHED, None, "", message=f"planner process {why}" + (f": {tail}" if tail else "")), elapsed


RETRIED = ("crashed", "error")  # rows that did not complete a plan are run again


def cached_row(run_dir: str | Path, chash: str) -> dict | None:
    """The saved row of ``run_dir`` if it completed with this config hash, else None."""
    try:
        row = json.loads((Path(run_dir) / "result.json").read_text())
    except (OSError, ValueError):
        return None
    ok = row.get("config_hash") == chash and row.get("status") and row["status"] not in RETRIED
    return row if ok else None


def validate(cfg: DictConfig):
    """Build scenario, method and flight (None: not flown) from the config and check they fit.

    Raises before anything is written.
    """
    seed = cfg.get("seed")
    if not isinstance(seed, int) or isinstance(seed, bool):
        raise ConfigError(f"seed must be an integer (got {seed!r})")
    scn = build_scenario_from_cfg(cfg.scenario)
    method = build_method_from_cfg(cfg.method)
    if hasattr(method, "validate"):
        method.validate(scn)
    return scn, method, flight_of(cfg, scn)


def run(cfg: DictConfig, run_dir: str | Path, *, isolate: bool = True, timeout_s: float = 3600.0) -> dict[str, Any]:
    """Validate, plan, check and write one run directory; returns the result row.

    Raises ``ScenarioError`` / ``ConfigError`` / ``ValueError`` before anything is written.
    With ``isolate`` the plan runs in a child process (``plan_in_child``).
    """
    scn, method, fc = validate(cfg)
    if isolate:
        result, runtime = plan_in_child(cfg, int(cfg.seed), timeout_s)
    else:
        result, runtime = _timed_plan(scn, method, int(cfg.seed))
    status, metrics = evaluate_plan(scn, result)
    flight = None
    if fc is not None:
        cols, flight = fly_and_check(cfg, scn, fc, result, status)
        metrics = {**metrics, **cols}
    return write_run(cfg, Path(run_dir), scn, result, status, metrics, runtime, flight)


def write_run(cfg: DictConfig, run_dir: Path, scn: Scenario, result: PlanResult, status: Status, metrics: dict,
              runtime: float, flight=None) -> dict[str, Any]:
    row = result_row(cfg, scn, result, status, metrics, runtime)
    atomic_write_text(run_dir / "config.yaml", OmegaConf.to_yaml(cfg, resolve=True))
    atomic_write_json(run_dir / "scenario.json", scn.to_json())
    if result.trajectory is not None and status is not Status.INVALID_OUTPUT:
        atomic_write_text(run_dir / "trajectory.csv", trajectory_csv(result))
    else:
        (run_dir / "trajectory.csv").unlink(missing_ok=True)  # never leave a stale trajectory beside a new row
    if flight is not None:
        atomic_write_text(run_dir / "flown.csv", flown_csv(flight))
        atomic_write_json(run_dir / "flight.json", flight_json(flight, row))
    else:
        for f in ("flown.csv", "flight.json"):
            (run_dir / f).unlink(missing_ok=True)
    info = {k: v for k, v in result.info.items() if isinstance(v, (int, float, str, bool)) or v is None}
    # result.json last: its presence marks the run directory complete
    atomic_write_json(run_dir / "result.json", {**row, "solver_info": info})
    return row


def error_row(cfg: DictConfig, run_dir: Path, message: str) -> dict[str, Any]:
    """Inside a sweep, bad input becomes a row with status ``error`` (the sweep goes on)."""
    nan = math.nan
    seed = cfg.get("seed")
    row = {"scenario": str(OmegaConf.select(cfg, "scenario.name", default="?")),
           "method": str(OmegaConf.select(cfg, "method.name", default="?")),
           "seed": seed if isinstance(seed, int) else nan,
           "config_hash": config_hash(cfg) if isinstance(seed, int) else "",
           "status": Status.ERROR.value, "solver_status": "", "message": message, "success": False,
           "stl_satisfied": False, "robustness": nan, "runtime_s": nan, **provenance()}
    (Path(run_dir) / "trajectory.csv").unlink(missing_ok=True)
    atomic_write_json(Path(run_dir) / "result.json", row)
    return row


def summary(row: dict, run_dir: str | Path) -> str:
    def f(key, fmt="{:.2f}"):
        v = row.get(key)
        return "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else fmt.format(v)

    def worst(prefix, unit):
        vals = [row.get(f"{prefix}{a}_{unit}") for a in "xyz"]
        vals = [v for v in vals if isinstance(v, (int, float)) and math.isfinite(v)]
        return f"{max(vals):.2f}" if vals else "n/a"

    vmax, amax = worst("max_abs_v", "mps"), worst("max_abs_a", "mps2")
    ok = "SUCCESS" if row.get("success") else "NOT A SOLUTION"
    flight = []
    if row.get("flight"):
        flight = [
            f"  flight {row['flight']}: {row.get('flight_status')}{' (' + row['flight_message'] + ')' if row.get('flight_message') else ''}"
            f"   tracking RMS {f('track_rms_m', '{:.3f}')} m, max {f('track_max_m', '{:.3f}')} m   "
            f"flown robustness {f('flown_robustness', '{:+.3f}')} (flown success: {row.get('flown_success')})   "
            f"triggers {f('n_triggers', '{:.0f}')} (replanned {f('n_replanned', '{:.0f}')}, "
            f"latency max {f('replan_latency_max_ms', '{:.0f}')} ms)"]
    return "\n".join([
        f"{row['scenario']} / {row['method']} / seed {row['seed']}: {ok}  "
        f"(status {row['status']}, solver: {row['solver_status'] or '-'}, {f('iterations', '{:.0f}')} iterations)",
        f"  exact robustness {f('robustness', '{:+.3f}')} (satisfied: {row.get('stl_satisfied')})   "
        f"min separation {f('min_separation_m')} m (>= {row['p_scenario_delta_min']:g})   "
        f"min clearance {f('min_clearance_m')} m (collision free: {row.get('collision_free')})",
        f"  max |v| {vmax} m/s (<= {row['p_scenario_v_max']:g})   max |a| {amax} m/s^2 "
        f"(<= {row['p_scenario_a_max']:g})   energy proxy {f('energy_proxy_m2ps3', '{:.1f}')} m^2/s^3   "
        f"mission time {f('mission_time_s', '{:.1f}')} s",
        *flight,
        f"  runtime {f('runtime_s')} s (build {f('build_time_s')} s, solve {f('solve_time_s')} s)   -> {run_dir}",
    ])
