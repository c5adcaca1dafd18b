"""Closed-form jerk-optimal primitive per axis (Mueller, Hehn, D'Andrea, IEEE T-RO 31(6), 2015).

Per axis, with start state (p0, v0, a0) and duration T, the primitive is

    p(t) = alpha/120 t^5 + beta/24 t^4 + gamma/6 t^3 + a0/2 t^2 + v0 t + p0
    v(t) = alpha/24 t^4 + beta/6 t^3 + gamma/2 t^2 + a0 t + v0
    a(t) = alpha/6 t^3 + beta/2 t^2 + gamma t + a0
    j(t) = alpha/2 t^2 + beta t + gamma

(the paper's eq. 2 prints ``a0 t^2`` without the 1/2; the 1/2 is right). The coefficients
minimise the integral of j^2 for a fixed end state or with the end velocity and/or
acceleration left free (Mueller 2015, Sec. III and Appendix A). All functions broadcast
over leading axes, so one call handles every axis and every segment.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np


class EndState(enum.Enum):
    """Which components of the end state are fixed; the others are free (optimal)."""

    PVA = "pva"  # position, velocity and acceleration fixed
    PV = "pv"  # end acceleration free
    PA = "pa"  # end velocity free
    P = "p"  # end velocity and acceleration free
    VA = "va"  # end position free
    V = "v"
    A = "a"


def jerk_coefficients(
    p0, v0, a0, T, pf=None, vf=None, af=None, end: EndState | str = EndState.PVA
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Return (alpha, beta, gamma) of the jerk-optimal primitive.

    Arrays broadcast; ``T`` must be > 0. Components not fixed by ``end`` are ignored.
    """
    end = EndState(end)
    p0, v0, a0, T = (np.asarray(x, dtype=float) for x in (p0, v0, a0, T))
    if np.any(T <= 0):
        raise ValueError(f"primitive duration T must be > 0 (got {T})")
    zero = np.zeros(np.broadcast(p0, v0, a0, T).shape)
    dp = (np.asarray(pf, float) - (p0 + v0 * T + a0 * T**2 / 2)) if pf is not None else zero
    dv = (np.asarray(vf, float) - (v0 + a0 * T)) if vf is not None else zero
    da = (np.asarray(af, float) - a0) if af is not None else zero
    need = {"p": dp is not zero, "v": dv is not zero, "a": da is not zero}
    for comp in end.value:
        if not need[comp]:
            raise ValueError(f"end state {end.value!r} needs the end {comp!r} component")
    T2, T3, T4, T5 = T**2, T**3, T**4, T**5
    if end is EndState.PVA:
        alpha = (720 * dp - 360 * T * dv + 60 * T2 * da) / T5
        beta = (-360 * T * dp + 168 * T2 * dv - 24 * T3 * da) / T5
        gamma = (60 * T2 * dp - 24 * T3 * dv + 3 * T4 * da) / T5
    elif end is EndState.PV:
        alpha = (320 * dp - 120 * T * dv) / T5
        beta = (-200 * T * dp + 72 * T2 * dv) / T5
        gamma = (40 * T2 * dp - 12 * T3 * dv) / T5
    elif end is EndState.PA:
        alpha = (90 * dp - 15 * T2 * da) / (2 * T5)
        beta = (-90 * T * dp + 15 * T3 * da) / (2 * T5)
        gamma = (30 * T2 * dp - 3 * T4 * da) / (2 * T5)
    elif end is EndState.P:
        alpha = 20 * dp / T5
        beta = -20 * dp / T4
        gamma = 10 * dp / T3
    elif end is EndState.VA:
        alpha = zero
        beta = (-12 * dv + 6 * T * da) / T3
        gamma = (6 * T * dv - 2 * T2 * da) / T3 + zero
    elif end is EndState.V:
        alpha = zero
        beta = -3 * dv / T3
        gamma = 3 * dv / T2
    else:  # EndState.A
        alpha = zero
        beta = zero
        gamma = da / T
    return np.asarray(alpha), np.asarray(beta), np.asarray(gamma)


@dataclass(frozen=True)
class Primitive:
    """One jerk-optimal segment per axis: start state and coefficients, all shaped like each other."""

    p0: np.ndarray
    v0: np.ndarray
    a0: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    gamma: np.ndarray
    duration: np.ndarray

    @classmethod
    def between(cls, p0, v0, a0, T, pf=None, vf=None, af=None, end=EndState.PVA) -> "Primitive":
        al, be, ga = jerk_coefficients(p0, v0, a0, T, pf, vf, af, end)
        arr = [np.asarray(x, float) for x in (p0, v0, a0)]
        return cls(*arr, al, be, ga, np.asarray(T, float))

    def sample(self, t) -> dict[str, np.ndarray]:
        """Position, velocity, acceleration and jerk at times ``t`` (seconds from the segment start).

        ``t`` broadcasts against the coefficient arrays: pass ``t[..., None]`` to sample many
        times for coefficient arrays of shape (n,).
        """
        t = np.asarray(t, float)
        al, be, ga, a0, v0, p0 = self.alpha, self.beta, self.gamma, self.a0, self.v0, self.p0
        return {
            "p": al / 120 * t**5 + be / 24 * t**4 + ga / 6 * t**3 + a0 / 2 * t**2 + v0 * t + p0,
            "v": al / 24 * t**4 + be / 6 * t**3 + ga / 2 * t**2 + a0 * t + v0,
            "a": al / 6 * t**3 + be / 2 * t**2 + ga * t + a0,
            "j": al / 2 * t**2 + be * t + ga,
        }

    def cost(self) -> np.ndarray:
        """Integral of j(t)^2 over the segment (closed form)."""
        al, be, ga, T = self.alpha, self.beta, self.gamma, self.duration
        return ga**2 * T + be * ga * T**2 + (be**2 + al * ga) / 3 * T**3 + al * be / 4 * T**4 + al**2 / 20 * T**5


def segment_extrema(prim: Primitive) -> dict[str, np.ndarray]:
    """Exact max |v| and max |a| of each segment over [0, duration], from the roots of a and j.

    Acceleration is cubic, so its extrema lie at the ends or at roots of the quadratic jerk;
    velocity is quartic, so its extrema lie at the ends or at roots of the cubic acceleration.
    Works elementwise on flattened coefficient arrays.
    """
    flat = {k: np.ravel(np.broadcast_to(getattr(prim, k), np.broadcast(*[getattr(prim, n) for n in
            ("p0", "v0", "a0", "alpha", "beta", "gamma", "duration")]).shape))
            for k in ("p0", "v0", "a0", "alpha", "beta", "gamma", "duration")}
    n = flat["duration"].size
    vmax = np.empty(n)
    amax = np.empty(n)
    for i in range(n):
        al, be, ga, a0, T = (flat[k][i] for k in ("alpha", "beta", "gamma", "a0", "duration"))
        seg = Primitive(*(np.asarray(flat[k][i]) for k in ("p0", "v0", "a0", "alpha", "beta", "gamma", "duration")))
        ta = _roots_in([al / 2, be, ga], T)
        tv = _roots_in([al / 6, be / 2, ga, a0], T)
        ts_a = np.concatenate([[0.0, T], ta])
        ts_v = np.concatenate([[0.0, T], tv])
        amax[i] = np.max(np.abs(seg.sample(ts_a)["a"]))
        vmax[i] = np.max(np.abs(seg.sample(ts_v)["v"]))
    shape = np.broadcast(prim.duration, prim.alpha).shape
    return {"v": vmax.reshape(shape), "a": amax.reshape(shape)}


def _roots_in(coeffs, T) -> np.ndarray:
    c = np.trim_zeros(np.asarray(coeffs, float), "f")
    if c.size <= 1:
        return np.empty(0)
    r = np.roots(c)
    r = r[np.abs(r.imag) < 1e-9].real
    return r[(r > 0) & (r < T)]


def sample_piecewise(knot_t, p, v, a, t) -> dict[str, np.ndarray]:
    """Sample a chain of fixed-end (PVA) primitives through knots.

    ``knot_t`` shape (K,), increasing; ``p, v, a`` shape (..., K) (for example (drones, 3, K));
    ``t`` shape (M,) inside [knot_t[0], knot_t[-1]]. Returns arrays shaped (..., M).
    """
    knot_t = np.asarray(knot_t, float)
    t = np.asarray(t, float)
    seg = np.clip(np.searchsorted(knot_t, t, side="right") - 1, 0, len(knot_t) - 2)
    tau = t - knot_t[seg]
    T = np.diff(knot_t)[seg]
    prim = Primitive.between(p[..., seg], v[..., seg], a[..., seg], T,
                             p[..., seg + 1], v[..., seg + 1], a[..., seg + 1])
    return prim.sample(tau)
