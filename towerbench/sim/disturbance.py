"""Disturbances of a flight: wind gusts (through RotorPy's aerodynamics) and pushes (external forces).

A gust is the "1 - cosine" discrete gust of MIL-F-8785C (sec. 3.7.3): the wind velocity rises
smoothly from zero to ``velocity`` at mid-gust and back to zero over ``duration`` seconds. It
acts through the airspeed, so its effect on each drone follows RotorPy's drag model. A push is
a constant world-frame force (N) on one drone for ``duration`` seconds: a bump, a tether snag,
a bird. A dropout is a lost link to the ground station for ``duration`` seconds: the drone's
autopilot holds the reference position it had when the link went (hovering there), and no new
reference reaches it, so the replanner cannot act on it either; when the link is back the drone
tracks its reference again, which has moved on meanwhile. Random disturbances are drawn from the
run's seed, so a flight is reproducible.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from towerbench.options import Range, check_value


class DisturbanceError(ValueError):
    """A disturbance spec that cannot be used; the message names the key and the value."""


def _vec3(key: str, v) -> np.ndarray:
    try:
        a = np.asarray(v, float)
    except (TypeError, ValueError):
        raise DisturbanceError(f"{key} must be a 3-vector of numbers (got {v!r})") from None
    if a.shape != (3,) or not np.all(np.isfinite(a)):
        raise DisturbanceError(f"{key} must be a finite 3-vector (got {v!r})")
    return a


def _num(key: str, v, lo: float = 0.0, strict: bool = False) -> float:
    return check_value(key, float, v, Range(lo, lo_open=strict), DisturbanceError)


@dataclass(frozen=True)
class Gust:
    t: float  # start (s)
    duration: float  # s
    velocity: np.ndarray  # peak wind velocity (m/s), world frame
    drones: tuple[int, ...] | None = None  # 1-based; None: every drone

    def wind(self, drone: int, t: float) -> np.ndarray:
        if (self.drones is not None and drone not in self.drones) or not (self.t <= t <= self.t + self.duration):
            return np.zeros(3)
        return self.velocity * 0.5 * (1.0 - math.cos(2.0 * math.pi * (t - self.t) / self.duration))


@dataclass(frozen=True)
class Push:
    t: float  # start (s)
    duration: float  # s
    force: np.ndarray  # N, world frame
    drone: int  # 1-based

    def force_on(self, drone: int, t: float) -> np.ndarray:
        if drone != self.drone or not (self.t <= t < self.t + self.duration):
            return np.zeros(3)
        return self.force


@dataclass(frozen=True)
class Dropout:
    t: float  # start (s)
    duration: float  # s
    drone: int  # 1-based

    def active(self, drone: int, t: float) -> bool:
        return drone == self.drone and self.t <= t < self.t + self.duration


@dataclass(frozen=True)
class Disturbances:
    steady_wind: np.ndarray = field(default_factory=lambda: np.zeros(3))
    gusts: tuple[Gust, ...] = ()
    pushes: tuple[Push, ...] = ()
    dropouts: tuple[Dropout, ...] = ()

    def dropout(self, drone: int, t: float) -> Dropout | None:
        """The link dropout drone ``drone`` (1-based) is in at t, or None."""
        return next((d for d in self.dropouts if d.active(drone, t)), None)

    def wind(self, drone: int, t: float) -> np.ndarray:
        w = self.steady_wind.copy()
        for g in self.gusts:
            w += g.wind(drone, t)
        return w

    def force(self, drone: int, t: float) -> np.ndarray:
        f = np.zeros(3)
        for p in self.pushes:
            f += p.force_on(drone, t)
        return f

    def to_json(self) -> dict:
        return {"steady_wind": self.steady_wind.tolist(),
                "gusts": [{"t": g.t, "duration": g.duration, "velocity": g.velocity.tolist(),
                           "drones": list(g.drones) if g.drones is not None else None} for g in self.gusts],
                "pushes": [{"t": p.t, "duration": p.duration, "force": p.force.tolist(), "drone": p.drone}
                           for p in self.pushes],
                "dropouts": [{"t": d.t, "duration": d.duration, "drone": d.drone} for d in self.dropouts]}

    @classmethod
    def from_config(cls, spec: dict | None, *, n_drones: int, T: float, seed: int) -> "Disturbances":
        """``flight.disturbances``: steady_wind, gusts, pushes, dropouts (explicit lists) and random (seeded)."""
        spec = dict(spec or {})
        known = {"steady_wind", "gusts", "pushes", "dropouts", "random"}
        for k in spec:
            if k not in known:
                raise DisturbanceError(f"flight.disturbances.{k} is not an option (options: {', '.join(sorted(known))})")
        wind = _vec3("flight.disturbances.steady_wind", spec.get("steady_wind") or [0, 0, 0])
        for k in ("gusts", "pushes", "dropouts"):
            if spec.get(k) is not None and not isinstance(spec[k], (list, tuple)):
                raise DisturbanceError(f"flight.disturbances.{k} must be a list of {k} (got {spec[k]!r})")
        gusts = [_gust(f"flight.disturbances.gusts[{i}]", g, n_drones, T) for i, g in enumerate(spec.get("gusts") or [])]
        pushes = [_push(f"flight.disturbances.pushes[{i}]", p, n_drones, T)
                  for i, p in enumerate(spec.get("pushes") or [])]
        drops = [_dropout(f"flight.disturbances.dropouts[{i}]", d, n_drones, T)
                 for i, d in enumerate(spec.get("dropouts") or [])]
        if spec.get("random") is not None and not isinstance(spec["random"], dict):
            raise DisturbanceError(f"flight.disturbances.random must be a mapping (got {spec['random']!r})")
        rnd = spec.get("random")
        if rnd:
            g2, p2, d2 = _random(dict(rnd), n_drones, T, seed)
            gusts += g2
            pushes += p2
            drops += d2
        return cls(wind, tuple(gusts), tuple(pushes), tuple(drops))


def _check_keys(key: str, spec, allowed: set[str]) -> dict:
    if not isinstance(spec, dict):
        raise DisturbanceError(f"{key} must be a mapping (got {spec!r})")
    for k in spec:
        if k not in allowed:
            raise DisturbanceError(f"{key}.{k} is not an option (options: {', '.join(sorted(allowed))})")
    return spec


def _time(key: str, spec: dict, T: float) -> tuple[float, float]:
    t = _num(f"{key}.t", spec.get("t"))
    dur = _num(f"{key}.duration", spec.get("duration"), strict=True)
    if t >= T:
        raise DisturbanceError(f"{key}.t must be inside the horizon [0, {T:g}) s (got {t!r})")
    return t, dur


def _drone(key: str, v, n_drones: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= n_drones:
        raise DisturbanceError(f"{key} must be a drone number in 1..{n_drones} (got {v!r})")
    return v


def _gust(key: str, spec, n_drones: int, T: float) -> Gust:
    spec = _check_keys(key, spec, {"t", "duration", "velocity", "drones"})
    t, dur = _time(key, spec, T)
    drones = spec.get("drones")
    if drones is not None:
        drones = tuple(_drone(f"{key}.drones", d, n_drones) for d in drones)
    return Gust(t, dur, _vec3(f"{key}.velocity", spec.get("velocity")), drones)


def _push(key: str, spec, n_drones: int, T: float) -> Push:
    spec = _check_keys(key, spec, {"t", "duration", "force", "drone"})
    t, dur = _time(key, spec, T)
    return Push(t, dur, _vec3(f"{key}.force", spec.get("force")), _drone(f"{key}.drone", spec.get("drone"), n_drones))


def _dropout(key: str, spec, n_drones: int, T: float) -> Dropout:
    spec = _check_keys(key, spec, {"t", "duration", "drone"})
    t, dur = _time(key, spec, T)
    return Dropout(t, dur, _drone(f"{key}.drone", spec.get("drone"), n_drones))


def _range(key: str, v) -> tuple[float, float]:
    if not (isinstance(v, (list, tuple)) and len(v) == 2):
        raise DisturbanceError(f"{key} must be [low, high] (got {v!r})")
    lo, hi = _num(f"{key}[0]", v[0]), _num(f"{key}[1]", v[1])
    if hi < lo:
        raise DisturbanceError(f"{key} must have low <= high (got {v!r})")
    return lo, hi


def _count(key: str, v) -> int | tuple[int, int]:
    """A number of disturbances: a count, or [low, high] to draw it from (both ends included)."""
    if isinstance(v, (list, tuple)):
        if len(v) != 2:
            raise DisturbanceError(f"{key} must be a count or [low, high] (got {list(v)!r})")
        lo, hi = (check_value(f"{key}[{i}]", int, x, Range(lo=0), DisturbanceError) for i, x in enumerate(v))
        if hi < lo:
            raise DisturbanceError(f"{key} must have low <= high (got {list(v)!r})")
        return int(lo), int(hi)
    return int(check_value(key, int, v, Range(lo=0), DisturbanceError))


def _random(spec: dict, n_drones: int, T: float, seed: int) -> tuple[list[Gust], list[Push], list[Dropout]]:
    """Seeded gusts, pushes and dropouts: counts fixed or uniform in [low, high], times uniform in
    [0.1 T, 0.9 T], horizontal directions uniform, pushes and dropouts on a drone drawn uniformly."""
    key = "flight.disturbances.random"
    _check_keys(key, spec, {"gusts", "pushes", "dropouts", "gust_speed_mps", "gust_duration_s", "push_force_N",
                            "push_duration_s", "dropout_duration_s"})
    counts = {k: _count(f"{key}.{k}", spec.get(k, 0)) for k in ("gusts", "pushes", "dropouts")}
    sp = _range(f"{key}.gust_speed_mps", spec.get("gust_speed_mps", [3.0, 8.0]))
    gd = _range(f"{key}.gust_duration_s", spec.get("gust_duration_s", [1.0, 4.0]))
    pf = _range(f"{key}.push_force_N", spec.get("push_force_N", [5.0, 15.0]))
    pd = _range(f"{key}.push_duration_s", spec.get("push_duration_s", [0.3, 1.0]))
    dd = _range(f"{key}.dropout_duration_s", spec.get("dropout_duration_s", [2.0, 5.0]))
    rng = np.random.default_rng([seed, 7])
    # a [low, high] count is drawn first; a fixed count draws nothing, so its flights are as before
    n_g, n_p, n_d = (c if isinstance(c, int) else int(rng.integers(c[0], c[1] + 1)) for c in counts.values())

    def horizontal(mag):
        ang = rng.uniform(0, 2 * np.pi)
        return np.array([math.cos(ang), math.sin(ang), 0.0]) * mag

    gusts = [Gust(float(rng.uniform(0.1 * T, 0.9 * T)), float(rng.uniform(*gd)), horizontal(rng.uniform(*sp)))
             for _ in range(n_g)]
    pushes = [Push(float(rng.uniform(0.1 * T, 0.9 * T)), float(rng.uniform(*pd)), horizontal(rng.uniform(*pf)),
                   int(rng.integers(1, n_drones + 1))) for _ in range(n_p)]
    # drawn after the gusts and pushes: a spec without dropouts draws as before
    drops = [Dropout(float(rng.uniform(0.1 * T, 0.9 * T)), float(rng.uniform(*dd)), int(rng.integers(1, n_drones + 1)))
             for _ in range(n_d)]
    return gusts, pushes, drops
