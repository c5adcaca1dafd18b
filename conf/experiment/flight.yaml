# @package _global_
# Fly the STL planner's and the RRT* baseline's plans (paper Fig. 12): in still air and in gusts.
#   towerbench experiment=flight
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t
      method: stl,rrtstar
      flight: nominal,gusts
      seed: 0,1,2
