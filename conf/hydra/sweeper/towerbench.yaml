# Hydra's basic sweeper, except that a job whose run is already in runs_dir (same config hash, whole, re-judged)
# is not launched: a resumed sweep starts no worker and submits no Slurm job for the runs it has
# (hydra_plugins/towerbench_launcher/sweeper.py). hydra/sweeper=basic gives Hydra's own.
_target_: hydra_plugins.towerbench_launcher.sweeper.TowerbenchSweeper
max_batch_size: null
params: null
