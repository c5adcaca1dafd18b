"""RotorPy's geometric tracking controller (``SE3Control.update``) in scalar arithmetic.

Every drone of a flight asks its controller for motor speeds once a control step. RotorPy computes
them from small numpy arrays (a scipy ``Rotation`` to read the attitude and another to write the
commanded one, ``np.cross``, ``np.linalg.norm``, 3x3 products); at these sizes the arrays' overhead is
the work, and the controller was about half of a flight's time once the derivative was scalar
(``rigid_body.py``). ``ScalarSE3Control`` is RotorPy's ``SE3Control`` (its gains, inertia and
allocation matrix, set by RotorPy's ``__init__``) with ``update`` computing the same law from floats
(Lee, Leok and McClamroch 2010, as RotorPy writes it):

- the desired force ``F = m (-kp e_x - kd e_v + a_ref + g e3)``, its projection on the body's z axis
  the thrust ``u1``;
- the desired attitude ``R_des = [b2 x b3, b2, b3]`` with ``b3 = F / |F|``, ``b2`` normal to ``b3`` and
  the yaw's heading; the attitude error ``vee(R_des^T R - R^T R_des) / 2``;
- the moment ``u2 = I (-kp_att e_R - kd_att e_w) + w x I w``; the rotor thrusts ``TM_to_f [u1, u2]``;
  the motor speeds ``sign(f / k_eta) sqrt(|f / k_eta|)``;
- the commanded attitude ``cmd_q`` from ``R_des`` by Markley's method, as ``Rotation.from_matrix``.

Where RotorPy's law has no attitude (no desired force, or a force along the yaw heading) RotorPy's
``update`` raises (``Rotation.from_matrix`` of a NaN matrix); this one raises a ValueError that says why,
and the flight is a row with ``flight_status`` error and that message.

It returns every key RotorPy's does. The sums run in another order than numpy's (and BLAS's), so the
commands agree with RotorPy's to rounding (``tests/sim/test_se3_control.py`` compares the two on random
states and over a tracked flight; ``benchmarks/bench_flight.py`` times whole flights both ways).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from towerbench.sim.rigid_body import floats, rotation


@functools.cache
def scalar_se3_control():
    """RotorPy's ``SE3Control`` with ``update`` in scalar arithmetic (``rotorpy_update``: RotorPy's own)."""
    from rotorpy.controllers.quadrotor_control import SE3Control

    class ScalarSE3Control(SE3Control):
        def __init__(self, quad_params):
            super().__init__(quad_params)
            self._terms = _terms(self)

        def update(self, t, state, flat_output):
            return _update(self._terms, state, flat_output)

        def rotorpy_update(self, t, state, flat_output):
            """RotorPy's own ``update``: what ``update`` is checked against."""
            return super().update(t, state, flat_output)

    return ScalarSE3Control


def _terms(c) -> tuple:
    """The controller's gains and constants as floats, in the order ``_update`` unpacks them."""
    tm = np.asarray(c.TM_to_f, float)
    if tm.shape != (4, 4):
        raise ValueError(f"the scalar SE3 controller takes 4 rotors (got TM_to_f of shape {tm.shape})")
    return (float(c.mass), float(c.g), floats(c.kp_pos), floats(c.kd_pos), float(c.kp_att), float(c.kd_att),
            floats(c.kp_vel), floats(c.inertia), tuple(floats(row) for row in tm), float(c.k_eta))


def _update(terms: tuple, state: dict, flat: dict) -> dict:
    """RotorPy's ``SE3Control.update``: the commands for ``state`` tracking the flat outputs ``flat``."""
    (mass, g, (kp0, kp1, kp2), (kd0, kd1, kd2), kp_att, kd_att, (kv0, kv1, kv2),
     (I00, I01, I02, I10, I11, I12, I20, I21, I22), tm, k_eta) = terms
    x0, x1, x2 = state["x"].tolist()
    v0, v1, v2 = state["v"].tolist()
    qx, qy, qz, qw = state["q"].tolist()
    w0, w1, w2 = state["w"].tolist()
    r0, r1, r2 = flat["x"].tolist()
    rv0, rv1, rv2 = flat["x_dot"].tolist()
    ra0, ra1, ra2 = flat["x_ddot"].tolist()
    yaw, yaw_dot = float(flat["yaw"]), float(flat["yaw_dot"])

    e0, e1, e2 = x0 - r0, x1 - r1, x2 - r2  # position and velocity errors
    d0, d1, d2 = v0 - rv0, v1 - rv1, v2 - rv2
    F0 = mass * (-kp0 * e0 - kd0 * d0 + ra0)  # the desired force
    F1 = mass * (-kp1 * e1 - kd1 * d1 + ra1)
    F2 = mass * (-kp2 * e2 - kd2 * d2 + ra2 + g)

    R00, R01, R02, R10, R11, R12, R20, R21, R22 = rotation(qx, qy, qz, qw)  # the attitude
    u1 = F0 * R02 + F1 * R12 + F2 * R22  # the thrust: the force on the body's z axis

    nF = math.sqrt(F0 * F0 + F1 * F1 + F2 * F2)  # b3 = F / |F|
    if not nF > 0.0:
        raise ValueError(f"SE3 controller: no desired thrust direction (desired force {[F0, F1, F2]!r} N)")
    b30, b31, b32 = F0 / nF, F1 / nF, F2 / nF
    cy, sy = math.cos(yaw), math.sin(yaw)  # c1 = (cos yaw, sin yaw, 0); b2 = b3 x c1 / |b3 x c1|
    p0, p1, p2 = -b32 * sy, b32 * cy, b30 * sy - b31 * cy
    np2 = math.sqrt(p0 * p0 + p1 * p1 + p2 * p2)
    if not np2 > 0.0:
        raise ValueError(f"SE3 controller: the desired thrust axis {[b30, b31, b32]!r} lies along the yaw heading "
                         f"({yaw!r} rad)")
    b20, b21, b22 = p0 / np2, p1 / np2, p2 / np2
    b10, b11, b12 = b21 * b32 - b22 * b31, b22 * b30 - b20 * b32, b20 * b31 - b21 * b30  # b1 = b2 x b3

    # the attitude error vee(S), S = (R_des^T R - R^T R_des) / 2, R_des's columns b1, b2, b3
    s12 = 0.5 * ((b20 * R02 + b21 * R12 + b22 * R22) - (R01 * b30 + R11 * b31 + R21 * b32))
    s02 = 0.5 * ((b10 * R02 + b11 * R12 + b12 * R22) - (R00 * b30 + R10 * b31 + R20 * b32))
    s01 = 0.5 * ((b10 * R01 + b11 * R11 + b12 * R21) - (R00 * b20 + R10 * b21 + R20 * b22))
    a0, a1, a2 = -s12, s02, -s01

    c0 = -kp_att * a0 - kd_att * w0  # the commanded body rates: PD on the attitude (w_des = (0, 0, yaw_dot))
    c1 = -kp_att * a1 - kd_att * w1
    c2 = -kp_att * a2 - kd_att * (w2 - yaw_dot)
    h0, h1, h2 = I00 * w0 + I01 * w1 + I02 * w2, I10 * w0 + I11 * w1 + I12 * w2, I20 * w0 + I21 * w1 + I22 * w2
    m0 = I00 * c0 + I01 * c1 + I02 * c2 + (w1 * h2 - w2 * h1)  # the moment, with w x I w
    m1 = I10 * c0 + I11 * c1 + I12 * c2 + (w2 * h0 - w0 * h2)
    m2 = I20 * c0 + I21 * c1 + I22 * c2 + (w0 * h1 - w1 * h0)

    thrusts = [t0 * u1 + t1 * m0 + t2 * m1 + t3 * m2 for t0, t1, t2, t3 in tm]
    speeds = [math.copysign(math.sqrt(abs(r)), r) if r != 0.0 else 0.0 for r in (f / k_eta for f in thrusts)]
    return {"cmd_motor_speeds": np.array(speeds), "cmd_motor_thrusts": np.array(thrusts), "cmd_thrust": u1,
            "cmd_moment": np.array([m0, m1, m2]),
            "cmd_q": np.array(_quat_of((b10, b20, b30), (b11, b21, b31), (b12, b22, b32))),
            "cmd_w": np.array([c0, c1, c2]),
            "cmd_v": np.array([-kv0 * e0 + rv0, -kv1 * e1 + rv1, -kv2 * e2 + rv2]),
            "cmd_acc": np.array([F0 / mass, F1 / mass, F2 / mass])}


def _quat_of(row0: tuple, row1: tuple, row2: tuple) -> list:
    """The unit quaternion [x, y, z, w] of a rotation matrix given by rows, by Markley's method (as scipy's
    ``Rotation.from_matrix`` for an orthogonal matrix: the case of the largest of the diagonal and the trace)."""
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = row0, row1, row2
    tr = m00 + m11 + m22
    best = max(m00, m11, m22, tr)  # the first of equals, as argmax
    if best == m00:
        q = [1 - tr + 2 * m00, m10 + m01, m20 + m02, m21 - m12]
    elif best == m11:
        q = [m10 + m01, 1 - tr + 2 * m11, m21 + m12, m02 - m20]
    elif best == m22:
        q = [m20 + m02, m21 + m12, 1 - tr + 2 * m22, m10 - m01]
    else:
        q = [m21 - m12, m02 - m20, m10 - m01, 1 + tr]
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    return [e / n for e in q]
