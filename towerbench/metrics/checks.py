"""Checks computed by the harness on the dense (Ts-grid) trajectory, never taken from a method.

Every function here reads only the scenario and the sampled trajectory. Missing values are
NaN, never 0: a run without a usable trajectory gets NaN metrics and ``stl_satisfied`` False.
"""

from __future__ import annotations

import math

import numpy as np

from towerbench.contract import PlanResult, Status, Trajectory
from towerbench.metrics.energy import energy_profile
from towerbench.scenarios import Scenario
from towerbench.stl import Signal

BOUND_TOL = 1e-6  # m/s or m/s^2: float round-off allowed on the bounds
FD_TOL = 1e-4  # m/s or m/s^2 on the finite differences: 9-digit positions differenced twice over Ts^2


def consistency(traj: Trajectory, a_max: float) -> dict:
    """Do the positions, velocities and accelerations describe one motion? (finite differences on the Ts grid)

    On each step k -> k+1 of length Ts the trapezoid rule must explain the change:
    ``|p[k+1] - p[k] - Ts (v[k] + v[k+1]) / 2| <= Ts^2 a_max / 4`` (the most a velocity with
    |dv/dt| <= a_max can leave) and ``|v[k+1] - v[k] - Ts (a[k] + a[k+1]) / 2| <= Ts a_max``
    (the most one jump of the acceleration inside a step can leave), per axis. The bounds are
    judged on the positions too: |p[k+1] - p[k]| / Ts is an average velocity and
    |p[k+1] - 2 p[k] + p[k-1]| / Ts^2 an average acceleration, so neither can exceed a true
    bound. A method that exports v and a its positions do not have fails ``consistent``.
    """
    p, v, a, Ts = traj.p, traj.v, traj.a, traj.Ts
    dp = np.diff(p, axis=1)
    rp = np.abs(dp - Ts / 2 * (v[:, 1:] + v[:, :-1]))
    rv = np.abs(np.diff(v, axis=1) - Ts / 2 * (a[:, 1:] + a[:, :-1]))
    fd_v = np.abs(dp / Ts)
    fd_a = np.abs(np.diff(p, n=2, axis=1) / Ts**2) if p.shape[1] > 2 else np.zeros((p.shape[0], 1, 3))
    out = {"consistency_p_m": float(rp.max()) if rp.size else 0.0,
           "consistency_v_mps": float(rv.max()) if rv.size else 0.0,
           "max_fd_v_mps": float(fd_v.max()) if fd_v.size else 0.0,
           "max_fd_a_mps2": float(fd_a.max()) if fd_a.size else 0.0}
    out["consistent"] = bool(out["consistency_p_m"] <= Ts**2 * a_max / 4 + 1e-6
                             and out["consistency_v_mps"] <= Ts * a_max + 1e-6)
    return out


def _point_distance(who: str, p: np.ndarray):
    """FCL's signed distance from an obstacle's FCL object to a point, as ``dist(obj, point)`` (m), for ``who``.

    ``p`` must be finite: FCL crashes on NaN. FCL needs a volume for the drone: the point sits at the centre of
    a sphere of 1 mm, which is added back.
    """
    import fcl

    if not np.all(np.isfinite(p)):
        raise ValueError(f"{who} needs finite positions (got NaN or inf)")
    radius = 1e-3
    req = fcl.DistanceRequest(enable_signed_distance=True)
    sphere = fcl.Sphere(radius)

    def dist(obj, point) -> float:
        probe = fcl.CollisionObject(sphere, fcl.Transform(point))
        return fcl.distance(obj, probe, req, fcl.DistanceResult()) + radius

    return dist


def fcl_clearance(scn: Scenario, p: np.ndarray) -> np.ndarray:
    """FCL signed distance of each drone (a point) to each obstacle: (n_drones, n_obstacles, n_steps).

    Negative inside an obstacle (penetration depth). ``p`` must be finite: FCL crashes on NaN.
    """
    dist = _point_distance("fcl_clearance", p)
    objs = [o.fcl_object() for o in scn.obstacles]
    out = np.empty((p.shape[0], len(objs), p.shape[1]))
    for d in range(p.shape[0]):
        for k in range(p.shape[1]):
            for i, o in enumerate(objs):
                out[d, i, k] = dist(o, p[d, k])
    return out


# FCL's signed distance is accurate to a few 1e-6 m (TOL_OF in harness/judge.py) and the FCL objects are built from
# the vertices of the half-spaces, which carry their rounding (1e-9 m): a point whose half-space bound exceeds the least
# FCL distance found by more than this cannot hold the minimum
PRUNE_MARGIN_M = 1e-3


def fcl_min_clearance(scn: Scenario, p: np.ndarray) -> np.ndarray:
    """The least FCL signed distance to each obstacle over every drone and step: (n_obstacles,).

    The same numbers as ``fcl_clearance(scn, p).min(axis=(0, 2))``, from FCL queries at fewer points. For a
    convex obstacle {x : A x <= b} with unit rows, ``max_i (a_i.x - b_i)`` is a lower bound of the signed
    distance (exact inside, at most the distance outside). The points are queried in the order of that bound
    and the rest skipped once it exceeds the least distance found by ``PRUNE_MARGIN_M``: each minimum is an
    FCL answer at one of the trajectory's points, never the bound.
    """
    dist = _point_distance("fcl_min_clearance", p)
    pts = p.reshape(-1, 3)
    out = np.empty(len(scn.obstacles))
    for i, o in enumerate(scn.obstacles):
        obj = o.fcl_object()
        bound = np.max(pts @ o.A.T - o.b[None, :], axis=1)
        best = math.inf
        for j in np.argsort(bound, kind="stable"):
            if bound[j] > best + PRUNE_MARGIN_M:
                break
            best = min(best, dist(obj, pts[j]))
        out[i] = best
    return out


def _mission_time(scn: Scenario, p: np.ndarray, t: np.ndarray) -> float:
    """Time by which every drone has visited its last target and is back inside its home region."""
    finish = []
    for d in range(scn.n_drones):
        route = scn.route(d + 1)
        start = 0
        for tg in route:
            inside = np.nonzero(tg.region.contains(p[d, start:]))[0]
            if inside.size == 0:
                return math.nan
            start += int(inside[0])
        home = np.nonzero(scn.home_of(d + 1).region.contains(p[d, start:]))[0]
        if home.size == 0:
            return math.nan
        finish.append(t[start + int(home[0])])
    return float(max(finish))


def nan_metrics(scn: Scenario) -> dict:
    """The metrics of a run without a usable trajectory: every key evaluate_trajectory gives, NaN or None.

    The keys come from evaluating the drones held at their starts, so they can never drift apart
    from the real metrics; the values are then blanked (checks None, numbers NaN).
    """
    prm = scn.params
    t = np.linspace(0.0, prm.T, prm.n_steps)
    p = np.repeat(scn.starts[:, None, :], t.size, axis=1)
    m = evaluate_trajectory(scn, Trajectory(t, p, np.zeros_like(p), np.zeros_like(p)))
    out = {k: (None if isinstance(v, bool) else math.nan) for k, v in m.items()}
    out.update(stl_satisfied=False, success=False)
    return out


def evaluate_trajectory(scn: Scenario, traj: Trajectory) -> dict:
    """All metrics of one finite trajectory on the scenario's Ts grid."""
    p, v, a, t = traj.p, traj.v, traj.a, traj.t
    prm = scn.params
    if p.shape[:2] != (scn.n_drones, prm.n_steps) or abs(traj.Ts - prm.Ts) > 1e-9:
        raise ValueError(f"trajectory shape {p.shape} / Ts {traj.Ts} does not match the scenario "
                         f"({scn.n_drones} drones, {prm.n_steps} steps, Ts {prm.Ts})")
    m: dict = {}
    named = scn.mission.named_robustness(Signal(p, prm.Ts))
    m["robustness"] = named.pop("mission")
    m.update({f"robustness_{k}": val for k, val in named.items()})
    m["stl_satisfied"] = bool(m["robustness"] > 0)
    sep = math.inf
    for i in range(scn.n_drones):
        for j in range(i + 1, scn.n_drones):
            sep = min(sep, float(np.linalg.norm(p[i] - p[j], axis=1).min()))
    m["min_separation_m"] = sep if scn.n_drones > 1 else math.nan
    clear = fcl_min_clearance(scn, p)
    for i, o in enumerate(scn.obstacles):
        m[f"clearance_{o.name}_m"] = float(clear[i])
    m["min_clearance_m"] = float(clear.min()) if scn.obstacles else math.nan
    ws = min(float(scn.workspace.signed_distance_faces(p[d]).min()) for d in range(scn.n_drones))
    m["min_workspace_margin_m"] = ws
    for j, ax in enumerate("xyz"):
        m[f"max_abs_v{ax}_mps"] = float(np.abs(v[..., j]).max())
        m[f"max_abs_a{ax}_mps2"] = float(np.abs(a[..., j]).max())
    m.update(consistency(traj, prm.a_max))
    m["collision_free"] = bool(not scn.obstacles or m["min_clearance_m"] > 0)
    m["in_workspace"] = bool(ws >= 0)
    m["separated"] = bool(scn.n_drones < 2 or sep >= prm.delta_min)
    m["within_bounds"] = bool(
        all(m[f"max_abs_v{ax}_mps"] <= prm.v_max + BOUND_TOL for ax in "xyz")
        and all(m[f"max_abs_a{ax}_mps2"] <= prm.a_max + BOUND_TOL for ax in "xyz")
        and m["max_fd_v_mps"] <= prm.v_max + FD_TOL and m["max_fd_a_mps2"] <= prm.a_max + FD_TOL)
    m["energy_proxy_m2ps3"] = float(np.trapezoid(np.sum(a**2, axis=2), t, axis=1).sum())
    power, energy = energy_profile(t, v, a)
    for d in range(scn.n_drones):
        m[f"energy_J_d{d + 1}"] = float(energy[d])
    m["energy_J"] = float(energy.sum())
    m["peak_power_W"] = float(power.max())
    m["path_length_m"] = float(np.linalg.norm(np.diff(p, axis=1), axis=2).sum())
    m["mission_time_s"] = _mission_time(scn, p, t)
    m["end_speed_mps"] = float(np.linalg.norm(v[:, -1], axis=1).max())
    return m


def evaluate_plan(scn: Scenario, result: PlanResult) -> tuple[Status, dict]:
    """(status, metrics) of one plan; the status turns ``invalid_output`` on a non-finite trajectory.

    ``success`` needs the solver to claim a plan *and* every independent check to pass.
    """
    status = result.status
    traj = result.trajectory
    if traj is None:
        return status, nan_metrics(scn)
    if not traj.is_finite():
        return Status.INVALID_OUTPUT, nan_metrics(scn)
    m = evaluate_trajectory(scn, traj)
    m["success"] = bool(status.has_plan and all(m[c] for c in CHECKS))
    return status, m


# every check a plan must pass to be a solution, beside the solver claiming one (Status.has_plan)
CHECKS = ("stl_satisfied", "collision_free", "in_workspace", "separated", "within_bounds", "consistent")


def failed_checks(row: dict) -> list[str]:
    """Why a row is not a solution: the checks its plan failed (by column name), ``no plan`` when there
    was none to check, or ``status <status>`` when every check passed but the method claimed no plan.
    A solution gives []."""
    def passed(v) -> bool:
        return v is True or str(v) in ("True", "true", "1", "1.0")

    if row.get("success") is True or passed(row.get("success")):
        return []
    if all(row.get(c) is None or (isinstance(row.get(c), float) and math.isnan(row[c])) for c in CHECKS[1:]):
        return ["no plan"]
    failed = [c for c in CHECKS if not passed(row.get(c))]
    return failed or [f"status {row.get('status')}"]
