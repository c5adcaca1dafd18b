"""A planning scenario: workspace, obstacles, targets with windows, homes, parameters and the mission."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from towerbench.scenarios.geometry import GeometryError, Region
from towerbench.stl import F, G, Formula, conjunction, inside, outside, separated
from towerbench.stl.formula import to_steps


class ScenarioError(ValueError):
    """A scenario value that cannot be planned with; the message names the key and the value."""


@dataclass(frozen=True)
class Params:
    """Table I of the paper. Times in seconds, speeds in m/s, accelerations in m/s^2."""

    Ts: float = 0.05
    T: float = 60.0
    v_max: float = 3.0
    a_max: float = 3.0
    delta_min: float = 3.0
    c: float = 5.0
    dwell_s: float = 1.0

    def __post_init__(self):
        for key in ("Ts", "T", "v_max", "a_max", "delta_min", "c"):
            _positive_finite(f"scenario.params.{key}", getattr(self, key))
        _finite(f"scenario.params.dwell_s", self.dwell_s)
        if self.dwell_s < 0:
            raise ScenarioError(f"scenario.params.dwell_s must be >= 0 (got {self.dwell_s})")
        steps = self.T / self.Ts
        if abs(steps - round(steps)) > 1e-6 * max(1.0, steps):
            raise ScenarioError(
                f"scenario.params.T must be a whole multiple of Ts (got T = {self.T}, Ts = {self.Ts})"
            )

    @property
    def n_steps(self) -> int:
        """Samples on the Ts grid, both ends included."""
        return int(round(self.T / self.Ts)) + 1


@dataclass(frozen=True)
class Target:
    region: Region
    drone: int  # 1-based drone id
    window_s: tuple[float, float]


@dataclass(frozen=True)
class Home:
    region: Region
    drone: int
    start: np.ndarray  # start position, inside the home region
    window_s: tuple[float, float]


@dataclass(frozen=True)
class Scenario:
    name: str
    params: Params
    workspace: Region
    obstacles: tuple[Region, ...]
    targets: tuple[Target, ...]
    homes: tuple[Home, ...]
    description: str = ""
    mission: Formula = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        self._validate()
        object.__setattr__(self, "mission", self._build_mission())
        self.mission.check(self.params.Ts, self.params.T)

    # ---------------------------------------------------------------------------------------
    @property
    def n_drones(self) -> int:
        return len(self.homes)

    @property
    def starts(self) -> np.ndarray:
        """(n_drones, 3) start positions, drone order."""
        return np.array([h.start for h in sorted(self.homes, key=lambda h: h.drone)])

    def home_of(self, drone: int) -> Home:
        return next(h for h in self.homes if h.drone == drone)

    def route(self, drone: int) -> list[Target]:
        """The drone's targets in navigation order (by window start)."""
        return sorted((t for t in self.targets if t.drone == drone), key=lambda t: t.window_s)

    @property
    def regions(self) -> dict[str, Region]:
        out = {"workspace": self.workspace}
        out.update({o.name: o for o in self.obstacles})
        out.update({t.region.name: t.region for t in self.targets})
        out.update({h.region.name: h.region for h in self.homes})
        return out

    # ---------------------------------------------------------------------------------------
    def _validate(self) -> None:
        p = self.params
        names = [r.name for r in [self.workspace, *self.obstacles]] + [t.region.name for t in self.targets] + [
            h.region.name for h in self.homes]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise ScenarioError(f"scenario {self.name!r}: region names must be unique (repeated: {sorted(dup)})")
        if self.n_drones < 1:
            raise ScenarioError(f"scenario {self.name!r}: needs at least one home (one per drone)")
        ids = sorted(h.drone for h in self.homes)
        if ids != list(range(1, self.n_drones + 1)):
            raise ScenarioError(f"scenario.homes: drone ids must be 1..{self.n_drones}, one home each (got {ids})")
        for t in self.targets:
            if t.drone not in ids:
                raise ScenarioError(f"scenario.targets.{t.region.name}.drone = {t.drone} has no home (drones {ids})")
        for kind, items in (("targets", self.targets), ("homes", self.homes)):
            for it in items:
                a, b = it.window_s
                key = f"scenario.{kind}.{it.region.name}.window_s"
                if not (math.isfinite(a) and math.isfinite(b)) or a < 0 or b < a or b > p.T + 1e-9:
                    raise ScenarioError(f"{key} must satisfy 0 <= start <= end <= T = {p.T} (got [{a}, {b}])")
                for v in (a, b):
                    try:
                        to_steps(v, p.Ts, key)
                    except ValueError as e:
                        raise ScenarioError(str(e)) from None
                if kind == "targets" and b - a < p.dwell_s:
                    raise ScenarioError(f"{key} = [{a}, {b}] is shorter than dwell_s = {p.dwell_s}")
        ws = self.workspace
        for t in self.targets:
            outside_ws = ~ws.contains(t.region.vertices, margin=-1e-9)
            if np.any(outside_ws):
                raise ScenarioError(f"target {t.region.name!r} lies partly outside the workspace")
            for o in self.obstacles:
                if o.contains(t.region.center[None], margin=0.0)[0]:
                    raise ScenarioError(f"target {t.region.name!r} lies inside obstacle {o.name!r}")
        for h in self.homes:
            s = h.start
            if not ws.contains(s[None])[0]:
                raise ScenarioError(f"home {h.region.name!r}: start {s.tolist()} is outside the workspace")
            for o in self.obstacles:
                if o.contains(s[None], margin=-1e-9)[0]:
                    raise ScenarioError(f"home {h.region.name!r}: start {s.tolist()} is inside obstacle {o.name!r}")
            if not h.region.contains(s[None])[0]:
                raise ScenarioError(f"home {h.region.name!r}: start {s.tolist()} is outside its own home region")
        starts = self.starts
        for i in range(self.n_drones):
            for j in range(i + 1, self.n_drones):
                d = float(np.linalg.norm(starts[i] - starts[j]))
                if d < p.delta_min:
                    raise ScenarioError(
                        f"homes of drones {i + 1} and {j + 1} are {d:.2f} m apart, less than delta_min = {p.delta_min}")

    def _build_mission(self) -> Formula:
        """The stated mission of Sec. V-A (not eq. 5 as printed, which is unsatisfiable).

        For every drone: always inside the workspace and outside every obstacle; each target of
        its cluster reached and held for ``dwell_s`` inside that target's window (windows in
        navigation order); its home reached inside the home window. For every pair: always at
        least ``delta_min`` apart.
        """
        p, ws = self.params, self.workspace
        parts: list[Formula] = []
        for d in range(1, self.n_drones + 1):
            i = d - 1
            safe = [inside(ws.name, ws.A, ws.b, i)] + [outside(o.name, o.A, o.b, i) for o in self.obstacles]
            parts.append(G(conjunction(safe), 0, p.T).named(f"safe_d{d}"))
            for t in self.route(d):
                r = t.region
                a, b = t.window_s
                reach = inside(r.name, r.A, r.b, i)
                if p.dwell_s > 0:
                    reach = G(reach, 0, p.dwell_s)
                parts.append(F(reach, a, b - p.dwell_s).named(f"reach_{r.name}"))
            h = self.home_of(d)
            parts.append(F(inside(h.region.name, h.region.A, h.region.b, i), *h.window_s).named(f"home_d{d}"))
        for i in range(self.n_drones):
            for j in range(i + 1, self.n_drones):
                parts.append(G(separated(i, j, p.delta_min), 0, p.T).named(f"sep_d{i + 1}_d{j + 1}"))
        return conjunction(parts)

    # ---------------------------------------------------------------------------------------
    def to_json(self) -> dict[str, Any]:
        """The plain export documented in the README (scenario.json)."""
        return {
            "name": self.name,
            "description": self.description,
            "workspace": self.workspace.to_json(),
            "obstacles": [o.to_json() for o in self.obstacles],
            "targets": [dict(t.region.to_json(), drone=t.drone, window_s=list(t.window_s)) for t in self.targets],
            "homes": [dict(h.region.to_json(), drone=h.drone, window_s=list(h.window_s), start=h.start.tolist())
                      for h in self.homes],
            "params": {k: getattr(self.params, k) for k in ("Ts", "T", "v_max", "a_max", "delta_min", "c", "dwell_s")},
            "mission": str(self.mission),
        }

    def draw(self, ax, *, alpha: float = 0.25):
        """Draw workspace (wireframe), obstacles (red), targets (cluster colours) and homes (magenta)."""
        from towerbench.scenarios.draw import draw_scenario

        return draw_scenario(self, ax, alpha=alpha)


def build_scenario(name: str, params: dict, workspace: dict, obstacles: list, targets: list, homes: list,
                   description: str = "") -> Scenario:
    """Build a validated Scenario from plain config values (the Hydra ``_target_``)."""
    try:
        prm = Params(**{k: _number(f"scenario.params.{k}", v) for k, v in dict(params).items()})
    except TypeError as e:
        raise ScenarioError(f"scenario.params: {e}") from None
    try:
        ws = Region.from_config("workspace", dict(workspace))
        obs = tuple(Region.from_config(_name("obstacles", i, o), dict(o)) for i, o in enumerate(obstacles))
        tgs = tuple(
            Target(Region.from_config(_name("targets", i, t), _strip(t, "drone", "window_s")),
                   _drone(f"scenario.targets.{_name('targets', i, t)}.drone", t), _window(t, prm.T))
            for i, t in enumerate(targets))
        hms = []
        for i, h in enumerate(homes):
            nm = _name("homes", i, h)
            start = np.asarray(h.get("start"), dtype=float) if h.get("start") is not None else None
            if start is None or start.shape != (3,) or not np.all(np.isfinite(start)):
                raise ScenarioError(f"scenario.homes.{nm}.start must be a finite 3-vector (got {h.get('start')})")
            win = h.get("window_s", [2 * prm.T / 3, prm.T])
            hms.append(Home(Region.from_config(nm, _strip(h, "drone", "window_s", "start")),
                            _drone(f"scenario.homes.{nm}.drone", h), start, (float(win[0]), float(win[1]))))
    except GeometryError as e:
        raise ScenarioError(str(e)) from None
    return Scenario(name, prm, ws, obs, tgs, tuple(hms), description)


def _name(group: str, i: int, spec) -> str:
    name = spec.get("name") if hasattr(spec, "get") else None
    if not name:
        raise ScenarioError(f"scenario.{group}[{i}] needs a name")
    return str(name)


def _strip(spec, *keys) -> dict:
    return {k: v for k, v in dict(spec).items() if k not in keys and k != "name"}


def _drone(key: str, spec) -> int:
    d = spec.get("drone")
    if isinstance(d, bool) or not isinstance(d, (int, float)) or d != int(d) or d < 1:
        raise ScenarioError(f"{key} must be a drone id 1, 2, ... (got {d!r})")
    return int(d)


def _window(spec, T: float) -> tuple[float, float]:
    w = spec.get("window_s")
    if w is None or len(w) != 2:
        raise ScenarioError(f"scenario.targets.{spec.get('name')}.window_s must be [start, end] (got {w!r})")
    return float(w[0]), float(w[1])


def _number(key: str, v) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        try:
            v = float(v)
        except (TypeError, ValueError):
            raise ScenarioError(f"{key} must be a number (got {v!r})") from None
    return float(v)


def _finite(key: str, v: float) -> None:
    if not math.isfinite(v):
        raise ScenarioError(f"{key} must be finite (got {v})")


def _positive_finite(key: str, v: float) -> None:
    _finite(key, v)
    if v <= 0:
        raise ScenarioError(f"{key} must be > 0 (got {v})")


def scenario_from_json(data: dict) -> Scenario:
    """Rebuild a Scenario from its scenario.json export (figures use this; nothing is re-planned)."""
    def spec(r):
        return {"name": r["name"], "A": r["A"], "b": r["b"]}

    return build_scenario(
        name=data["name"], description=data.get("description", ""), params=data["params"],
        workspace=spec(data["workspace"]),
        obstacles=[spec(o) for o in data["obstacles"]],
        targets=[dict(spec(t), drone=t["drone"], window_s=t["window_s"]) for t in data["targets"]],
        homes=[dict(spec(h), drone=h["drone"], window_s=h["window_s"], start=h["start"]) for h in data["homes"]],
    )
