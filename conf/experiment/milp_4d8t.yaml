# @package _global_
# stl_milp on the 4-drone mission, two seeds (HiGHS's random_seed and the stl start's initial route), under
# its stated time limit (300 s).
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_4d8t
      method: stl_milp
      seed: range(0,2)
