# @package _global_
# Basic (eq. 3) against energy-aware (eq. 4) planner on the power-tower scenarios.
# The planner is deterministic, so one seed per case.
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t,power_tower_2d4t_ea
      method: stl,stl_energy
      seed: 0
