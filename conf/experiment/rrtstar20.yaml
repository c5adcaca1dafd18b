# @package _global_
# RRT* on 20 seeds (issue 13's bar: >= 95 % on 2d4t, >= 90 % on 4d8t): seeds 10-19 here, 0-9 in
# experiment=paper. The seed is OMPL's random seed.
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t,power_tower_4d8t
      method: rrtstar
      seed: range(10,20)
