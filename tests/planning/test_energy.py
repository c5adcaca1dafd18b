"""Energy: the momentum-theory power model, and the energy-aware variant of the planner."""

import numpy as np
import pytest

from conftest import load_scenario
from towerbench.metrics.energy import G, QuadrotorEnergyModel, energy_profile


def test_hover_power_by_hand():
    m = QuadrotorEnergyModel()
    T = 1.5 * G
    A = 4 * np.pi * 0.127**2
    want = T * np.sqrt(T / (2 * 1.225 * A)) / 0.6  # T v_h / FM
    assert m.hover_power_W() == pytest.approx(want)
    assert 100 < want < 170  # an F450 hovers on roughly 150 W


def test_climb_costs_more_than_hover_and_descent_less():
    m = QuadrotorEnergyModel()
    hover = m.hover_power_W()
    up = m.power_W(np.array([0, 0, 2.0]), np.zeros(3))
    down = m.power_W(np.array([0, 0, -2.0]), np.zeros(3))
    assert up > hover > down > 0
    # climbing at v_c adds at least the work rate T v_c / FM minus the induced-power saving
    assert up - hover > 0.5 * 1.5 * G * 2.0 / 0.6
    # accelerating needs more thrust, hence more power
    assert m.power_W(np.zeros(3), np.array([2.0, 0, 0])) > hover


def test_energy_of_a_hover_is_power_times_time():
    t = np.linspace(0, 10, 201)
    v = np.zeros((2, t.size, 3))
    P, E = energy_profile(t, v, v)
    assert P.shape == (2, 201)
    assert E == pytest.approx([QuadrotorEnergyModel().hover_power_W() * 10] * 2)


@pytest.mark.slow
def test_energy_aware_variant_adds_the_energy_cost_and_plans():
    from towerbench.methods.stl_planner import STLPlanner
    from towerbench.metrics.checks import evaluate_plan

    scn = load_scenario("power_tower_2d4t_short")
    basic = STLPlanner().plan(scn, seed=0)
    aware = STLPlanner(energy_weight=0.1).plan(scn, seed=0)
    # eq. (4) is one more cost piece (eps = a^2 at the optimum, so no slacks): same variables
    assert "energy" in aware.info["costs"] and "energy" not in basic.info["costs"]
    assert aware.info["n_variables"] == basic.info["n_variables"]
    _, mb = evaluate_plan(scn, basic)
    _, ma = evaluate_plan(scn, aware)
    assert ma["success"] and mb["success"]
    # energies come from the trajectory: positive, per drone, summing to the total
    assert ma["energy_J"] == pytest.approx(ma["energy_J_d1"] + ma["energy_J_d2"])
    assert ma["energy_J"] > 0 and mb["energy_J"] > 0
