"""A planning scenario: workspace, obstacles, targets with windows, homes, parameters and the mission."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from towerbench.options import check_fields, check_instance, option
from towerbench.scenarios.allocation import distance
from towerbench.scenarios.geometry import GeometryError, Region
from towerbench.stl import Formula, conjunction
from towerbench.stl.formula import Separation, to_steps
from towerbench.stl.parse import Names, parse_parts


HOME_GRID_S = 0.5  # the grid of the home conjunct's start (home_text): the planner's eval grid
MAX_STEPS = 100_000  # samples per drone on the Ts grid (2d4t has 1200): beyond this every check takes hours


class ScenarioError(ValueError):
    """A scenario value that cannot be planned with; the message names the key and the value."""


@dataclass(frozen=True)
class Params:
    """Table I of the paper. Times in seconds, speeds in m/s, accelerations in m/s^2."""

    Ts: float = option(0.05, gt=0)
    T: float = option(60.0, gt=0)
    v_max: float = option(3.0, gt=0)
    a_max: float = option(3.0, gt=0)
    delta_min: float = option(3.0, gt=0)
    c: float = option(5.0, gt=0)
    dwell_s: float = option(1.0, ge=0)

    def __post_init__(self):
        check_instance(self, "scenario.params", ScenarioError)
        steps = self.T / self.Ts
        if not math.isfinite(steps) or steps > MAX_STEPS:
            raise ScenarioError(f"scenario.params.T / Ts must be at most {MAX_STEPS} samples (got T = {self.T}, "
                                f"Ts = {self.Ts}: {steps:.3g})")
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
    mission_text: dict | None = None  # {name: text} conjuncts; None states the mission of Sec. V-A
    mission: Formula = field(init=False, repr=False, compare=False)

    def __repr__(self) -> str:
        """One screen: the name, the fleet, the geometry's counts, the horizon and the mission's parts."""
        prm = self.params
        parts = list(self.mission_text or {})
        shown = ", ".join(parts[:6]) + (f", ... ({len(parts)} in all)" if len(parts) > 6 else "")
        return (f"Scenario({self.name!r}: {self.n_drones} drones, {len(self.targets)} targets, "
                f"{len(self.obstacles)} obstacles, T={prm.T:g} s, Ts={prm.Ts:g} s, v_max={prm.v_max:g} m/s, "
                f"a_max={prm.a_max:g} m/s^2, delta_min={prm.delta_min:g} m; mission: {shown})")

    def __post_init__(self):
        self._validate()
        if self.mission_text is None:
            object.__setattr__(self, "mission_text", self.stated_mission_text())
        if not isinstance(self.mission_text, dict) or not self.mission_text:
            raise ScenarioError(f"scenario.mission must be a mapping of names to formulas (got {self.mission_text!r})")
        parts = parse_parts(self.mission_text, self.names(),
                            lambda name, msg: ScenarioError(f"scenario.mission.{name}: {msg}"))
        for name, part in zip(self.mission_text, parts):
            try:
                part.check(self.params.Ts, self.params.T)
            except ValueError as e:
                raise ScenarioError(f"scenario.mission.{name}: {e}") from None
            for node in part.walk():  # one fact, one place: the separation is scenario.params.delta_min
                if isinstance(node, Separation) and abs(node.d - self.params.delta_min) > 1e-9:
                    raise ScenarioError(
                        f"scenario.mission.{name}: dist(d{node.i + 1}, d{node.j + 1}) >= {node.d:g} disagrees with "
                        f"scenario.params.delta_min = {self.params.delta_min:g}; write '>= delta_min'")
        object.__setattr__(self, "mission", conjunction(parts))

    def names(self) -> Names:
        """What the mission language's names resolve to in this scenario."""
        regions = {"workspace": (self.workspace.A, self.workspace.b, None)}
        regions.update({o.name: (o.A, o.b, None) for o in self.obstacles})
        regions.update({t.region.name: (t.region.A, t.region.b, t.drone) for t in self.targets})
        regions.update({h.region.name: (h.region.A, h.region.b, h.drone) for h in self.homes})
        p = self.params
        return Names(regions, self.n_drones, [o.name for o in self.obstacles], "workspace", p.Ts, p.T,
                     {"T": p.T, "Ts": p.Ts, "delta_min": p.delta_min, "dwell_s": p.dwell_s})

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
                d = distance(starts[i], starts[j])  # the same bits on every CPU: a start at delta_min is one verdict
                if d < p.delta_min:
                    raise ScenarioError(
                        f"homes of drones {i + 1} and {j + 1} are {d:.2f} m apart, less than delta_min = {p.delta_min}")

    def home_text(self, drone: int) -> str:
        """Back inside the home region by three quarters of the home window [a, T], and inside it until T.

        ``G[b, T](in(home))`` with b = a + 3 (T - a) / 4 rounded down to HOME_GRID_S. Why not "back at
        any time in [a, T], then inside until T": with fixed intervals that is a disjunction of
        ``G[t, T](in(home))`` over t, which equals its weakest term, ``G[T, T](in(home))``
        (inside at T only); writing "outside before t" into it instead caps the robustness at
        the few centimetres a drone moves in one Ts step as it crosses the boundary.
        """
        n = lambda x: format(float(x), ".10g")  # noqa: E731
        return f"G[{n(self.home_by(drone))},{n(self.params.T)}](in({self.home_of(drone).region.name}))"

    def home_by(self, drone: int) -> float:
        """The time from which the drone must stay inside its home region (``home_text``)."""
        return home_by(self.home_of(drone).window_s[0], self.params.T)

    def stated_mission_text(self) -> dict[str, str]:
        """The stated mission of Sec. V-A, in the mission language (not eq. 5, which is unsatisfiable).

        For every drone: always inside the workspace and outside every obstacle; each target of
        its cluster reached and held for ``dwell_s`` inside that target's window (windows in
        navigation order); back inside its home region by three quarters of the home window
        [2T/3, T] and inside it from then until T (``home_text``). For every pair: always at least
        ``delta_min`` apart.
        """
        p = self.params
        n = lambda x: format(float(x), ".10g")  # noqa: E731
        out: dict[str, str] = {}
        for d in range(1, self.n_drones + 1):
            out[f"safe_d{d}"] = f"G[0,{n(p.T)}](safe(d{d}))"
            for t in self.route(d):
                a, b = t.window_s
                reach = f"in({t.region.name})"
                if p.dwell_s > 0:
                    reach = f"G[0,{n(p.dwell_s)}]({reach})"
                out[f"reach_{t.region.name}"] = f"F[{n(a)},{n(b - p.dwell_s)}]({reach})"
            out[f"home_d{d}"] = self.home_text(d)
        for i in range(1, self.n_drones + 1):
            for j in range(i + 1, self.n_drones + 1):
                out[f"sep_d{i}_d{j}"] = f"G[0,{n(p.T)}](dist(d{i}, d{j}) >= {n(p.delta_min)})"
        return out

    # ---------------------------------------------------------------------------------------
    def json_text(self) -> str:
        """scenario.json as the harness writes it, byte for byte (suites record its SHA-256)."""
        return json.dumps(self.to_json(), indent=2) + "\n"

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
            "mission_parts": dict(self.mission_text),
        }

    def draw(self, ax, *, alpha: float = 0.25):
        """Draw workspace (wireframe), obstacles (red), targets (cluster colours) and homes (magenta)."""
        from towerbench.scenarios.draw import draw_scenario

        return draw_scenario(self, ax, alpha=alpha)


def build_scenario(name: str, params: dict, workspace: dict, obstacles: list, targets: list, homes: list,
                   description: str = "", mission: dict | None = None, allocation: str | None = None,
                   window_grid_s: float = 0.25) -> Scenario:
    """Build a validated Scenario from plain config values (the Hydra ``_target_``).

    With ``allocation`` (``paper`` or ``balanced``, see ``allocation.py``) the targets carry no
    ``drone`` or ``window_s``: both are computed, on a ``window_grid_s`` grid, together with each
    home's window, and the mission is the stated one for that allocation.
    """
    _shape(name, params, workspace, obstacles, targets, homes)
    # the params first: the allocation's windows follow from T
    prm = Params(**check_fields(Params, dict(params), "scenario.params", ScenarioError))
    if allocation is not None:
        grid = _number("scenario.window_grid_s", window_grid_s)
        if not (math.isfinite(grid) and 0 < grid <= prm.T):
            raise ScenarioError(f"scenario.window_grid_s must be in (0, T] (got {window_grid_s!r})")
        targets, homes = _allocated(params, targets, homes, str(allocation), grid)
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
            win = _window(h, prm.T, "homes", [2 * prm.T / 3, prm.T])
            hms.append(Home(Region.from_config(nm, _strip(h, "drone", "window_s", "start")),
                            _drone(f"scenario.homes.{nm}.drone", h), start, win))
    except GeometryError as e:
        raise ScenarioError(str(e)) from None
    if mission is not None and (not isinstance(mission, dict) or not mission):
        raise ScenarioError(f"scenario.mission must be a non-empty mapping of names to formulas, or left out for "
                            f"the stated mission (got {mission!r})")
    return Scenario(name, prm, ws, obs, tgs, tuple(hms), description, dict(mission) if mission is not None else None)


def home_by(home_start: float, T: float) -> float:
    """Three quarters into the home window [home_start, T], on HOME_GRID_S: from then on a drone stays home."""
    return max(home_start, math.floor((home_start + 3 * T) / 4 / HOME_GRID_S + 1e-9) * HOME_GRID_S)


def _shape(name, params, workspace, obstacles, targets, homes) -> None:
    """The config's structure before its values: mappings where mappings belong, lists of mappings."""
    if not isinstance(name, str) or not name:
        raise ScenarioError(f"scenario.name must be a non-empty string (got {name!r})")
    for key, v in (("params", params), ("workspace", workspace)):
        if not isinstance(v, dict):
            raise ScenarioError(f"scenario.{key} must be a mapping (got {v!r})")
    for key, v in (("obstacles", obstacles), ("targets", targets), ("homes", homes)):
        if not isinstance(v, (list, tuple)):
            raise ScenarioError(f"scenario.{key} must be a list (got {v!r})")
        for i, item in enumerate(v):
            if not isinstance(item, dict):
                raise ScenarioError(f"scenario.{key}[{i}] must be a mapping with a name (got {item!r})")


def _allocated(params: dict, targets: list, homes: list, method: str, grid: float):
    from towerbench.scenarios.allocation import allocate, windows

    for group, items, keys in (("targets", targets, ("drone", "window_s")), ("homes", homes, ("window_s",))):
        for i, t in enumerate(items):
            for key in keys:
                if key in t:
                    raise ScenarioError(f"scenario.{group}.{_name(group, i, t)}.{key} is set, but "
                                        f"scenario.allocation = {method!r} computes it: remove one of them")
    try:
        centers = np.array([Region.from_config(_name("targets", i, t), _strip(t)).center
                            for i, t in enumerate(targets)])
    except GeometryError as e:
        raise ScenarioError(str(e)) from None
    starts = []
    for i, h in enumerate(homes):
        start = np.asarray(h.get("start", [np.nan] * 3), dtype=float)
        if start.shape != (3,) or not np.all(np.isfinite(start)):
            raise ScenarioError(f"scenario.homes.{_name('homes', i, h)}.start must be a finite 3-vector "
                                f"(got {h.get('start')})")
        starts.append(start)
    order_ids = {_drone(f"scenario.homes.{_name('homes', i, h)}.drone", h): i for i, h in enumerate(homes)
                 if "drone" in h}
    if sorted(order_ids) != list(range(1, len(order_ids) + 1)) or len(order_ids) not in (0, len(homes)):
        raise ScenarioError(f"scenario.homes: drone ids must be 1..{len(homes)}, one home each, or left out "
                            f"(got {sorted(order_ids)})")
    try:
        routes = allocate(np.array(starts)[[order_ids.get(d + 1, d) for d in range(len(homes))]], centers, method)
    except ValueError as e:
        raise ScenarioError(str(e)) from None
    T = float(params.get("T", Params.T))
    out_t = [dict(t) for t in targets]
    out_h = [dict(h) for h in homes]
    for d, route in enumerate(routes):
        wins, home_win = windows(len(route), T, grid)
        for idx, w in zip(route, wins):
            out_t[idx].update(drone=d + 1, window_s=list(w))
        out_h[order_ids.get(d + 1, d)].update(drone=d + 1, window_s=list(home_win))
    return out_t, out_h


def _name(group: str, i: int, spec) -> str:
    name = spec.get("name") if hasattr(spec, "get") else None
    if not name:
        raise ScenarioError(f"scenario.{group}[{i}] needs a name")
    return str(name)


def _strip(spec, *keys) -> dict:
    return {k: v for k, v in dict(spec).items() if k not in keys and k != "name"}


def _drone(key: str, spec) -> int:
    d = spec.get("drone")
    if isinstance(d, bool) or not isinstance(d, (int, float)) or not math.isfinite(d) or d != int(d) or d < 1:
        raise ScenarioError(f"{key} must be a drone id 1, 2, ... (got {d!r})")
    return int(d)


def _window(spec, T: float, group: str = "targets", default=None) -> tuple[float, float]:
    w = spec.get("window_s", default)
    key = f"scenario.{group}.{spec.get('name')}.window_s"
    if not isinstance(w, (list, tuple)) or len(w) != 2:
        raise ScenarioError(f"{key} must be [start, end] (got {w!r})")
    return _number(f"{key}[0]", w[0]), _number(f"{key}[1]", w[1])


def _number(key: str, v) -> float:
    """A typed number: a string or a bool where a number belongs is an error naming the key."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ScenarioError(f"{key} must be a number (got {v!r})")
    try:
        return float(v)
    except OverflowError:
        raise ScenarioError(f"{key} must be a number of reasonable size (got {v!r})") from None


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
        mission=data.get("mission_parts"),
    )
