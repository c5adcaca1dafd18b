"""The kinodynamic RRT* baseline: steering in closed form, determinism per seed, harness checks."""

import sys

import numpy as np
import pytest

from conftest import ROOT
from forked import run_py
from towerbench.dynamics import double_integrator as di

P0, V0, P1, V1 = np.array([0.0, 1, 2]), np.array([0.5, 0, -0.3]), np.array([4.0, -1, 3]), np.array([0.0, 0.2, 0])


def test_cubic_meets_both_states():
    tau = 2.3
    c2, c3 = di.coefficients(P0, V0, P1, V1, tau)
    p, v, a = di.sample(P0, V0, c2, c3, np.array([0.0, tau]))
    assert np.allclose(p, [P0, P1]) and np.allclose(v, [V0, V1])


def test_cost_formula_matches_the_integral_and_tau_star_is_the_minimum():
    rho = 0.7
    for tau in (0.8, 2.0, 5.0):
        c2, c3 = di.coefficients(P0, V0, P1, V1, tau)
        t = np.linspace(0, tau, 20001)
        _, _, a = di.sample(P0, V0, c2, c3, t)
        numeric = tau + rho * np.trapezoid(np.sum(a**2, axis=1), t)
        assert di.cost(P0, V0, P1, V1, tau, rho) == pytest.approx(numeric, rel=1e-6)
        assert tau + rho * di.effort(c2, c3, tau) == pytest.approx(numeric, rel=1e-6)
    ts = di.optimal_time(P0, V0, P1, V1, rho)
    grid = np.linspace(0.2, 20, 5000)
    best = grid[np.argmin([di.cost(P0, V0, P1, V1, g, rho) for g in grid])]
    assert ts == pytest.approx(best, abs=0.01)
    assert di.optimal_time(P0, V0, P0, V0 * 0, rho) > 0 or np.allclose(V0, 0)
    assert di.optimal_time(P0, np.zeros(3), P0, np.zeros(3), rho) == 0.0


def test_extrema_are_exact():
    tau = 3.0
    c2, c3 = di.coefficients(P0, V0, P1, V1, tau)
    vmax, amax = di.extrema(V0, c2, c3, tau)
    _, v, a = di.sample(P0, V0, c2, c3, np.linspace(0, tau, 100001))
    assert np.allclose(vmax, np.abs(v).max(axis=0), atol=1e-6)
    assert np.allclose(amax, np.abs(a).max(axis=0), atol=1e-6)


def _run(tmp, seed, extra=()):
    # fresh interpreters: forks of one process would share OMPL's random state, and hide a seed not passed on
    proc = run_py([sys.executable, "-m", "towerbench", "scenario=power_tower_2d4t_short", "method=rrtstar",
                   f"seed={seed}", "method.motion_checks_per_leg=300", f"runs_dir={tmp}", *extra],
                  cwd=ROOT, capture_output=True, text=True, timeout=600, fresh=True)
    assert proc.returncode in (0, 3), proc.stderr[-2000:]
    run = next((tmp / "power_tower_2d4t_short" / "rrtstar").glob(f"seed{seed}-*/trajectory.csv"))
    return run.read_text(), run.parent


@pytest.mark.slow
def test_deterministic_per_seed_and_checked_by_the_harness(tmp_path):
    import json

    a, run_a = _run(tmp_path / "a", 0)
    b, _ = _run(tmp_path / "b", 0)
    c, _ = _run(tmp_path / "c", 1)
    assert a == b  # same seed, fresh processes: the same trajectory
    assert a != c  # another seed explores differently
    row = json.loads((run_a / "result.json").read_text())
    assert row["status"] in ("solved", "approximate")
    assert "Exact solution" in row["solver_status"] or "Approximate solution" in row["solver_status"]
    # the same harness metrics as every method, computed from the trajectory
    for key in ("robustness", "min_separation_m", "min_clearance_m", "energy_J", "max_abs_ax_mps2"):
        assert row[key] is not None
    assert row["within_bounds"] and row["in_workspace"] and row["collision_free"]
    assert row["min_separation_m"] >= 3.0  # the space-time corridors
    if row["status"] == "approximate":
        assert row["success"] is False  # an approximate solution is not a solution
    # anytime data: each leg's best cost as RRT* improved it, never worse within a leg
    import pandas as pd

    prog = pd.read_csv(run_a / "progress.csv", keep_default_na=False, na_values=[""])
    assert "progress.csv" in row["files"] and len(prog) >= 2 and prog["time_s"].is_monotonic_increasing
    assert prog["claimed_robustness"].isna().all() and prog["best_cost"].gt(0).all()
    assert prog["phase"].str.fullmatch(r"d\d+ leg \d+( re-planned \d+)?").all()
    for _, leg in prog.groupby("phase"):
        assert leg["best_cost"].is_monotonic_decreasing
    assert prog["phase"].str.startswith("d1 leg 1").any() and prog["phase"].str.startswith("d2 ").any()


def _straight_leg(p0, p1, rho=1.0):
    from towerbench.methods.rrtstar import Segment

    z = np.zeros(3)
    tau = di.optimal_time(p0, z, p1, z, rho)
    c2, c3 = di.coefficients(p0, z, p1, z, tau)
    return [Segment(0.0, tau, np.asarray(p0, float), z.copy(), c2, c3)], tau


def test_a_leg_waits_for_an_earlier_drone_and_holds_its_target_until_the_window_opens():
    from towerbench.methods.rrtstar import KinodynamicRRTStar

    m = KinodynamicRRTStar()
    tgrid = np.linspace(0.0, 60.0, 1201)
    start, goal = np.array([0.0, 0.0, 5.0]), np.array([10.0, 0.0, 5.0])
    leg, tau = _straight_leg(start, goal)
    state = np.concatenate([start, np.zeros(3)])
    # an earlier drone hovers on the straight line until t = 8 s, then leaves far away
    other = np.where((tgrid < 8.0)[:, None], [5.0, 0.0, 5.0], [5.0, 30.0, 5.0])
    alone = m._schedule(tgrid, state, leg, 0.0, 0.0, 40.0, 1.5, [], 3.3)
    assert alone.wait == 0.0
    timed = m._schedule(tgrid, state, leg, 0.0, 0.0, 40.0, 1.5, [other], 3.3)
    assert timed.min_sep >= 3.3
    assert timed.wait > 0 and timed.wait % m.wait_step_s == 0
    # without the wait the same leg comes closer than delta_min + margin
    assert alone.min_sep == np.inf
    from towerbench.methods.rrtstar import _min_separation
    assert _min_separation(alone.segments, tgrid, 0.0, alone.t_end, alone.end_state, [other]) < 3.3
    # a target whose window opens at 20 s: the drone arrives early and holds it from 20 s for the dwell
    early = m._schedule(tgrid, state, leg, 0.0, 20.0, 40.0, 1.5, [], 3.3)
    assert tau < 20.0 and early.t_end == pytest.approx(21.5)
    # a wait that would miss the window's latest arrival is not taken: the best separation instead
    late = m._schedule(tgrid, state, leg, 0.0, 0.0, tau + 1.0, 1.5, [other], 3.3)
    assert late.wait <= 1.0 and late.min_sep < 3.3


@pytest.mark.slow
def test_the_fleet_of_four_is_coordinated_and_every_leg_keeps_its_ompl_outcome(tmp_path):
    import json

    # a third of the default budget: the coordination is the same, the legs cheaper (the committed paper rows
    # have this run at the default budget, re-judged by check_runs --rejudge); 300 checks per leg leave d4's
    # first leg approximate and the mission unmet
    proc = run_py([sys.executable, "-m", "towerbench", "scenario=power_tower_4d8t", "method=rrtstar", "seed=0",
                   "method.motion_checks_per_leg=500", f"runs_dir={tmp_path}"], cwd=ROOT, capture_output=True,
                  text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-2000:]
    row = json.loads(next(tmp_path.glob("power_tower_4d8t/rrtstar/seed0-*/result.json")).read_text())
    assert row["success"] is True and row["status"] == "solved"  # judged by the harness, 4 drones, 8 targets
    assert row["min_separation_m"] >= 3.0 and row["robustness"] > 0
    status = row["solver_status"]
    assert status.startswith("priority order ")
    for d in range(1, 5):
        for k in range(1, 4):
            assert f"d{d} leg {k}: " in status  # OMPL's outcome, per leg
    assert "waits" in status  # at least one leg waited for an earlier drone
