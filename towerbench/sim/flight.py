"""Fly a plan: RotorPy's rigid-body quadrotor and SE(3) controller tracking each drone's reference.

Every drone is a ``rotorpy.vehicles.multirotor.Multirotor`` (rigid body, motor lag, frame
drag, rotor drag and translational lift) with the F450 parameters of ``towerbench.sim.vehicle``,
its derivative computed in scalar arithmetic (``towerbench.sim.rigid_body``; RotorPy's integrator),
commanded at ``rate_hz`` by RotorPy's geometric tracking controller ``SE3Control`` (Lee, Leok
and McClamroch, CDC 2010; its ``update`` in scalar arithmetic, ``towerbench.sim.se3_control``) from
position, velocity and acceleration of the reference (yaw 0).
The drones start hovering at their plan's first position. Wind enters through RotorPy's
airspeed (state ``wind``); pushes are world-frame forces added to the rigid body's dynamics.
The flown states are kept on the scenario's Ts grid, so the harness judges the flown path with
the same checks as the plan.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from towerbench.contract import Trajectory
from towerbench.options import check_fields, option
from towerbench.scenarios import Scenario
from towerbench.sim.disturbance import DisturbanceError, Disturbances
from towerbench.sim.reference import Reference, Segment, flat_output
from towerbench.sim.replanner import Replanner, ReplannerConfig, ReplannerError, Trigger
from towerbench.sim.rigid_body import pushed_multirotor
from towerbench.sim.se3_control import scalar_se3_control
from towerbench.sim.vehicle import F450, hover_rotor_speed


class FlightError(ValueError):
    """A flight option that cannot be used; the message names the key and the value."""


MAX_RATE_HZ = 2000.0  # the controller's rate; above this a flight takes hours and the tracking does not change


@dataclass(frozen=True)
class FlightConfig:
    name: str = "none"
    enabled: bool = False
    rate_hz: float = option(100.0, ge=100, le=MAX_RATE_HZ)
    disturbances: Disturbances = field(default_factory=Disturbances)
    replanner: ReplannerConfig = field(default_factory=lambda: ReplannerConfig(enabled=False))

    @classmethod
    def from_config(cls, spec: dict | None, scn: Scenario, seed: int) -> "FlightConfig":
        """Validate ``flight.*`` against the scenario (rates, times, drone numbers)."""
        spec = check_fields(cls, dict(spec or {}), "flight", FlightError)
        enabled, rate = spec.get("enabled", False), spec.get("rate_hz", 100.0)
        if not enabled:  # an unflown run: nothing below constrains it
            return cls(str(spec.get("name", "none")), False, float(rate), Disturbances(), ReplannerConfig(enabled=False))
        Ts = scn.params.Ts
        per = Ts * rate
        if abs(per - round(per)) > 1e-6:
            raise FlightError(f"flight.rate_hz must make Ts = {Ts:g} s a whole number of control steps (got {rate!r})")
        try:
            dist = Disturbances.from_config(spec.get("disturbances"), n_drones=scn.n_drones, T=scn.params.T, seed=seed)
            rp = ReplannerConfig.from_config(spec.get("replanner") or {"enabled": False}, Ts)
        except (DisturbanceError, ReplannerError) as e:
            raise FlightError(str(e)) from None
        return cls(str(spec.get("name", "flight")), enabled, float(rate), dist, rp)


@dataclass
class FlightResult:
    flown: Trajectory  # measured states on the Ts grid
    reference: Trajectory  # the reference actually tracked (plan with replanned segments) on the Ts grid
    triggers: list[Trigger]
    n_held: int  # checks past eta at which a trigger was held (an external force still acting)
    rotor_energy_J: np.ndarray  # shaft energy per drone, integral of sum k_m omega^3 (J)
    max_tilt_deg: float
    max_rotor_speed_frac: float  # largest commanded rotor speed / limit
    wall_s: float
    prepare_s: float  # building the replanner's NLPs before the flight
    replanner_enabled: bool
    reference_ref: Reference = field(repr=False)


def fly(scn: Scenario, plan: Trajectory, cfg: FlightConfig) -> FlightResult:
    """Simulate every drone tracking ``plan`` under ``cfg``'s disturbances, with the replanner if enabled."""
    wall0 = time.perf_counter()
    fleet = _Fleet(scn, plan, cfg)
    dt, stride, n = fleet.dt, fleet.stride, fleet.n
    said = _said_progress(cfg, 0.0, n * dt, 0, None)
    for k in range(n + 1):
        t = k * dt
        now = fleet.tracked(t, k)  # the reference each drone tracks at t
        if k % stride == 0:
            fleet.record(k // stride, t, now)
            said = _said_progress(cfg, t, n * dt, len(fleet.triggers), said)
        if k == n:
            break
        if fleet.replanner is not None and k > 0 and k % fleet.check_every == 0:
            fleet.check(t, now)
        fleet.step(t, now)
    return fleet.result(time.perf_counter() - wall0)


def _said_progress(cfg: FlightConfig, t: float, T: float, n_triggers: int, said: float | None) -> float:
    """The flight's sign of life for the harness's heartbeat (``report_progress``), at most once a wall second:
    the wall time it was last said."""
    wall = time.perf_counter()
    if said is not None and wall - said < 1.0:
        return said
    from towerbench.contract import report_progress

    report_progress(f"flight {cfg.name}: {t:.0f} of {T:.0f} s flown, {n_triggers} trigger(s)")
    return wall


class _Fleet:
    """The drones of one flight: their simulated vehicles, controllers and states, and what is measured of them."""

    def __init__(self, scn: Scenario, plan: Trajectory, cfg: FlightConfig):
        prm = scn.params
        self.prm, self.cfg = prm, cfg
        self.dt = dt = 1.0 / cfg.rate_hz
        self.stride = int(round(prm.Ts / dt))
        self.n_grid = n_grid = prm.n_steps
        self.n = (n_grid - 1) * self.stride
        self.D = D = plan.n_drones
        self.ref = Reference(plan)
        # the plan at every control step, sampled once per drone (vectorised; the per-step call costs about a tenth
        # of a flight's time): tracked() lays any replanned segment over it
        steps = np.arange(self.n + 1) * dt  # k * dt, as fly() takes t
        self.plan_at = [self.ref.planned(d, steps) for d in range(plan.n_drones)]
        self.controllers = [scalar_se3_control()(F450) for _ in range(D)]
        self.replanner, self.prepare_s, self.check_every = None, 0.0, 0
        if cfg.replanner.enabled:
            ctl = self.controllers[0]  # its gains predict the drone's return to the plan (accept="better")
            self.replanner = Replanner(scn, self.ref, cfg.replanner, gains=(ctl.kp_pos, ctl.kd_pos))
            if cfg.replanner.prebuild:
                self.replanner.prepare()
                self.prepare_s = self.replanner.prepare_s
            self.check_every = int(round(cfg.replanner.T_e / dt))
        w_hover = hover_rotor_speed(F450)
        self.vehicles, self.states = [], []
        for d in range(D):
            st = {"x": plan.p[d, 0].copy(), "v": plan.v[d, 0].copy(), "q": np.array([0.0, 0.0, 0.0, 1.0]),
                  "w": np.zeros(3), "wind": np.zeros(3), "rotor_speeds": np.full(4, w_hover)}
            self.vehicles.append(pushed_multirotor()(F450, initial_state=st, control_abstraction="cmd_motor_speeds",
                                                      aero=True))
            self.states.append({k: np.array(v, float) for k, v in st.items()})
        self.P, self.V, self.R, self.A = (np.empty((D, n_grid, 3)) for _ in range(4))
        self.v_prev = [s["v"].copy() for s in self.states]
        self.a_meas = [np.zeros(3) for _ in range(D)]
        self.energy = np.zeros(D)
        self.tilt = 0.0
        self.w_frac = 0.0
        self.triggers: list[Trigger] = []
        self.pending: list[Trigger] = []  # replans whose rejoin time has not come yet
        self.f_ext = [np.zeros(3) for _ in range(D)]  # low-passed external force estimate (N)
        self.held = 0
        self.hold_at: dict[int, dict] = {}  # drones in a link dropout: the reference they hover at
        # drones the replanner stopped: "give_way" (holding clear of a silent drone, on again once their plan
        # is clear) or "hold" (their return to the plan was beyond the vehicle: tried again at the next check)
        self.stopped: dict[int, str] = {}

    def tracked(self, t: float, k: int) -> list:
        """The reference each drone tracks at t: its own, or, in a link dropout, the position it held when
        the link went, at rest (the autopilot hovers there)."""
        now = []
        for d in range(self.D):
            drop = self.cfg.disturbances.dropout(d + 1, t)
            if drop is None:
                self.hold_at.pop(d, None)
                now.append(self.ref.at(d, t, planned={c: v[k:k + 1] for c, v in self.plan_at[d].items()}))
                continue
            if d not in self.hold_at:
                p = self.ref.at(d, drop.t)["p"]
                self.hold_at[d] = {"p": p, "v": np.zeros_like(p), "a": np.zeros_like(p), "j": np.zeros_like(p)}
            now.append(self.hold_at[d])
        return now

    def record(self, i: int, t: float, now: list) -> None:
        """Sample i of the Ts grid: the measured states, the reference, and the rejoins that are due."""
        for d in range(self.D):
            self.P[d, i], self.V[d, i], self.A[d, i] = self.states[d]["x"], self.states[d]["v"], self.a_meas[d]
            self.R[d, i] = now[d]["p"][0]
        for tr in [tr for tr in self.pending if tr.rejoin_t <= t + 1e-9]:
            err = float(np.linalg.norm(self.states[tr.drone - 1]["x"] - self.ref.planned(tr.drone - 1, [t])["p"][0]))
            tr.rejoin_error_m = err
            tr.rejoined = bool(err <= self.cfg.replanner.eta)
            self.pending.remove(tr)

    def check(self, t: float, now: list) -> None:
        """The ground station's check every T_e: a drone off its reference by more than eta is replanned."""
        rc = self.cfg.replanner
        self.replanner.silent = {k: h["p"][0] for k, h in self.hold_at.items()} if rc.yield_to_silent else {}
        for d in range(self.D):
            if d in self.hold_at:  # no link: the ground station cannot reach the drone
                continue
            why = self.stopped.get(d)
            if why is not None and (why == "hold" or self.ref.active(d, t) is None
                                    or not self.replanner.conflict(d, t, planned=True)):
                del self.stopped[d]  # on again, from where it is: the deviation from the plan triggers a replan
                self.ref.add(d, Segment.back_to_plan(t))
                now[d] = self.ref.at(d, t)
            if d not in self.stopped and self.replanner.conflict(d, t):
                s = self.states[d]
                tr = self.replanner.give_way(d, t, s["x"], s["v"], self.a_meas[d],
                                             float(np.linalg.norm(s["x"] - now[d]["p"][0])))
                self.triggers.append(tr)
                if tr.action == "give_way":
                    self.stopped[d] = "give_way"
                    self.pending = [p for p in self.pending if p.drone != tr.drone]  # superseded
                    now[d] = self.ref.at(d, t)
                    continue
            dev = float(np.linalg.norm(self.states[d]["x"] - now[d]["p"][0]))
            hold = rc.hold_force_N
            if dev > rc.eta and hold is not None and np.linalg.norm(self.f_ext[d]) > hold:
                self.held += 1  # a push is still acting: the controller fights it, the replanner waits
            elif dev > rc.eta:
                if rc.start == "measured":  # Sec. IV-B: the measured state
                    v0, a0 = self.states[d]["v"], self.a_meas[d]
                else:  # the measured position with the reference's velocity and acceleration
                    v0, a0 = now[d]["v"][0], now[d]["a"][0]
                i = int(round(t / self.prm.Ts))  # the Ts grid's samples recorded so far: 0..i
                tr = self.replanner.replan(d, t, self.states[d]["x"], v0, a0, dev, past=self.P[:, : i + 1])
                self.triggers.append(tr)
                self.stopped.pop(d, None)  # a reconnection (or the plan) replaces a hold
                if tr.action == "hold":
                    self.stopped[d] = "hold"
                now[d] = self.ref.at(d, t)  # the new segment (or the plan again) from t on
                if tr.replanned:
                    self.pending = [p for p in self.pending if p.drone != tr.drone]  # superseded
                    self.pending.append(tr)

    def step(self, t: float, now: list) -> None:
        """Every drone one step of dt: disturbances, controller, vehicle, and the measurements."""
        cfg, dt = self.cfg, self.dt
        k_m, w_max, k_eta, mass = F450["k_m"], F450["rotor_speed_max"], F450["k_eta"], F450["mass"]
        for d in range(self.D):
            s = self.states[d]
            s["wind"] = cfg.disturbances.wind(d + 1, t)
            self.vehicles[d].f_ext = cfg.disturbances.force(d + 1, t)
            u = self.controllers[d].update(t, s, flat_output(now[d]))
            s = self.vehicles[d].step(s, u, dt)
            self.states[d] = s
            self.a_meas[d] = (s["v"] - self.v_prev[d]) / dt
            self.v_prev[d] = s["v"].copy()
            w = s["rotor_speeds"]
            qx, qy, qz, qw = s["q"]
            b3 = np.array([2 * (qx * qz + qw * qy), 2 * (qy * qz - qw * qx), 1 - 2 * (qx * qx + qy * qy)])
            f_hat = mass * (self.a_meas[d] + np.array([0.0, 0.0, 9.81])) - k_eta * float(np.sum(w**2)) * b3
            self.f_ext[d] += (dt / 0.1) * (f_hat - self.f_ext[d])
            self.energy[d] += float(np.sum(k_m * np.abs(w) ** 3)) * dt
            self.w_frac = max(self.w_frac, float(np.max(np.clip(u["cmd_motor_speeds"], 0, None))) / w_max)
            self.tilt = max(self.tilt, math.degrees(math.acos(max(-1.0, min(1.0, b3[2])))))

    def result(self, wall_s: float) -> FlightResult:
        for tr in self.pending:  # a rejoin time past the end of the flight
            tr.rejoined = None
        D, ref = self.D, self.ref
        t_grid = np.linspace(0.0, self.prm.T, self.n_grid)
        ref_traj = Trajectory(t_grid, self.R, *(np.stack([ref.at(d, t_grid)[key] for d in range(D)])
                                                for key in ("v", "a")))
        return FlightResult(Trajectory(t_grid, self.P, self.V, self.A), ref_traj, self.triggers, self.held,
                            self.energy, self.tilt, self.w_frac, wall_s, self.prepare_s, self.cfg.replanner.enabled,
                            ref)


# flight metrics that are not harness checks of the flown path; each is NaN when a run is not flown
FLIGHT_KEYS = ("track_rms_m", "track_max_m", "track_ref_rms_m", "flown_success", "flown_rotor_energy_J",
               "flown_max_tilt_deg", "flown_max_rotor_speed_frac", "n_triggers", "n_replanned", "n_rejoined", "n_held",
               "replan_latency_max_ms", "replan_latency_median_ms", "replan_prepare_s", "flight_wall_s")


def nan_flight_metrics(scn: Scenario) -> dict:
    """The metrics of a run that was not flown (no plan to fly, or the flight failed): NaN / None."""
    from towerbench.metrics.checks import nan_metrics

    m = {k: math.nan for k in FLIGHT_KEYS}
    m.update({f"track_rms_m_d{d + 1}": math.nan for d in range(scn.n_drones)})
    m.update({f"flown_{k}": (None if isinstance(v, bool) or v is None else v) for k, v in nan_metrics(scn).items()})
    m["flown_success"] = False
    return m


def flight_metrics(scn: Scenario, plan: Trajectory, res: FlightResult) -> dict:
    """Tracking error against the original plan and the harness checks of the flown path (``flown_*``)."""
    from towerbench.metrics.checks import evaluate_trajectory

    err = np.linalg.norm(res.flown.p - plan.p, axis=2)  # (D, n)
    ref_err = np.linalg.norm(res.flown.p - res.reference.p, axis=2)
    flown = evaluate_trajectory(scn, res.flown)
    lat = [tr.latency_ms for tr in res.triggers]
    m: dict = {
        "track_rms_m": float(np.sqrt(np.mean(err**2))),
        "track_max_m": float(err.max()),
        "track_ref_rms_m": float(np.sqrt(np.mean(ref_err**2))),
        "flown_success": bool(flown["stl_satisfied"] and flown["collision_free"] and flown["in_workspace"]
                              and flown["separated"]),
        "flown_rotor_energy_J": float(res.rotor_energy_J.sum()),
        "flown_max_tilt_deg": res.max_tilt_deg,
        "flown_max_rotor_speed_frac": res.max_rotor_speed_frac,
        "n_triggers": len(res.triggers),
        "n_replanned": sum(tr.replanned for tr in res.triggers),
        "n_rejoined": sum(bool(tr.rejoined) for tr in res.triggers),
        "n_held": res.n_held,
        "replan_latency_max_ms": float(max(lat)) if lat else math.nan,
        "replan_latency_median_ms": float(np.median(lat)) if lat else math.nan,
        "replan_prepare_s": res.prepare_s if res.replanner_enabled else math.nan,
        "flight_wall_s": res.wall_s,
    }
    assert set(m) == set(FLIGHT_KEYS), "flight_metrics and FLIGHT_KEYS disagree"
    m.update({f"track_rms_m_d{d + 1}": float(np.sqrt(np.mean(err[d] ** 2))) for d in range(plan.n_drones)})
    m.update({f"flown_{k}": v for k, v in flown.items() if k != "success"})
    return m
