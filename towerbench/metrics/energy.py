"""Physical energy of a trajectory: thrust from mass and acceleration, rotor power from momentum theory.

Model (per drone, point mass, no drag): the thrust vector is f = m (a + g e_z), its size
T = |f|. Actuator-disk momentum theory for a rotor in axial flow at climb speed v_c along
the thrust gives the ideal power T (v_c/2 + sqrt((v_c/2)^2 + v_h^2)) with the hover induced
velocity v_h = sqrt(T / (2 rho A)), A the total disk area of the four rotors (Leishman,
*Principles of Helicopter Aerodynamics*, 2nd ed., Cambridge 2006, eqs. 2.14 and 2.48); the
real rotor needs that divided by the figure of merit FM. In descent the formula is only an
approximation (the vortex-ring state is not modelled); it stays positive. Electrical losses
(motors, ESCs) are not included: the result is rotor (shaft) energy.

Vehicle: a DJI F450-class quadrotor. Parameters:
- mass 1.5 kg, within the F450's stated take-off weight of 0.8 to 1.6 kg (DJI Flame Wheel
  F450 user manual, v1.0, 2015) and the value used for this project (REPRODUCTION.md);
- four 10 x 4.5 inch propellers (the manual's recommended DJI 1045 props): radius 0.127 m;
- air density 1.225 kg/m^3 (ISA sea level); figure of merit 0.6, typical of small rotors
  (Leishman 2006, Sec. 2.9: 0.5 to 0.7 at this scale).
At hover this gives T = 14.7 N and about 133 W of rotor power.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

G = 9.81


@dataclass(frozen=True)
class QuadrotorEnergyModel:
    mass_kg: float = 1.5
    n_rotors: int = 4
    rotor_radius_m: float = 0.127
    air_density: float = 1.225
    figure_of_merit: float = 0.6

    @property
    def disk_area_m2(self) -> float:
        return self.n_rotors * np.pi * self.rotor_radius_m**2

    def power_W(self, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Rotor power (W) for velocities and accelerations shaped (..., 3)."""
        f = self.mass_kg * (a + np.array([0.0, 0.0, G]))
        T = np.linalg.norm(f, axis=-1)
        axis = f / np.maximum(T, 1e-9)[..., None]
        vc = np.sum(v * axis, axis=-1)
        vh = np.sqrt(T / (2 * self.air_density * self.disk_area_m2))
        return T * (vc / 2 + np.sqrt((vc / 2) ** 2 + vh**2)) / self.figure_of_merit

    def hover_power_W(self) -> float:
        return float(self.power_W(np.zeros(3), np.zeros(3)))


def energy_profile(t: np.ndarray, v: np.ndarray, a: np.ndarray, model: QuadrotorEnergyModel | None = None):
    """(power (n_drones, n_steps) in W, energy per drone (n_drones,) in J) of a sampled trajectory."""
    model = model or QuadrotorEnergyModel()
    P = model.power_W(v, a)
    return P, np.trapezoid(P, t, axis=-1)
