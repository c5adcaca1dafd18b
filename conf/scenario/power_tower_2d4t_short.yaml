# power_tower_2d4t with a reduced horizon (T = 36 s instead of 60 s): the same geometry and
# mission; the windows ([0, T/3], [T/3, 2T/3], [2T/3, T]) and the mission follow from T. Used
# by the end-to-end tests and the smoke sweep; not a paper scenario.
defaults:
  - power_tower_2d4t
  - _self_
name: power_tower_2d4t_short
description: "power_tower_2d4t with T = 36 s (tests and smoke runs)"
params:
  T: 36.0
