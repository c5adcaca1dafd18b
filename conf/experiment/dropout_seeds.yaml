# @package _global_
# power_tower_2d4t / stl, seeds 0-19. Seeded link dropouts (flight=random_dropouts: one or two dropouts of 3-6 s, drawn
# from the seed), each seed flown twice, with the event-triggered replanner on and off: the same
# plan, the same dropouts. Unlike the 12 N pushes, they make the controller alone fail (it chases a
# reference that moved on), so they test whether the replanner recovers the mission (towerbench.claims).
#   towerbench experiment=dropout_seeds
runs_dir: results/disturbance_seeds/runs
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t
      method: stl
      flight: random_dropouts
      flight.replanner.enabled: true,false
      seed: range(0,20)
