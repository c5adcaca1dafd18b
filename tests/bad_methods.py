"""Methods that misbehave on purpose, to exercise the harness: a NaN trajectory, a hang, a seed-blind plan."""

import os
import time

import numpy as np

from towerbench.contract import PlanResult, Status, Trajectory


class FakeMethod:
    """What every test-only method shares: a name, no options to validate, and the scenario's Ts grid."""

    def __init__(self, name: str):
        self.name = name

    def validate(self, scenario):
        pass

    @staticmethod
    def grid(scenario) -> np.ndarray:
        return np.linspace(0, scenario.params.T, scenario.params.n_steps)


class NaNMethod(FakeMethod):
    """Claims success but returns a trajectory full of NaN."""

    def __init__(self, name: str = "nan"):
        super().__init__(name)

    def plan(self, scenario, *, seed: int):
        t = self.grid(scenario)
        p = np.full((scenario.n_drones, t.size, 3), np.nan)
        return PlanResult(Status.SOLVED, Trajectory(t, p, p.copy(), p.copy()), "Solve_Succeeded", 1, 0.0, 0.0)


class SleepMethod(FakeMethod):
    """Never returns within any sensible budget."""

    def __init__(self, name: str = "sleep"):
        super().__init__(name)

    def plan(self, scenario, *, seed: int):
        from towerbench.contract import report_progress

        report_progress("asleep, as asked")  # what the harness's heartbeat shows beside the time
        time.sleep(3600)


class HoverMethod(FakeMethod):
    """Ignores its seed: every drone holds its start. Seeds of it are one sample, not replicates."""

    def __init__(self, name: str = "hover"):
        super().__init__(name)

    def plan(self, scenario, *, seed: int):
        t = self.grid(scenario)
        p = np.repeat(scenario.starts[:, None, :], t.size, axis=1)
        return PlanResult(Status.SOLVED, Trajectory(t, p, np.zeros_like(p), np.zeros_like(p)), "held", 0, 0.0, 0.0)


class SlowHoverMethod(HoverMethod):
    """Holds every drone at its start, after ``nap_s`` seconds of "planning": a run long enough to interrupt."""

    def __init__(self, name: str = "slow_hover", nap_s: float = 20.0):
        super().__init__(name)
        self.nap_s = nap_s

    def plan(self, scenario, *, seed: int):
        # TOWERBENCH_TEST_NAP_S: a test that has interrupted the nap once lets the run it resumes finish at once
        time.sleep(float(os.environ.get("TOWERBENCH_TEST_NAP_S", self.nap_s)))
        return super().plan(scenario, seed=seed)


class ClaimingHoverMethod(HoverMethod):
    """Holds every drone at its start and claims a robustness, a gap and anytime progress: the harness records
    the claims as the method's words and judges the plan by its own checks."""

    def __init__(self, name: str = "claiming_hover"):
        super().__init__(name)

    def plan(self, scenario, *, seed: int):
        import dataclasses

        from towerbench.contract import report_anytime

        report_anytime(robustness=0.5, bound=1.0, phase="start, then  hover")  # a comma and a double space
        report_anytime(robustness=float("nan"), cost="many")  # says nothing usable: no point
        report_anytime(cost=2.0, infeasibility=0.0, phase="done")
        return dataclasses.replace(super().plan(scenario, seed=seed), claimed_robustness=0.75, gap=0.125,
                                   progress=((0.5, 0.25), (1.0, 0.75)))


class OffGridMethod(HoverMethod):
    """Hovers, but on a grid one sample short of the scenario's: the conformance check must say so."""

    def __init__(self, name: str = "off_grid"):
        super().__init__(name)

    def plan(self, scenario, *, seed: int):
        import dataclasses

        r = super().plan(scenario, seed=seed)
        tr = r.trajectory
        return dataclasses.replace(r, trajectory=Trajectory(tr.t[:-1], tr.p[:, :-1], tr.v[:, :-1], tr.a[:, :-1]))


class UnseededMethod(HoverMethod):
    """Hovers at a random offset drawn without its seed: two plans of one seed differ."""

    def __init__(self, name: str = "unseeded"):
        super().__init__(name)

    def plan(self, scenario, *, seed: int):
        import dataclasses

        r = super().plan(scenario, seed=seed)
        p = r.trajectory.p + np.random.default_rng().uniform(-0.01, 0.01, (scenario.n_drones, 1, 3))
        return dataclasses.replace(r, trajectory=dataclasses.replace(r.trajectory, p=p))


class UntypedMethod(HoverMethod):
    """Hovers, with a number option taken as it comes (no ``towerbench.options.option`` field): text passes."""

    def __init__(self, name: str = "untyped", height: float = 1.0):
        super().__init__(name)
        self.height = height
