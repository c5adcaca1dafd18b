"""One run: validate a composed config, plan, check, fly, and write the run directory whole.

``run()`` validates everything in the calling process (bad input raises before anything is
written), then runs ``execute()`` (plan, checks, flight, files) in a child process that the
harness timeout covers whole and that dies with its parent (``towerbench.harness.isolate``).
The child writes into a staging directory; the parent moves it into place
(``towerbench.harness.rundir``). A crash or a timeout becomes a row with its status, and never
replaces a completed run.
"""

from __future__ import annotations

import dataclasses
import math
import sys
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from towerbench.contract import Status
from towerbench.harness import judge, rundir
from towerbench.harness.config import ConfigError, _error_hash, _select, config_hash, harness_of, run_dir_of, validate
from towerbench.harness.execute import execute
from towerbench.harness.isolate import check_stopped, execute_in_child
from towerbench.harness.provenance import provenance
from towerbench.harness.rows import suite_columns


RETRIED = ("crashed", "error")  # rows that did not complete a run are run again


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
    wrong = judge.rejudge(run_dir)  # a checksum finds damage; only the judge finds an edit that was resealed
    if wrong:
        print(f"towerbench: {run_dir}: its row disagrees with the checks of its saved trajectory "
              f"({'; '.join(wrong)}); running it again", file=sys.stderr)
        return None
    if row["status"] == "timeout" and timeout_s is not None:
        before = row.get("p_harness_timeout_s")
        if not isinstance(before, (int, float)) or before < timeout_s:
            return None
    return row


def prepare_runs_dir(cfg: DictConfig) -> Path:
    """``runs_dir``, created and writable, with stale staging directories of dead processes removed."""
    runs = Path(cfg.runs_dir)
    try:
        runs.mkdir(parents=True, exist_ok=True)
        with rundir.staged(runs) as probe:
            pass
        rundir.discard(probe)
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
    scn, method, fc = validate(cfg)
    check_stopped()
    h = harness_of(cfg)
    isolate = h.isolate if isolate is None else isolate
    runs = prepare_runs_dir(cfg)
    check_stopped()
    dest = run_dir_of(cfg, config_hash(cfg, scn))
    if isolate:
        stage, row = execute_in_child(cfg, scn, fc, runs, h.timeout_s, overrides, timeout_why)
    else:
        with rundir.staged(runs) as stage:
            row = execute(cfg, stage, overrides, validated=(scn, method, fc))
    try:
        check_stopped()  # a stop asked for during the run: the attempt is abandoned, its stage removed
    except BaseException:
        rundir.discard(stage)
        raise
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
           "stl_satisfied": False, "robustness": nan, "runtime_s": nan, **suite_columns(cfg), **provenance()}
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
