"""Child process of the harness: ``python -m towerbench.worker JOB.json``.

JOB.json holds the resolved config, the staging directory and the overrides. The child
plans, checks, flies and writes the whole run into the staging directory
(``towerbench.harness.execute.execute``); the parent moves it into place. A native crash here kills only
this process, and the parent turns it into a row with status ``crashed``; the parent's
timeout covers all of it.

The child ignores SIGUSR1 and SIGUSR2: Slurm sends a job's warning signal (``--signal``, which
submitit sets to USR2 for a coming time limit or a preemption) to every process of the job, and
it is the parent's to act on (submitit requeues the job, and the parent then stops this child).
"""

from __future__ import annotations

import json
import os
import signal
import sys
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
CANNOT_WRITE = 74  # sysexits' EX_IOERR: the run's files could not be written


def main(argv: list[str]) -> int:
    for sig in (signal.SIGUSR1, signal.SIGUSR2):
        signal.signal(sig, signal.SIG_IGN)
    from omegaconf import OmegaConf

    from towerbench.harness.execute import execute

    job = json.loads(Path(argv[0]).read_text())
    try:
        execute(OmegaConf.create(job["config"]), Path(job["stage"]), job.get("overrides", ""))
    except OSError as e:  # the stage cannot be written (a full disk): no row can be, the parent says so
        print(f"cannot write the run: {e}", file=sys.stderr)
        return CANNOT_WRITE
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
