"""Kinodynamic RRT* baseline (Webb and van den Berg, ICRA 2013) on OMPL, planned drone by drone.

What runs: OMPL's geometric ``RRTstar`` over a 6-D ``RealVectorStateSpace`` (position and
velocity), with a Python ``MotionValidator`` that checks the *optimal double-integrator
connection* between two states (free final time, cost = time + effort_weight * integral
||a||^2, closed form, ``towerbench.dynamics.double_integrator``) and an
``OptimizationObjective`` whose motion cost is that connection's cost. OMPL's nearest
neighbours use the plain 6-D Euclidean distance, not the steering cost, and OMPL's path
simplifier is never called (it would draw straight lines between states).

Mission it can express: each drone flies its cluster's targets in order and returns home,
one RRT* problem per leg (goal: target centre at rest), hovering ``dwell_s`` + ``hover_extra_s``
at each target. It has no notion of time windows; the harness scores it with the same exact
STL robustness as every method.

Fleets: drones are planned one after another. For a leg that starts at time t0, the samples
of the earlier drones' trajectories in [t0, t0 + window] are forbidden points (closer than
delta_min + separation_margin_m) for every sampled point of every connection; the window is
grown and the leg re-planned if the leg lasts longer. This is conservative (it forbids where
an earlier drone is at any time of the window) and, because equal times fall in the window,
keeps the separation at equal times; the assembled trajectories are verified again at the end.

Reproducibility: the budget is a number of motion checks per leg (deterministic), not a
time; OMPL's seed is process-wide and can be set once, so the harness plans each run in a
fresh process. OMPL's own outcome is kept: an approximate solution is status ``approximate``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from towerbench.dynamics import double_integrator as di
from towerbench.contract import PlanResult, Status, Trajectory
from towerbench.scenarios import Scenario


@dataclass
class Segment:
    t0: float
    tau: float
    p0: np.ndarray
    v0: np.ndarray
    c2: np.ndarray
    c3: np.ndarray


class _Checker:
    """Everything a connection must satisfy: workspace, obstacles, bounds, corridors."""

    def __init__(self, scn: Scenario, rho: float, clearance: float, dt: float):
        self.scn, self.rho, self.clearance, self.dt = scn, rho, clearance, dt
        self.corridor: cKDTree | None = None
        self.corridor_r = 0.0
        self.checks = 0

    def point_ok(self, P: np.ndarray) -> bool:
        if np.any(self.scn.workspace.signed_distance_faces(P) < self.clearance):
            return False
        for o in self.scn.obstacles:
            if np.any(o.signed_distance_faces(P) > -self.clearance):
                return False
        if self.corridor is not None:
            d, _ = self.corridor.query(P, k=1)
            if np.any(d < self.corridor_r):
                return False
        return True

    def connect(self, s1, s2):
        """(tau, c2, c3) of the optimal connection if it is valid, else None."""
        self.checks += 1
        p0, v0, p1, v1 = s1[:3], s1[3:], s2[:3], s2[3:]
        tau = di.optimal_time(p0, v0, p1, v1, self.rho)
        if tau <= 1e-6:
            return (0.0, np.zeros(3), np.zeros(3)) if np.allclose(s1, s2) else None
        c2, c3 = di.coefficients(p0, v0, p1, v1, tau)
        vmax, amax = di.extrema(v0, c2, c3, tau)
        prm = self.scn.params
        if np.any(vmax > prm.v_max) or np.any(amax > prm.a_max):
            return None
        n = max(2, int(math.ceil(tau / self.dt)) + 1)
        P, _, _ = di.sample(p0, v0, c2, c3, np.linspace(0, tau, n))
        return (tau, c2, c3) if self.point_ok(P) else None


@dataclass
class KinodynamicRRTStar:
    name: str = "rrtstar"
    effort_weight: float = 1.0  # rho in J = tau + rho * integral ||a||^2 dt
    motion_checks_per_leg: int = 1500  # deterministic budget per leg
    goal_threshold: float = 0.6  # 6-D Euclidean distance to the goal state
    clearance_m: float = 0.3  # margin kept from obstacles and workspace faces
    separation_margin_m: float = 0.3  # added to delta_min for the corridors
    hover_extra_s: float = 0.5
    range: float = 100.0  # OMPL's extension length: large, the steering decides
    check_dt_s: float = 0.05
    max_corridor_rounds: int = 4

    def __post_init__(self):
        for key in ("effort_weight", "goal_threshold", "range", "check_dt_s"):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise ValueError(f"method.{key} must be a finite number > 0 (got {v!r})")
        if not isinstance(self.motion_checks_per_leg, int) or self.motion_checks_per_leg < 10:
            raise ValueError(f"method.motion_checks_per_leg must be an integer >= 10 (got {self.motion_checks_per_leg!r})")

    def validate(self, scenario: Scenario) -> None:
        """Every option is checked when the method is built; none depends on the scenario."""

    # ---------------------------------------------------------------------------------------
    def plan(self, scenario: Scenario, *, seed: int) -> PlanResult:
        from ompl import util as ou

        ou.setLogLevel(ou.LogLevel.LOG_WARN)  # OMPL informs about every solve otherwise
        ou.RNG.setSeed(int(seed) + 1)  # OMPL rejects 0; once per process (the harness forks one per run)
        t0 = time.perf_counter()
        scn, prm = scenario, scenario.params
        chk = _Checker(scn, self.effort_weight, self.clearance_m, self.check_dt_s)
        tgrid = np.linspace(0.0, prm.T, prm.n_steps)
        done_p: list[np.ndarray] = []
        sampled: list[tuple] = []
        outcomes, approx = [], []
        for d in range(1, scn.n_drones + 1):
            segs: list[Segment] = []
            state = np.concatenate([scn.home_of(d).start, np.zeros(3)])
            t = 0.0
            goals = [(tg.region.center, prm.dwell_s + self.hover_extra_s) for tg in scn.route(d)]
            goals.append((scn.home_of(d).start, 0.0))
            for k, (goal_p, hover) in enumerate(goals):
                goal = np.concatenate([goal_p, np.zeros(3)])
                leg, outcome = self._leg(scn, chk, state, goal, t, done_p, tgrid)
                outcomes.append(f"d{d} leg {k + 1}: {outcome}")
                if outcome != "Exact solution":
                    approx.append(f"d{d} leg {k + 1}")
                for s in leg:
                    s.t0 = t
                    segs.append(s)
                    t += s.tau
                state = np.concatenate(_end(leg[-1])) if leg else state
                if hover > 0:
                    segs.append(Segment(t, hover, state[:3].copy(), np.zeros(3), np.zeros(3), np.zeros(3)))
                    state[3:] = 0.0
                    t += hover
            sampled.append(_sample(segs, tgrid, state))
            done_p.append(sampled[-1][0])
        traj = Trajectory(tgrid, *(np.stack([s[i] for s in sampled]) for i in range(3)))
        elapsed = time.perf_counter() - t0
        status = Status.APPROXIMATE if approx else Status.SOLVED
        msg = ("approximate: " + ", ".join(approx)) if approx else ""
        return PlanResult(status, traj, "; ".join(outcomes), None, elapsed, None, msg,
                          {"motion_checks": chk.checks, "legs": len(outcomes)})

    # ---------------------------------------------------------------------------------------
    def _leg(self, scn, chk, start, goal, t_start, done_p, tgrid):
        """Plan one leg (with corridor rounds); returns (segments, OMPL's outcome)."""
        prm = scn.params
        window = 3.0 * np.linalg.norm(goal[:3] - start[:3]) / (0.5 * prm.v_max) + 5.0
        outcome, segs = "no attempt", []
        for _ in range(self.max_corridor_rounds):
            if done_p:
                mask = (tgrid >= t_start - 1e-9) & (tgrid <= t_start + window + 1e-9)
                pts = np.concatenate([p[mask] for p in done_p]) if mask.any() else np.zeros((0, 3))
                chk.corridor = cKDTree(pts) if len(pts) else None
                chk.corridor_r = prm.delta_min + self.separation_margin_m
            segs, outcome = self._ompl_leg(scn, chk, start, goal)
            dur = sum(s.tau for s in segs)
            if dur <= window or not done_p:
                break
            window = dur + 5.0
        chk.corridor = None
        return segs, outcome

    def _ompl_leg(self, scn, chk, start, goal):
        from ompl import base as ob
        from ompl import geometric as og

        prm = scn.params
        lo = scn.workspace.vertices.min(axis=0)
        hi = scn.workspace.vertices.max(axis=0)
        space = ob.RealVectorStateSpace(6)
        bounds = ob.RealVectorBounds(6)
        for i in range(3):
            bounds.setLow(i, float(lo[i])), bounds.setHigh(i, float(hi[i]))
            bounds.setLow(3 + i, -prm.v_max), bounds.setHigh(3 + i, prm.v_max)
        space.setBounds(bounds)
        si = ob.SpaceInformation(space)
        vec = lambda s: np.array([s[i] for i in range(6)])  # noqa: E731

        class Validity(ob.StateValidityChecker):
            def isValid(self, s):
                return chk.point_ok(vec(s)[None, :3])

        class Motion(ob.MotionValidator):
            def checkMotion(self, s1, s2):
                return chk.connect(vec(s1), vec(s2)) is not None

        rho = self.effort_weight

        class SteeringCost(ob.OptimizationObjective):
            def stateCost(self, s):
                return ob.Cost(0.0)

            def motionCost(self, s1, s2):
                a, b = vec(s1), vec(s2)
                tau = di.optimal_time(a[:3], a[3:], b[:3], b[3:], rho)
                return ob.Cost(0.0 if tau <= 0 else di.cost(a[:3], a[3:], b[:3], b[3:], tau, rho))

        validity, motion = Validity(si), Motion(si)
        si.setStateValidityChecker(validity)
        si.setMotionValidator(motion)
        si.setup()
        s0, sg = space.allocState(), space.allocState()
        for i in range(6):
            s0[i], sg[i] = float(start[i]), float(goal[i])
        pdef = ob.ProblemDefinition(si)
        pdef.setStartAndGoalStates(s0, sg, self.goal_threshold)
        objective = SteeringCost(si)
        pdef.setOptimizationObjective(objective)
        planner = og.RRTstar(si)
        planner.setRange(self.range)
        planner.setProblemDefinition(pdef)
        planner.setup()
        budget = chk.checks + self.motion_checks_per_leg
        planner.solve(ob.PlannerTerminationCondition(lambda: chk.checks >= budget))
        exact = pdef.hasExactSolution()
        if not pdef.hasSolution():
            return [], "No solution"
        path = pdef.getSolutionPath()
        states = [vec(path.getState(i)) for i in range(path.getStateCount())]
        outcome = "Exact solution" if exact else "Approximate solution"
        if exact and not np.allclose(states[-1], goal):
            if chk.connect(states[-1], goal) is not None:  # finish at rest on the goal itself
                states.append(goal.copy())
        segs = []
        for a, b in zip(states[:-1], states[1:]):
            conn = chk.connect(a, b)
            if conn is None:  # OMPL accepted it, so this only happens with a changed corridor
                return segs, "Approximate solution"
            tau, c2, c3 = conn
            if tau > 0:
                segs.append(Segment(0.0, tau, a[:3].copy(), a[3:].copy(), c2, c3))
        return segs, outcome


def _end(seg: Segment):
    p, v, _ = di.sample(seg.p0, seg.v0, seg.c2, seg.c3, np.array([seg.tau]))
    return p[0], v[0]


def _sample(segs: list[Segment], tgrid: np.ndarray, last_state: np.ndarray):
    """(P, V, A) on the grid: each segment where it runs, hovering at the last state afterwards."""
    P = np.repeat(last_state[None, :3], tgrid.size, axis=0)
    V, A = np.zeros_like(P), np.zeros_like(P)
    for s in segs:
        m = (tgrid >= s.t0 - 1e-12) & (tgrid <= s.t0 + s.tau + 1e-12)
        if m.any():
            P[m], V[m], A[m] = di.sample(s.p0, s.v0, s.c2, s.c3, tgrid[m] - s.t0)
    return P, V, A
