"""The row of a run: keys, parameters, outcome, metrics and provenance, and its one-paragraph summary."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from towerbench.contract import PlanResult, Status
from towerbench.harness.config import config_hash, harness_of
from towerbench.harness.provenance import provenance
from towerbench.scenarios import Scenario


def _params(prefix: str, d: dict) -> dict:
    return {f"{prefix}{k}": v for k, v in d.items() if k not in ("_target_", "name") and (
        v is None or isinstance(v, (int, float, str, bool)))}


def result_row(cfg: DictConfig, scn: Scenario, result: PlanResult, status: Status, metrics: dict,
               runtime_s: float, overrides: str = "") -> dict[str, Any]:
    """One tidy row: keys, parameters, outcome, metrics, provenance. Missing is NaN (null in JSON)."""
    sp = dataclasses.asdict(scn.params)
    sp.update(n_drones=scn.n_drones, n_targets=len(scn.targets), n_obstacles=len(scn.obstacles))
    nan = math.nan
    row: dict[str, Any] = {
        "scenario": scn.name,
        "method": str(cfg.method.name),
        "seed": int(cfg.seed),
        "config_hash": config_hash(cfg, scn),
        "overrides": overrides,
        **_params("p_scenario_", sp),
        **_params("p_method_", OmegaConf.to_container(cfg.method, resolve=True)),
        "p_harness_timeout_s": harness_of(cfg).timeout_s,
        "status": status.value,
        "solver_status": result.solver_status,
        "message": result.message,
        "iterations": result.iterations if result.iterations is not None else nan,
        "runtime_s": runtime_s,
        "build_time_s": result.build_time_s if result.build_time_s is not None else nan,
        "solve_time_s": result.solve_time_s if result.solve_time_s is not None else nan,
        "mip_gap": _number_or_nan(result.gap),
        "solver_robustness": _number_or_nan(result.claimed_robustness),
    }
    row.update(suite_columns(cfg))
    row.update(metrics)
    row.update(provenance())
    return row


def suite_columns(cfg: DictConfig) -> dict[str, Any]:
    """A suite instance's ``suite``, ``instance`` and ``instance_seed``, and each variation as ``var_<key>``."""
    try:
        node = OmegaConf.select(cfg, "scenario.suite", default=None, throw_on_resolution_failure=False)
        info = OmegaConf.to_container(node, resolve=True) if node is not None else None
    except Exception:
        return {}
    if not isinstance(info, dict):
        return {}
    out: dict[str, Any] = {"suite": str(info.get("name")), "instance": str(info.get("instance")),
                           "instance_seed": info.get("seed")}
    for k, v in (info.get("variation") or {}).items():
        out[f"var_{k}"] = v if v is None or isinstance(v, (int, float, str, bool)) else str(v)
    return out


def _number_or_nan(v) -> float:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) and v is not None else math.nan


def _flat(prefix: str, d: dict) -> dict:
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(f"{prefix}{k}_", v))
        elif k != "name" and (v is None or isinstance(v, (int, float, str, bool))):
            out[f"{prefix}{k}"] = v
    return out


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
