# @package _global_
# Basic (eq. 3) against energy-aware (eq. 4) planner on the power-tower scenarios.
# Five seeds per case: a seed other than 0 starts the planner from a seeded variant of its route.
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t,power_tower_2d4t_ea
      method: stl,stl_energy
      seed: range(0,5)
