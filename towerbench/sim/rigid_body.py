"""RotorPy's quadrotor dynamics (``Multirotor._s_dot_fn``) in scalar arithmetic, with an external force.

``Multirotor.step`` integrates ``_s_dot_fn`` with scipy's RK45, about eight evaluations per control
step. RotorPy builds each evaluation from small numpy arrays (a scipy ``Rotation``, ``hat_map``
matrices, an einsum); at these sizes the arrays' overhead is most of the work, and the derivative was about
60 % of a flight's time. ``PushedMultirotor`` computes the same terms, in the same model, from Python floats:

- attitude from the normalised quaternion (as ``Rotation.from_quat``), the quaternion rate from the
  unnormalised one (as ``quat_dot``);
- per rotor, the local airspeed (body airspeed plus body rate x rotor position), thrust
  ``k_eta w^2`` plus translational lift ``k_h (u^2 + v^2)``, rotor drag ``-w K_d u_local``, flapping
  moment ``-k_flap w (u_local x e3)`` and yaw torque ``dir k_m w^2``; parasitic drag ``-|u| C_D u``;
- Newton-Euler: ``v_dot = (weight + R F + f_ext) / m``, ``w_dot = I^-1 (M - w x I w)``, motor lag
  ``(cmd - w) / tau_m``.

The sums run in another order than numpy's, so the derivative agrees with RotorPy's to rounding
(``tests/sim/test_rigid_body.py`` compares the two on random states and over a tracked flight;
``benchmarks/bench_flight.py`` times whole flights both ways). With RotorPy's ground model on, the vehicle
is RotorPy's own.
"""

from __future__ import annotations

import functools
import math

import numpy as np


@functools.cache
def pushed_multirotor(scalar: bool = True):
    """RotorPy's Multirotor with an external world-frame force (``f_ext``, N), its derivative the scalar one
    (``scalar=False``: RotorPy's own, to compare with)."""
    from rotorpy.vehicles.multirotor import Multirotor

    class PushedMultirotor(Multirotor):
        f_ext = np.zeros(3)

        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self._terms = _terms(self) if scalar and not self._enable_ground else None

        def _s_dot_fn(self, t, s, cmd_rotor_speeds):
            if self._terms is None:  # RotorPy's own (asked for, or its ground contact)
                return self.rotorpy_s_dot(t, s, cmd_rotor_speeds)
            return np.array(_s_dot(self._terms, s.tolist(), cmd_rotor_speeds.tolist(), self.f_ext.tolist()))

        def rotorpy_s_dot(self, t, s, cmd_rotor_speeds):
            """RotorPy's own derivative with the external force: what ``_s_dot_fn`` is checked against."""
            s_dot = super()._s_dot_fn(t, s, cmd_rotor_speeds)
            s_dot[3:6] += self.f_ext / self.mass
            return s_dot

    return PushedMultirotor


def floats(a) -> tuple:
    """An array's entries as Python floats, flattened."""
    return tuple(float(x) for x in np.ravel(a))


def _terms(v) -> tuple:
    """The vehicle's constants as floats, in the order ``_s_dot`` unpacks them."""
    if v.num_rotors != 4 or v.rotor_geometry.shape != (4, 3):
        raise ValueError(f"the scalar quadrotor dynamics take 4 rotors (got num_rotors={v.num_rotors!r})")
    kd = np.asarray(v.rotor_drag_matrix, float)
    cd = np.asarray(v.drag_matrix, float)
    for name, m in (("rotor_drag_matrix", kd), ("drag_matrix", cd)):
        if np.any(m != np.diag(np.diag(m))):
            raise ValueError(f"the scalar quadrotor dynamics take a diagonal {name} (got {m.tolist()!r})")

    on = 1.0 if v.aero else 0.0  # without RotorPy's aerodynamics every aero term is zero: thrust alone
    return (1.0 / v.tau_m, float(v.k_eta), float(v.k_m), float(on * v.k_h), float(on * v.k_flap),
            floats(on * np.diag(kd)), floats(on * np.diag(cd)), tuple(floats(r) for r in v.rotor_geometry),
            floats(v.rotor_dir),
            floats(v.inertia), floats(v.inv_inertia), float(v.mass), float(v.weight[2]))


def rotation(qx: float, qy: float, qz: float, qw: float) -> tuple:
    """The rotation matrix of the quaternion [x, y, z, w] after normalising it, row by row (as scipy's
    ``Rotation.from_quat(q).as_matrix()``)."""
    n = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
    x, y, z, c = qx / n, qy / n, qz / n, qw / n
    xx, yy, zz, cc = x * x, y * y, z * z, c * c
    xy, zc, xz, yc, yz, xc = x * y, z * c, x * z, y * c, y * z, x * c
    return (xx - yy - zz + cc, 2 * (xy - zc), 2 * (xz + yc),
            2 * (xy + zc), -xx + yy - zz + cc, 2 * (yz - xc),
            2 * (xz - yc), 2 * (yz + xc), -xx - yy + zz + cc)


def _s_dot(terms: tuple, s: list, cmd: list, f_ext: list) -> list:
    """d/dt of RotorPy's 20-element state (x, v, q, w, wind, rotor speeds), as RotorPy's ``_s_dot_fn``."""
    (inv_tau, k_eta, k_m, k_h, k_flap, (kdx, kdy, kdz), (cdx, cdy, cdz), geometry, dirs,
     (I00, I01, I02, I10, I11, I12, I20, I21, I22), (J00, J01, J02, J10, J11, J12, J20, J21, J22), mass, g_z) = terms
    _, _, _, v0, v1, v2, qx, qy, qz, qw, w0, w1, w2, u0, u1, u2 = s[:16]
    speeds = s[16:20]
    R00, R01, R02, R10, R11, R12, R20, R21, R22 = rotation(qx, qy, qz, qw)  # normalised; quat_dot's q is not
    a0, a1, a2 = v0 - u0, v1 - u1, v2 - u2  # airspeed, world frame
    b0 = R00 * a0 + R10 * a1 + R20 * a2  # R^T: body frame
    b1 = R01 * a0 + R11 * a1 + R21 * a2
    b2 = R02 * a0 + R12 * a1 + R22 * a2
    nb = (b0 * b0 + b1 * b1 + b2 * b2) ** 0.5
    F0, F1, F2 = -nb * cdx * b0, -nb * cdy * b1, -nb * cdz * b2  # parasitic drag at the centre of mass
    M0 = M1 = M2 = 0.0
    for (r0, r1, r2), om, d in zip(geometry, speeds, dirs):
        l0 = b0 + (w1 * r2 - w2 * r1)  # the rotor's local airspeed: body airspeed + w x r
        l1 = b1 + (w2 * r0 - w0 * r2)
        l2 = b2 + (w0 * r1 - w1 * r0)
        om2 = om * om
        f0, f1, f2 = -om * kdx * l0, -om * kdy * l1, k_eta * om2 + k_h * (l0 * l0 + l1 * l1) - om * kdz * l2
        M0 -= k_flap * om * l1  # flapping: -k_flap w (l x e3)
        M1 += k_flap * om * l0
        F0 += f0
        F1 += f1
        F2 += f2
        M0 += r1 * f2 - r2 * f1  # r x f
        M1 += r2 * f0 - r0 * f2
        M2 += r0 * f1 - r1 * f0 + d * k_m * om2  # and the rotor's drag torque
    e0, e1, e2 = f_ext
    h0 = I00 * w0 + I01 * w1 + I02 * w2  # I w
    h1 = I10 * w0 + I11 * w1 + I12 * w2
    h2 = I20 * w0 + I21 * w1 + I22 * w2
    m0, m1, m2 = M0 - (w1 * h2 - w2 * h1), M1 - (w2 * h0 - w0 * h2), M2 - (w0 * h1 - w1 * h0)
    c0, c1, c2, c3 = cmd
    o0, o1, o2, o3 = speeds
    return [v0, v1, v2,
            (R00 * F0 + R01 * F1 + R02 * F2) / mass + e0 / mass,
            (R10 * F0 + R11 * F1 + R12 * F2) / mass + e1 / mass,
            (g_z + R20 * F0 + R21 * F1 + R22 * F2) / mass + e2 / mass,
            0.5 * (qw * w0 - qz * w1 + qy * w2),  # quat_dot: 0.5 G^T w, [i, j, k, w]
            0.5 * (qz * w0 + qw * w1 - qx * w2),
            0.5 * (-qy * w0 + qx * w1 + qw * w2),
            0.5 * (-qx * w0 - qy * w1 - qz * w2),
            J00 * m0 + J01 * m1 + J02 * m2,
            J10 * m0 + J11 * m1 + J12 * m2,
            J20 * m0 + J21 * m1 + J22 * m2,
            0.0, 0.0, 0.0,  # the wind is set from outside, as in RotorPy
            inv_tau * (c0 - o0), inv_tau * (c1 - o1), inv_tau * (c2 - o2), inv_tau * (c3 - o3)]
