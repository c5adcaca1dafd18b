"""Bounds of a formula's exact robustness that hold for every signal: ``robustness_range(phi)``.

The mission's ceiling (its upper bound) is what no trajectory can exceed, whatever the
dynamics: inside a polytope a drone's robustness is at most the polytope's Chebyshev radius
(the radius of the largest ball inside it), a conjunction is at most its least conjunct, and
the temporal operators keep their operand's bounds. The planner compares a solve's robustness
with it to tell a poor local optimum from a mission that cannot do better (``STLPlanner.restarts``).
Keep-outs and separations are unbounded above (a drone can always be farther away).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import linprog

from towerbench.stl.visitor import Visitor


def chebyshev_radius(A: np.ndarray, b: np.ndarray) -> float:
    """max over x of min_i (b_i - a_i x) for rows a_i of unit norm: the radius of the largest ball inside
    {x : A x <= b}, negative when that set is empty (the most an inside-predicate can reach), inf when
    it holds any ball."""
    A = np.atleast_2d(np.asarray(A, float))
    # max r s.t. a_i x + r <= b_i, with r free: always feasible
    res = linprog(np.r_[np.zeros(A.shape[1]), -1.0], A_ub=np.c_[A, np.ones(len(A))], b_ub=np.asarray(b, float),
                  bounds=[(None, None)] * (A.shape[1] + 1), method="highs")
    if res.status == 3:
        return math.inf
    if res.status != 0:
        raise RuntimeError(f"chebyshev_radius: HiGHS ended with {res.message}")
    return float(-res.fun)


class Range(Visitor):
    """(lo, hi) with lo <= rho(phi, s, k) <= hi for every signal s: ``Range(starts).visit(phi, at0)``.

    ``at0``: the bounds of the robustness at time 0 only, where the drones stand at ``starts``
    (n_drones, 3), the positions every plan begins at: an atom there has its one value, and an
    always whose window opens at 0 can be no more robust than its operand is then (a separation
    kept from the start is at most the starting distance's margin). None: every time.
    """

    def __init__(self, starts: np.ndarray | None = None):
        self.starts = None if starts is None else np.asarray(starts, float)
        self._memo: dict[tuple[int, bool], tuple[float, float]] = {}

    def visit(self, node, at0: bool = False):
        at0 = at0 and self.starts is not None
        key = (id(node), at0)
        if key not in self._memo:
            self._memo[key] = super().visit(node, at0)
        return self._memo[key]

    def _at_start(self, node) -> float:
        from towerbench.stl.formula import Signal

        return float(node._exact(Signal(self.starts[:, None, :], 1.0), {})[0])

    def visit_polytope(self, node, at0):
        if at0:
            v = self._at_start(node)
            return v, v
        r = chebyshev_radius(node.A, node.b)
        return (-math.inf, r) if node.inside else (-r, math.inf)

    def visit_separation(self, node, at0):
        if at0:
            v = self._at_start(node)
            return v, v
        return -node.d, math.inf  # a distance is >= 0

    def visit_not(self, node, at0):
        lo, hi = self.visit(node.phi, at0)
        return -hi, -lo

    def visit_and(self, node, at0):
        los, his = zip(*(self.visit(c, at0) for c in node.children))
        return min(los), min(his)

    def visit_or(self, node, at0):
        los, his = zip(*(self.visit(c, at0) for c in node.children))
        return max(los), max(his)

    def visit_always(self, node, at0):
        lo, hi = self.visit(node.phi)
        if at0 and node.a == 0:  # the window holds time 0
            hi = min(hi, self.visit(node.phi, True)[1])
        return lo, hi

    def visit_eventually(self, node, at0):
        lo, hi = self.visit(node.phi)
        if at0 and node.a == node.b == 0:
            lo = max(lo, self.visit(node.phi, True)[0])
        return lo, hi

    def visit_until(self, node, at0):
        # a min of psi at k' and phi up to k', maximised over k': at most psi's ceiling, at least the lesser floor
        (lo1, _), (lo2, hi2) = self.visit(node.phi), self.visit(node.psi)
        return min(lo1, lo2), hi2


def robustness_range(phi, starts: np.ndarray | None = None) -> tuple[float, float]:
    """(floor, ceiling) of ``phi``'s exact robustness at time 0 over every signal that starts at ``starts``
    (n_drones, 3; None: any start). Either may be infinite."""
    return Range(starts).visit(phi, True)
