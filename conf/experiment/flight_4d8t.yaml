# @package _global_
# Fly case B (4 drones, 8 targets) with the STL planner: still air and gusts.
#   towerbench experiment=flight_4d8t
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_4d8t
      method: stl
      flight: nominal,gusts
      seed: 0
