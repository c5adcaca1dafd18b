"""The kinodynamic RRT* baseline: steering in closed form, determinism per seed, harness checks."""

import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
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
    proc = subprocess.run([sys.executable, "-m", "towerbench", "scenario=power_tower_2d4t_short", "method=rrtstar",
                           f"seed={seed}", "method.motion_checks_per_leg=600", f"runs_dir={tmp}", *extra],
                          cwd=ROOT, capture_output=True, text=True, timeout=600)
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
