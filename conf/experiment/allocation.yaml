# @package _global_
# The paper's clustering against balanced allocation on the 4-drone / 8-target scenario.
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_4d8t
      method: stl
      seed: 0
      scenario.allocation: paper,balanced
