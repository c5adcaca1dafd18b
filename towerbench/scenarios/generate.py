"""A seeded family of tower scenarios with n drones and m targets, for scaling studies.

The scene is the power-tower one (14 x 18 x 23 m workspace, 20 m octagonal tower of radius
3 m with a camera on top). Targets are 2 m boxes on a ring around the tower (centres 5 m from
its axis, heights 8 to 20 m), drawn with ``numpy.random.default_rng(seed)`` and kept at least
4 m apart, so that drones inspecting neighbours at the same time can keep 3 m; when random
placement cannot hold that many (about 25), a staggered lattice on the ring (heights 6 to 20 m) at
least 3.6 m apart. Homes sit on
the ground, spread evenly along a rectangle 2 m inside the walls (more than 8 drones: on its
corners and evenly between them, 1 m inside, so that no two start within delta_min). Allocation is ``balanced``
by default. More than 32 targets (17 drones and up) do not fit around one tower: the family then
grows a line of towers 20 m apart with cables between them, 16 targets on each
(``towerbench.scenarios.line``). Every instance goes through the same validation as the paper
scenarios.
"""

from __future__ import annotations

import numpy as np

from towerbench.options import Range, check_value
from towerbench.scenarios.scenario import Scenario, ScenarioError, build_scenario

W, L, H = 14.0, 18.0, 23.0
CX, CY = 7.0, 9.0


def _homes(n: int) -> list[list[float]]:
    """n start positions on the ground along a rectangle inside the walls."""
    lo, hi = np.array([2.0, 2.0]), np.array([W - 2.0, L - 2.0])
    if n > 8:  # evenly along the perimeter would leave neighbours across a corner closer than 3 m
        return _homes_from_corners(n)
    return _perimeter(n, lo, hi)


def _perimeter(n: int, lo, hi) -> list[list[float]]:
    """n points evenly along the rectangle [lo, hi] (x, y), starting half a step from its lo corner, at z = 1 m."""
    perim = 2 * float((hi - lo).sum())
    pts = []
    for k in range(n):
        s = (k + 0.5) * perim / n
        x, y = lo
        for dx, dy, seg in ((1, 0, hi[0] - lo[0]), (0, 1, hi[1] - lo[1]), (-1, 0, hi[0] - lo[0]), (0, -1, hi[1] - lo[1])):
            step = min(s, seg)
            x, y = x + dx * step, y + dy * step
            s -= step
            if s <= 0:
                break
        pts.append([round(float(x), 3), round(float(y), 3), 1.0])
    return pts


def _homes_from_corners(n: int) -> list[list[float]]:
    """Big fleets: a home on every corner of a rectangle 1 m inside the walls and evenly between them."""
    lo, hi = np.array([1.0, 1.0]), np.array([W - 1.0, L - 1.0])
    half = (n + 1) // 2  # intervals on one x side plus one y side
    best = max(((nx, half - nx) for nx in range(1, half)),
               key=lambda p: min((hi[0] - lo[0]) / p[0], (hi[1] - lo[1]) / p[1]))
    nx, ny = best
    xs, ys = np.linspace(lo[0], hi[0], nx + 1), np.linspace(lo[1], hi[1], ny + 1)
    ring = ([(x, lo[1]) for x in xs[:-1]] + [(hi[0], y) for y in ys[:-1]]
            + [(x, hi[1]) for x in xs[::-1][:-1]] + [(lo[0], y) for y in ys[::-1][:-1]])
    return [[round(float(x), 3), round(float(y), 3), 1.0] for x, y in ring[:n]]


def _targets(m: int, rng: np.random.Generator, min_gap: float = 4.0, center: tuple[float, float] = (CX, CY),
             clear=None, lattice: bool = True) -> list[list[float]]:
    """m target centres on the ring around the tower at ``center``; ``clear(c)`` may refuse a centre (a cable)."""
    cx, cy = center
    pts: list[np.ndarray] = []
    for _ in range(20000):
        if len(pts) == m:
            break
        ang = rng.uniform(0, 2 * np.pi)
        c = np.array([cx + 5.0 * np.cos(ang), cy + 5.0 * np.sin(ang), rng.uniform(8.0, 20.0)])
        if all(np.linalg.norm(c - p) >= min_gap for p in pts) and (clear is None or clear(c)):
            pts.append(c)
    if len(pts) < m:
        if not lattice:
            raise ScenarioError(f"cannot place {m} targets {min_gap} m apart around the tower at "
                                f"({cx:g}, {cy:g}) clear of the cables")
        pts = _lattice(m, rng, min_gap)
    return [list(map(float, np.round(p, 3))) for p in pts]


def _lattice(m: int, rng: np.random.Generator, min_gap: float) -> list[np.ndarray]:
    """m of the points of a staggered ring lattice (heights 6 to 20 m), for fleets that random placement cannot hold."""
    for levels in range(2, 7):
        z = np.linspace(6.0, 20.0, levels)
        if levels > 1 and z[1] - z[0] < min_gap * 0.5:
            break
        per = int(np.ceil(m / levels))
        chord = 2 * 5.0 * np.sin(np.pi / per)
        if np.hypot(chord / 2, z[1] - z[0]) < min_gap or chord < min_gap * 0.9:
            continue
        phase = rng.uniform(0, 2 * np.pi)
        pts = [np.array([CX + 5.0 * np.cos(a), CY + 5.0 * np.sin(a), zz])
               for i, zz in enumerate(z) for a in phase + (np.arange(per) + 0.5 * (i % 2)) * 2 * np.pi / per]
        gaps = [np.linalg.norm(p - q) for i, p in enumerate(pts) for q in pts[i + 1:]]
        if min(gaps) >= 0.9 * min_gap and len(pts) >= m:
            keep = np.sort(rng.choice(len(pts), size=m, replace=False))
            return [pts[i] for i in keep]
    raise ScenarioError(f"tower_family: cannot place {m} targets {min_gap} m apart around the tower")


def tower_family(n_drones: int, n_targets: int | None = None, seed: int = 0, T: float = 60.0,
                 name: str | None = None, allocation: str = "balanced", params: dict | None = None) -> Scenario:
    """n drones and m targets (default m = 2 n), validated like the paper scenarios."""
    if n_targets is None and isinstance(n_drones, int) and not isinstance(n_drones, bool):
        n_targets = 2 * n_drones
    for key, v in (("n_drones", n_drones), ("n_targets", n_targets)):
        check_value(f"scenario.{key}", int, v, Range(lo=1), ScenarioError)
    if n_targets < n_drones:
        raise ScenarioError(f"scenario.n_targets = {n_targets} is fewer than n_drones = {n_drones}")
    if n_targets > 32:  # more than the lattice holds around one tower: a line of towers
        return _on_a_line(n_drones, n_targets, seed, T, name, allocation, params)
    rng = np.random.default_rng(seed)
    prm = {"Ts": 0.05, "T": T, "v_max": 3.0, "a_max": 3.0, "delta_min": 3.0, "c": 5.0, "dwell_s": 1.0}
    prm.update(params or {})
    targets = [{"name": f"tr{i + 1}", "box": {"lo": [c[0] - 1, c[1] - 1, c[2] - 1], "hi": [c[0] + 1, c[1] + 1, c[2] + 1]}}
               for i, c in enumerate(_targets(n_targets, rng))]
    homes = [{"name": f"home{k + 1}", "start": s, "box": {"lo": [s[0] - 0.75, s[1] - 0.75, 0.0],
                                                          "hi": [s[0] + 0.75, s[1] + 0.75, 2.0]}}
             for k, s in enumerate(_homes(n_drones))]
    return build_scenario(
        name=name or f"tower_{n_drones}d{n_targets}t_s{seed}",
        description=f"generated: {n_drones} drones, {n_targets} targets around the tower, seed {seed}",
        params=prm,
        workspace={"box": {"lo": [0.0, 0.0, 0.0], "hi": [W, L, H]}},
        obstacles=[{"name": "tower", "prism": {"center": [CX, CY], "apothem": 3.0, "sides": 8, "z": [0.0, 20.0]}},
                   {"name": "camera", "box": {"lo": [CX - 1, CY - 1, 20.0], "hi": [CX + 1, CY + 1, 21.5]}}],
        targets=targets, homes=homes, allocation=allocation)


def _on_a_line(n_drones: int, n_targets: int, seed: int, T: float, name: str | None, allocation: str,
               params: dict | None) -> Scenario:
    """tower_family past one tower: a line of towers 20 m apart with cables (towerbench.scenarios.line),
    16 targets on each."""
    from towerbench.scenarios.line import TARGETS_PER_TOWER, LineSpec, line_config

    towers = -(-n_targets // TARGETS_PER_TOWER)
    cfg = line_config(LineSpec(n_drones=n_drones, n_targets=n_targets, towers=towers, seed=seed, T=T),
                      name or f"tower_{n_drones}d{n_targets}t_s{seed}")
    cfg["params"].update(params or {})
    cfg["allocation"] = allocation
    cfg["description"] = (f"generated: {n_drones} drones, {n_targets} targets on a line of {towers} towers, "
                          f"seed {seed}")
    return build_scenario(**cfg)
