"""Hydra's submitit Slurm launcher, with a sweep that ends clearly when Slurm ends one of its jobs.

Hydra's launcher collects the jobs' results in order and stops at the first job that ended
without one (cancelled, killed by Slurm, a node lost), with submitit's traceback, while the
sweep's other jobs still run. This launcher waits for them, then names every job that ended
without its result, with its overrides and its Slurm state, and exits with code 4. The runs
those jobs finished are on disk; the same command again makes only what is missing.

``hydra/launcher=slurm`` (conf/hydra/launcher/slurm.yaml) selects it. It lives in Hydra's
``hydra_plugins`` namespace because Hydra instantiates launchers only from there.
"""

from __future__ import annotations

import re
import subprocess
import sys
import time
from typing import Sequence

from hydra.core.utils import JobReturn
from hydra_plugins.hydra_submitit_launcher.submitit_launcher import SlurmLauncher as _SubmititSlurm

INCOMPLETE_EXIT = 4
_PENDING = ("PENDING", "RUNNING", "REQUEUED", "COMPLETING", "SUSPENDED", "RESIZING")
_JOB = re.compile(r"Job (\d+)(?:_\d+)?\b")


class SweepIncomplete(SystemExit):
    """Some jobs of the sweep ended without their result; the message names them."""


def _squeue(job: str) -> list[str]:
    out = subprocess.run(["squeue", "-h", "-j", job, "-o", "%i"], capture_output=True, text=True)
    return out.stdout.split() if out.returncode == 0 else []


def _states(job: str) -> dict[str, str]:
    """The last state of each task of a job (array), by task index ('' for a job that is no array)."""
    out = subprocess.run(["sacct", "-X", "-n", "-P", "-j", job, "-o", "JobID,State"], capture_output=True,
                         text=True)
    states: dict[str, str] = {}
    for line in out.stdout.splitlines():
        jid, _, state = line.partition("|")
        if jid == job or jid.startswith(f"{job}_"):
            states[jid.partition("_")[2]] = state.split()[0] if state.strip() else "?"
    return states


class SlurmLauncher(_SubmititSlurm):
    def launch(self, job_overrides: Sequence[Sequence[str]], initial_job_idx: int) -> Sequence[JobReturn]:
        from submitit.core.utils import UncompletedJobError

        try:
            return super().launch(job_overrides, initial_job_idx)
        except UncompletedJobError as e:
            m = _JOB.search(str(e))
            if m is None:
                raise
            job = m.group(1)
        print(f"sweep: a job of Slurm job {job} ended without its result; waiting for the others", file=sys.stderr,
              flush=True)
        while _squeue(job):
            time.sleep(2)
        deadline = time.time() + 30  # accounting gets a job's end a moment after squeue drops it
        states = _states(job)
        while any(v in _PENDING for v in states.values()) and time.time() < deadline:
            time.sleep(1)
            states = _states(job)
        lines = []
        for i, overrides in enumerate(job_overrides):
            state = states.get(str(i), states.get("", "?")) if len(job_overrides) > 1 else states.get("", "?")
            if state != "COMPLETED":
                lines.append(f"  {job}_{i} {state}: {' '.join(overrides)}")
        print(f"sweep incomplete: {len(lines)} of {len(job_overrides)} jobs ended without their result:\n"
              + "\n".join(lines) + "\nthe runs of the other jobs are on disk; the same command again makes only "
              "what is missing", file=sys.stderr, flush=True)
        raise SweepIncomplete(INCOMPLETE_EXIT)
