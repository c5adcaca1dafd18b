# @package _global_
# The paper's replanner (Sec. IV-B: every checked segment is flown, triggers never held) on the
# seeds of experiment=disturbance_seeds (power_tower_2d4t / stl, seeds 0-19, the same seeded plans
# and pushes), to pair with that experiment's replanner-off flights (towerbench.claims).
#   towerbench experiment=disturbance_seeds_paper
runs_dir: results/disturbance_seeds/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t
      method: stl
      flight: random_pushes
      flight.replanner.accept: always
      flight.replanner.hold_force_N: "null"
      seed: range(0,20)
