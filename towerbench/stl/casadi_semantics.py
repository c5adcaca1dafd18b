"""The smooth (LSE) robustness of a formula on CasADi symbols, evaluated lazily per time index.

Positions come as one matrix per drone, shaped (3, n_steps): CasADi ``SX``/``MX`` for the
optimizer, or a numpy array (n_drones, n_steps, 3) to evaluate numerically with the very same
traversal (the optimizer uses that to start its auxiliary variables).

Each min/max block becomes either

* its LSE with the max-shift (default), which equals ``Formula.smooth``, or
* whatever a ``block(kind, leaves)`` callback returns for the stacked leaf vector (the
  optimizer introduces one auxiliary variable per block there).

Only the time indices the formula reaches from t = 0 are built.
"""

from __future__ import annotations

from typing import Callable

import casadi as ca
import numpy as np

from towerbench.stl.formula import MAX, MIN, _DUAL, Formula, Polytope
from towerbench.stl.visitor import Visitor

Block = Callable[[str, object], object]


class CasadiSemantics(Visitor):
    """Smooth robustness of formulas over symbolic (or numeric) drone positions.

    ``share_nested_min``: inside a temporal operator that is itself evaluated at many times
    (``F(G(...))``), give a min-kind child its own block instead of copying its leaves into every
    window. Only value-preserving when min blocks are exact (the optimizer's epigraph encoding).
    """

    def __init__(self, positions, Ts: float, c: float, block: Block | None = None, share_nested_min: bool = False):
        if not c > 0:
            raise ValueError(f"LSE scaling c must be > 0 (got {c})")
        if isinstance(positions, np.ndarray):
            self._numeric = True
            self.P = [np.asarray(positions[d], float).T for d in range(positions.shape[0])]
        else:
            self._numeric = False
            self.P = list(positions)
        self.Ts, self.c = float(Ts), float(c)
        self.n_steps = int(self.P[0].shape[1])
        self._block = block or self._lse
        self.share_nested_min = share_nested_min
        self._values: dict = {}
        self._terms: dict = {}
        self._faces: dict = {}

    # public ---------------------------------------------------------------------------------
    def value(self, node: Formula, k: int = 0):
        key = (id(node), k)
        if key not in self._values:
            if node.kind is None:
                self._values[key] = self._atom(node, k)
            else:
                self._values[key] = self.reduce(node.kind, self.terms(node, node.kind, k))
        return self._values[key]

    def reduce(self, kind: str, chunks: list):
        n = sum(self._size(ch) for ch in chunks)
        if n == 0:
            return np.inf if kind == MIN else -np.inf
        x = self._stack(chunks)
        if n == 1:
            return x[0] if self._numeric else x
        return self._block(kind, x)

    # backend helpers ------------------------------------------------------------------------
    def _size(self, ch) -> int:
        return int(np.size(ch)) if self._numeric else int(ch.numel())

    def _stack(self, chunks):
        if self._numeric:
            return np.concatenate([np.atleast_1d(np.asarray(ch, float)) for ch in chunks])
        return ca.vertcat(*chunks)

    def _lse(self, kind: str, x):
        s = 1.0 if kind == MAX else -1.0
        y = s * self.c * x
        if self._numeric:
            m = y.max()
            return s * (m + np.log(np.exp(y - m).sum())) / self.c
        m = ca.mmax(y)
        return s * (m + ca.log(ca.sum1(ca.exp(y - m)))) / self.c

    # tree walk -------------------------------------------------------------------------------
    def terms(self, node: Formula, kind: str, k: int, nested: bool = False) -> list:
        """Leaf chunks of ``node``'s ``kind``-block at time k: its value is LSE_kind of all leaves."""
        key = (id(node), kind, k, nested)
        if key in self._terms:
            return self._terms[key]
        if node.op != "not" and (node.kind != kind or (nested and kind == MIN and self.share_nested_min
                                                       and node.op in ("always", "polytope"))):
            out = [self.value(node, k)]
        else:
            out = self.visit(node, kind, k, nested)
        self._terms[key] = out
        return out

    def unhandled(self, node, *args):
        raise TypeError(f"no CasADi semantics for {type(node).__name__}")

    def visit_not(self, node, kind, k, nested):
        return [-x for x in self.terms(node.phi, _DUAL[kind], k, nested)]

    def visit_polytope(self, node, kind, k, nested):
        d = self._face_distances(node)[:, k]
        return [d if node.inside else -d]

    def visit_and(self, node, kind, k, nested):
        return [x for p in node.phis for x in self.terms(p, kind, k, nested)]

    visit_or = visit_and

    def visit_always(self, node, kind, k, nested):
        return [x for kk in self._window(node, k) for x in self.terms(node.phi, kind, kk, True)]

    visit_eventually = visit_always

    def visit_until(self, node, kind, k, nested):
        out = []
        for kk in self._window(node, k):
            inner = list(self.terms(node.psi, MIN, kk, True))
            for j in range(k, kk + 1):
                inner.extend(self.terms(node.phi, MIN, j, True))
            out.append(self.reduce(MIN, inner))
        return out

    def _face_distances(self, node: Polytope):
        """b - A p for every face and sample of the node's drone: (m, n_steps), built once."""
        key = id(node)
        if key not in self._faces:
            P = self.P[node.drone]
            if self._numeric:
                self._faces[key] = node.b[:, None] - node.A @ P
            else:
                self._faces[key] = ca.repmat(ca.DM(node.b), 1, self.n_steps) - ca.mtimes(ca.DM(node.A), P)
        return self._faces[key]

    def _window(self, node, k: int) -> range:
        ka, kb = node._steps(self.Ts)
        return range(k + ka, min(k + kb, self.n_steps - 1) + 1)

    def _atom(self, node: Formula, k: int):
        if node.op == "separation":
            diff = self.P[node.i][:, k] - self.P[node.j][:, k]
            if self._numeric:
                return float(np.linalg.norm(diff)) - node.d
            return ca.norm_2(diff) - node.d
        if node.op == "not":
            return -self._atom(node.phi, k)
        raise TypeError(f"no CasADi semantics for atom {type(node).__name__}")
