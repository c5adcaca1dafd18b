# @package _global_
# Beyond Sec. IV-B: hold triggers while the estimated external force exceeds 3 N (the push is
# still acting), then replan; with the paper's two pushes.
#   towerbench experiment=replanner_hold
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t,power_tower_2d4t_short
      method: stl,rrtstar
      flight: paper_disturbances
      flight.replanner.hold_force_N: 3.0
      seed: 0
