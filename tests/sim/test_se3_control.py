"""The scalar SE(3) controller (towerbench/sim/se3_control.py) against RotorPy's own ``SE3Control.update``."""

import numpy as np
import pytest

from towerbench.sim.rigid_body import pushed_multirotor
from towerbench.sim.se3_control import scalar_se3_control
from towerbench.sim.vehicle import F450, hover_rotor_speed
from tracked_circle import DT, STEPS, circle, fly_circle, hover_state


def _random(rng) -> tuple[dict, dict]:
    """Any state and reference: far apart, tilted, spinning, the quaternion not of unit norm, any yaw."""
    state = {"x": rng.normal(size=3) * 10, "v": rng.normal(size=3) * 4, "q": rng.normal(size=4),
             "w": rng.normal(size=3) * 3}
    flat = {"x": rng.normal(size=3) * 10, "x_dot": rng.normal(size=3) * 4, "x_ddot": rng.normal(size=3) * 3,
            "x_dddot": np.zeros(3), "x_ddddot": np.zeros(3), "yaw": rng.uniform(-np.pi, np.pi),
            "yaw_dot": rng.normal()}
    return state, flat


def test_every_command_is_rotorpys_to_rounding_on_random_states():
    ctl = scalar_se3_control()(F450)
    rng = np.random.default_rng(11)
    for _ in range(1000):
        state, flat = _random(rng)
        ours, theirs = ctl.update(0.0, state, flat), ctl.rotorpy_update(0.0, state, flat)
        assert ours.keys() == theirs.keys()
        for key, want in theirs.items():
            want = np.atleast_1d(want)
            got = np.atleast_1d(ours[key])
            assert got.shape == want.shape, key
            np.testing.assert_allclose(got, want, rtol=0, atol=1e-13 * np.max(np.abs(want)), err_msg=key)


def test_level_at_the_reference_it_commands_hover():
    ctl = scalar_se3_control()(F450)
    state = {"x": np.ones(3), "v": np.zeros(3), "q": np.array([0.0, 0.0, 0.0, 1.0]), "w": np.zeros(3)}
    flat = {"x": np.ones(3), "x_dot": np.zeros(3), "x_ddot": np.zeros(3), "x_dddot": np.zeros(3),
            "x_ddddot": np.zeros(3), "yaw": 0.0, "yaw_dot": 0.0}
    u = ctl.update(0.0, state, flat)
    np.testing.assert_allclose(u["cmd_motor_speeds"], hover_rotor_speed(), rtol=1e-12)
    np.testing.assert_allclose(u["cmd_q"], [0.0, 0.0, 0.0, 1.0], atol=1e-15)
    assert u["cmd_thrust"] == pytest.approx(F450["mass"] * 9.81)


def test_where_the_law_has_no_attitude_it_raises_as_rotorpys_does_and_says_why():
    """A reference falling freely (x_ddot = -g at the reference) leaves no desired force; a desired force along the
    yaw heading leaves no b2. RotorPy's update raises on both (from_matrix of a NaN matrix); so does this one,
    naming the cause."""
    ctl = scalar_se3_control()(F450)
    state = {"x": np.zeros(3), "v": np.zeros(3), "q": np.array([0.0, 0.0, 0.0, 1.0]), "w": np.zeros(3)}
    rest = {"x": np.zeros(3), "x_dot": np.zeros(3), "x_dddot": np.zeros(3), "x_ddddot": np.zeros(3), "yaw_dot": 0.0}
    falling = {**rest, "x_ddot": np.array([0.0, 0.0, -9.81]), "yaw": 0.0}
    sideways = {**rest, "x_ddot": np.array([5.0, 0.0, -9.81]), "yaw": 0.0}  # F along x, the heading
    for flat, why in ((falling, r"no desired thrust direction \(desired force \[0\.0, 0\.0, 0\.0\] N\)"),
                      (sideways, r"lies along the yaw heading \(0\.0 rad\)")):
        with pytest.raises(ValueError, match=why):
            ctl.update(0.0, state, flat)
        with np.errstate(invalid="ignore", divide="ignore"), pytest.raises(np.linalg.LinAlgError):
            ctl.rotorpy_update(0.0, state, flat)


def test_a_tracked_flight_with_the_scalar_controller_and_vehicle_flies_rotorpys_path():
    """600 control steps tracking a climbing circle under a push and wind, yawing: the scalar controller on the
    scalar vehicle flies the path RotorPy's controller flies on RotorPy's vehicle."""
    ctl = scalar_se3_control()(F450)
    paths = [fly_circle(pushed_multirotor(scalar=ours)(F450, control_abstraction="cmd_motor_speeds", aero=True,
                                                       initial_state=hover_state()),
                        ctl.update if ours else ctl.rotorpy_update, yaw_rate=0.3)
             for ours in (True, False)]
    ours, theirs = paths
    assert np.ptp(theirs[:, 0]) > 2.0 and np.ptp(theirs[:, 2]) > 2.0  # it flew the circle and climbed
    after = circle(DT * np.arange(1, STEPS + 1))  # where the reference is after each step
    assert np.max(np.linalg.norm(theirs[300:, :3] - after[300:], axis=1)) < 0.5  # and tracked it, the push over
    scale = np.max(np.abs(theirs), axis=0)
    assert np.max(np.abs(ours - theirs) / scale) < 1e-12


def test_a_controller_it_does_not_model_is_refused_by_name():
    from towerbench.sim.se3_control import _terms

    ctl = scalar_se3_control()(F450)
    ctl.TM_to_f = np.eye(6)
    with pytest.raises(ValueError, match=r"4 rotors \(got TM_to_f of shape \(6, 6\)\)"):
        _terms(ctl)
