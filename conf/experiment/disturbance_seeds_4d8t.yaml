# @package _global_
# power_tower_4d8t / stl, seeds 0-9. Seeded disturbances (flight=random_pushes: one or two 12 N pushes for 1 s, drawn from the seed),
# each seed flown twice, with the event-triggered replanner on and off: the same plan, the same
# pushes. The pairs test the paper's claim that replanning recovers the mission (towerbench.claims).
#   towerbench experiment=disturbance_seeds   (also _4d8t, _rrtstar)
runs_dir: results/disturbance_seeds/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_4d8t
      method: stl
      flight: random_pushes
      flight.replanner.enabled: true,false
      seed: range(0,10)
