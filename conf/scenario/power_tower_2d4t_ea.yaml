# The energy-aware case of Silano et al. (Sec. V-B, Figs. 5, 7, 11; Table I, EA column): the
# power-tower scene with T = 110 s. The windows follow from T as in power_tower_2d4t, on a
# 0.5 s grid (the planner's eval grid): targets inside [0, 73] (2T/3 = 73.33 rounded down),
# two per drone in order, then home inside [73, 110].
defaults:
  - power_tower_2d4t
  - _self_
name: power_tower_2d4t_ea
description: "power tower, 2 drones, 4 targets, T = 110 s (paper's energy-aware case)"
window_grid_s: 0.5
params:
  T: 110.0
