"""Event-triggered replanner (Silano et al., Sec. IV-B).

Every ``T_e`` seconds the ground station compares each drone's measured position with the
reference it is tracking; when they are more than ``eta`` apart it replans that drone from its
measured state to the next "topic" waypoint of the original plan (the plan subsampled every
``T_g`` seconds), and the drone rejoins the original plan there. If the next topic waypoint
is closer than ``min_lead_s``, or no feasible path reaches it, the following ones are tried
(up to ``lookahead``, within ``budget_ms`` of wall time). When none can be reached, the drone goes back to tracking the original
plan (which satisfied the mission), and its controller pulls it back.

The replanning problem is the planner's problem reshaped to the window (a CasADi/IPOPT NLP):
knot states every ``knot_dt`` (at most) joined by jerk-optimal primitives, the first knot the
measured state and the last the plan's state at the rejoin time (position, velocity and
acceleration, so the original plan continues smoothly); |v| <= v_max and |a| <= a_max on the
Bernstein hull of every segment (the whole segment, not only samples); every obstacle kept out
of on a grid of period ``sample_dt`` through a log-sum-exp over its faces (scaling ``c``), the
workspace kept in, and delta_min kept from the other drones' current references. The objective
is the integral of jerk^2 plus ``track_weight`` times the squared distance to the original
plan, so the new segment stays close to a path that satisfies the mission. One NLP per window
length is built (CasADi derivatives included) before the flight, so a trigger pays only the
solve. Every solution is then checked exactly (obstacle face distances, workspace, separation
on the Ts grid, bounds from the segment extrema) before the drone is given it.

Beyond the paper (``accept="better"``, the default): a checked segment is given to the drone only
when it is predicted to keep the mission better than the controller alone would. Both futures are
scored by the mission's exact robustness on the Ts grid, every drone at its current reference:
the segment, against the drone pulled back to the plan by its position controller (the
closed-loop error of a PD law with the controller's gains, from the measured deviation and
velocity). Only the sub-formulas the two futures change are compared, the smallest of each;
the segment must win by ``accept_margin_m``. ``accept="always"`` is Sec. IV-B: every checked
segment is flown. Triggers are also held while a push still acts (``hold_force_N``, default 3 N),
so the replanner plans once the controller has stopped fighting it.

Beyond the paper, for link dropouts (``yield_to_silent``): a drone whose link is down hovers where
its reference was, out of the ground station's reach. Every prediction of the replanner takes it
there, and a linked drone whose reference would come within delta_min + margin of it in the next
``yield_horizon_s`` gives way: it stops and holds, until its plan is clear of the silent drone, then
reconnects to the plan like after any trigger.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from typing import Literal

import casadi as ca
import numpy as np
from scipy.linalg import expm

from towerbench.dynamics import Primitive, segment_extrema
from towerbench.dynamics.knots import (
    hull_weights,
    jerk_weights,
    per_segment,
    sample_map,
    to_dm,
)
from towerbench.optim import ipopt
from towerbench.optim.nlp import NLPBuilder
from towerbench.options import check_fields, check_instance, option
from towerbench.scenarios import Scenario
from towerbench.sim.reference import Reference, Segment
from towerbench.stl import Signal

SEGMENT_LADDER = (1, 2, 3, 4, 6, 8, 12, 16, 24)  # chain lengths built (one NLP each)


class ReplannerError(ValueError):
    """A replanner option that cannot be used; the message names the key and the value."""


@dataclass(frozen=True)
class ReplannerConfig:
    enabled: bool = True
    T_e: float = option(0.25, gt=0)  # event-check period (s), a multiple of Ts
    T_g: float = option(2.0, gt=0)  # topic waypoint period (s), a multiple of T_e
    eta: float = option(0.5, gt=0)  # trigger threshold on |p_measured - p_reference| (m)
    min_lead_s: float = option(1.5, ge=0)  # a rejoin at least this long after the trigger
    lookahead: int = option(3, ge=0)  # topic waypoints tried after the first
    knot_dt: float = option(0.5, gt=0)  # longest segment of the replanned chain (s)
    sample_dt: float = option(0.2, gt=0)  # grid of the obstacle and separation constraints (s); the exact check is on Ts
    c: float = option(20.0, gt=0)  # LSE scaling of the keep-out constraints
    margin_m: float = option(0.2, ge=0)  # keep-out and separation margin of the constraints (m)
    track_weight: float = option(1.0, ge=0)  # weight of the squared distance to the original plan
    robustness_weight: float = option(10.0, ge=0)  # weight of the keep-out margin reached (per m and s of window)
    max_iter: int = option(40, ge=1)  # a reconnection needs 10 to 30; more is spent proving infeasibility
    tol: float = option(1e-4, gt=0, lt=1)  # IPOPT's tol (every segment is checked exactly before use, whatever IPOPT says)
    mu_strategy: Literal["adaptive", "monotone"] = "adaptive"  # IPOPT's barrier update: adaptive or monotone
    prebuild: bool = True  # build every window's NLP before the flight
    # where a replanned segment starts: "measured" (position, velocity, acceleration: Sec. IV-B) or
    # "position" (measured position, the reference's velocity and acceleration: the controller keeps
    # damping the velocity a push gave the drone instead of the new reference adopting it)
    start: Literal["measured", "position"] = "measured"
    budget_ms: float = option(500.0, gt=0)  # wall time a trigger may spend on waypoints before going back to the plan
    # beyond the paper: hold triggers while the estimated external force on the drone (mass times
    # measured acceleration minus thrust and gravity, low-passed over 0.1 s; drag and wind count)
    # exceeds this many newtons, so the controller fights a push that is still acting and the
    # replanner plans once it has passed. None: trigger as Sec. IV-B does.
    hold_force_N: float | None = option(3.0, gt=0)
    # beyond the paper: "better" flies a checked segment only when it is predicted to keep the mission's
    # exact robustness better than the controller pulling the drone back to the plan (by accept_margin_m),
    # and, where that return is beyond the vehicle (not predicted), only a segment predicted to meet the
    # mission (robustness > 0); "always" flies every checked segment (Sec. IV-B)
    accept: Literal["always", "better"] = "better"
    accept_margin_m: float = option(0.02, ge=0)
    # beyond the paper (accept="better" only): when the controller's return is predicted to miss a target
    # of this drone whose window is still open (its reach sub-formula <= 0 on the flown past and the
    # predicted future), a detour is tried first: to the target's centre, held there for the dwell plus
    # recover_hold_s, then back to a topic waypoint of the plan; flown when predicted better, as any segment
    recover: bool = True
    recover_hold_s: float = option(0.5, ge=0)
    # beyond the paper: a drone whose link is down hovers where its reference was when the link went, and
    # the ground station cannot reach it. A linked drone whose reference comes within delta_min + margin_m
    # of that point in the next yield_horizon_s stops (a checked segment to rest) and holds there; it
    # goes on (a reconnection to the plan, as after any trigger) once its plan is clear of every silent
    # drone for yield_horizon_s. False: linked drones fly on as if every drone followed the plan
    yield_to_silent: bool = True
    yield_horizon_s: float = option(3.0, gt=0)

    def __post_init__(self):
        check_instance(self, "flight.replanner", ReplannerError)

    @classmethod
    def from_config(cls, spec: dict | None, Ts: float) -> "ReplannerConfig":
        cfg = cls(**check_fields(cls, dict(spec or {}), "flight.replanner", ReplannerError))
        if not _multiple(cfg.T_e, Ts):
            raise ReplannerError(f"flight.replanner.T_e must be a multiple of Ts = {Ts:g} s (got {cfg.T_e!r})")
        if not _multiple(cfg.T_g, cfg.T_e):
            raise ReplannerError(f"flight.replanner.T_g must be a multiple of T_e = {cfg.T_e:g} s (got {cfg.T_g!r})")
        return cfg


def _multiple(x: float, unit: float) -> bool:
    r = x / unit
    return abs(r - round(r)) < 1e-6 and round(r) >= 1


@dataclass
class Trigger:
    """One event: who, when, how far off, what the replanner did and how long it took."""

    drone: int  # 1-based
    t: float  # trigger time (s)
    deviation_m: float  # |p_measured - p_reference| at t
    rejoin_t: float  # time of the topic waypoint rejoined (NaN when no replan was accepted)
    replanned: bool  # a checked segment was handed to the drone
    # "replanned", "back_to_plan" (no feasible reconnection: track the original plan again), "hold" (nothing
    # checked and the return beyond the vehicle: stopped, tried again at the next check), "give_way" (stopped
    # and holding clear of a silent drone), "no_way" (a give-way with no checked stop: flies on)
    action: str
    latency_ms: float  # wall time from the trigger to the decision (solve and exact checks)
    solve_ms: float  # time inside IPOPT (sum over the tried waypoints)
    tried: int  # topic waypoints tried
    solver_status: str
    rejoin_error_m: float = math.nan  # |p_flown - p_plan| when the drone reaches rejoin_t
    rejoined: bool | None = None  # rejoin_error_m <= eta
    # accept="better": the mission's exact robustness predicted with the best checked segment and with the
    # controller's return to the plan (the smallest of the sub-formulas they change; NaN when not scored)
    predicted_segment_m: float = math.nan
    predicted_return_m: float = math.nan
    detour: str = ""  # the target a flown segment detours to (recover), else empty

    def to_json(self) -> dict:
        return asdict(self)


class Replanner:
    def __init__(self, scn: Scenario, ref: Reference, cfg: ReplannerConfig, gains=None,
                 thrust_accel: float | None = None):
        """``gains``: the position controller's (kp, kd) per axis, for the prediction of its return to the
        plan (``accept="better"``); None takes RotorPy's SE3 controller on the F450 the flights use.
        ``thrust_accel``: the vehicle's largest thrust over its mass (m/s^2); a predicted return whose PD
        law asks for more (with gravity) is one the vehicle cannot fly, and is not trusted. None: the F450's."""
        self.scn, self.ref, self.cfg = scn, ref, cfg
        self.plan = ref.plan
        self._nlps: dict[int, dict] = {}
        self.prepare_s = 0.0
        # the drones whose link is down (0-based) and the point each hovers at, as the ground station knows
        # them at the current check (set by the flight): every prediction of another drone's future takes
        # a silent drone there for the longest window, in place of its reference
        self.silent: dict[int, np.ndarray] = {}
        # the margin the replanner aims for: no more than the plan's own exact robustness
        self.r_cap = float(scn.mission.robustness(Signal(ref.plan.p, scn.params.Ts)))
        from towerbench.sim.vehicle import F450

        if gains is None:
            from rotorpy.controllers.quadrotor_control import SE3Control

            ctl = SE3Control(F450)
            gains = (ctl.kp_pos, ctl.kd_pos)
        if thrust_accel is None:
            thrust_accel = 4 * F450["k_eta"] * F450["rotor_speed_max"] ** 2 / F450["mass"]
        self.thrust_accel = float(thrust_accel)
        kp, kd = (np.broadcast_to(np.asarray(g, float), (3,)) for g in gains)
        self._kp, self._kd = kp, kd
        Ts = scn.params.Ts
        # one Ts step of the closed-loop error e'' = -kd e' - kp e, per axis: (3, 2, 2)
        self._return_step = np.stack([expm(np.array([[0.0, 1.0], [-kp[j], -kd[j]]]) * Ts) for j in range(3)])
        self.t_grid = np.linspace(0.0, scn.params.T, scn.params.n_steps)

    # windows -------------------------------------------------------------------------------
    def _steps(self, window: float) -> int:
        return int(round(window / self.cfg.T_e))

    def rejoin_times(self, t: float) -> list[float]:
        """Topic waypoint times tried for a trigger at t: the next ones at least min_lead_s ahead."""
        T, Tg = self.scn.params.T, self.cfg.T_g
        g = math.floor((t + self.cfg.min_lead_s) / Tg + 1e-9) + 1
        return [k * Tg for k in range(g, g + 1 + self.cfg.lookahead) if k * Tg <= T + 1e-9]

    def n_segments(self, window: float) -> int:
        """Segments of the chain for a window: the smallest of SEGMENT_LADDER with h <= knot_dt."""
        need = window / self.cfg.knot_dt - 1e-9
        return next((n for n in SEGMENT_LADDER if n >= need), math.ceil(need))

    def longest(self) -> float:
        """The longest window a trigger plans (s): to the last topic waypoint it may try."""
        return self.cfg.min_lead_s + (1 + self.cfg.lookahead) * self.cfg.T_g

    def prepare(self) -> None:
        """Build the NLP of every chain length a trigger can need (before the flight)."""
        t0 = time.perf_counter()
        for n in sorted({self.n_segments(k * self.cfg.T_e) for k in range(1, self._steps(self.longest()) + 1)}):
            self._nlp(n)
        self.prepare_s = time.perf_counter() - t0

    def _nlp(self, n_seg: int) -> dict:
        """The replanning NLP for a chain of ``n_seg`` equal segments, in normalised time.

        With s = (t - t0) / h on each segment and the knot states scaled to (p, h v, h^2 a), the
        jerk-optimal primitive's samples are fixed linear maps of the knots for any h, so one
        NLP serves every window length: the window enters only through the bounds (v_max h,
        a_max h^2), the cost weights and the parameters.
        """
        if n_seg in self._nlps:
            return self._nlps[n_seg]
        cfg, scn = self.cfg, self.scn
        K = n_seg + 1
        per = max(1, int(round(cfg.knot_dt / cfg.sample_dt)))  # constraint samples per segment
        M = n_seg * per + 1
        s_all = np.linspace(0.0, n_seg, M)
        seg = np.minimum((s_all + 1e-9).astype(int), K - 2)
        Wp = to_dm(sample_map(1.0, s_all - seg, seg, K, "p"))
        nb = 3 * K
        D = scn.n_drones
        # the planner's machinery (towerbench.optim.nlp, towerbench.dynamics.knots), in SX: this small
        # problem is solved many times, and SX evaluates faster than MX there
        nlp = NLPBuilder(sym=ca.SX)
        x = nlp.add_vars("knots", 3 * nb)  # bounds and start come per trigger
        r = nlp.add_vars("margin", 1)  # robustness margin reached on the window (obstacles, m)
        others = nlp.add_params("others", max(D - 1, 0) * M * 3)
        planned = nlp.add_params("planned", M * 3)
        weights = nlp.add_params("weights", 3)  # jerk (1 / h^5), tracking (dt of a sample), robustness (window)
        pos = ca.horzcat(*[ca.mtimes(Wp, x[j * nb:(j + 1) * nb]) for j in range(3)])  # (M, 3)
        # Bernstein hull of dp/ds and d2p/ds2 (bounds v_max h and a_max h^2 come per call)
        Wh, kinds = hull_weights(1.0, 2)
        Hm = to_dm(per_segment(Wh, K))
        kinds = np.tile(kinds, K - 1)
        for j in range(3):
            nlp.add_constraints("hull", ca.mtimes(Hm, x[j * nb:(j + 1) * nb]), -np.inf, np.inf)
        inner = slice(1, M - 1)  # the ends are fixed states: measured and planned
        ws = scn.workspace
        nlp.add_constraints("workspace", ca.vec(ca.repmat(ca.DM(ws.b).T, M - 2, 1) - ca.mtimes(pos[inner, :], ws.A.T)),
                            0.0, np.inf)
        c = cfg.c
        for o in scn.obstacles:
            e = c * (ca.mtimes(pos[inner, :], o.A.T) - ca.repmat(ca.DM(o.b).T, M - 2, 1))  # (M-2, faces)
            nlp.add_constraints("keep_out", ca.log(ca.sum2(ca.exp(e))) / c - r, 0.0, np.inf)
        for k in range(D - 1):
            q = ca.reshape(others[k * M * 3:(k + 1) * M * 3], M, 3)
            nlp.add_constraints("separation", ca.sum2((pos[inner, :] - q[inner, :]) ** 2), 0.0, np.inf)
        Jm = to_dm(per_segment(jerk_weights(1.0), K))  # integral of (d3p/ds3)^2; weights[0] = 1/h^5 scales it
        nlp.add_cost("jerk", weights[0] * sum(ca.sumsqr(ca.mtimes(Jm, x[j * nb:(j + 1) * nb])) for j in range(3)))
        nlp.add_cost("track", weights[1] * ca.sumsqr(pos - ca.reshape(planned, M, 3)))
        nlp.add_cost("robustness", -weights[2] * r)
        # each waypoint gets an equal share of the trigger's budget: a hard case cannot hold the drone up
        share_s = cfg.budget_ms / 1e3 / (1 + cfg.lookahead)
        solver, _ = nlp.solver(ipopt.options(max_iter=cfg.max_iter, tol=cfg.tol, mu_strategy=cfg.mu_strategy,
                                             max_wall_time=share_s))
        out = {"solver": solver, "K": K, "M": M, "s": s_all, "nb": nb,
               "kinds": kinds, "n_ws": (M - 2) * ws.b.size, "n_obs": (M - 2) * len(scn.obstacles),
               "n_sep": (M - 2) * (D - 1)}
        self._nlps[n_seg] = out
        return out

    # one trigger ---------------------------------------------------------------------------
    def replan(self, drone: int, t: float, p: np.ndarray, v: np.ndarray, a: np.ndarray,
               deviation: float, past: np.ndarray | None = None) -> Trigger:
        """Replan drone ``drone`` (0-based) from its measured state at ``t``; lay the segment on the reference.

        ``past``: the flown positions of every drone on the Ts grid up to t, (D, i + 1, 3); the predictions
        of ``accept="better"`` take the flown past from it (without it, the references' past)."""
        t_start = time.perf_counter()
        cfg = self.cfg
        v0, a0 = self._within_bounds(v, a)
        clock = {"solve_ms": 0.0, "tried": 0, "status": "no topic waypoint ahead"}
        judge = self._judge(drone, t, p, v, past) if cfg.accept == "better" else None
        best = (math.nan, math.nan)
        t_budget = time.perf_counter()  # the budget is the candidates'; the prediction comes before them

        def spent() -> bool:
            if 1e3 * (time.perf_counter() - t_budget) >= cfg.budget_ms:
                clock["status"] = f"budget of {cfg.budget_ms:g} ms spent"
                return True
            return False

        def candidates():
            # first the detours to targets the controller's return would miss (they need the prediction)
            if judge is not None and cfg.recover:
                for name, legs in self._detours(drone, t, p, v0, judge.missed):
                    yield name, legs
            for tr in self.rejoin_times(t):
                yield "", [(tr, self.ref.planned(drone, [tr]))]

        for name, legs in candidates():
            if spent():
                break
            clock["tried"] += 1
            segm = self._chain(drone, t, p, v0, a0, legs, clock)
            if segm is None or not self.check(drone, segm):
                continue
            if judge is not None:
                seg_m, ret_m = judge(segm)
                if not best[0] >= seg_m:  # the best segment so far (NaN: the first)
                    best = (seg_m, ret_m)
                if not seg_m > ret_m + cfg.accept_margin_m:
                    clock["status"] = (f"{clock['status']}; the controller's return predicted as good "
                                       f"({ret_m:+.3f} m against {seg_m:+.3f} m)")
                    continue
                if judge.beyond and not seg_m > 0:
                    # the return is not predicted (-inf), not predicted to fail: a segment predicted to fail the
                    # mission is not flown in its place, and the controller pulls the drone back to the plan
                    clock["status"] = (f"{clock['status']}; predicted to fail the mission ({seg_m:+.3f} m), "
                                       "the return beyond the vehicle is not predicted")
                    continue
            self.ref.add(drone, segm)
            return Trigger(drone + 1, t, deviation, legs[-1][0], True, "replanned",
                           1e3 * (time.perf_counter() - t_start), clock["solve_ms"], clock["tried"], clock["status"],
                           predicted_segment_m=best[0], predicted_return_m=best[1], detour=name)
        if judge is not None and judge.beyond and math.isnan(best[0]):
            # nothing checked, and the controller's return asks more thrust than the vehicle has: rather
            # than that chase (which tilts the drone over), it stops and holds, and the next check tries again
            stop = self._stop(drone, t, p, v0, a0, t + cfg.T_e, clock)
            if stop is not None:
                self.ref.add(drone, stop)
                return Trigger(drone + 1, t, deviation, math.nan, False, "hold",
                               1e3 * (time.perf_counter() - t_start), clock["solve_ms"], clock["tried"],
                               f"{clock['status']}; the return is beyond the vehicle: stopped")
        # no checked (or no better) reconnection: the original plan, which satisfied the mission, is the
        # reference again, and the controller pulls the drone back to it
        self.ref.add(drone, Segment.back_to_plan(t))
        return Trigger(drone + 1, t, deviation, math.nan, False, "back_to_plan",
                       1e3 * (time.perf_counter() - t_start), clock["solve_ms"], clock["tried"], clock["status"],
                       predicted_segment_m=best[0], predicted_return_m=best[1])

    def _chain(self, drone: int, t: float, p, v, a, legs, clock: dict, rejoin: bool = True) -> Segment | None:
        """One segment from the state (p, v, a) at t through ``legs``: [(time, goal state {p, v, a} (1, 3) each)],
        the last goal a waypoint of the plan (``rejoin``; else every leg tracks its own straight primitive). A
        goal equal to the one before it (the same position, at rest) is held in place; every other leg is one
        solve of the window's NLP, the last one tracking the plan. None when a solve gives no finite knots."""
        ts, ks = [np.array([t])], [np.stack([p, v, a], axis=1)[:, :, None]]  # (3 axes, 3 comps, 1)
        t0, s0 = t, (p, v, a)
        for k, (t1, goal) in enumerate(legs):
            g = (goal["p"][0], goal["v"][0], goal["a"][0])
            if all(np.array_equal(x, y) for x, y in zip(s0, g)):  # hover: a knot per knot_dt keeps it a chain
                n = max(1, math.ceil((t1 - t0) / self.cfg.knot_dt - 1e-9))
                kt = np.linspace(t0, t1, n + 1)[1:]
                kn = np.repeat(np.stack(g, axis=1)[:, :, None], kt.size, axis=2)
            else:
                leg = self._leg(drone, t0, s0, t1, g, clock, track_plan=rejoin and k == len(legs) - 1)
                if leg is None:
                    return None
                kt, kn = leg.knot_t[1:], leg.knots[:, :, 1:]
            ts.append(kt), ks.append(kn)
            t0, s0 = t1, g
        return Segment(np.concatenate(ts), np.concatenate(ks, axis=2))

    def _leg(self, drone: int, t: float, start, tr: float, goal, clock: dict,
             track_plan: bool = True) -> Segment | None:
        """The window NLP from the state ``start`` (p, v, a) at t to ``goal`` (p, v, a) at tr, tracking the plan
        (``track_plan``: the leg that rejoins it) or else its own straight primitive (a detour's)."""
        prm, cfg = self.scn.params, self.cfg
        p, v0, a0 = start
        W = tr - t
        n_seg = self.n_segments(W)
        nlp = self._nlp(n_seg)
        K, M, nb = nlp["K"], nlp["M"], nlp["nb"]
        h = W / n_seg
        knot_t = t + h * np.arange(K)
        # initial guess: the single fixed-end primitive from the measured state to the waypoint
        prim = Primitive.between(p, v0, a0, W, *goal)
        s0 = prim.sample((knot_t - t)[:, None])  # (K, 3) each
        scale = (1.0, h, h * h)  # normalised knots: p, h v, h^2 a
        x0 = np.concatenate([np.concatenate([s0["p"][:, j], h * s0["v"][:, j], h * h * s0["a"][:, j]])
                             for j in range(3)])
        lbx, ubx = np.full(3 * nb, -np.inf), np.full(3 * nb, np.inf)
        ends = ((p, goal[0]), (v0, goal[1]), (a0, goal[2]))
        for j in range(3):
            for comp, (first, last) in enumerate(ends):
                i0, i1 = j * nb + comp * K, j * nb + comp * K + K - 1
                lbx[i0] = ubx[i0] = x0[i0] = scale[comp] * first[j]
                lbx[i1] = ubx[i1] = x0[i1] = scale[comp] * last[j]
        r_cap = max(cfg.margin_m, self.r_cap)
        x0 = np.append(x0, cfg.margin_m)
        lbx, ubx = np.append(lbx, cfg.margin_m), np.append(ubx, r_cap)
        hull = np.where(nlp["kinds"] == "v", prm.v_max * h, prm.a_max * h * h)
        sep = (prm.delta_min + cfg.margin_m) ** 2
        lbg = np.concatenate([np.tile(-hull, 3), np.zeros(nlp["n_ws"] + nlp["n_obs"]), np.full(nlp["n_sep"], sep)])
        ubg = np.concatenate([np.tile(hull, 3), np.full(nlp["n_ws"] + nlp["n_obs"] + nlp["n_sep"], np.inf)])
        times = t + h * nlp["s"]
        others = [self._other(k, times) for k in range(self.scn.n_drones) if k != drone]
        dt_s = W / (M - 1)
        track = self.ref.planned(drone, times)["p"] if track_plan else prim.sample((times - t)[:, None])["p"]
        par = np.concatenate([*(o.T.reshape(-1) for o in others), track.T.reshape(-1),
                              [h**-5, cfg.track_weight * dt_s, cfg.robustness_weight * W]])
        t1 = time.perf_counter()
        sol = nlp["solver"](x0=x0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg, p=par)
        clock["solve_ms"] += 1e3 * (time.perf_counter() - t1)
        clock["status"] = str(nlp["solver"].stats().get("return_status", "unknown"))
        xs = np.asarray(sol["x"]).ravel()[:-1]
        if not np.all(np.isfinite(xs)):
            return None
        knots = xs.reshape(3, 3, K) / np.array(scale)[None, :, None]  # (axis, comp, knot), back to p, v, a
        return Segment(knot_t, knots)

    def _detours(self, drone: int, t: float, p, v, missed: set):
        """(target name, legs) for each target of ``drone`` in ``missed`` whose window is still open: to the
        target's centre at rest, held for the dwell plus ``recover_hold_s``, back to each of the plan's
        topic waypoints that ``rejoin_times`` gives from there; arriving as early as the speed limit
        allows, or half as fast again."""
        prm, cfg = self.scn.params, self.cfg
        longest = self.longest()  # the windows the prepared NLPs cover
        rest = np.zeros((1, 3))
        for tg in self.scn.route(drone + 1):
            name = f"reach_{tg.region.name}"
            lo, hi = tg.window_s
            if name not in missed:
                continue
            centre = np.asarray(tg.region.center, float)
            dist = float(np.linalg.norm(centre - p))
            fast = max(cfg.min_lead_s, 2.0 * dist / prm.v_max + np.linalg.norm(v) / prm.a_max)
            for w in (fast, 1.5 * fast):
                arrive = max(lo, cfg.T_e * math.ceil((t + w) / cfg.T_e - 1e-9))
                leave = arrive + prm.dwell_s + cfg.recover_hold_s
                if arrive - t > longest or arrive + prm.dwell_s > hi + 1e-9:
                    continue
                at = {"p": centre[None, :], "v": rest, "a": rest}
                for tr in self.rejoin_times(leave):
                    yield name, [(arrive, at), (leave, at), (tr, self.ref.planned(drone, [tr]))]

    def _judge(self, drone: int, t: float, p: np.ndarray, v: np.ndarray, past: np.ndarray | None = None) -> "_Judge":
        """The predictions of a trigger of ``drone`` at ``t`` (``_Judge``): the flown past (``past``, every
        drone's positions on the Ts grid up to t; the references' where not given), then every other
        drone at its current reference, and ``drone`` either on a segment (then the plan) or returning to
        the plan as its PD position loop would from the measured deviation and velocity."""
        grid = self.t_grid
        base = np.stack([self.ref.at(k, grid)["p"] for k in range(self.scn.n_drones)])
        if past is not None:
            base[:, : past.shape[1]] = past
        after = grid >= t - 1e-9
        for k, h in self.silent.items():  # a silent drone hovers, for the windows planned now
            if k != drone:
                base[k, after & (grid <= t + self.longest() + 1e-9)] = h
        plan = self.ref.planned(drone, grid[after])
        now = self.ref.planned(drone, [t])
        err = np.stack([p - now["p"][0], v - now["v"][0]], axis=1)  # (3 axes, e and e')
        e, de = np.empty((int(after.sum()), 3)), np.empty((int(after.sum()), 3))
        for k in range(e.shape[0]):
            e[k], de[k] = err[:, 0], err[:, 1]
            err = np.einsum("jab,jb->ja", self._return_step, err)
        ret = base.copy()
        ret[drone, after] = plan["p"] + e
        # the thrust the PD law asks for on the way back (its acceleration plus gravity): past the vehicle's
        # largest, the linear prediction does not hold (the drone saturates, tilts over, may flip)
        need = plan["a"] - self._kp * e - self._kd * de + np.array([0.0, 0.0, 9.81])
        beyond = float(np.linalg.norm(need, axis=1).max(initial=0.0)) > self.thrust_accel
        return _Judge(self.scn, grid, drone, base, after, plan["p"], ret, beyond)

    def _other(self, k: int, times: np.ndarray) -> np.ndarray:
        """Drone k's positions at ``times`` (inside one window) as the ground station predicts them: its reference,
        or, while its link is down, the point it hovers at."""
        if k in self.silent:
            return np.repeat(self.silent[k][None, :], np.size(times), axis=0)
        return self.ref.at(k, times)["p"]

    # silent drones ---------------------------------------------------------------------------
    def conflict(self, drone: int, t: float, planned: bool = False) -> bool:
        """Whether drone ``drone``'s reference (``planned``: its original plan) comes within delta_min + margin_m
        of a silent drone's hover point in the next ``yield_horizon_s``, on the Ts grid."""
        others = [h for k, h in self.silent.items() if k != drone]
        if not others:
            return False
        prm = self.scn.params
        times = np.arange(t, min(t + self.cfg.yield_horizon_s, prm.T) + 1e-9, prm.Ts)
        q = (self.ref.planned if planned else self.ref.at)(drone, times)["p"]
        lim = prm.delta_min + self.cfg.margin_m
        return any(float(np.linalg.norm(q - h, axis=1).min()) < lim for h in others)

    def give_way(self, drone: int, t: float, p: np.ndarray, v: np.ndarray, a: np.ndarray,
                 deviation: float) -> Trigger:
        """Drone ``drone`` (0-based) gives way to a silent drone: from its measured state at t to rest, along its
        heading (as far as a constant deceleration takes it), then held there to the end of the longest window.
        Laid on its reference when the exact checks pass (the silent drones at their hover points); not judged
        against the controller's return, which is the flight into the silent drone."""
        t_start = time.perf_counter()
        v0, a0 = self._within_bounds(v, a)
        clock = {"solve_ms": 0.0, "tried": 1, "status": ""}
        segm = self._stop(drone, t, p, v0, a0, t + self.longest(), clock)
        ok = segm is not None
        if ok:
            self.ref.add(drone, segm)
        else:
            clock["status"] = f"{clock['status'] or 'no time left'}; no checked stop: flies on"
        return Trigger(drone + 1, t, deviation, math.nan, False, "give_way" if ok else "no_way",
                       1e3 * (time.perf_counter() - t_start), clock["solve_ms"], clock["tried"], clock["status"])

    def _within_bounds(self, v: np.ndarray, a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """A measured velocity and acceleration clipped inside the bounds: the measured state may be outside them
        (the drone was pushed); a segment starts from it clipped, and the controller absorbs the difference."""
        prm = self.scn.params
        return (np.clip(v, -0.999 * prm.v_max, 0.999 * prm.v_max), np.clip(a, -0.999 * prm.a_max, 0.999 * prm.a_max))

    def _stop(self, drone: int, t: float, p, v, a, until: float, clock: dict) -> Segment | None:
        """From the state (p, v, a) at t to rest, along its heading as far as a constant deceleration takes it
        (at least min_lead_s, on the T_e grid), held there to ``until`` (at most the mission's end; at least the
        stop's end). None when it fails the exact checks or no time is left."""
        prm, cfg = self.scn.params, self.cfg
        w = cfg.T_e * math.ceil(max(cfg.min_lead_s, 2.0 * float(np.linalg.norm(v)) / prm.a_max) / cfg.T_e - 1e-9)
        if t + w > prm.T - 1e-9:
            return None
        rest = np.zeros((1, 3))
        at = {"p": (p + 0.5 * w * v)[None, :], "v": rest, "a": rest}
        legs = [(t + w, at)] + ([(min(prm.T, until), at)] if until > t + w + 1e-9 else [])
        segm = self._chain(drone, t, p, v, a, legs, clock, rejoin=False)
        return segm if segm is not None and self.check(drone, segm) else None

    def check(self, drone: int, seg: Segment) -> bool:
        """Exact checks of a replanned segment: bounds (extrema), obstacles, workspace, separation (Ts grid)."""
        prm = self.scn.params
        kn = seg.knots
        prim = Primitive.between(kn[:, 0, :-1], kn[:, 1, :-1], kn[:, 2, :-1], np.diff(seg.knot_t)[None, :],
                                 kn[:, 0, 1:], kn[:, 1, 1:], kn[:, 2, 1:])
        ext = segment_extrema(prim)
        if ext["v"].max() > prm.v_max + 1e-6 or ext["a"].max() > prm.a_max + 1e-6:
            return False
        n = max(2, int(round((seg.t1 - seg.t0) / prm.Ts)) + 1)
        times = np.linspace(seg.t0, seg.t1, n)
        P = seg.sample(times)["p"]
        if np.any(self.scn.workspace.signed_distance_faces(P) < 0):
            return False
        for o in self.scn.obstacles:
            if np.any(np.max(P @ o.A.T - o.b[None, :], axis=1) <= 0):
                return False
        for k in range(self.scn.n_drones):
            if k != drone and np.any(np.linalg.norm(P - self._other(k, times), axis=1) < prm.delta_min):
                return False
        return True


class _Judge:
    """A trigger's two futures scored by the mission's exact robustness on the Ts grid.

    Called with a segment: (its score, the controller's return's score), each the least exact
    robustness among the named sub-formulas (and the mission) whose values the two futures do not
    share. A return the vehicle cannot fly (``beyond``) scores -inf, and the segment the whole
    mission's robustness. ``missed``: the drone's reach sub-formulas that the return is predicted to
    leave <= 0 (for a return beyond the vehicle, those still <= 0 if the drone stayed where it is).
    """

    def __init__(self, scn: Scenario, grid: np.ndarray, drone: int, base: np.ndarray, after: np.ndarray,
                 plan_p: np.ndarray, ret: np.ndarray, beyond: bool = False):
        self.scn, self.grid, self.drone, self.base, self.after, self.plan_p = scn, grid, drone, base, after, plan_p
        self.beyond = beyond  # the return asks for more thrust than the vehicle has: it scores -inf
        mine = {f"reach_{tg.region.name}" for tg in scn.route(drone + 1)}
        if beyond:  # no prediction of the return to go by: every target the flown past has not reached yet
            hover = base.copy()
            hover[drone, after] = ret[drone, after][0]  # the drone staying where it is now
            ret = hover
        self.r_ret = scn.mission.named_robustness(Signal(ret, scn.params.Ts))  # unscored when beyond
        self.missed = {n for n in mine if n in self.r_ret and self.r_ret[n] <= 0}

    def __call__(self, seg: Segment) -> tuple[float, float]:
        grid, after, r_ret = self.grid, self.after, self.r_ret
        fly = self.base.copy()
        on = after & (grid <= seg.t1)
        fly[self.drone, after] = self.plan_p
        fly[self.drone, on] = seg.sample(grid[on])["p"]
        if self.beyond:
            return float(self.scn.mission.robustness(Signal(fly, self.scn.params.Ts))), -math.inf
        r_seg = self.scn.mission.named_robustness(Signal(fly, self.scn.params.Ts))
        moved = [n for n in r_seg if abs(r_seg[n] - r_ret[n]) > 1e-9]
        if not moved:
            return r_ret["mission"], r_ret["mission"]
        return min(r_seg[n] for n in moved), min(r_ret[n] for n in moved)
