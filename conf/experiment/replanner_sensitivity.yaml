# @package _global_
# The paper's two pushes against the replanner's trigger threshold eta and event period T_e.
#   towerbench experiment=replanner_sensitivity
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t,power_tower_2d4t_short
      method: stl
      flight: paper_disturbances
      flight.replanner.eta: 0.3,0.5,1.0
      flight.replanner.T_e: 0.1,0.25
      seed: 0
