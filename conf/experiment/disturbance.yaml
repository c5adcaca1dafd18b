# @package _global_
# The paper's two major disturbances (Fig. 6), with and without the event-triggered replanner.
#   towerbench experiment=disturbance
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t,power_tower_2d4t_short
      method: stl,rrtstar
      flight: paper_disturbances
      flight.replanner.enabled: true,false
      seed: 0
