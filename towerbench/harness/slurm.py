"""What a run needs from Slurm when it runs as a Slurm job: how long the job has left.

A job past its time limit is killed by Slurm, and a killed job writes no row. So a run inside a
Slurm job plans, flies and checks under ``min(harness.timeout_s, budget)``, where the budget is
the job's time left (``squeue -o %L``) less the lead of the launcher's warning signal
(submitit sends USR2 ``hydra.launcher.signal_delay_s`` before the limit and then ends the job;
Slurm may send it up to a minute early) and a margin for writing the row. A run that outgrows the budget ends as a ``timeout`` row,
like any other timeout, before Slurm ends the job.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys

MARGIN_S = 10.0  # for writing the timeout row and leaving the job before the signal
# sbatch(1), --signal: "Due to the resolution of event handling by Slurm, the signal may be sent
# up to 60 seconds earlier than specified" (seen here: 18 s early on a 1-minute job)
SIGNAL_EARLY_S = 60.0

_TIME = re.compile(r"^(?:(\d+)-)?(?:(\d+):)?(\d+):(\d+)$")


def parse_time_left(text: str) -> float | None:
    """Seconds in squeue's ``%L`` (``[days-][hours:]minutes:seconds``); None for no limit (UNLIMITED, NOT_SET)."""
    text = text.strip()
    m = _TIME.match(text)
    if m is None:
        if text.upper() in ("UNLIMITED", "NOT_SET", "INVALID", ""):
            return None
        raise ValueError(f"squeue time left {text!r} is not [days-][hours:]minutes:seconds")
    d, h, mi, s = (int(g) if g else 0 for g in m.groups())
    return float(((d * 24 + h) * 60 + mi) * 60 + s)


def job_time_left_s(environ=os.environ) -> float | None:
    """Seconds until this Slurm job's time limit; None outside a Slurm job, with no limit, or when squeue fails."""
    job = environ.get("SLURM_JOB_ID")
    if not job:
        return None
    try:
        out = subprocess.run(["squeue", "-h", "-j", job, "-o", "%L"], capture_output=True, text=True, timeout=30)
        if out.returncode != 0:
            raise OSError(out.stderr.strip() or f"exit {out.returncode}")
        return parse_time_left(out.stdout.splitlines()[0] if out.stdout.strip() else "")
    except (OSError, subprocess.TimeoutExpired, ValueError) as e:
        print(f"towerbench: cannot read Slurm job {job}'s time left ({e}); only harness.timeout_s limits this run",
              file=sys.stderr)
        return None


def timeout_within_job(timeout_s: float, signal_lead_s: float, time_left_s: float | None) -> tuple[float, str]:
    """The run's timeout inside a Slurm job with ``time_left_s``, and why: (timeout, "") when the job allows it all."""
    if time_left_s is None:
        return timeout_s, ""
    early = SIGNAL_EARLY_S if signal_lead_s > 0 else 0.0
    budget = time_left_s - signal_lead_s - early - MARGIN_S
    if budget >= timeout_s:
        return timeout_s, ""
    budget = max(budget, 1.0)
    signal = f", the launcher's signal lead of {signal_lead_s:g} s (which Slurm may send {early:g} s early)" \
        if signal_lead_s > 0 else ""
    return budget, (f"the Slurm job's time limit: {time_left_s:g} s left at the start, less{signal} and a "
                    f"margin of {MARGIN_S:g} s")


def launcher_signal_lead_s(launcher) -> float:
    """The lead of the warning signal a Hydra launcher config asks Slurm for (submitit's signal_delay_s), else 0."""
    if launcher is None:
        return 0.0
    lead = launcher.get("signal_delay_s", 0)
    return float(lead) if isinstance(lead, (int, float)) and not isinstance(lead, bool) else 0.0
