"""The smooth (LSE) robustness of a formula on CasADi symbols, evaluated lazily per time index.

Two ways to turn each min/max block into CasADi:

* ``expression`` (default): the LSE itself with the max-shift. Equal to ``Formula.smooth``.
* a ``block`` callback: called as ``block(kind, terms)`` for every block of more than one
  leaf, it returns a symbol standing for that block (the optimizer uses this to introduce one
  auxiliary variable per block, with the constraint sum_i exp(+-c (x_i - z)) <= / >= 1, which
  keeps the Hessian sparse).

Only the time indices the formula reaches from t = 0 are built, so a mission of a few
top-level conjuncts over a long horizon costs one leaf per sample and operator.
"""

from __future__ import annotations

from typing import Callable, Sequence

import casadi as ca
import numpy as np

from towerbench.stl.formula import (
    MAX,
    MIN,
    Always,
    Eventually,
    Formula,
    Not,
    Polytope,
    Separation,
    Until,
    _DUAL,
    _NAry,
)

Block = Callable[[str, list], object]


class CasadiSemantics:
    """Smooth robustness of ``formula`` over symbolic positions.

    ``positions[d][k]`` is the symbolic 3-vector (or a length-3 sequence of symbols) of drone d
    at grid sample k; ``Ts`` is that grid's period.
    """

    def __init__(self, positions: Sequence[Sequence], Ts: float, c: float, block: Block | None = None):
        if not c > 0:
            raise ValueError(f"LSE scaling c must be > 0 (got {c})")
        self.positions, self.Ts, self.c = positions, float(Ts), float(c)
        self.n_steps = len(positions[0])
        self._block = block or self._lse
        self._values: dict = {}
        self._terms: dict = {}

    # public ---------------------------------------------------------------------------------
    def value(self, node: Formula, k: int = 0):
        key = (id(node), k)
        if key not in self._values:
            if node.kind is None:
                self._values[key] = self._atom(node, k)
            else:
                self._values[key] = self.reduce(node.kind, self.terms(node, node.kind, k))
        return self._values[key]

    def reduce(self, kind: str, terms: list):
        if not terms:
            return ca.inf if kind == MIN else -ca.inf
        if len(terms) == 1:
            return terms[0]
        return self._block(kind, terms)

    # the LSE itself -------------------------------------------------------------------------
    def _lse(self, kind: str, terms: list):
        x = ca.vertcat(*terms)
        s = 1.0 if kind == MAX else -1.0
        y = s * self.c * x
        m = ca.mmax(y)
        return s * (m + ca.log(ca.sum1(ca.exp(y - m)))) / self.c

    # tree walk -------------------------------------------------------------------------------
    def terms(self, node: Formula, kind: str, k: int) -> list:
        """Leaves x_i of ``node``'s ``kind``-block at time k: the block's value is LSE_kind(x_i)."""
        key = (id(node), kind, k)
        if key in self._terms:
            return self._terms[key]
        if isinstance(node, Not):
            out = [-x for x in self.terms(node.phi, _DUAL[kind], k)]
        elif node.kind != kind:
            out = [self.value(node, k)]
        elif isinstance(node, Polytope):
            p = self._pos(node.drone, k)
            d = [float(node.b[i]) - sum(float(node.A[i, j]) * p[j] for j in range(3) if node.A[i, j] != 0.0)
                 for i in range(node.A.shape[0])]
            out = d if node.inside else [-x for x in d]
        elif isinstance(node, _NAry):
            out = [x for p in node.phis for x in self.terms(p, kind, k)]
        elif isinstance(node, (Always, Eventually)):
            out = [x for kk in self._window(node, k) for x in self.terms(node.phi, kind, kk)]
        elif isinstance(node, Until):
            out = []
            for kk in self._window(node, k):
                inner = list(self.terms(node.psi, MIN, kk))
                for j in range(k, kk + 1):
                    inner.extend(self.terms(node.phi, MIN, j))
                out.append(self.reduce(MIN, inner))
        else:
            raise TypeError(f"no CasADi semantics for {type(node).__name__}")
        self._terms[key] = out
        return out

    def _window(self, node, k: int) -> range:
        ka, kb = node._steps(self.Ts)
        return range(k + ka, min(k + kb, self.n_steps - 1) + 1)

    def _pos(self, d: int, k: int):
        p = self.positions[d][k]
        return [p[j] for j in range(3)]

    def _atom(self, node: Formula, k: int):
        if isinstance(node, Separation):
            pi, pj = self._pos(node.i, k), self._pos(node.j, k)
            return ca.sqrt(sum((pi[a] - pj[a]) ** 2 for a in range(3))) - node.d
        if isinstance(node, Not):
            return -self._atom(node.phi, k)
        raise TypeError(f"no CasADi semantics for atom {type(node).__name__}")


def numeric_positions(positions: np.ndarray) -> list:
    """Wrap a numeric (n_drones, n_steps, 3) array so ``CasadiSemantics`` can read it (tests)."""
    return [[list(map(float, positions[d, k])) for k in range(positions.shape[1])] for d in range(positions.shape[0])]
