"""A power line: towers in a row with cables between them, targets around each, a fleet of drones.

The generator behind problem suites (``towerbench.suite``) and behind ``tower_family`` once one
tower cannot hold the targets. Each tower is the power-tower scene's (a 20 m octagonal prism of
apothem 3 m with a camera box on top); towers stand ``spacing_m`` apart along x, and a cable
hangs between neighbouring camera tops with a sag of 1.5 m, modelled as three thin boxes per
span. Targets (2 m boxes) lie on the 5 m ring around each tower (heights 8 to 20 m), drawn with
``numpy.random.default_rng(seed)``, at least 4 m apart and 1 m clear of every cable; the towers
share the targets evenly. Extra obstacles are ground masts and sheds placed clear of towers,
targets and homes. Homes lie on the ground, either around the workspace (``perimeter``) or
together in a block at the line's west end (``block``).

**Window tightness.** With ``tightness`` the horizon T is not given but derived:
T = tightness x T_est, rounded up to a whole second, where T_est is the shortest horizon at which every
drone could keep its windows flying straight lines rest to rest at v_max and a_max, ignoring
obstacles and the other drones (``least_horizon``). tightness 1 is at or below the feasible
horizon; larger is easier.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from towerbench.options import check_fields, check_instance, option
from towerbench.scenarios.allocation import distance
from towerbench.scenarios.tower import CX, CY, H, L, W, _homes, _perimeter, _targets
from towerbench.scenarios.scenario import Scenario, ScenarioError, build_scenario, home_by

GENERATOR_VERSION = "1"
HOME_LAYOUTS = ("perimeter", "block")
SAG_M = 1.5
CABLE_Z = 21.2  # the cable leaves each camera top (21.5 m) just below its top
TARGETS_PER_TOWER = 16
WINDOW_GRID_S = 0.5  # windows on the STL planners' evaluation grid  # what tower_family puts on one tower of a line it grows


# each variation's letter in instance names (towerbench.suite) and configuration labels (report.frame, which
# writes a home layout by its name alone)
SHORT_NAMES = {"n_drones": "d", "targets_per_drone": "p", "towers": "k", "obstacles": "o", "tightness": "w",
               "homes": "h", "T": "T", "spacing_m": "sp"}


@dataclasses.dataclass(frozen=True)
class LineSpec:
    """The variations of a power-line instance, each with its type and range."""

    n_drones: int = option(2, ge=1, le=64)
    targets_per_drone: int = option(2, ge=1, le=8)
    towers: int = option(1, ge=1, le=12)
    obstacles: int = option(0, ge=0, le=20)  # extra masts and sheds on the ground
    tightness: float | None = option(None, ge=1.0, le=10.0)  # T / T_est; None: T is given
    homes: str = "perimeter"  # perimeter | block
    seed: int = option(0, ge=0, le=2**32 - 1)
    T: float = option(60.0, gt=0, le=3600)  # the horizon when tightness is None
    spacing_m: float = option(20.0, ge=14.0, le=100.0)
    n_targets: int | None = option(None, ge=1, le=512)  # instead of n_drones x targets_per_drone

    def __post_init__(self):
        check_instance(self, "scenario", ScenarioError)
        if self.homes not in HOME_LAYOUTS:
            raise ScenarioError(f"scenario.homes must be one of {', '.join(HOME_LAYOUTS)} (got {self.homes!r})")


def _box(c, half) -> dict:
    c, half = np.asarray(c, float), np.asarray(half, float)
    return {"lo": [round(float(v), 3) for v in c - half], "hi": [round(float(v), 3) for v in c + half]}


def _cables(xs: list[float]) -> list[dict]:
    """Three thin boxes per span between neighbouring camera tops, following the sag."""
    out = []
    for i in range(len(xs) - 1):
        a, b = xs[i] + 1.0, xs[i + 1] - 1.0
        cuts = np.linspace(a, b, 4)
        for j in range(3):
            s0, s1 = (cuts[j] - a) / (b - a), (cuts[j + 1] - a) / (b - a)
            z = [CABLE_Z - SAG_M * 4 * s * (1 - s) for s in (s0, s1, (s0 + s1) / 2)]
            out.append({"name": f"cable{i + 1}_{j + 1}",
                        "box": {"lo": [round(float(cuts[j]), 3), CY - 0.15, round(min(z) - 0.15, 3)],
                                "hi": [round(float(cuts[j + 1]), 3), CY + 0.15, round(max(z) + 0.15, 3)]}})
    return out


def _clear_of(boxes: list[dict], margin: float):
    lo = np.array([b["box"]["lo"] for b in boxes]).reshape(-1, 3)
    hi = np.array([b["box"]["hi"] for b in boxes]).reshape(-1, 3)

    def clear(c) -> bool:  # a 2 m target box at c, ``margin`` m clear of every box
        return not np.any(np.all((c + 1 + margin > lo) & (c - 1 - margin < hi), axis=1))
    return clear


def _line_homes(n: int, width: float, layout: str) -> list[list[float]]:
    if layout == "block":  # together in the south-west corner: two rows 3.2 m apart, growing east
        per_row = int((width - 3.0) // 3.2) + 1
        if n > 2 * per_row:
            raise ScenarioError(f"scenario.homes = 'block': a {width:g} m line holds at most {2 * per_row} "
                                f"homes in a block (got n_drones = {n})")
        return [[round(1.5 + 3.2 * (k // 2), 3), round(1.5 + 3.2 * (k % 2), 3), 1.0] for k in range(n)]
    if width == W:  # one tower: tower_family's homes
        return _homes(n)
    lo, hi = np.array([1.5, 1.5]), np.array([width - 1.5, L - 1.5])
    perim = 2 * float((hi - lo).sum())
    if perim / n < 3.2:
        raise ScenarioError(f"scenario.n_drones = {n}: the perimeter of a {width:g} m line holds at most "
                            f"{int(perim // 3.2)} homes 3.2 m apart")
    return _perimeter(n, lo, hi)


def _extra_obstacles(k: int, rng, width: float, keep_out: list[dict]) -> list[dict]:
    """k masts (1 x 1 x 6-12 m) and sheds (3 x 1.5 x 4 m) on the ground, clear of everything in keep_out."""
    out: list[dict] = []
    for _ in range(5000):
        if len(out) == k:
            return out
        mast = rng.random() < 0.5
        half = np.array([0.5, 0.5, 0.0]) if mast else np.array([1.5, 0.75, 0.0])
        hgt = rng.uniform(6.0, 12.0) if mast else 4.0
        c = np.array([rng.uniform(1.5 + half[0], width - 1.5 - half[0]), rng.uniform(1.5 + half[1], L - 1.5 - half[1]), 0])
        box = {"lo": [round(float(c[0] - half[0]), 3), round(float(c[1] - half[1]), 3), 0.0],
               "hi": [round(float(c[0] + half[0]), 3), round(float(c[1] + half[1]), 3), round(float(hgt), 3)]}
        lo, hi = np.array(box["lo"]) - 1.5, np.array(box["hi"]) + 1.5
        if all(np.any(hi <= np.array(o["box"]["lo"])) or np.any(lo >= np.array(o["box"]["hi"])) for o in keep_out + out):
            out.append({"name": f"{'mast' if mast else 'shed'}{len(out) + 1}", "box": box})
    raise ScenarioError(f"scenario.obstacles = {k}: only {len(out)} fit clear of the towers, targets and homes")


def line_config(spec: LineSpec, name: str | None = None) -> dict:
    """The ``build_scenario`` keyword arguments of one power-line instance (allocation ``balanced``)."""
    s = spec
    rng = np.random.default_rng(s.seed)
    xs = [CX + s.spacing_m * i for i in range(s.towers)]
    width = W + s.spacing_m * (s.towers - 1)
    obstacles = []
    for i, x in enumerate(xs):
        tag = "" if s.towers == 1 else str(i + 1)
        obstacles += [{"name": f"tower{tag}", "prism": {"center": [x, CY], "apothem": 3.0, "sides": 8, "z": [0.0, 20.0]}},
                      {"name": f"camera{tag}", "box": _box([x, CY, 20.75], [1.0, 1.0, 0.75])}]
    cables = _cables(xs)
    obstacles += cables
    m = s.n_targets if s.n_targets is not None else s.n_drones * s.targets_per_drone
    if m < s.n_drones:
        raise ScenarioError(f"scenario.n_targets = {m} is fewer than n_drones = {s.n_drones}")
    share = [m // s.towers + (1 if i < m % s.towers else 0) for i in range(s.towers)]
    clear = _clear_of(cables, 1.0) if cables else None
    centres = []
    for x, k in zip(xs, share):
        if k:
            centres += _targets(k, rng, center=(x, CY), clear=clear, lattice=not cables)
    targets = [{"name": f"tr{i + 1}", "box": _box(c, [1.0, 1.0, 1.0])} for i, c in enumerate(centres)]
    starts = _line_homes(s.n_drones, width, s.homes)
    homes = [{"name": f"home{k + 1}", "start": p, "box": _box([p[0], p[1], 1.0], [0.75, 0.75, 1.0])}
             for k, p in enumerate(starts)]
    if s.obstacles:
        keep = [{"box": _box([x, CY, 10.0], [4.5, 4.5, 11.0])} for x in xs] + targets + homes
        obstacles += _extra_obstacles(s.obstacles, rng, width, [{"box": k["box"]} for k in keep])
    prm = {"Ts": 0.05, "T": float(s.T), "v_max": 3.0, "a_max": 3.0, "delta_min": 3.0, "c": 5.0, "dwell_s": 1.0}
    cfg = {"name": name or f"line_{s.n_drones}d{m}t_k{s.towers}_s{s.seed}",
           "description": (f"generated power line: {s.towers} tower(s), {s.n_drones} drones, {m} targets, "
                           f"{s.obstacles} extra obstacles, homes {s.homes}, seed {s.seed}"),
           "params": prm, "workspace": {"box": {"lo": [0.0, 0.0, 0.0], "hi": [width, L, H]}},
           "obstacles": obstacles, "targets": targets, "homes": homes, "allocation": "balanced",
           "window_grid_s": WINDOW_GRID_S}
    if s.tightness is not None:
        t_est = least_horizon(cfg)
        cfg["params"]["T"] = float(math.ceil(s.tightness * t_est - 1e-9))  # whole seconds: the STL planners' knots
        cfg["description"] += f", T = {s.tightness:g} x T_est ({t_est:.1f} s)"
    return cfg


def tower_line(n_drones: int = 2, targets_per_drone: int = 2, towers: int = 1, obstacles: int = 0,
               tightness: float | None = None, homes: str = "perimeter", seed: int = 0, T: float = 60.0,
               spacing_m: float = 20.0, name: str | None = None) -> Scenario:
    """A validated power-line instance (``scenario=`` ``_target_``: towerbench.scenarios.line.tower_line)."""
    kw = dict(n_drones=n_drones, targets_per_drone=targets_per_drone, towers=towers, obstacles=obstacles,
              tightness=tightness, homes=homes, seed=seed, T=T, spacing_m=spacing_m)
    spec = LineSpec(**check_fields(LineSpec, kw, "scenario", ScenarioError))
    return build_scenario(**line_config(spec, name))


def _rest_to_rest_s(d: float, v: float, a: float) -> float:
    """The least time to fly d metres from rest to rest with |v| <= v, |a| <= a."""
    return d / v + v / a if d > v * v / a else 2.0 * math.sqrt(max(d, 0.0) / a)


def _to_box(p: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> tuple[float, np.ndarray]:
    q = np.clip(p, lo, hi)
    return distance(q, p), q


def least_horizon(cfg: dict, lo: float = 1.0, hi: float = 3600.0) -> float:
    """T_est: the least horizon (to 0.05 s) at which straight rest-to-rest flights keep every window.

    The windows are the ones the allocation gives for that T (they scale with it); obstacles and
    separation are ignored, so a real plan needs more. Raises ScenarioError when even ``hi`` fails.
    """
    from towerbench.scenarios.allocation import allocate, windows

    prm = cfg["params"]
    v, a, dwell = prm["v_max"], prm["a_max"], prm["dwell_s"]
    tl = np.array([t["box"]["lo"] for t in cfg["targets"]])
    th = np.array([t["box"]["hi"] for t in cfg["targets"]])
    starts = np.array([h["start"] for h in cfg["homes"]], float)
    hl = np.array([h["box"]["lo"] for h in cfg["homes"]])
    hh = np.array([h["box"]["hi"] for h in cfg["homes"]])
    routes = allocate(starts, (tl + th) / 2, cfg.get("allocation", "balanced"))

    def feasible(T: float) -> bool:
        for d, route in enumerate(routes):
            wins, (home_a, _) = windows(len(route), T, cfg.get("window_grid_s", WINDOW_GRID_S))
            t, p = 0.0, starts[d]
            for idx, (wa, wb) in zip(route, wins):
                dist, q = _to_box(p, tl[idx], th[idx])
                start = max(t + _rest_to_rest_s(dist, v, a), wa)
                if start > wb - dwell + 1e-9:
                    return False
                t, p = start + dwell, q
            if t + _rest_to_rest_s(_to_box(p, hl[d], hh[d])[0], v, a) > home_by(home_a, T) + 1e-9:
                return False
        return True

    if not feasible(hi):
        raise ScenarioError(f"scenario: no horizon up to {hi:g} s lets the drones keep their windows")
    while hi - lo > 0.05:
        mid = (lo + hi) / 2
        lo, hi = (lo, mid) if feasible(mid) else (mid, hi)
    return round(hi, 2)
