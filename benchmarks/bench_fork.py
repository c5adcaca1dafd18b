"""What a run's child costs: a small sweep with each run's child forked from the towerbench process, against
the same sweep with a fresh interpreter per run (``TOWERBENCH_FORK_RUNS=0``), pair by pair.

    python benchmarks/bench_fork.py [--pairs 5] [--seeds 0,1,2] [overrides ...]

Each pair runs ``towerbench -m scenario=power_tower_2d4t_short method=stl seed=SEEDS force=true`` (and the
overrides) once each way, in turn, into a scratch folder, and prints both wall times and their ratio; then
the medians, the median ratio (pairs measured side by side hold when the machine's speed drifts) and the
time saved per run. Both ways must plan the same trajectories: the script compares the runs'
trajectory.csv files by hash and fails if they differ.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def sweep(runs: Path, seeds: str, overrides: list[str], fork: bool) -> tuple[float, dict]:
    """Wall seconds of one sweep, and {run directory name: trajectory hash} of its runs."""
    env = dict(os.environ, TOWERBENCH_FORK_RUNS="1" if fork else "0")
    args = [sys.executable, "-m", "towerbench", "-m", "scenario=power_tower_2d4t_short", "method=stl",
            f"seed={seeds}", f"runs_dir={runs}", "force=true", *overrides]
    t0 = time.perf_counter()
    proc = subprocess.run(args, cwd=ROOT, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if proc.returncode != 0:
        raise SystemExit(f"bench_fork: the sweep failed (exit {proc.returncode}): {proc.stderr.strip()[-400:]}")
    hashes = {p.parent.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in runs.rglob("trajectory.csv")}
    return wall, hashes


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=5)
    ap.add_argument("--seeds", default="0,1,2")
    ap.add_argument("overrides", nargs="*")
    a = ap.parse_args()
    n_runs = len(a.seeds.split(","))
    sys.path.insert(0, str(ROOT))
    from towerbench.harness.provenance import provenance

    prov = provenance()
    print(f"git {prov.get('git_sha')}{' (dirty)' if prov.get('git_dirty') else ''}; machine: {prov['cpu']}, "
          f"{prov['n_cpus']} CPUs; {n_runs} runs per sweep")
    forked, fresh, ratios = [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(a.pairs):
            t_fork, h_fork = sweep(Path(tmp) / "fork", a.seeds, a.overrides, True)
            t_fresh, h_fresh = sweep(Path(tmp) / "fresh", a.seeds, a.overrides, False)
            if h_fork != h_fresh:
                print(f"bench_fork: the forked and the fresh runs planned different trajectories: {h_fork} {h_fresh}",
                      file=sys.stderr)
                return 1
            forked.append(t_fork)
            fresh.append(t_fresh)
            ratios.append(t_fork / t_fresh)
            print(f"pair {i + 1}: forked {t_fork:6.2f} s   fresh {t_fresh:6.2f} s   ratio {t_fork / t_fresh:.3f}")
    saved = (statistics.median(fresh) - statistics.median(forked)) / n_runs
    print(f"median: forked {statistics.median(forked):.2f} s, fresh {statistics.median(fresh):.2f} s, "
          f"ratio {statistics.median(ratios):.3f}; {saved:.2f} s less per run; the same trajectories")
    return 0


if __name__ == "__main__":
    sys.exit(main())
