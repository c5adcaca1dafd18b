"""A DJI F450-class quadrotor for RotorPy's ``Multirotor`` (rigid body, rotor and frame aerodynamics).

Every value and where it comes from:

- mass 1.5 kg: as in the energy model (towerbench/metrics/energy.py), within the F450's stated
  take-off weight of 0.8 to 1.6 kg (DJI Flame Wheel F450 user manual, v1.0, 2015).
- arm length 0.225 m: the F450's 450 mm diagonal wheelbase (same manual), X configuration.
- inertia: a lumped-mass estimate, not a measurement. Four motor + ESC + arm lumps of 0.15 kg
  at the rotor hubs give Ixx = Iyy = 4 m (0.225/sqrt 2)^2 = 0.0152 and Izz = 0.0304 kg m^2;
  a 0.9 kg central body (battery, flight controller, frame plates) as a 0.15 x 0.15 x 0.08 m
  box adds 0.0022 and 0.0034. Totals: 0.0174, 0.0174, 0.0338 kg m^2.
- rotors: 10 x 4.5 inch propellers (the manual's DJI 1045), radius 0.127 m. Static thrust and
  power coefficients C_T = 0.11, C_P = 0.045, the values measured for 10 x 4.5 propellers at
  low Reynolds number (Brandt and Selig, "Propeller performance data at low Reynolds numbers",
  AIAA 2011-1255, UIUC propeller database). With T = C_T rho n^2 D^4 and Q = C_P rho n^2 D^5 /
  (2 pi), n = omega / (2 pi): k_eta = C_T rho D^4 / (4 pi^2) = 1.42e-5 N/(rad/s)^2 and
  k_m = C_P rho D^5 / (8 pi^3) = 2.35e-7 N m/(rad/s)^2. Hover then needs 509 rad/s (4860 rpm)
  and 124 W of shaft power, against 133 W from the momentum-theory model: the two agree.
- rotor speed limit 800 rad/s (7640 rpm): 9.1 N per rotor, a thrust-to-weight ratio of 2.5,
  the order of the 0.8 to 0.9 kgf per rotor published for the F450's 2212/920 kV motor with
  1045 propellers on 3S.
- motor time constant 0.03 s: brushless motors of this size respond in 20 to 50 ms (an
  assumption; RotorPy's 0.5 kg Hummingbird uses 5 ms).
- frame drag c_D = 0.5 rho C_d A with C_d = 1 and A = 0.05 m^2 side-on, 0.1 m^2 top-down:
  0.031 and 0.061 N/(m/s)^2. Rotor drag, induced inflow and translational lift coefficients
  are RotorPy's Hummingbird values scaled by disk area (x 1.61): estimates, not measurements.
"""

from __future__ import annotations

import numpy as np

from towerbench.metrics.energy import QuadrotorEnergyModel

_BODY = QuadrotorEnergyModel()  # one source for the mass and rotor size the energy model also uses
ARM_M = 0.225
_S = np.sqrt(0.5)

F450: dict = {
    "mass": _BODY.mass_kg,
    "Ixx": 0.0174, "Iyy": 0.0174, "Izz": 0.0338, "Ixy": 0.0, "Iyz": 0.0, "Ixz": 0.0,
    "num_rotors": _BODY.n_rotors,
    "rotor_radius": _BODY.rotor_radius_m,
    "rotor_pos": {
        "r1": ARM_M * np.array([_S, _S, 0.0]),
        "r2": ARM_M * np.array([_S, -_S, 0.0]),
        "r3": ARM_M * np.array([-_S, -_S, 0.0]),
        "r4": ARM_M * np.array([-_S, _S, 0.0]),
    },
    "rotor_directions": np.array([1, -1, 1, -1]),
    "rI": np.zeros(3),
    "c_Dx": 0.031, "c_Dy": 0.031, "c_Dz": 0.061,
    "k_eta": 1.42e-5,
    "k_m": 2.35e-7,
    "k_d": 1.92e-4,
    "k_z": 3.74e-4,
    "k_h": 5.46e-3,
    "k_flap": 0.0,
    "tau_m": 0.03,
    "rotor_speed_min": 0.0,
    "rotor_speed_max": 800.0,
    "motor_noise_std": 0.0,
    # attitude gains of RotorPy's SE3 controller (moments are I * (-kp e_R - kd e_w)): lower than
    # RotorPy's defaults so the attitude loop stays slower than the 0.03 s motors
    "kp_att": 150.0,
    "kd_att": 24.0,
}


def hover_rotor_speed(params: dict = F450) -> float:
    """Rotor speed (rad/s) at which the four rotors carry the weight."""
    return float(np.sqrt(params["mass"] * 9.81 / (params["num_rotors"] * params["k_eta"])))
