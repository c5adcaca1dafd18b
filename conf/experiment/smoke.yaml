# @package _global_
# Minutes-long check of the whole pipeline: every method on the reduced-horizon scenario.
#   towerbench experiment=smoke [hydra/launcher=joblib]
defaults:
  - override /scenario: power_tower_2d4t_short
runs_dir: runs/smoke
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      scenario: power_tower_2d4t_short
      method: stl,stl_energy,rrtstar
      seed: 0,1
