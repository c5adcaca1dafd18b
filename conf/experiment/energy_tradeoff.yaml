# @package _global_
# The energy-aware planner's trade-off curve: energy weight against energy and robustness.
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t_ea
      method: stl_energy
      seed: 0
      method.energy_weight: 0.001,0.01,0.1,1.0,10.0
