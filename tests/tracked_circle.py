"""A short tracked flight for the simulation tests: a climbing circle, under a push and a wind, from hover."""

import numpy as np

from towerbench.sim.vehicle import hover_rotor_speed

DT, STEPS = 0.01, 600  # 6 s at RotorPy's control step of the flights (100 Hz)


def hover_state() -> dict:
    """At rest at the origin, level, the rotors at hover speed."""
    return {"x": np.zeros(3), "v": np.zeros(3), "q": np.array([0.0, 0.0, 0.0, 1.0]), "w": np.zeros(3),
            "wind": np.zeros(3), "rotor_speeds": np.full(4, hover_rotor_speed())}


def circle(t):
    """The circle's positions at times ``t``, (len(t), 3): radius 3 m, climbing 0.5 m/s from the origin."""
    t = np.asarray(t, float)
    return np.stack([3 * np.sin(t), 3 - 3 * np.cos(t), 0.5 * t], axis=-1)


def fly_circle(vehicle, update, yaw_rate: float = 0.0) -> np.ndarray:
    """``vehicle`` (a RotorPy Multirotor with ``f_ext``) flown by ``update(t, state, flat)`` along the circle,
    yawing at ``yaw_rate``, a 4 N push along x from 1 s to 2 s and a (2, -1, 0) m/s wind throughout: the states
    after each step, (STEPS, 17) as x, v, q, w, rotor speeds."""
    s, xs = hover_state(), []
    for k in range(STEPS):
        t = DT * k
        flat = {"x": circle(t), "x_dot": np.array([3 * np.cos(t), 3 * np.sin(t), 0.5]),
                "x_ddot": np.array([-3 * np.sin(t), 3 * np.cos(t), 0.0]), "x_dddot": np.zeros(3),
                "x_ddddot": np.zeros(3), "yaw": yaw_rate * t, "yaw_dot": yaw_rate, "yaw_ddot": 0.0}
        vehicle.f_ext = np.array([4.0, 0.0, 0.0]) if 1.0 <= t < 2.0 else np.zeros(3)
        s["wind"] = np.array([2.0, -1.0, 0.0])
        s = vehicle.step(s, update(t, s, flat), DT)
        xs.append(np.concatenate([s["x"], s["v"], s["q"], s["w"], s["rotor_speeds"]]))
    return np.array(xs)
