"""A planner of your own, in one file: fly each drone from target to target and home on straight, smooth legs.

It knows nothing of STL. Each drone visits its targets in the order of their windows, aiming to arrive
at a target's centre at ``arrive_at`` of its window (no sooner than ``limits`` of the scenario's speed
and acceleration bounds allow) and holding it for the dwell, then flies home and holds its start.
Each leg is a quintic in time (rest to rest: zero velocity and acceleration at both ends). It does
not avoid the tower: the harness says so when a leg crosses it (``collision_free``), as it judges
every planner.

Use it with the harness (from the repository root):

    PYTHONPATH=examples/waypoints towerbench hydra.searchpath=[file://$PWD/examples/waypoints/conf] \\
        method=waypoints scenario=power_tower_2d4t_short
    PYTHONPATH=examples/waypoints python -m towerbench.check_method \\
        hydra.searchpath=[file://$PWD/examples/waypoints/conf] method=waypoints

What a method is: ``towerbench.contract.Method`` (``validate`` and ``plan``); what it returns:
``PlanResult`` with a ``Trajectory`` on the scenario's Ts grid. Options are typed and ranged with
``towerbench.options.option``, so a bad value is refused with its name before anything runs.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from towerbench.contract import PlanResult, Status, Trajectory, report_progress
from towerbench.options import option


@dataclass
class WaypointPlanner:
    name: str = "waypoints"
    dwell_s: float = option(1.5, ge=0.0, le=30.0)   # how long each target is held
    arrive_at: float = option(0.5, ge=0.0, le=1.0)  # where in a target's window to arrive (0 opens, 1 closes)
    limits: float = option(0.9, gt=0.0, le=1.0)     # the share of v_max and a_max a leg may use

    def validate(self, scenario) -> None:
        for d in range(1, scenario.n_drones + 1):
            if not any(t.drone == d for t in scenario.targets):
                raise ValueError(f"method: drone {d} has no target in scenario {scenario.name!r}")

    def plan(self, scenario, *, seed: int) -> PlanResult:
        prm = scenario.params
        t = np.arange(prm.n_steps) * prm.Ts
        p = np.empty((scenario.n_drones, t.size, 3))
        v, a = np.zeros_like(p), np.zeros_like(p)
        for d in range(scenario.n_drones):
            report_progress(f"drone {d + 1} of {scenario.n_drones}")
            stops = self._stops(scenario, d + 1)
            p[d], v[d], a[d] = _fly(t, scenario.starts[d], stops, self.limits * prm.v_max, self.limits * prm.a_max)
        return PlanResult(Status.SOLVED, Trajectory(t, p, v, a), solver_status="waypoints",
                          message=f"{len(scenario.targets) + scenario.n_drones} legs")

    def _stops(self, scenario, drone: int) -> list[tuple[float, float, np.ndarray]]:
        """(arrive, leave, where) of each stop: the drone's targets by window, then home until the end."""
        out = []
        for tg in sorted((t for t in scenario.targets if t.drone == drone), key=lambda t: t.window_s):
            lo, hi = tg.window_s
            arrive = lo + self.arrive_at * (hi - lo)
            out.append((arrive, arrive + self.dwell_s, tg.region.vertices.mean(axis=0)))
        home = next(h for h in scenario.homes if h.drone == drone)
        out.append((home.window_s[0], scenario.params.T, np.asarray(home.start, float)))
        return out


def _fly(t: np.ndarray, start: np.ndarray, stops, v_max: float, a_max: float
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions, velocities and accelerations on ``t``: rest-to-rest quintic legs between holds.

    A quintic leg of length L and duration D peaks at speed 1.875 L / D and acceleration
    5.774 L / D^2, so a leg takes at least what keeps both within the limits; a stop is reached
    at its planned time or, when that is too soon, as soon as the limits allow (then held as long).
    """
    p = np.repeat(np.asarray(start, float)[None], t.size, axis=0)
    v, a = np.zeros_like(p), np.zeros_like(p)
    here, free_from = np.asarray(start, float), 0.0
    for arrive, leave, where in stops:
        length = float(np.linalg.norm(where - here))
        shortest = max(1.875 * length / v_max, np.sqrt(5.7735 * length / a_max), 1e-6)
        late = max(0.0, free_from + shortest - arrive)
        arrive, leave = arrive + late, max(leave, arrive + late)
        leg = (t >= free_from) & (t < arrive)
        s = (t[leg] - free_from) / (arrive - free_from)
        span = arrive - free_from
        blend = 10 * s**3 - 15 * s**4 + 6 * s**5           # position: 0 -> 1, rest at both ends
        rate = (30 * s**2 - 60 * s**3 + 30 * s**4) / span   # its time derivative
        accel = (60 * s - 180 * s**2 + 120 * s**3) / span**2
        step = where - here
        p[leg] = here + blend[:, None] * step
        v[leg] = rate[:, None] * step
        a[leg] = accel[:, None] * step
        hold = (t >= arrive) & (t <= leave)
        p[hold], v[hold], a[hold] = where, 0.0, 0.0
        here, free_from = where, leave
    p[t > free_from] = here
    return p, v, a
