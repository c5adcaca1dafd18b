"""STL formula tree with exact (Def. 1) and smooth log-sum-exp (Def. 2) robustness in numpy.

Signals are discrete: drone positions on a uniform grid of period ``Ts`` (``Signal``).
Intervals are given in seconds and must lie on the grid.

Semantics (k is a time index, [a, b] an interval in steps):

* predicates: inside a convex polytope {x : A x <= b} has robustness
  ``min_i (b_i - a_i.x)/||a_i||`` (the signed face distance); outside is its negation;
  ``dist(i, j) >= d`` has robustness ``||p_i - p_j|| - d``;
* ``not``, ``and``, ``or``, ``G[a,b]``, ``F[a,b]`` with the usual min/max semantics;
* ``phi U[a,b] psi`` at k is ``max_{k' in k+[a,b]} min(psi(k'), min_{k'' in [k, k']} phi(k''))``.

End-of-signal convention. ``robustness(signal)`` evaluates at t = 0 and requires the
formula's horizon (the latest time it looks at) to lie inside the signal; otherwise it
raises. Robustness *signals* at later times (``robustness_signal``, and nested temporal
operators) truncate every window at the last sample: ``F`` and ``U`` over an empty window
are ``-inf`` and ``G`` over an empty window is ``+inf`` (no sample can witness or violate).

Smooth semantics (Def. 2). Every min and max is replaced by log-sum-exp with scaling c,
computed with the max-shift so that large c and long horizons do not overflow. A chain of
nested operators of the same kind (min inside min, for example ``G(in(ws) & out(o))`` with
the polytope's face-min) is one n-ary min, so it gets one LSE over all its leaves rather than
an LSE of LSEs. This keeps max <= LSE-max <= max + log(m)/c with m the number of leaves,
and it is what the optimizer encodes with one auxiliary variable per block.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

MIN, MAX = "min", "max"
_DUAL = {MIN: MAX, MAX: MIN, None: None}
_SIGN = {MIN: -1.0, MAX: 1.0}
_GRID_TOL = 1e-6


@dataclass(frozen=True)
class Signal:
    """Positions of every drone on a uniform time grid.

    ``positions`` has shape (n_drones, n_steps, 3); sample k is at time k * Ts.
    """

    positions: np.ndarray
    Ts: float

    def __post_init__(self):
        pos = np.asarray(self.positions, dtype=float)
        if pos.ndim != 3 or pos.shape[2] != 3:
            raise ValueError(f"Signal.positions must have shape (n_drones, n_steps, 3) (got {pos.shape})")
        if not (np.isfinite(self.Ts) and self.Ts > 0):
            raise ValueError(f"Signal.Ts must be > 0 (got {self.Ts})")
        object.__setattr__(self, "positions", pos)

    @property
    def n_steps(self) -> int:
        return self.positions.shape[1]

    @property
    def duration_s(self) -> float:
        return (self.n_steps - 1) * self.Ts


def to_steps(seconds: float, Ts: float, what: str) -> int:
    """Convert a time in seconds to grid steps; raise if it is off the Ts grid."""
    k = round(seconds / Ts)
    if abs(k * Ts - seconds) > _GRID_TOL * max(1.0, abs(seconds)):
        raise ValueError(f"{what} = {seconds} s is not on the Ts = {Ts} s grid")
    return int(k)


class Formula:
    """Base of the formula tree. Combine with ``&``, ``|`` and ``~``; name with ``.named()``."""

    kind: str | None = None  # MIN or MAX for operators that are a min or max, None for atoms
    name: str | None = None
    op = ""  # the operator's name, for towerbench.stl.visitor (each node class sets its own)

    @property
    def children(self) -> tuple["Formula", ...]:
        return ()

    def named(self, name: str) -> "Formula":
        self.name = name
        return self

    def __and__(self, other: "Formula") -> "Formula":
        return And(self, other)

    def __or__(self, other: "Formula") -> "Formula":
        return Or(self, other)

    def __invert__(self) -> "Formula":
        return Not(self)

    # -- structure ---------------------------------------------------------------------------
    @property
    def horizon_s(self) -> float:
        """Latest time (s) the formula looks at when evaluated at t = 0."""
        return max((c.horizon_s for c in self.children), default=0.0)

    def walk(self) -> Iterable["Formula"]:
        yield self
        for c in self.children:
            yield from c.walk()

    def check(self, Ts: float, horizon_s: float | None = None) -> None:
        """Raise ValueError if an interval is off the Ts grid or the formula outruns ``horizon_s``."""
        for node in self.walk():
            node._steps(Ts)
        if horizon_s is not None and self.horizon_s > horizon_s + _GRID_TOL:
            raise ValueError(
                f"formula needs {self.horizon_s} s of signal but the horizon is {horizon_s} s: {self}"
            )

    def _steps(self, Ts: float) -> tuple[int, int] | None:
        return None

    # -- exact semantics (Def. 1) ---------------------------------------------------------------
    def robustness_signal(self, signal: Signal) -> np.ndarray:
        """Exact robustness at every time index, shape (n_steps,)."""
        return self._exact(signal, {})

    def robustness(self, signal: Signal) -> float:
        """Exact robustness at t = 0."""
        self.check(signal.Ts, signal.duration_s)
        return float(self._exact(signal, {})[0])

    def named_robustness(self, signal: Signal) -> dict[str, float]:
        """Exact robustness at t = 0 of the whole formula and of every named sub-formula."""
        self.check(signal.Ts, signal.duration_s)
        memo: dict = {}
        out = {"mission": float(self._exact(signal, memo)[0])}
        for node in self.walk():
            if node.name:
                out[node.name] = float(node._exact(signal, memo)[0])
        return out

    def _exact(self, s: Signal, memo: dict) -> np.ndarray:
        key = id(self)
        if key not in memo:
            memo[key] = self._exact_impl(s, memo)
        return memo[key]

    def _exact_impl(self, s: Signal, memo: dict) -> np.ndarray:
        raise NotImplementedError

    # -- smooth semantics (Def. 2) --------------------------------------------------------------
    def smooth(self, signal: Signal, c: float) -> float:
        """Smooth LSE robustness at t = 0 with scaling ``c``."""
        if not c > 0:
            raise ValueError(f"LSE scaling c must be > 0 (got {c})")
        self.check(signal.Ts, signal.duration_s)
        return float(self._smooth_value(signal, c, {})[0])

    def smooth_signal(self, signal: Signal, c: float) -> np.ndarray:
        return self._smooth_value(signal, c, {})

    def _smooth_value(self, s: Signal, c: float, memo: dict) -> np.ndarray:
        if self.kind is None:
            return self._atom_value(s)
        return _SIGN[self.kind] / c * self._acc(s, c, self.kind, memo)

    def _acc(self, s: Signal, c: float, kind: str, memo: dict) -> np.ndarray:
        """log(sum_i exp(sign(kind) * c * x_i)) over the leaves x_i of this node's kind-block."""
        key = (id(self), kind)
        if key not in memo:
            if self.kind == kind:
                memo[key] = self._acc_block(s, c, kind, memo)
            else:
                memo[key] = _SIGN[kind] * c * self._smooth_value(s, c, memo)
        return memo[key]

    def _acc_block(self, s: Signal, c: float, kind: str, memo: dict) -> np.ndarray:
        raise NotImplementedError

    def _atom_value(self, s: Signal) -> np.ndarray:
        raise NotImplementedError

    def __repr__(self) -> str:
        return str(self)


# ---------------------------------------------------------------------------------------------
# predicates


class Polytope(Formula):
    """Drone ``drone`` inside (or outside) the convex polytope {x : A x <= b} named ``region``."""

    op = "polytope"

    def __init__(self, region: str, A, b, drone: int, inside: bool = True):
        A = np.atleast_2d(np.asarray(A, dtype=float))
        b = np.asarray(b, dtype=float).reshape(-1)
        if A.shape != (b.size, 3):
            raise ValueError(f"region {region!r}: A must be (m, 3) and b (m,) (got {A.shape} and {b.shape})")
        norms = np.linalg.norm(A, axis=1)
        if not (np.all(np.isfinite(A)) and np.all(np.isfinite(b)) and np.all(norms > 0)):
            raise ValueError(f"region {region!r}: A and b must be finite with non-zero rows")
        self.region, self.drone, self.inside = region, int(drone), bool(inside)
        self.A, self.b = A / norms[:, None], b / norms
        self.kind = MIN if inside else MAX

    def face_distances(self, positions: np.ndarray) -> np.ndarray:
        """(b_i - a_i.x)/||a_i|| for every face i and sample: shape (m, n_steps)."""
        return self.b[:, None] - self.A @ positions.T

    def _leaves(self, s: Signal) -> np.ndarray:
        d = self.face_distances(s.positions[self.drone])
        return d if self.inside else -d

    def _exact_impl(self, s, memo):
        leaves = self._leaves(s)
        return leaves.min(axis=0) if self.inside else leaves.max(axis=0)

    def _acc_block(self, s, c, kind, memo):
        return _lse(_SIGN[kind] * c * self._leaves(s), axis=0)

    def __str__(self):
        return f"{'in' if self.inside else 'out'}({self.region}, d{self.drone + 1})"


class Separation(Formula):
    """``||p_i - p_j|| >= d``: robustness ``||p_i - p_j|| - d``."""

    op = "separation"

    def __init__(self, i: int, j: int, d: float):
        if not (np.isfinite(d) and d > 0):
            raise ValueError(f"separation distance must be > 0 (got {d})")
        if i == j:
            raise ValueError(f"separation needs two different drones (got {i} and {j})")
        self.i, self.j, self.d = int(i), int(j), float(d)

    def _atom_value(self, s):
        return np.linalg.norm(s.positions[self.i] - s.positions[self.j], axis=1) - self.d

    def _exact_impl(self, s, memo):
        return self._atom_value(s)

    def __str__(self):
        return f"dist(d{self.i + 1}, d{self.j + 1}) >= {self.d:g}"


# ---------------------------------------------------------------------------------------------
# boolean operators


class Not(Formula):
    op = "not"

    def __init__(self, phi: Formula):
        self.phi = phi
        self.kind = _DUAL[phi.kind]

    @property
    def children(self):
        return (self.phi,)

    def _exact_impl(self, s, memo):
        return -self.phi._exact(s, memo)

    def _atom_value(self, s):
        return -self.phi._atom_value(s)

    def _acc(self, s, c, kind, memo):
        # -LSE_min(x) = LSE_max(-x): the accumulator of the dual kind carries the same terms.
        return self.phi._acc(s, c, _DUAL[kind], memo)

    def __str__(self):
        return f"!({self.phi})"


class _NAry(Formula):
    symbol = ""

    def __init__(self, *phis: Formula):
        flat: list[Formula] = []
        for p in phis:
            if not isinstance(p, Formula):
                raise TypeError(f"{type(self).__name__} takes formulas (got {p!r})")
            flat.append(p)
        if not flat:
            raise ValueError(f"{type(self).__name__} needs at least one operand")
        self.phis = tuple(flat)

    @property
    def children(self):
        return self.phis

    def _acc_block(self, s, c, kind, memo):
        return _lse(np.stack([p._acc(s, c, kind, memo) for p in self.phis]), axis=0)

    def __str__(self):
        return "(" + f" {self.symbol} ".join(str(p) for p in self.phis) + ")"


class And(_NAry):
    op = "and"
    kind = MIN
    symbol = "&"

    def _exact_impl(self, s, memo):
        return np.min(np.stack([p._exact(s, memo) for p in self.phis]), axis=0)


class Or(_NAry):
    op = "or"
    kind = MAX
    symbol = "|"

    def _exact_impl(self, s, memo):
        return np.max(np.stack([p._exact(s, memo) for p in self.phis]), axis=0)


def conjunction(phis: Sequence[Formula]) -> Formula:
    return phis[0] if len(phis) == 1 else And(*phis)


# ---------------------------------------------------------------------------------------------
# temporal operators


class _Temporal(Formula):
    symbol = ""

    def __init__(self, a: float, b: float):
        a, b = float(a), float(b)
        if not (math.isfinite(a) and math.isfinite(b)):
            raise ValueError(f"interval [{a}, {b}] must be finite")
        if a < 0:
            raise ValueError(f"interval [{a}, {b}] starts before 0")
        if a > b:
            raise ValueError(f"interval [{a}, {b}] is reversed")
        self.a, self.b = a, b

    def _steps(self, Ts):
        return (to_steps(self.a, Ts, f"start of interval [{self.a:g}, {self.b:g}] in {self.symbol}"),
                to_steps(self.b, Ts, f"end of interval [{self.a:g}, {self.b:g}] in {self.symbol}"))

    @property
    def horizon_s(self):
        return self.b + max(c.horizon_s for c in self.children)

    def _windows(self, x: np.ndarray, Ts: float, pad: float) -> np.ndarray:
        """x[k + a .. k + b] for every k, padded past the end: shape (n_steps, b - a + 1)."""
        ka, kb = self._steps(Ts)
        padded = np.concatenate([x, np.full(kb, pad)])
        return np.lib.stride_tricks.sliding_window_view(padded, kb + 1)[:, ka:]

    def _interval(self):
        return f"[{self.a:g},{self.b:g}]"


class _UnaryTemporal(_Temporal):
    """A temporal operator over one formula on a window: the base of G and F, which are siblings."""

    def __init__(self, phi: Formula, a: float, b: float):
        super().__init__(a, b)
        self.phi = phi

    @property
    def children(self):
        return (self.phi,)

    def _acc_block(self, s, c, kind, memo):
        return _lse(self._windows(self.phi._acc(s, c, kind, memo), s.Ts, -np.inf), axis=1)

    def __str__(self):
        return f"{self.symbol}{self._interval()}({self.phi})"


class Always(_UnaryTemporal):
    op = "always"
    kind = MIN
    symbol = "G"

    def _exact_impl(self, s, memo):
        return self._windows(self.phi._exact(s, memo), s.Ts, np.inf).min(axis=1)


class Eventually(_UnaryTemporal):
    op = "eventually"
    kind = MAX
    symbol = "F"

    def _exact_impl(self, s, memo):
        return self._windows(self.phi._exact(s, memo), s.Ts, -np.inf).max(axis=1)


class Until(_Temporal):
    """``phi U[a,b] psi``: psi at some k' in k+[a,b], phi at every sample of [k, k']."""

    op = "until"
    kind = MAX
    symbol = "U"

    def __init__(self, phi: Formula, psi: Formula, a: float, b: float):
        super().__init__(a, b)
        self.phi, self.psi = phi, psi

    @property
    def children(self):
        return (self.phi, self.psi)

    def _pairs(self, phi: np.ndarray, psi: np.ndarray, Ts: float, pad_psi: float, running):
        """Windows of psi at k + j and of phi combined over [k, k + j], for j in [a, b]."""
        ka, kb = self._steps(Ts)
        ph = np.lib.stride_tricks.sliding_window_view(np.concatenate([phi, np.full(kb, phi[-1])]), kb + 1)
        ps = np.lib.stride_tricks.sliding_window_view(np.concatenate([psi, np.full(kb, pad_psi)]), kb + 1)
        return running(ph, axis=1)[:, ka:], ps[:, ka:]

    def _exact_impl(self, s, memo):
        # past the signal end psi is -inf (nothing can witness it), whatever phi pads with
        run, ps = self._pairs(self.phi._exact(s, memo), self.psi._exact(s, memo), s.Ts, -np.inf,
                              np.minimum.accumulate)
        return np.minimum(run, ps).max(axis=1)

    def _acc_block(self, s, c, kind, memo):
        # inner(k, j) = LSE-min of psi's min-leaves at k+j and phi's min-leaves over [k, k+j]
        # in accumulator space psi = -inf past the end is a +inf accumulator
        run, ps = self._pairs(self.phi._acc(s, c, MIN, memo), self.psi._acc(s, c, MIN, memo),
                              s.Ts, np.inf, np.logaddexp.accumulate)
        inner = -np.logaddexp(run, ps) / c
        return _lse(_SIGN[kind] * c * inner, axis=1)

    def __str__(self):
        return f"({self.phi} U{self._interval()} {self.psi})"


# ---------------------------------------------------------------------------------------------
# constructors that read like the math


def G(phi: Formula, a: float, b: float) -> Always:
    return Always(phi, a, b)


def F(phi: Formula, a: float, b: float) -> Eventually:
    return Eventually(phi, a, b)


def U(phi: Formula, psi: Formula, a: float, b: float) -> Until:
    return Until(phi, psi, a, b)


def inside(region: str, A, b, drone: int) -> Polytope:
    return Polytope(region, A, b, drone, inside=True)


def outside(region: str, A, b, drone: int) -> Polytope:
    return Polytope(region, A, b, drone, inside=False)


def separated(i: int, j: int, d: float) -> Separation:
    return Separation(i, j, d)


def _lse(x: np.ndarray, axis: int) -> np.ndarray:
    """log(sum(exp(x))) along ``axis`` with the max-shift; all -inf gives -inf."""
    m = np.max(x, axis=axis, keepdims=True)
    safe = np.where(np.isfinite(m), m, 0.0)
    with np.errstate(divide="ignore"):
        out = np.log(np.sum(np.exp(x - safe), axis=axis, keepdims=True)) + safe
    out = np.where(np.isposinf(m), np.inf, out)
    return np.squeeze(out, axis=axis)
