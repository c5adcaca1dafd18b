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
from towerbench.contract import PlanResult, Status, Trajectory, anytime_active, report_anytime
from towerbench.options import check_instance, option
from towerbench.scenarios import Scenario


@dataclass
class Segment:
    t0: float
    tau: float
    p0: np.ndarray
    v0: np.ndarray
    c2: np.ndarray
    c3: np.ndarray


@dataclass
class _Timed:
    """A leg placed in time: wait, flight and hold as segments, and its separation from the earlier drones."""
    segments: list[Segment]
    t_start: float
    wait: float
    t_end: float
    end_state: np.ndarray
    min_sep: float


@dataclass
class _Fleet:
    """One priority order's plan: per drone its samples, per leg OMPL's outcome, and what failed."""
    order: list[int]
    sampled: dict
    outcomes: list[str]
    approx: list[str]
    conflicts: list[str]
    failed: list[int]
    waited: float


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
    effort_weight: float = option(1.0, gt=0)  # rho in J = tau + rho * integral ||a||^2 dt
    motion_checks_per_leg: int = option(1500, ge=10)  # deterministic budget per leg
    goal_threshold: float = option(0.6, gt=0)  # 6-D Euclidean distance to the goal state
    clearance_m: float = option(0.3, ge=0)  # margin kept from obstacles and workspace faces
    separation_margin_m: float = option(0.3, ge=0)  # added to delta_min for the corridors
    hover_extra_s: float = option(0.5, ge=0)
    range: float = option(100.0, gt=0)  # OMPL's extension length: large, the steering decides
    check_dt_s: float = option(0.05, gt=0)
    goal_bias: float = option(0.05, ge=0, le=1)  # OMPL's RRTstar goal bias (OMPL's default)
    leg_rounds: int = option(2, ge=1)  # a leg without an exact solution gets up to this many budgets (OMPL's tree grows on)
    goal_joins: int = option(25, ge=0)  # a leg without an exact solution tries the tree's nearest vertices to the goal
    replans: int = option(3, ge=0)  # rounds of re-planning a leg around the earlier drones when no wait separates it
    priority_orders: int = option(3, ge=1)  # fleets re-planned with the first failing drone first, at most this many orders
    max_wait_s: float = option(20.0, ge=0)  # the longest hover before a leg to let an earlier drone pass
    wait_step_s: float = option(0.25, gt=0)

    def __post_init__(self):
        check_instance(self, "method")

    def validate(self, scenario: Scenario) -> None:
        """Every option is checked when the method is built; none depends on the scenario."""

    # ---------------------------------------------------------------------------------------
    def plan(self, scenario: Scenario, *, seed: int) -> PlanResult:
        from ompl import util as ou

        ou.setLogLevel(ou.LogLevel.LOG_WARN)  # OMPL informs about every solve otherwise
        ou.RNG.setSeed(int(seed) + 1)  # OMPL rejects 0; once per process (the harness forks one per run)
        t0 = time.perf_counter()
        scn = scenario
        chk = _Checker(scn, self.effort_weight, self.clearance_m, self.check_dt_s)
        order = list(range(1, scn.n_drones + 1))
        tried, best = [], None
        for _ in range(self.priority_orders):
            fleet = self._fleet(scn, chk, order)
            tried.append(order)
            if best is None or len(fleet.failed) < len(best.failed):
                best = fleet
            if not fleet.failed:
                break
            first = fleet.failed[0]  # the first drone that failed goes first next time
            order = [first] + [d for d in order if d != first]
            if order in tried:
                break
        tgrid = np.linspace(0.0, scn.params.T, scn.params.n_steps)
        traj = Trajectory(tgrid, *(np.stack([best.sampled[d][i] for d in range(1, scn.n_drones + 1)])
                                   for i in range(3)))
        elapsed = time.perf_counter() - t0
        status = Status.APPROXIMATE if best.failed else Status.SOLVED
        msg = "; ".join(x for x in (
            ("approximate: " + ", ".join(best.approx)) if best.approx else "",
            ("separation not resolved: " + ", ".join(best.conflicts)) if best.conflicts else "") if x)
        head = f"priority order {'-'.join(map(str, best.order))} ({len(tried)} tried); "
        return PlanResult(status, traj, head + "; ".join(best.outcomes), None, elapsed, None, msg,
                          {"motion_checks": chk.checks, "legs": len(best.outcomes), "wait_s": best.waited,
                           "priority_orders": len(tried)})

    def _fleet(self, scn: Scenario, chk: _Checker, order: list[int]) -> _Fleet:
        """Every drone's legs, the drones in priority ``order``: each leg waits for, or is
        re-planned around, the drones planned before it."""
        prm = scn.params
        tgrid = np.linspace(0.0, prm.T, prm.n_steps)
        need = prm.delta_min + self.separation_margin_m
        done_p: list[np.ndarray] = []
        fleet = _Fleet(order, {}, [], [], [], [], 0.0)
        for d in order:
            segs: list[Segment] = []
            state = np.concatenate([scn.home_of(d).start, np.zeros(3)])
            t = 0.0
            # (goal, earliest start of the dwell, latest arrival, hold after arrival); home: hold to T
            goals = [(tg.region.center, tg.window_s[0], tg.window_s[1] - prm.dwell_s - self.hover_extra_s,
                      prm.dwell_s + self.hover_extra_s) for tg in scn.route(d)]
            goals.append((scn.home_of(d).start, 0.0, scn.home_by(d), None))
            for k, (goal_p, opens, latest, hold) in enumerate(goals):
                goal = np.concatenate([goal_p, np.zeros(3)])
                name = f"d{d} leg {k + 1}"
                leg, outcome = self._ompl_leg(scn, chk, state, goal, name)
                plan = self._schedule(tgrid, state, leg, t, opens, latest, hold, done_p, need)
                forbidden = np.zeros((0, 3))
                for r in range(self.replans):  # waiting is not enough: re-plan around the others
                    if plan.min_sep >= need or not done_p:
                        break
                    forbidden = np.concatenate([forbidden, _conflict_points(plan, tgrid, done_p, need)])
                    leg2, outcome2 = self._leg_with_corridor(scn, chk, state, goal, forbidden, need,
                                                             f"{name} re-planned {r + 1}")
                    plan2 = self._schedule(tgrid, state, leg2, t, opens, latest, hold, done_p, need)
                    if _reaches(outcome2) >= _reaches(outcome) and plan2.min_sep > plan.min_sep:
                        leg, plan = leg2, plan2
                        outcome = f"{outcome2} (re-planned around the other drones, round {r + 1})"
                if plan.wait > 0:
                    outcome += f", waits {plan.wait:g} s"
                    fleet.waited += plan.wait
                fleet.outcomes.append(f"{name}: {outcome}")
                if not _reaches(outcome):
                    fleet.approx.append(name)
                if plan.min_sep < need:
                    fleet.conflicts.append(f"{name} ({plan.min_sep:.2f} m)")
                if (not _reaches(outcome) or plan.min_sep < need) and d not in fleet.failed:
                    fleet.failed.append(d)
                segs.extend(plan.segments)
                t, state = plan.t_end, plan.end_state
            fleet.sampled[d] = _sample(segs, tgrid, state)
            done_p.append(fleet.sampled[d][0])
        return fleet

    # ---------------------------------------------------------------------------------------
    def _schedule(self, tgrid, start, leg, t, opens, latest, hold, done_p, need) -> _Timed:
        """The leg in time: the first wait at its start (hovering) that keeps the separation.

        The drone hovers at ``start`` for the wait, flies the leg, and holds its goal until the
        dwell is done inside the target's window (``opens`` + ``hold`` at the earliest) or, for
        the home leg (``hold`` None), until T. Waits run on a ``wait_step_s`` grid up to
        ``max_wait_s`` and while the arrival is no later than ``latest``; the first one whose
        samples are at least delta_min + separation_margin_m from every earlier drone's at the
        same times is taken, else the one with the largest such distance.
        """
        T = float(tgrid[-1])
        dur = sum(s.tau for s in leg)
        end = np.concatenate(_end(leg[-1])) if leg else start.copy()
        n_wait = int(math.floor(max(0.0, min(self.max_wait_s, latest - t - dur)) / self.wait_step_s + 1e-9))
        best = None
        for i in range(n_wait + 1):
            w = i * self.wait_step_s
            arrive = t + w + dur
            t_end = T if hold is None else max(arrive, opens) + hold
            segs = [Segment(t, w, start[:3].copy(), np.zeros(3), np.zeros(3), np.zeros(3))] if w > 0 else []
            tt = t + w
            for s in leg:
                segs.append(Segment(tt, s.tau, s.p0, s.v0, s.c2, s.c3))
                tt += s.tau
            if t_end > arrive:
                segs.append(Segment(arrive, t_end - arrive, end[:3].copy(), np.zeros(3), np.zeros(3), np.zeros(3)))
            sep = _min_separation(segs, tgrid, t, min(t_end, T), end, done_p)
            timed = _Timed(segs, t, w, min(t_end, T), np.concatenate([end[:3], np.zeros(3)]), sep)
            if sep >= need:
                return timed
            if best is None or sep > best.min_sep:
                best = timed
        return best

    def _leg_with_corridor(self, scn, chk, start, goal, forbidden, need, phase: str = ""):
        """The leg again, with the earlier drones' positions where it conflicted as forbidden
        points (within delta_min + separation_margin_m). They are a heuristic that steers the
        tree away; ``_schedule`` checks the separation at equal times again."""
        chk.corridor = cKDTree(forbidden) if len(forbidden) else None
        chk.corridor_r = need
        try:
            return self._ompl_leg(scn, chk, start, goal, phase)
        finally:
            chk.corridor = None

    def _ompl_leg(self, scn, chk, start, goal, phase: str = ""):
        """One leg by OMPL's RRT*; its best cost is reported (``report_anytime``, phase ``phase``) as it improves."""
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
        planner.setGoalBias(self.goal_bias)
        planner.setProblemDefinition(pdef)
        planner.setup()
        rounds, best = 0, [math.inf]
        watch = anytime_active()

        def done() -> bool:
            if watch:  # RRT*'s best cost so far (infinite until a path reaches the goal region)
                c = planner.bestCost().value()
                if c < best[0]:
                    best[0] = c
                    report_anytime(cost=c, phase=phase)
            return chk.checks >= budget

        while rounds < self.leg_rounds and not pdef.hasExactSolution():
            budget = chk.checks + self.motion_checks_per_leg
            planner.solve(ob.PlannerTerminationCondition(done))
            rounds += 1
        exact = pdef.hasExactSolution()
        if not pdef.hasSolution():
            return [], "No solution"
        path = pdef.getSolutionPath()
        states = [vec(path.getState(i)) for i in range(path.getStateCount())]
        outcome = "Exact solution" if exact else "Approximate solution"
        if rounds > 1:
            outcome += f" after {rounds} budgets"
        if not exact and self.goal_joins > 0:
            joined = self._join_goal(planner, si, chk, goal, vec)
            if joined is not None:
                states, outcome = joined, outcome + ", joined to the goal from its tree"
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


    def _join_goal(self, planner, si, chk, goal, vec):
        """States from the root to the goal through the tree vertex nearest the goal (6-D) whose
        optimal connection to the goal is valid; None if none of the ``goal_joins`` nearest is."""
        from ompl import base as ob

        data = ob.PlannerData(si)
        planner.getPlannerData(data)
        n = data.numVertices()
        if n == 0:
            return None
        V = np.array([vec(data.getVertex(i).getState()) for i in range(n)])
        root = data.getStartIndex(0)
        for i in np.argsort(np.linalg.norm(V - goal, axis=1))[: self.goal_joins]:
            if chk.connect(V[i], goal) is None:
                continue
            chain, j = [int(i)], int(i)
            while j != root:
                parents = data.getIncomingEdges(j)
                if not parents or len(chain) > n:
                    break
                j = int(parents[0])
                chain.append(j)
            if j == root:
                return [V[k] for k in reversed(chain)] + [goal.copy()]
        return None


def _end(seg: Segment):
    p, v, _ = di.sample(seg.p0, seg.v0, seg.c2, seg.c3, np.array([seg.tau]))
    return p[0], v[0]


def _reaches(outcome: str) -> bool:
    """The leg ends on its goal: OMPL's exact solution, or an approximate one joined to the goal."""
    return outcome.startswith("Exact solution") or "joined to the goal" in outcome


def _conflict_points(plan: _Timed, tgrid, done_p, need, pad_s: float = 1.0) -> np.ndarray:
    """The earlier drones' positions within ``pad_s`` of the times at which ``plan`` comes closer than ``need``."""
    m = (tgrid >= plan.t_start - 1e-9) & (tgrid <= plan.t_end + 1e-9)
    idx = np.flatnonzero(m)
    P = _sample(plan.segments, tgrid[m], plan.end_state)[0]
    pad = int(round(pad_s / (tgrid[1] - tgrid[0])))
    out = []
    for q in done_p:
        bad = idx[np.linalg.norm(P - q[m], axis=1) < need]
        if bad.size:
            near = np.unique(np.clip((bad[:, None] + np.arange(-pad, pad + 1)[None, :]).ravel(), 0, len(tgrid) - 1))
            out.append(q[near])
    return np.concatenate(out) if out else np.zeros((0, 3))


def _min_separation(segs, tgrid, t0, t1, last_state, done_p) -> float:
    """The least distance, at equal times in [t0, t1] on the grid, to any earlier drone (inf if none)."""
    if not done_p:
        return math.inf
    m = (tgrid >= t0 - 1e-9) & (tgrid <= t1 + 1e-9)
    P = _sample(segs, tgrid[m], np.concatenate([last_state[:3], np.zeros(3)]))[0]
    return float(min(np.linalg.norm(P - q[m], axis=1).min() for q in done_p))


def _sample(segs: list[Segment], tgrid: np.ndarray, last_state: np.ndarray):
    """(P, V, A) on the grid: each segment where it runs, hovering at the last state afterwards."""
    P = np.repeat(last_state[None, :3], tgrid.size, axis=0)
    V, A = np.zeros_like(P), np.zeros_like(P)
    for s in segs:
        m = (tgrid >= s.t0 - 1e-12) & (tgrid <= s.t0 + s.tau + 1e-12)
        if m.any():
            P[m], V[m], A[m] = di.sample(s.p0, s.v0, s.c2, s.c3, tgrid[m] - s.t0)
    return P, V, A
