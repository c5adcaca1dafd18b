"""Re-judging a saved run: the harness's checks run again on its saved trajectory and the verdict is compared
with its row.

A checksum detects damage (a file that changed after it was written); it cannot detect an edit
that was resealed with the project's own functions. Only judging the plan again can, so every
reader that hands a run on as a solution (the CLI's cache, ``export``, ``collect --rejudge``,
``check_runs --rejudge``) asks ``rejudge`` first and refuses a run whose row says what the
judge does not.
"""

from __future__ import annotations

import math
from pathlib import Path

from towerbench.contract import PlanResult, Status, Trajectory
from towerbench.harness import rundir
from towerbench.metrics.checks import evaluate_plan

# the verdict: every independent check and the success they make
CHECKS = ("success", "stl_satisfied", "collision_free", "in_workspace", "separated", "within_bounds", "consistent")
# the numbers the checks stand on (the saved trajectory has 9 significant digits: they agree to 1e-6)
NUMBERS = ("robustness", "min_separation_m", "min_clearance_m", "min_workspace_margin_m", "max_abs_vx_mps",
           "max_abs_vy_mps", "max_abs_vz_mps", "max_abs_ax_mps2", "max_abs_ay_mps2", "max_abs_az_mps2")
TOL = 1e-6
# FCL's signed distance (GJK/EPA) is itself accurate to a few 1e-6 m: on a 16-drone plan the row's clearance and
# the judge's, from positions that differ by the CSV's rounding (1e-7 m), differ by 2.2e-6 m
TOL_OF = {"min_clearance_m": 1e-5}


class EditedRunError(rundir.DamagedRunError):
    """A run whose row says what the harness's checks on its saved trajectory do not."""


def rejudge(run_dir: str | Path) -> list[str]:
    """What the row of ``run_dir`` claims that the checks on its saved trajectory do not say (empty: it agrees).

    Raises ``DamagedRunError`` / ``MissingRunError`` when the run cannot be read.
    """
    row = rundir.read_row(run_dir)
    if "trajectory.csv" not in row["files"]:  # no plan was saved: the row may claim nothing of one
        return [f"{k}: the row says {row[k]!r}, but the run has no trajectory" for k in CHECKS if row.get(k)]
    data = rundir.load_run(run_dir)
    try:
        status = Status(row["status"])
    except ValueError:
        return [f"status: {row['status']!r} is no status"]
    _, m = evaluate_plan(data.scenario, PlanResult(status, Trajectory(data.t, data.p, data.v, data.a)))
    out = [f"{k}: the row says {row.get(k)!r}, the judge says {m.get(k)!r}"
           for k in CHECKS if bool(row.get(k)) != bool(m.get(k))]
    for k in NUMBERS:
        a, b = row.get(k), m.get(k)
        a = math.nan if a is None else float(a)
        b = math.nan if b is None else float(b)
        if not (math.isnan(a) and math.isnan(b)) and not abs(a - b) <= TOL_OF.get(k, TOL) * max(1.0, abs(b)):
            out.append(f"{k}: the row says {a!r}, the judge says {b!r}")
    return out


def check(run_dir: str | Path) -> dict:
    """The row of ``run_dir`` once the judge agrees with it; ``EditedRunError`` naming what it disagrees on."""
    wrong = rejudge(run_dir)
    if wrong:
        raise EditedRunError(f"{run_dir}: its row disagrees with the harness's checks of its saved trajectory "
                             f"({'; '.join(wrong)}): edited after it was written")
    return rundir.read_row(run_dir)


def _verdict(run_dir: Path) -> str | None:
    try:
        check(run_dir)
    except (rundir.DamagedRunError, rundir.MissingRunError) as e:
        return str(e)
    return None


def verdicts(run_dirs: list[Path], jobs: int = 1) -> list[str | None]:
    """``check`` of each run directory, in their order: None where the judge agrees with the row, else why not.

    ``jobs`` > 1 judges them in that many worker processes (each run's checks are independent, and CPU-bound).
    """
    if jobs <= 1 or len(run_dirs) < 2:
        return [_verdict(d) for d in run_dirs]
    from concurrent.futures import ProcessPoolExecutor

    jobs = min(jobs, len(run_dirs))
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        return list(pool.map(_verdict, run_dirs, chunksize=max(1, len(run_dirs) // (4 * jobs))))
