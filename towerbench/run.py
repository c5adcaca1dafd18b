"""One run: validate a composed config, plan, check, fly, and write the run directory whole.

``run()`` validates everything in the calling process (bad input raises before anything is
written), then runs ``execute()`` (plan, checks, flight, files) in a child process that the
harness timeout covers whole and that dies with its parent. The child writes into a staging
directory; the parent moves it into place (``towerbench.rundir``). A crash or a timeout
becomes a row with its status, and never replaces a completed run.
"""

from __future__ import annotations

import ctypes
import dataclasses
import functools
import hashlib
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import threading
import time
import traceback
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from towerbench import rundir
from towerbench.contract import PlanResult, Status
from towerbench.metrics.checks import evaluate_plan
from towerbench.provenance import provenance
from towerbench.scenarios import Scenario
from towerbench.typed import check_fields

TRAJECTORY_COLUMNS = rundir.TRAJECTORY_COLUMNS
SEED_MAX = 2**32 - 1  # OMPL's and numpy's seeds are 32-bit
RETRIED = ("crashed", "error")  # rows that did not complete a run are run again


class ConfigError(ValueError):
    """A config value that cannot be used; the message names the key and the value."""


@dataclasses.dataclass(frozen=True)
class Harness:
    """``harness.*``: how a run is executed (not part of what is planned, so not in the config hash)."""

    isolate: bool = True  # plan, fly and check in a child process (needed for the timeout)
    timeout_s: float = 3600.0  # the child is killed past this (plan, flight and checks together)


def harness_of(cfg: DictConfig) -> Harness:
    node = cfg.get("harness")
    spec = OmegaConf.to_container(node, resolve=True) if node is not None else {}
    h = Harness(**check_fields(Harness, dict(spec), "harness", ConfigError))
    if not (math.isfinite(h.timeout_s) and 0 < h.timeout_s <= 1e6):
        raise ConfigError(f"harness.timeout_s must be a number of seconds in (0, 1e6] (got {h.timeout_s!r})")
    return h


def check_top(cfg: DictConfig) -> None:
    """seed, force and runs_dir: the keys of config.yaml itself."""
    seed = cfg.get("seed")
    if not isinstance(seed, int) or isinstance(seed, bool) or not 0 <= seed <= SEED_MAX:
        raise ConfigError(f"seed must be an integer in 0..{SEED_MAX} (got {seed!r})")
    force = cfg.get("force", False)
    if not isinstance(force, bool):
        raise ConfigError(f"force must be true or false (got {force!r})")
    runs = cfg.get("runs_dir")
    if not isinstance(runs, str) or not runs.strip():
        raise ConfigError(f"runs_dir must be a directory path (got {runs!r})")


def _import(target: str):
    import importlib

    mod, _, attr = target.rpartition(".")
    try:
        return getattr(importlib.import_module(mod), attr)
    except (ImportError, AttributeError, ValueError):
        raise ConfigError(f"_target_ {target!r} cannot be imported") from None


def build_scenario_from_cfg(node: DictConfig) -> Scenario:
    kw = OmegaConf.to_container(node, resolve=True)
    target = kw.pop("_target_", "towerbench.scenarios.build_scenario")
    try:
        return _import(target)(**kw)
    except TypeError as e:
        raise ConfigError(f"scenario: {e}") from None


def build_method_from_cfg(node: DictConfig):
    """The method, its options checked against the class's typed fields (a string is no bool)."""
    kw = OmegaConf.to_container(node, resolve=True)
    target = kw.pop("_target_", None)
    if target is None:
        raise ConfigError("method._target_ is missing")
    cls = _import(target)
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
        "mip_gap": _number_or_nan(result.info.get("mip_gap")),
        "solver_robustness": _number_or_nan(result.info.get("solver_robustness")),
    }
    row.update(metrics)
    row.update(provenance())
    return row


def _number_or_nan(v) -> float:
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) and v is not None else math.nan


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


def validate(cfg: DictConfig):
    """Check every value of the config and build scenario, method and flight (None: not flown).

    Raises ``ConfigError`` / ``ScenarioError`` / ``ValueError`` naming the key, before anything
    is written or run; a method's ``validate(scenario)`` checks what needs the scenario
    (grids, an IPOPT linear solver that this build has).
    """
    check_top(cfg)
    harness_of(cfg)
    scn = build_scenario_from_cfg(cfg.scenario)
    method = build_method_from_cfg(cfg.method)
    method.validate(scn)  # the Method protocol (towerbench.contract)
    return scn, method, flight_of(cfg, scn)


def cached_row(run_dir: str | Path, chash: str, timeout_s: float | None = None) -> dict | None:
    """The saved row of ``run_dir`` if it is whole (checksums), made with this config hash and completed.

    A timeout row is not reused when the run now has a longer timeout than it had.
    """
    try:
        row = rundir.read_row(run_dir)
    except rundir.MissingRunError:
        return None
    except rundir.DamagedRunError as e:
        print(f"towerbench: {e}; running it again", file=sys.stderr)
        return None
    if row.get("config_hash") != chash or row["status"] in RETRIED:
        return None
    if row["status"] == "timeout" and timeout_s is not None:
        before = row.get("p_harness_timeout_s")
        if not isinstance(before, (int, float)) or before < timeout_s:
            return None
    return row


def write_stage(cfg: DictConfig, stage: Path, scn: Scenario, result: PlanResult, status: Status, metrics: dict,
                runtime: float, flight=None, overrides: str = "") -> dict[str, Any]:
    """Write every file of the run into ``stage``, result.json (with the checksums) last."""
    row = result_row(cfg, scn, result, status, metrics, runtime, overrides)
    rundir.write_file(stage, "config.yaml", OmegaConf.to_yaml(cfg, resolve=True))
    rundir.write_file(stage, "scenario.json", json.dumps(scn.to_json(), indent=2) + "\n")
    if result.trajectory is not None and status is not Status.INVALID_OUTPUT:
        rundir.write_file(stage, "trajectory.csv", rundir.trajectory_csv(result.trajectory))
    if flight is not None:
        rundir.write_file(stage, "flown.csv", rundir.flown_csv(flight))
        rundir.write_file(stage, "flight.json", json.dumps(rundir.flight_json(flight, row), indent=2) + "\n")
    info = {k: v for k, v in result.info.items() if isinstance(v, (int, float, str, bool)) or v is None}
    return rundir.seal(stage, row, info)


def execute(cfg: DictConfig, stage: Path, overrides: str = "") -> dict[str, Any]:
    """Plan, check, fly and write the run into ``stage`` (the child process's whole job)."""
    scn, method, fc = validate(cfg)
    result, runtime = _timed_plan(scn, method, int(cfg.seed))
    status, metrics = evaluate_plan(scn, result)
    flight = None
    if fc is not None:
        cols, flight = fly_and_check(cfg, scn, fc, result, status)
        metrics = {**metrics, **cols}
    return write_stage(cfg, stage, scn, result, status, metrics, runtime, flight, overrides)


def _die_with_parent() -> None:  # pragma: no cover - runs in the child between fork and exec
    try:
        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _failed_stage(discard: Path, cfg: DictConfig, scn: Scenario, fc, runs_dir: Path, status: Status, message: str,
                  elapsed: float, overrides: str) -> tuple[Path, dict]:
    """A fresh stage, in place of the child's (``discard``), holding the row of a run that did not finish."""
    shutil.rmtree(discard, ignore_errors=True)
    result = PlanResult(status, None, "", message=message)
    st, metrics = evaluate_plan(scn, result)
    if fc is not None:
        cols, _ = fly_and_check(cfg, scn, fc, result, st)
        metrics = {**metrics, **cols}
    with rundir.staged(runs_dir) as stage:  # a full disk: no half-written stage stays behind
        return stage, write_stage(cfg, stage, scn, result, st, metrics, elapsed, None, overrides)


# A child ended by one of these was stopped from outside (scancel, kill, a shutdown), not by its method: the
# attempt is abandoned, with no row, like the parent it belongs to.
STOPPED_FROM_OUTSIDE = (signal.SIGTERM, signal.SIGINT, signal.SIGHUP)


class Stopped(SystemExit):
    """The run was stopped from outside (a signal to it or to its child); nothing of it was written."""


def _stop(signum, frame):
    raise Stopped(128 + signum)


def execute_in_child(cfg: DictConfig, scn: Scenario, fc, runs_dir: Path, timeout_s: float,
                     overrides: str = "", timeout_why: str = "") -> tuple[Path, dict]:
    """``execute`` in a fresh interpreter (``towerbench.worker``), killed past ``timeout_s`` or with its parent.

    ``scn`` and ``fc`` are the config's scenario and flight as the parent validated them: the
    row of a run that did not finish is made from them.

    A subprocess rather than multiprocessing, so it works the same under every launcher
    (joblib's loky workers cannot spawn multiprocessing children), and a fresh process per
    run gives methods with process-wide state (OMPL's seed) a clean start.

    SIGTERM to this process while the child runs (Slurm's scancel; submitit's job process
    would otherwise ignore it), or a child killed by SIGTERM, SIGINT or SIGHUP, raises
    ``Stopped``: the child goes, its stage is removed, and no row is written.
    """
    main = threading.current_thread() is threading.main_thread()
    before = signal.signal(signal.SIGTERM, _stop) if main else None
    try:
        return _execute_in_child(cfg, scn, fc, runs_dir, timeout_s, overrides, timeout_why)
    finally:
        if main:
            signal.signal(signal.SIGTERM, before if before is not None else signal.SIG_DFL)


def _execute_in_child(cfg: DictConfig, scn: Scenario, fc, runs_dir: Path, timeout_s: float, overrides: str,
                      timeout_why: str) -> tuple[Path, dict]:
    stage = rundir.new_stage(runs_dir)
    job = stage.with_name(stage.name + ".job.json")
    job.write_text(json.dumps({"config": OmegaConf.to_container(cfg, resolve=True), "stage": str(stage),
                               "overrides": overrides}))
    t0 = time.perf_counter()
    try:
        proc = subprocess.Popen([sys.executable, "-m", "towerbench.worker", str(job)], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, start_new_session=True,
                                preexec_fn=_die_with_parent)
        try:
            _, err = proc.communicate(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            _kill(proc)
            elapsed = time.perf_counter() - t0
            return _failed_stage(stage, cfg, scn, fc, runs_dir, Status.TIMEOUT,
                                 f"harness timeout after {timeout_s:g} s (plan, flight and checks)"
                                 + (f", set by {timeout_why}" if timeout_why else ""), elapsed, overrides)
        except BaseException:  # Ctrl-C, SIGTERM, submitit's requeue: the child goes too, and its half-written stage
            _kill(proc)
            shutil.rmtree(stage, ignore_errors=True)
            raise
    finally:
        job.unlink(missing_ok=True)
    elapsed = time.perf_counter() - t0
    if proc.returncode == 0:
        try:
            return stage, rundir.read_row(stage)
        except (rundir.MissingRunError, rundir.DamagedRunError) as e:
            err = f"{err}\n{e}"
    code = proc.returncode
    if code < 0 and -code in STOPPED_FROM_OUTSIDE:
        shutil.rmtree(stage, ignore_errors=True)
        raise Stopped(128 - code)
    why = f"killed by signal {signal.Signals(-code).name}" if code < 0 else f"exited with code {code}"
    tail = " | ".join((err or "").strip().splitlines()[-3:])
    return _failed_stage(stage, cfg, scn, fc, runs_dir, Status.CRASHED,
                         f"run process {why}" + (f": {tail}" if tail else ""), elapsed, overrides)


def _kill(proc: subprocess.Popen) -> None:
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass
    proc.wait()


def prepare_runs_dir(cfg: DictConfig) -> Path:
    """``runs_dir``, created and writable, with stale staging directories of dead processes removed."""
    runs = Path(cfg.runs_dir)
    try:
        runs.mkdir(parents=True, exist_ok=True)
        probe = rundir.new_stage(runs)
        probe.rmdir()
    except OSError as e:
        raise ConfigError(f"runs_dir = {str(runs)!r} cannot hold runs ({e.strerror or e})") from None
    rundir.clean_stale(runs)
    return runs


@dataclasses.dataclass(frozen=True)
class Outcome:
    row: dict  # the row of this attempt
    run_dir: Path
    kept: bool  # False: the attempt failed and a completed run at run_dir was kept instead


def run(cfg: DictConfig, *, overrides: str = "", isolate: bool | None = None, timeout_why: str = "") -> Outcome:
    """Validate, then plan, check, fly and write one run directory whole.

    Raises ``ScenarioError`` / ``ConfigError`` / ``ValueError`` before anything is written.
    ``timeout_why`` says what set ``harness.timeout_s`` when it is not the user's value (a Slurm
    job's time limit); a timeout row's message gives it.
    """
    scn, _, fc = validate(cfg)
    h = harness_of(cfg)
    isolate = h.isolate if isolate is None else isolate
    runs = prepare_runs_dir(cfg)
    dest = run_dir_of(cfg, config_hash(cfg, scn))
    if isolate:
        stage, row = execute_in_child(cfg, scn, fc, runs, h.timeout_s, overrides, timeout_why)
    else:
        with rundir.staged(runs) as stage:
            row = execute(cfg, stage, overrides)
    return Outcome(row, dest, rundir.commit(stage, dest))


def error_row(cfg: DictConfig, message: str, overrides: str = "") -> tuple[dict, Path | None]:
    """Inside a sweep, bad input becomes a row with status ``error`` in a run directory of its own."""
    nan = math.nan
    seed = cfg.get("seed")
    chash = _error_hash(cfg)
    dest = rundir.run_path(cfg.get("runs_dir") or "runs", _select(cfg, "scenario.name"),
                           _select(cfg, "method.name"), cfg.get("seed", "unknown"), chash)
    row = {"scenario": _select(cfg, "scenario.name"), "method": _select(cfg, "method.name"),
           "seed": seed if isinstance(seed, int) and not isinstance(seed, bool) else nan,
           "config_hash": chash, "overrides": overrides,
           "status": Status.ERROR.value, "solver_status": "", "message": message, "success": False,
           "stl_satisfied": False, "robustness": nan, "runtime_s": nan, **provenance()}
    try:
        runs = Path(str(cfg.get("runs_dir") or "runs"))
        runs.mkdir(parents=True, exist_ok=True)
        stage = rundir.new_stage(runs)
        try:
            text = OmegaConf.to_yaml(cfg, resolve=True)
        except Exception:
            text = OmegaConf.to_yaml(cfg, resolve=False)
        rundir.write_file(stage, "config.yaml", text)
        rundir.seal(stage, row)
        rundir.commit(stage, dest)
    except OSError as e:
        print(f"towerbench: cannot write the error row to {dest}: {e}", file=sys.stderr)
        return row, None
    return row, dest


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
