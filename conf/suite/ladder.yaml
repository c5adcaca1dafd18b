# A ladder of difficulty on power lines: fleets of 1 to 32 drones (32 on a line of 4 towers), three window tightnesses, one and three towers, clutter and clustered homes, 3 seeds each.
# Not a Hydra config: a spec for python -m towerbench.suite (towerbench/suite/__init__.py).
#   towerbench -m suite=ladder method=stl,rrtstar        (made under runs_dir/suites/ladder)
#   python -m towerbench.suite make conf/suite/ladder.yaml --out my_ladder --seeds 100-104
# tightness is the horizon over T_est, the least horizon at which straight rest-to-rest flights
# keep every window (towerbench/scenarios/line.py): 1.25 is tight, 2.5 loose. Each case is
# every combination of its lists; the rungs share the middle tightness 1.6.
name: ladder
description: fleet size, window tightness, towers, clutter and home layout, one rung at a time
seeds: 0-2
cases:
  - {n_drones: [1, 2, 4, 8, 16], towers: 1, tightness: 1.6}   # fleet size
  - {n_drones: [2, 8], towers: 1, tightness: [1.25, 2.5]}      # window tightness
  - {n_drones: [4, 8], towers: 3, tightness: 1.6}             # a line of towers with cables
  - {n_drones: 4, towers: 1, obstacles: 4, homes: block, tightness: 1.6}   # clutter, clustered homes
  - {n_drones: 32, towers: 4, tightness: 1.6}                 # the largest fleet, on a line
