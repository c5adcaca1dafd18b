# The energy-aware planner of Silano et al. (eq. 4): the STL planner with slack variables
# eps >= a_k^2 (per eval sample, drone and axis) and the penalty eps' Q eps, Q = energy_weight
# * eval_dt * I. At the optimum eps = a^2, so the penalty is energy_weight * sum a^4 dt: a
# fourth-power penalty on acceleration, which punishes peaks harder than a plain quadratic
# sum a^2 dt (the energy proxy) would; the planner adds it as that one cost piece (the slacks
# have the same optimum and are left out); see README.
defaults:
  - stl
  - _self_
name: stl_energy
energy_weight: 0.1
