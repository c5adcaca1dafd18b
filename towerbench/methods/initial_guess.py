"""A timed route through each drone's targets, used to start the optimizer.

Straight legs at a cruise speed, detoured around obstacles they pass too close to, each
target reached early in its window and held for the dwell, then home. The result is a
piecewise-linear timed path; the optimizer turns it into knots.
"""

from __future__ import annotations

import numpy as np

from towerbench.scenarios import Scenario


def _too_close(scn: Scenario, pts: np.ndarray, margin: float):
    """(index of the first sample inside an obstacle inflated by ``margin``, that obstacle) or None."""
    for o in scn.obstacles:
        d = o.signed_distance_faces(pts)
        hit = np.nonzero(d > -margin)[0]
        if hit.size:
            return int(hit[np.argmax(d[hit])]), o
    return None


def _leg_points(a: np.ndarray, b: np.ndarray, step: float = 0.1) -> np.ndarray:
    """Points every ``step`` metres along the straight leg from a to b, both ends included."""
    n = max(2, int(np.ceil(np.linalg.norm(b - a) / step)) + 1)
    return a + np.linspace(0, 1, n)[:, None] * (b - a)


def detour(scn: Scenario, a: np.ndarray, b: np.ndarray, margin: float, depth: int = 4) -> list[np.ndarray]:
    """Points from a to b (both included) whose straight legs keep ``margin`` from every obstacle, if found."""
    if depth == 0:
        return [a, b]
    pts = _leg_points(a, b)
    hit = _too_close(scn, pts, margin)
    if hit is None:
        return [a, b]
    k, obs = hit
    q, c = pts[k], obs.center
    lo, hi = scn.workspace.vertices.min(axis=0), scn.workspace.vertices.max(axis=0)
    side = np.array([q[0] - c[0], q[1] - c[1], 0.0])
    if np.linalg.norm(side) < 1e-6:
        side = np.cross(b - a, [0.0, 0.0, 1.0])
    side /= max(np.linalg.norm(side), 1e-9)
    candidates = []
    steps = np.arange(0.25, 12.0, 0.25)
    for direction in (side, -side, np.array([0.0, 0.0, 1.0])):
        # the first step along the direction that clears every obstacle by 1.2 margins
        P = np.clip(q + steps[:, None] * direction, lo + margin, hi - margin)
        clear = np.ones(len(P), bool)
        for o in scn.obstacles:
            clear &= o.signed_distance_faces(P) <= -1.2 * margin
        first = np.flatnonzero(clear)
        if first.size:
            candidates.append(P[first[0]])
    best = None
    for p in candidates:
        route = detour(scn, a, p, margin, depth - 1)[:-1] + detour(scn, p, b, margin, depth - 1)
        length = sum(np.linalg.norm(route[i + 1] - route[i]) for i in range(len(route) - 1))
        if best is None or length < best[0]:
            best = (length, route)
    return best[1] if best else [a, b]


def _jittered(region, rng, jitter_m: float) -> np.ndarray:
    """The region's centre moved by a seeded offset of up to ``jitter_m`` per axis, kept 0.2 m inside."""
    c = region.center
    if rng is None or jitter_m <= 0:
        return c
    off = rng.uniform(-jitter_m, jitter_m, 3)
    for _ in range(6):
        if region.contains((c + off)[None], margin=0.2)[0]:
            return c + off
        off = off / 2
    return c


def timed_route(scn: Scenario, drone: int, *, cruise_mps: float, margin_m: float, hold_extra_s: float = 2.0,
                rng: np.random.Generator | None = None, jitter_m: float = 0.0):
    """Timed path nodes (times (n,), points (n, 3)) for ``drone`` (1-based).

    With ``rng`` the route is a seeded variant: each target is aimed at a point up to
    ``jitter_m`` from its centre, and the cruise speed is scaled by a factor in [0.8, 1.2].
    """
    p = scn.params
    pos = scn.home_of(drone).start.astype(float)
    times, pts = [0.0], [pos]
    t = 0.0
    if rng is not None:
        cruise_mps = cruise_mps * rng.uniform(0.8, 1.2)
    stops = [(_jittered(tg.region, rng, jitter_m), tg.window_s, p.dwell_s + hold_extra_s) for tg in scn.route(drone)]
    home = scn.home_of(drone)
    stops.append((home.start.astype(float), home.window_s, np.inf))
    for goal, (wa, wb), hold in stops:
        legs = detour(scn, pos, goal, margin_m)
        lens = np.array([np.linalg.norm(legs[i + 1] - legs[i]) for i in range(len(legs) - 1)])
        L = float(lens.sum())
        latest = wb - p.dwell_s - 0.5 if np.isfinite(hold) else wb - 1.0
        arrive = max(t + L / cruise_mps, wa + 0.5)
        if arrive > latest:  # hurry, but not beyond what the bounds allow
            arrive = max(latest, t + L / (0.8 * p.v_max))
        frac = np.concatenate([[0.0], np.cumsum(lens)]) / max(L, 1e-9)
        for f, q in zip(frac[1:], legs[1:]):
            times.append(t + f * (arrive - t))
            pts.append(q)
        depart = min(arrive + hold, p.T) if np.isfinite(hold) else p.T
        depart = min(depart, wb - 0.25) if np.isfinite(hold) else depart
        if depart > arrive:
            times.append(depart)
            pts.append(goal)
        t, pos = max(depart, arrive), goal
    times, pts = np.array(times), np.array(pts)
    if times[-1] < p.T:
        times, pts = np.append(times, p.T), np.vstack([pts, pts[-1]])
    return times, pts


def knot_guess(scn: Scenario, knot_t: np.ndarray, *, cruise_mps: float, margin_m: float, seed: int = 0,
               jitter_m: float = 0.0, attempt: int = 0) -> np.ndarray:
    """Knot states (n_drones, 3 axes, 3 [p, v, a], K) from the timed routes.

    Seed 0 is the plain route; any other seed a seeded variant of it (``timed_route``), so the
    optimizer starts elsewhere and the seeds of a sweep are replicates of the method. A restart
    (``attempt`` > 0) is a variant drawn from (seed, attempt), seed 0 included.
    """
    K = knot_t.size
    out = np.zeros((scn.n_drones, 3, 3, K))
    dt = knot_t[1] - knot_t[0]
    vlim, alim = 0.9 * scn.params.v_max, 0.9 * scn.params.a_max
    rng = np.random.default_rng([seed, attempt]) if attempt else np.random.default_rng(seed) if seed else None
    for d in range(scn.n_drones):
        times, pts = timed_route(scn, d + 1, cruise_mps=cruise_mps, margin_m=margin_m, rng=rng, jitter_m=jitter_m)
        for j in range(3):
            pj = np.interp(knot_t, times, pts[:, j])
            vj = np.clip(np.gradient(pj, dt), -vlim, vlim)
            vj[0] = vj[-1] = 0.0
            aj = np.clip(np.gradient(vj, dt), -alim, alim)
            aj[0] = aj[-1] = 0.0
            out[d, j] = pj, vj, aj
    return out
