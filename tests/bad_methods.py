"""Methods that misbehave on purpose, to exercise the harness: a NaN trajectory, a hang."""

import time

import numpy as np

from towerbench.contract import PlanResult, Status, Trajectory


class NaNMethod:
    """Claims success but returns a trajectory full of NaN."""

    def __init__(self, name: str = "nan"):
        self.name = name

    def validate(self, scenario):
        pass

    def plan(self, scenario, *, seed: int):
        t = np.linspace(0, scenario.params.T, scenario.params.n_steps)
        p = np.full((scenario.n_drones, t.size, 3), np.nan)
        return PlanResult(Status.SOLVED, Trajectory(t, p, p.copy(), p.copy()), "Solve_Succeeded", 1, 0.0, 0.0)


class SleepMethod:
    """Never returns within any sensible budget."""

    def __init__(self, name: str = "sleep"):
        self.name = name

    def validate(self, scenario):
        pass

    def plan(self, scenario, *, seed: int):
        time.sleep(3600)


class HoverMethod:
    """Ignores its seed: every drone holds its start. Seeds of it are one sample, not replicates."""

    def __init__(self, name: str = "hover"):
        self.name = name

    def validate(self, scenario):
        pass

    def plan(self, scenario, *, seed: int):
        t = np.linspace(0, scenario.params.T, scenario.params.n_steps)
        p = np.repeat(scenario.starts[:, None, :], t.size, axis=1)
        return PlanResult(Status.SOLVED, Trajectory(t, p, np.zeros_like(p), np.zeros_like(p)), "held", 0, 0.0, 0.0)
