# towerbench: one scenario, one method, one seed.
#   towerbench scenario=power_tower_2d4t method=stl seed=0
defaults:
  - scenario: power_tower_2d4t
  - method: stl
  - flight: none       # flight=nominal|gusts|paper_disturbances flies the plan (towerbench/sim)
  - _self_
  - experiment: null   # experiment=smoke|paper|... sets a sweep (after _self_, so it wins)
  - override hydra/job_logging: stdout
  - override hydra/hydra_logging: none
  - override hydra/sweeper: towerbench   # launches only the runs runs_dir does not have (conf/hydra/sweeper)

seed: 0
# where runs go; one directory per (scenario, method, seed)
runs_dir: runs
# re-run even when runs_dir already holds this run with the same config (hash)
force: false
harness:
  isolate: true       # plan in a child process: a crash or hang becomes a row, not a lost sweep
  timeout_s: 3600.0   # kill a plan that runs longer (status timeout)

# Run directories are runs_dir/<scenario>/<method>/seed<seed>-<config hash>, chosen by the
# harness (towerbench/rundir.py), not by Hydra: runs that differ in any value (a method option,
# a scenario parameter, a flight) never share one, whatever the names. Hydra's own directories
# are only where a sweep leaves multirun.yaml; override_dirname is recorded in the row as
# `overrides` (the run's variant).
hydra:
  run:
    dir: .
  sweep:
    dir: ${runs_dir}
    subdir: .
  output_subdir: null   # the run writes its own composed config, atomically, after validation
  callbacks:
    sweep_progress:
      _target_: towerbench.harness.sweep.SweepProgress
  job:
    chdir: false
    config:
      override_dirname:
        exclude_keys: [scenario, method, seed, runs_dir, experiment, force, harness.isolate, harness.timeout_s]
