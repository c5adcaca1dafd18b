"""The contract between methods, the harness and the simulator: what a method is and what it returns.

``Method`` is what the harness calls (``validate`` before anything runs, ``plan`` in the
child process); ``PlanResult`` is a trajectory on the Ts grid with the solver's own account
of itself; ``Status`` names every outcome. Methods, metrics and sim import these from here,
so none depends on another's package.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np


class Status(str, enum.Enum):
    """Outcome of one run as reported by the method (or the harness, for crashes)."""

    SOLVED = "solved"  # the solver says it converged; our checks decide whether it is a solution
    ACCEPTABLE = "acceptable"  # IPOPT's Solved_To_Acceptable_Level
    APPROXIMATE = "approximate"  # OMPL's approximate solution: not a solution
    ITERATION_LIMIT = "iteration_limit"
    TIMEOUT = "timeout"
    INFEASIBLE = "infeasible"
    INVALID_OUTPUT = "invalid_output"  # NaN or inf in what the solver returned
    ERROR = "error"
    CRASHED = "crashed"

    @property
    def has_plan(self) -> bool:
        return self in (Status.SOLVED, Status.ACCEPTABLE)


@dataclass(frozen=True)
class Trajectory:
    """Positions, velocities and accelerations shaped (n_drones, n_steps, 3) on a grid of period Ts."""

    t: np.ndarray
    p: np.ndarray
    v: np.ndarray
    a: np.ndarray

    @property
    def Ts(self) -> float:
        return float(self.t[1] - self.t[0])

    @property
    def n_drones(self) -> int:
        return self.p.shape[0]

    def is_finite(self) -> bool:
        return bool(np.all(np.isfinite(self.p)) and np.all(np.isfinite(self.v)) and np.all(np.isfinite(self.a)))


@dataclass(frozen=True)
class PlanResult:
    """What a method returns: its trajectory on the Ts grid and its own account of the solve.

    Any method may fill the claim fields; the harness records them as the method's words
    (row columns ``solver_robustness`` and ``mip_gap``, the run's ``progress.csv``) and judges
    the plan by its own checks only:

    * ``claimed_robustness``: the robustness (or the bound of it) the method's own model claims;
    * ``gap``: the method's relative optimality gap (0: proven optimal in its model);
    * ``progress``: anytime data, ``(seconds since plan() began, the claimed robustness then)``;
      a method that can report as it goes calls ``report_anytime`` instead (richer, timed by
      the harness).
    """

    status: Status
    trajectory: Trajectory | None
    solver_status: str = ""  # the solver's own words, kept as is (IPOPT return_status)
    iterations: int | None = None
    solve_time_s: float | None = None
    build_time_s: float | None = None
    message: str = ""
    info: dict[str, Any] = field(default_factory=dict)
    claimed_robustness: float | None = None
    gap: float | None = None
    progress: tuple[tuple[float, float], ...] = ()
    # the harness's record of the plan's anytime data: report_anytime's points and ``progress``, by time
    anytime: tuple["AnytimePoint", ...] = ()


class Method(Protocol):
    """A planner the harness can run: built from ``method.*`` options, then validated, then asked to plan.

    ``validate`` raises ``ValueError`` naming the option when this configuration cannot plan
    ``scenario`` (before anything is written); ``plan`` returns a ``PlanResult`` and never
    grades itself: the harness checks the trajectory. What it claims of its plan goes in
    ``PlanResult.claimed_robustness``, ``gap`` and ``progress``, or, as it goes,
    ``report_anytime``.
    """

    name: str

    def validate(self, scenario) -> None: ...

    def plan(self, scenario, *, seed: int) -> PlanResult: ...


# the file the harness reads a running plan's last progress line from (set in the run's child process)
PROGRESS_ENV = "TOWERBENCH_PROGRESS"


def report_progress(message: str) -> None:
    """A method's sign of life while it plans, in one line (``"exact stage, round 3: 2512 rows"``).

    The harness shows the latest line beside its heartbeat while the run is running; once plan()
    returns, the harness says its own phases the same way (checking the plan, how far a flight is).
    Outside the harness (no TOWERBENCH_PROGRESS) it does nothing. It never raises: progress is a courtesy.
    """
    import os

    path = os.environ.get(PROGRESS_ENV)
    if not path:
        return
    try:
        tmp = f"{path}.tmp"
        with open(tmp, "w") as f:
            f.write(" ".join(str(message).split())[:200])
        os.replace(tmp, path)
    except OSError:
        pass


# anytime data ------------------------------------------------------------------------------------
# what a method may say of its best so far, in this order (progress.csv's columns after time_s)
ANYTIME_FIELDS = ("claimed_robustness", "best_cost", "bound", "infeasibility")


@dataclass(frozen=True)
class AnytimePoint:
    """One report: seconds since plan() began and what the method claimed then (None: not said)."""

    time_s: float
    claimed_robustness: float | None = None
    best_cost: float | None = None
    bound: float | None = None
    infeasibility: float | None = None
    phase: str = ""


class _AnytimeRecorder:
    def __init__(self):
        import time

        self._clock = time.perf_counter
        self.t0 = self._clock()
        self.points: list[AnytimePoint] = []

    def add(self, values: dict, phase: str) -> None:
        clean = {}
        for k, v in values.items():
            try:
                v = None if v is None else float(v)
            except (TypeError, ValueError):
                v = None
            clean[k] = v if v is not None and np.isfinite(v) else None
        if all(v is None for v in clean.values()):
            return  # a point that says nothing (or only NaN) is no point
        self.points.append(AnytimePoint(self._clock() - self.t0, phase=" ".join(str(phase).split())[:80], **clean))


_RECORDER: _AnytimeRecorder | None = None


def report_anytime(*, robustness: float | None = None, cost: float | None = None, bound: float | None = None,
                   infeasibility: float | None = None, phase: str = "") -> None:
    """A method's best so far, as it plans (OMPL's progress properties; benchopt's curves).

    - ``robustness``: the robustness the method's own model claims for its current plan (or iterate);
    - ``cost``: its own objective's best value so far (lower is better: RRT*'s path cost);
    - ``bound``: a proven bound of the robustness (a MILP's dual bound: robustness <= bound);
    - ``infeasibility``: how far the current iterate is from the method's constraints (>= 0);
    - ``phase``: where the method is (``"smooth round 2"``, ``"d2 leg 3"``), a few words.

    The harness times each call from the start of ``plan()`` on the same clock as ``runtime_s``
    and writes the points to the run's ``progress.csv``; they are the method's words, never
    used to judge the plan. Outside a harness plan it does nothing, and it never raises: a
    value that is not a finite number is left out of the point.
    """
    rec = _RECORDER
    if rec is not None:
        rec.add({"claimed_robustness": robustness, "best_cost": cost, "bound": bound,
                 "infeasibility": infeasibility}, phase)


def anytime_active() -> bool:
    """Whether ``report_anytime`` is being recorded (a method may skip the work of its points otherwise)."""
    return _RECORDER is not None


class recording_anytime:
    """``with recording_anytime() as rec: method.plan(...)``: the ``report_anytime`` points of that plan in ``rec.points``.

    Its clock starts when the block is entered. Recorders do not nest: the harness records
    one plan at a time in one process, and a second one would steal the first's points.
    """

    def __enter__(self) -> _AnytimeRecorder:
        global _RECORDER
        if _RECORDER is not None:
            raise RuntimeError("recording_anytime: a plan is already being recorded in this process")
        self.rec = _RECORDER = _AnytimeRecorder()
        return self.rec

    def __exit__(self, *exc) -> None:
        global _RECORDER
        _RECORDER = None
