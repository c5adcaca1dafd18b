"""Where a result came from: code version, package versions, machine."""

from __future__ import annotations

import datetime as _dt
import functools
import os
import platform
import subprocess
from importlib import metadata
from pathlib import Path

PACKAGES = ("numpy", "scipy", "casadi", "python-fcl", "hydra-core", "pandas", "matplotlib", "ompl", "rotorpy")


def _git(*args: str) -> str | None:
    try:
        out = subprocess.run(["git", *args], cwd=Path(__file__).resolve().parent, capture_output=True,
                             text=True, timeout=10)
    except (OSError, subprocess.TimeoutExpired):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def _cpu() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def provenance() -> dict:
    status = _git("status", "--porcelain", "--untracked-files=no")
    out = {
        "git_sha": _git("rev-parse", "HEAD") or "unknown",
        "git_dirty": None if status is None else bool(status),
        "host": platform.node(),
        "cpu": _cpu(),
        "n_cpus": os.cpu_count(),
        "python": platform.python_version(),
        "timestamp_utc": _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds"),
    }
    return {**out, **_versions()}


@functools.cache
def _versions() -> dict:
    """The installed versions of PACKAGES, read once per process (about 20 ms of metadata files a run): what a
    process imported does not change under it, even when a package on disk is upgraded meanwhile."""
    out = {}
    for pkg in PACKAGES:
        try:
            out[f"v_{pkg.replace('-', '_')}"] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[f"v_{pkg.replace('-', '_')}"] = None
    return out
