"""Target allocation: which drone inspects which targets, in which order, in which windows.

* ``paper``: the paper's clustering (Sec. V-A): the targets, in the order listed, are split
  into w = n_drones consecutive clusters of equal size, cluster k for drone k, visited in
  the listed order. It ignores where drones and targets are.
* ``balanced``: accounts for drone positions and distances: a balanced assignment (each
  drone gets m / n targets, or one more) minimising the summed home-to-target distances
  (SciPy's ``linear_sum_assignment`` on the cost matrix with each drone repeated for each of
  its slots), then each drone's targets ordered to minimise its closed route home -> targets
  -> home (exhaustive for up to 6 targets, nearest neighbour beyond).

Windows: a drone with k targets gets k consecutive windows splitting [0, 2T/3] (rounded
down to ``grid`` seconds), and its home window is [2T/3, T].
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from scipy.optimize import linear_sum_assignment

METHODS = ("paper", "balanced")


def allocate(homes: np.ndarray, targets: np.ndarray, method: str) -> list[list[int]]:
    """Per drone, the indices of its targets in visiting order. ``homes`` (n, 3), ``targets`` (m, 3)."""
    n, m = len(homes), len(targets)
    if method not in METHODS:
        raise ValueError(f"scenario.allocation must be one of {', '.join(METHODS)} (got {method!r})")
    if m < n:
        raise ValueError(f"scenario.targets: {m} targets for {n} drones; every drone needs one")
    sizes = [m // n + (1 if d < m % n else 0) for d in range(n)]
    if method == "paper":
        out, i = [], 0
        for s in sizes:
            out.append(list(range(i, i + s)))
            i += s
        return out
    slots = [d for d in range(n) for _ in range(sizes[d])]
    cost = distances(homes[slots], targets)
    rows, cols = linear_sum_assignment(cost)
    mine = [[int(c) for r, c in zip(rows, cols) if slots[r] == d] for d in range(n)]
    return [_best_order(homes[d], targets, mine[d]) for d in range(n)]


def distance(p, q) -> float:
    """|p - q|, computed the same on every machine: sqrt(dx*dx + dy*dy + ...) in that order, in IEEE double
    arithmetic, each step rounded (``numpy.linalg.norm`` sums through the CPU's vector instructions, with fused
    multiply-adds where it has them, and its last bit differs between machines).

    Scenario generation compares such distances, and many of them tie: a closed route and its reverse have the
    same length, targets on a lattice are equally far apart. The last bit breaks those ties, so with ``norm`` one
    seed gave two scenarios, depending on the CPU (on an AVX-512 machine, 8 of the ladder's 39 instances and
    tower_family(16, seed=1) came out different from the ones the committed rows were planned on)."""
    if len(p) == 3 == len(q):  # the scenes' points, written out: the same operations in the same order
        a0, a1, a2 = map(float, p)
        b0, b1, b2 = map(float, q)
        d0, d1, d2 = a0 - b0, a1 - b1, a2 - b2
        return math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)  # 0.0 + d0 * d0 is d0 * d0: a square is never -0.0
    s = 0.0
    for a, b in zip(map(float, p), map(float, q)):
        s = s + (a - b) * (a - b)
    return math.sqrt(s)


def distances(P: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """The (len(P), len(Q)) matrix of ``distance``: elementwise operations in the same order, so the same bits."""
    d = np.asarray(P, float)[:, None, :] - np.asarray(Q, float)[None, :, :]
    s = np.zeros(d.shape[:2])
    for k in range(d.shape[2]):
        s = s + d[..., k] * d[..., k]
    return np.sqrt(s)


def _route_length(home, targets, order) -> float:
    pts = [home] + [targets[i] for i in order] + [home]
    total = 0.0
    for k in range(len(pts) - 1):  # not sum(): Python 3.12's sum() of floats compensates, and would round otherwise
        total = total + distance(pts[k + 1], pts[k])
    return total


def _best_order(home, targets, idx: list[int]) -> list[int]:
    if len(idx) <= 6:
        return list(min(itertools.permutations(idx), key=lambda o: _route_length(home, targets, o)))
    left, order, at = set(idx), [], home
    while left:
        nxt = min(left, key=lambda i: distance(targets[i], at))
        order.append(nxt)
        left.remove(nxt)
        at = targets[nxt]
    return order


def windows(k: int, T: float, grid: float) -> tuple[list[tuple[float, float]], tuple[float, float]]:
    """k consecutive target windows over [0, 2T/3] and the home window [2T/3, T], on ``grid``."""
    end = math.floor(2 * T / 3 / grid + 1e-9) * grid
    cuts = [round(math.floor(end * i / k / grid + 1e-9) * grid, 10) for i in range(k)] + [round(end, 10)]
    return [(cuts[i], cuts[i + 1]) for i in range(k)], (round(end, 10), float(T))
