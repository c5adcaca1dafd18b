# test-only method (tests/bad_methods.py): holds every drone at its start after nap_s seconds; a shorter nap than
# slow_hover's, for interrupting a local sweep mid-run (the Slurm tests keep slow_hover: a job's start takes longer)
_target_: bad_methods.SlowHoverMethod
name: napping_hover
nap_s: 8.0
