"""Optimal connection of a double integrator per axis (Webb and van den Berg, ICRA 2013).

Cost of reaching (p1, v1) from (p0, v0) in time tau with acceleration a(t):
J = tau + rho * integral ||a||^2 dt. For a fixed tau the optimal a(t) is linear, p(t) cubic:

    p(t) = p0 + v0 t + c2 t^2 + c3 t^3,   c2 = (3 dp - dv tau) / tau^2,  c3 = (dv tau - 2 dp) / tau^3
    dp = p1 - p0 - v0 tau,  dv = v1 - v0

and its cost is J(tau) = tau + rho (12 A / tau^3 - 12 B / tau^2 + 4 C / tau), with
A = sum (p1 - p0)^2, B = sum (p1 - p0).(v0 + v1), C = sum (v0^2 + v0 v1 + v1^2). The free
final time tau* is the positive root of J'(tau) = 0, that is of the quartic
tau^4 - 4 rho C tau^2 + 24 rho B tau - 36 rho A = 0, with the least cost.
"""

from __future__ import annotations

import numpy as np


def _abc(p0, v0, p1, v1):
    P = np.asarray(p1, float) - np.asarray(p0, float)
    v0, v1 = np.asarray(v0, float), np.asarray(v1, float)
    return float(P @ P), float(P @ (v0 + v1)), float(v0 @ v0 + v0 @ v1 + v1 @ v1)


def cost(p0, v0, p1, v1, tau: float, rho: float) -> float:
    A, B, C = _abc(p0, v0, p1, v1)
    return tau + rho * (12 * A / tau**3 - 12 * B / tau**2 + 4 * C / tau)


def optimal_time(p0, v0, p1, v1, rho: float) -> float:
    """tau* minimising J(tau); 0 when the two states coincide."""
    A, B, C = _abc(p0, v0, p1, v1)
    if A < 1e-18 and C < 1e-18:
        return 0.0
    roots = np.roots([1.0, 0.0, -4 * rho * C, 24 * rho * B, -36 * rho * A])
    taus = [r.real for r in roots if abs(r.imag) < 1e-8 * max(1.0, abs(r)) and r.real > 1e-9]
    if not taus:  # J decreases without bound only if nothing is to be done
        return 0.0
    return min(taus, key=lambda t: cost(p0, v0, p1, v1, t, rho))


def coefficients(p0, v0, p1, v1, tau: float):
    """(c2, c3), each shaped like p0, of the cubic reaching (p1, v1) at tau."""
    p0, v0, p1, v1 = (np.asarray(x, float) for x in (p0, v0, p1, v1))
    dp = p1 - p0 - v0 * tau
    dv = v1 - v0
    return (3 * dp - dv * tau) / tau**2, (dv * tau - 2 * dp) / tau**3


def sample(p0, v0, c2, c3, t):
    """Positions, velocities, accelerations at times t (shape (n,)) -> each (n, 3)."""
    t = np.asarray(t, float)[:, None]
    p = p0 + v0 * t + c2 * t**2 + c3 * t**3
    v = v0 + 2 * c2 * t + 3 * c3 * t**2
    a = 2 * c2 + 6 * c3 * t
    return p, v, a


def effort(c2, c3, tau: float) -> float:
    """integral ||a||^2 dt of the cubic over [0, tau]."""
    return float(np.sum(4 * c2**2 * tau + 12 * c2 * c3 * tau**2 + 12 * c3**2 * tau**3))


def extrema(v0, c2, c3, tau: float):
    """Max |v| and max |a| per axis over [0, tau] (a is linear; v has one vertex)."""
    a_max = np.maximum(np.abs(2 * c2), np.abs(2 * c2 + 6 * c3 * tau))
    ends = np.maximum(np.abs(v0), np.abs(v0 + 2 * c2 * tau + 3 * c3 * tau**2))
    with np.errstate(divide="ignore", invalid="ignore"):
        tv = np.where(np.abs(c3) > 1e-12, -c2 / (3 * c3), -1.0)
    inside = (tv > 0) & (tv < tau)
    vv = np.abs(v0 + 2 * c2 * tv + 3 * c3 * tv**2)
    return np.where(inside, np.maximum(ends, vv), ends), a_max
