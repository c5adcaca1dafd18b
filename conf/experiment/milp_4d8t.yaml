# @package _global_
# stl_milp on the 4-drone mission, one seed, under its stated time limit (300 s).
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_4d8t
      method: stl_milp
      seed: "0"
