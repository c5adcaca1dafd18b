"""One run in this process: plan (timed the same way for every method), check, fly, and write its stage."""

from __future__ import annotations

import dataclasses
import json
import time
import traceback
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from towerbench.contract import AnytimePoint, PlanResult, Status, recording_anytime, report_progress
from towerbench.harness import rundir
from towerbench.harness.config import validate
from towerbench.harness.rows import _flat, result_row
from towerbench.metrics.checks import evaluate_plan
from towerbench.scenarios import Scenario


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


_PLANNED_HERE: list[bool] = []  # a method planned in this process (_timed_plan)


def planned_in_this_process() -> bool:
    """Whether a method planned in this process (through the harness: ``plan_and_check``, ``execute``)."""
    return bool(_PLANNED_HERE)


def plan_and_check(scn: Scenario, method, seed: int) -> tuple[PlanResult, Status, dict, float]:
    """Time ``method.plan`` the same way for every method, then run the harness checks (in-process)."""
    result, runtime = _timed_plan(scn, method, seed)
    status, metrics = evaluate_plan(scn, result)
    return result, status, metrics, runtime


def _timed_plan(scn: Scenario, method, seed: int) -> tuple[PlanResult, float]:
    """``method.plan`` timed, its report_anytime points recorded on the same clock (``PlanResult.anytime``)."""
    _PLANNED_HERE[:] = [True]
    with recording_anytime() as rec:
        t0 = time.perf_counter()
        try:
            result = method.plan(scn, seed=seed)
        except Exception as e:  # a method bug is an ``error`` row, not a lost run
            result = PlanResult(Status.ERROR, None, "", message=f"{type(e).__name__}: {e}",
                                info={"traceback": traceback.format_exc()[-2000:]})
        runtime = time.perf_counter() - t0
    if isinstance(result, PlanResult):  # anything else is judged (and refused) as it is
        result = dataclasses.replace(result, anytime=_anytime(rec.points, result))
    return result, runtime


def _anytime(points, result) -> tuple[AnytimePoint, ...]:
    """The recorded points and the method's own ``progress`` pairs, in time order (reports first on a tie)."""
    pairs = []
    for t, v in result.progress or ():
        try:
            pairs.append(AnytimePoint(float(t), claimed_robustness=float(v), phase="progress"))
        except (TypeError, ValueError):
            continue
    merged = [p for p in list(points) + pairs if p.time_s == p.time_s]
    return tuple(sorted(merged, key=lambda p: p.time_s))


def write_stage(cfg: DictConfig, stage: Path, scn: Scenario, result: PlanResult, status: Status, metrics: dict,
                runtime: float, flight=None, overrides: str = "") -> dict[str, Any]:
    """Write every file of the run into ``stage``, result.json (with the checksums) last."""
    row = result_row(cfg, scn, result, status, metrics, runtime, overrides)
    rundir.write_file(stage, "config.yaml", OmegaConf.to_yaml(cfg, resolve=True))
    rundir.write_file(stage, "scenario.json", scn.json_text())
    if result.trajectory is not None and status is not Status.INVALID_OUTPUT:
        rundir.write_file(stage, "trajectory.csv", rundir.trajectory_csv(result.trajectory))
    if result.anytime:
        rundir.write_file(stage, "progress.csv", rundir.progress_csv(result.anytime))
    if flight is not None:
        rundir.write_file(stage, "flown.csv", rundir.flown_csv(flight))
        rundir.write_file(stage, "flight.json", json.dumps(rundir.flight_json(flight, row), indent=2) + "\n")
    info = {k: v for k, v in result.info.items() if isinstance(v, (int, float, str, bool)) or v is None}
    return rundir.seal(stage, row, info)


def execute(cfg: DictConfig, stage: Path, overrides: str = "", validated=None) -> dict[str, Any]:
    """Plan, check, fly and write the run into ``stage`` (the child process's whole job).

    ``validated``: what ``validate(cfg)`` gave in this process (the run in the caller's own process,
    ``harness.isolate=false``); a child validates its config itself."""
    scn, method, fc = validate(cfg) if validated is None else validated
    result, runtime = _timed_plan(scn, method, int(cfg.seed))
    # the heartbeat's line from here on is the harness's, not the method's last word while it planned
    report_progress(f"planned in {runtime:.1f} s; checking the plan")
    status, metrics = evaluate_plan(scn, result)
    flight = None
    if fc is not None:
        cols, flight = fly_and_check(cfg, scn, fc, result, status)
        metrics = {**metrics, **cols}
    return write_stage(cfg, stage, scn, result, status, metrics, runtime, flight, overrides)
