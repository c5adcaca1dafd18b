# towerbench: one scenario, one method, one seed.
#   towerbench scenario=power_tower_2d4t method=stl seed=0
defaults:
  - scenario: power_tower_2d4t
  - method: stl
  - _self_
  - override hydra/job_logging: stdout
  - override hydra/hydra_logging: none

seed: 0
# where runs go; one directory per (scenario, method, seed)
runs_dir: runs
# write PNG figures of the run next to its results
figures: false

hydra:
  run:
    dir: ${runs_dir}/${scenario.name}/${method.name}/seed${seed}
  output_subdir: null   # the run writes its own composed config, atomically, after validation
  job:
    chdir: false
