# @package _global_
# Fleet-size curve on the generated tower family: n drones, 2 n targets (see also
# benchmarks/bench_scaling.py, which prints the same curve without a sweep).
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: tower_family
      method: stl
      seed: 0
      scenario.n_drones: 1,2,4
