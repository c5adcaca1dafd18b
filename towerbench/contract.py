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
    * ``progress``: anytime data, ``(seconds since plan() began, the claimed robustness then)``.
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


class Method(Protocol):
    """A planner the harness can run: built from ``method.*`` options, then validated, then asked to plan.

    ``validate`` raises ``ValueError`` naming the option when this configuration cannot plan
    ``scenario`` (before anything is written); ``plan`` returns a ``PlanResult`` and never
    grades itself: the harness checks the trajectory. What it claims of its plan goes in
    ``PlanResult.claimed_robustness``, ``gap`` and ``progress``.
    """

    name: str

    def validate(self, scenario) -> None: ...

    def plan(self, scenario, *, seed: int) -> PlanResult: ...


# the file the harness reads a running plan's last progress line from (set in the run's child process)
PROGRESS_ENV = "TOWERBENCH_PROGRESS"


def report_progress(message: str) -> None:
    """A method's sign of life while it plans, in one line (``"exact stage, round 3: 2512 rows"``).

    The harness shows the latest line beside its heartbeat while the run is running; outside
    the harness (no TOWERBENCH_PROGRESS) it does nothing. It never raises: progress is a courtesy.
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
