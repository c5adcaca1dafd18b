"""One tower's scene, shared by the tower family (generate.py) and power lines (line.py).

The power-tower workspace (14 x 18 x 23 m, the tower's axis at (7, 9)), homes on the ground along
a rectangle inside the walls, and target centres on the 5 m ring around a tower: drawn at random at
least ``min_gap`` apart, or (when random placement cannot hold that many) on a staggered lattice.
"""

from __future__ import annotations

import numpy as np

from towerbench.scenarios.allocation import distance
from towerbench.scenarios.scenario import ScenarioError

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
        if all(distance(c, p) >= min_gap for p in pts) and (clear is None or clear(c)):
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
        gaps = [distance(p, q) for i, p in enumerate(pts) for q in pts[i + 1:]]
        if min(gaps) >= 0.9 * min_gap and len(pts) >= m:
            keep = np.sort(rng.choice(len(pts), size=m, replace=False))
            return [pts[i] for i in keep]
    raise ScenarioError(f"tower_family: cannot place {m} targets {min_gap} m apart around the tower")
