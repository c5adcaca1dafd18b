"""The harness: a config checked and built, one run executed (in a child process), run directories, sweeps and Slurm."""
