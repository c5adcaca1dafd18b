"""Knot chains of jerk-optimal primitives as linear maps: samples, Bernstein hulls and jerk of every segment.

A chain stores, per drone and axis, the knot states in one block ``[p(K), v(K), a(K)]``. Between
two knots the fixed-end primitive is linear in the six end states (p0, v0, a0, p1, v1, a1), so
positions, velocities, accelerations and jerks at any time, and the Bernstein coefficients of a
segment's velocity (degree 4) and acceleration (degree 3), are fixed sparse linear maps of the
block. The planner and the replanner build their problems from these maps.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import scipy.sparse

from towerbench.dynamics.primitive import Primitive, sample_piecewise


def segment_weights(h: float, taus, what: str) -> np.ndarray:
    """Weights (len(taus), 6) of (p0, v0, a0, p1, v1, a1) giving ``what`` ("p", "v", "a", "j") at taus in a segment of length h."""
    E = np.eye(6)
    prim = Primitive.between(E[0], E[1], E[2], h, E[3], E[4], E[5])
    W = prim.sample(np.asarray(taus, float)[:, None])[what]
    W[np.abs(W) < 1e-12] = 0.0  # round-off would make the sparse problem dense
    return W


def bernstein_weights(h: float, degree: int, what: str, u0: float, u1: float) -> np.ndarray:
    """Weights (degree+1, 6) of the Bernstein coefficients of ``what`` on [u0 h, u1 h] of a segment."""
    s = np.linspace(0.0, 1.0, degree + 1)
    B = np.array([[math.comb(degree, i) * sj**i * (1 - sj) ** (degree - i) for i in range(degree + 1)] for sj in s])
    W = np.linalg.solve(B, segment_weights(h, h * (u0 + s * (u1 - u0)), what))
    W[np.abs(W) < 1e-10] = 0.0
    return W


def hull_weights(h: float, splits: int) -> tuple[np.ndarray, np.ndarray]:
    """Bernstein coefficients of v (degree 4) and a (degree 3) on ``splits`` sub-intervals of a segment.

    Returns the stacked (rows, 6) weights and each row's kind ("v" or "a"): bounding every
    coefficient bounds |v| <= v_max and |a| <= a_max on the whole segment (convex-hull property).
    """
    W, kinds = [], []
    u = np.linspace(0.0, 1.0, splits + 1)
    for u0, u1 in zip(u[:-1], u[1:]):
        for degree, what in ((4, "v"), (3, "a")):
            W.append(bernstein_weights(h, degree, what, u0, u1))
            kinds += [what] * (degree + 1)
    return np.vstack(W), np.array(kinds)


def jerk_weights(h: float) -> np.ndarray:
    """(3, 6) weights whose squared outputs sum to the integral of jerk^2 over a segment (3-point Gauss, exact)."""
    gx, gw = np.polynomial.legendre.leggauss(3)
    return segment_weights(h, h * (gx + 1) / 2, "j") * np.sqrt(gw * h / 2)[:, None]


def segment_columns(s: int, K: int) -> list[int]:
    """Columns of (p_s, v_s, a_s, p_s+1, v_s+1, a_s+1) in one drone-axis block [p(K), v(K), a(K)]."""
    return [s, K + s, 2 * K + s, s + 1, K + s + 1, 2 * K + s + 1]


def sample_map(h: float, tau: np.ndarray, seg: np.ndarray, K: int, what: str) -> scipy.sparse.csc_matrix:
    """Sparse (M, 3K) map from one drone-axis block of knots to ``what`` at M samples (segment seg, offset tau)."""
    W = segment_weights(h, tau, what)
    cols = np.array([segment_columns(int(s), K) for s in seg]).reshape(len(tau), 6)
    rows = np.repeat(np.arange(len(tau)), 6)
    m = scipy.sparse.csc_matrix((W.ravel(), (rows, cols.ravel())), shape=(len(tau), 3 * K))
    m.eliminate_zeros()
    return m


def per_segment(W: np.ndarray, K: int) -> scipy.sparse.csc_matrix:
    """Sparse ((K-1) r, 3K) map applying the (r, 6) segment weights W to every segment of a drone-axis block."""
    r = W.shape[0]
    rows = np.arange((K - 1) * r).repeat(6)
    cols = np.concatenate([np.tile(segment_columns(s, K), r) for s in range(K - 1)])
    vals = np.tile(W.ravel(), K - 1)
    m = scipy.sparse.csc_matrix((vals, (rows, cols)), shape=((K - 1) * r, 3 * K))
    m.eliminate_zeros()
    return m


def to_dm(m) -> ca.DM:
    """A CasADi sparse matrix from a SciPy sparse one (duplicates summed)."""
    m = scipy.sparse.csc_matrix(m)
    m.sum_duplicates()
    m.sort_indices()
    return ca.DM(ca.Sparsity(m.shape[0], m.shape[1], m.indptr.tolist(), m.indices.tolist()), m.data.tolist())


def sample_chain(knot_t: np.ndarray, knots: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions, velocities and accelerations, each (n_drones, len(t), 3), of the knot chains ``knots``.

    ``knots`` is (n_drones, 3 axes, 3 states (p, v, a), K) at the increasing times ``knot_t`` (K,);
    every planner that optimises knots samples its plan here, on the scenario's Ts grid.
    """
    s = [sample_piecewise(knot_t, knots[d, :, 0], knots[d, :, 1], knots[d, :, 2], t) for d in range(knots.shape[0])]
    return tuple(np.stack([si[k].T for si in s]) for k in ("p", "v", "a"))
