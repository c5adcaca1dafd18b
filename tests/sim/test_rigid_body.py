"""The scalar quadrotor derivative (towerbench/sim/rigid_body.py) against RotorPy's own ``_s_dot_fn``."""

import numpy as np
import pytest

from towerbench.sim.rigid_body import pushed_multirotor
from towerbench.sim.vehicle import F450
from tracked_circle import fly_circle, hover_state


def _vehicle(params=F450, cls=None, **kw):
    return (cls or pushed_multirotor())(params, initial_state=hover_state(), control_abstraction="cmd_motor_speeds",
                                        **kw)


def _random_state(rng):
    """Any state RotorPy takes: far from hover, tilted, spinning, in wind, the quaternion not of unit norm."""
    return np.concatenate([rng.normal(size=3) * 10, rng.normal(size=3) * 4, rng.normal(size=4),
                           rng.normal(size=3) * 3, rng.normal(size=3) * 5, rng.uniform(0, 800, 4)])


@pytest.mark.parametrize("aero", [True, False])
@pytest.mark.parametrize("k_flap", [0.0, 4e-4])
def test_the_derivative_is_rotorpys_to_rounding_on_random_states(aero, k_flap):
    veh = _vehicle({**F450, "k_flap": k_flap}, aero=aero)
    rng = np.random.default_rng(7)
    for _ in range(500):
        s, cmd = _random_state(rng), rng.uniform(0, 800, 4)
        veh.f_ext = rng.normal(size=3) * 5
        ours, theirs = veh._s_dot_fn(0.0, s, cmd), veh.rotorpy_s_dot(0.0, s, cmd)
        assert ours.shape == theirs.shape == (20,)
        np.testing.assert_allclose(ours, theirs, rtol=1e-11, atol=1e-11 * np.max(np.abs(theirs)))


def test_a_tracked_flight_integrates_to_rotorpys_path():
    """600 control steps of RotorPy's SE3 controller tracking a climbing circle under a push and wind: RotorPy's
    RK45 over the scalar derivative flies the path it flies over RotorPy's."""
    from rotorpy.controllers.quadrotor_control import SE3Control

    ctl = SE3Control(F450)
    paths = [fly_circle(_vehicle(cls=cls, aero=True), ctl.update)
             for cls in (pushed_multirotor(), pushed_multirotor(scalar=False))]
    ours, theirs = paths
    assert np.ptp(theirs[:, 0]) > 2.0 and np.ptp(theirs[:, 2]) > 2.0  # it flew the circle and climbed
    scale = np.max(np.abs(theirs), axis=0)  # each state's own size over the flight
    assert np.max(np.abs(ours - theirs) / scale) < 1e-12


def test_with_rotorpys_ground_model_the_vehicle_is_rotorpys():
    veh = _vehicle(aero=True, enable_ground=True)
    s, cmd = np.concatenate([[0.0, 0.0, 0.0005], np.zeros(3), [0, 0, 0, 1.0], np.zeros(6), np.full(4, 100.0)]), \
        np.full(4, 100.0)
    veh.f_ext = np.zeros(3)
    ground = veh._s_dot_fn(0.0, s, cmd)
    np.testing.assert_array_equal(ground, veh.rotorpy_s_dot(0.0, s, cmd))
    assert ground[5] == pytest.approx(0.0)  # on the ground, RotorPy's normal force holds the weight


def test_a_vehicle_it_does_not_model_is_refused_by_name():
    veh = _vehicle()
    veh.drag_matrix = veh.drag_matrix + 0.01
    from towerbench.sim.rigid_body import _terms

    with pytest.raises(ValueError, match=r"diagonal drag_matrix \(got \[\["):
        _terms(veh)
