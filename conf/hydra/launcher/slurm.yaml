# towerbench's settings for Hydra's submitit Slurm launcher; each key can be overridden:
#   towerbench experiment=paper hydra/launcher=slurm hydra.launcher.partition=<name>
# One Slurm job per run, submitted as one job array. See README.md, "Sweeps on a Slurm cluster".
defaults:
  - submitit_slurm
  - _self_

# Hydra's launcher, except that a job Slurm ends without its result (scancel, a lost node) does
# not stop the sweep while its other jobs run: they are waited for, and the sweep then names
# each missing job and exits 4 (hydra_plugins/towerbench_launcher/slurm.py)
_target_: hydra_plugins.towerbench_launcher.slurm.SlurmLauncher
name: towerbench
partition: null           # the cluster's default partition unless set
timeout_min: 60           # the job's time limit; a run that would outgrow it ends as a timeout row first
cpus_per_task: 1          # IPOPT and OMPL run on one core (OMP_NUM_THREADS=1)
mem_gb: 4                 # a 16-drone stl run peaked at 0.66 GB (max RSS), a flown 2d4t run at 0.18 GB
array_parallelism: 32     # at most this many runs of the array at once (sbatch --array=0-N%32)
signal_delay_s: 60        # submitit's warning signal (USR2) comes this long before the time limit
max_num_timeout: 0        # a run past the limit is a timeout row, not resubmitted; preemption is always requeued
# submitit's sbatch scripts, pickles and per-job logs: runs_dir/.submitit/<job id>/
# (hidden, so collect skips it)
submitit_folder: ${hydra.sweep.dir}/.submitit/%j
