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


# the checkout this code runs from, if it runs from one: towerbench/harness/provenance.py is two folders down
CHECKOUT = Path(__file__).resolve().parents[2]


def _git(*args: str) -> str | None:
    """git's output in the checkout, or None. Only in a checkout of towerbench itself: an installed towerbench
    (site-packages) inside a git repository of one's own (a project's .venv) must not name that project's commit."""
    if not (CHECKOUT / ".git").exists() or not (CHECKOUT / "towerbench" / "harness" / "provenance.py").is_file():
        return None
    try:
        out = subprocess.run(["git", *args], cwd=CHECKOUT, capture_output=True, text=True, timeout=10)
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


def _commit_and_dirty() -> tuple[str, bool | None]:
    """HEAD's commit and whether a tracked file differs from it, from one ``git status`` (its porcelain v2 header
    names the commit); ("unknown", None) outside a git checkout, "unknown" before the first commit."""
    status = _git("status", "--porcelain=v2", "--branch", "--untracked-files=no")
    if status is None:
        return "unknown", None
    lines = status.splitlines()
    oid = next((ln.split()[2] for ln in lines if ln.startswith("# branch.oid ")), "unknown")
    return (oid if oid != "(initial)" else "unknown"), any(not ln.startswith("#") for ln in lines)


def provenance() -> dict:
    sha, dirty = _commit_and_dirty()
    out = {
        "git_sha": sha,
        "git_dirty": dirty,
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
    from towerbench import __version__

    out = {"v_towerbench": __version__}  # the code itself: all an installed wheel can say of its version
    for pkg in PACKAGES:
        try:
            out[f"v_{pkg.replace('-', '_')}"] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[f"v_{pkg.replace('-', '_')}"] = None
    return out
