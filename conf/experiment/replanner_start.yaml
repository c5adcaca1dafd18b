# @package _global_
# Where a replanned segment starts, with the paper's two pushes: the measured state (Sec. IV-B)
# against the measured position with the reference's velocity and acceleration.
#   towerbench experiment=replanner_start
runs_dir: results/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t,power_tower_2d4t_short
      method: stl,rrtstar
      flight: paper_disturbances
      flight.replanner.start: position
      seed: 0
