"""The tail over seeds: every seed of one scenario planned by stl, its time against the median, its robustness.

    python benchmarks/bench_seeds.py [--scenario power_tower_2d4t] [--seeds 0-19] [--repeat 1] [--baseline de4630c]
                                     [--slow 3] [--pairs A,B,...] [overrides ...]

Each seed plans in a fresh interpreter (as the harness's worker does, ``bench_planner.run_one``),
one after another. The table gives per seed the build, solve and plan() time, IPOPT's iterations,
the exact robustness the harness computes (and, where the first start fell under the restart bar, each
attempt's robustness at the round it ended), and the plan time over the median; then the slowest
seed's ratio (issue 27's goal: at most 3x) and the least robustness (goal: at least +0.95), each
with its verdict, and the same ratio in IPOPT iterations, which no machine's speed moves. ``--repeat R``
plans every seed R times in R passes over the seeds (0, 1, ..., 0, 1, ...), so that a machine that speeds
up or slows down during the run moves every seed alike, and takes each seed's median time. With
``--baseline COMMIT`` the three slowest seeds (and any over ``--slow`` x the median) are planned again
by that commit's package and configs, back to back with the current code, and the ratio old / new is
printed per seed (``--pairs A,B`` adds seeds of your choice, such as the ones that were slow at the
baseline): pairs measured side by side hold when the machine's speed drifts.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_planner import ROOT, checkout, run_one  # noqa: E402


def seed_range(text: str) -> list[int]:
    lo, _, hi = text.partition("-")
    try:
        seeds = list(range(int(lo), int(hi or lo) + 1))
    except ValueError:
        raise SystemExit(f"bench_seeds: --seeds must be A or A-B (got {text!r})") from None
    if not seeds:
        raise SystemExit(f"bench_seeds: --seeds {text!r} is empty")
    return seeds


def _pairs(text: str | None) -> list[int]:
    try:
        return [int(x) for x in (text or "").split(",") if x.strip()]
    except ValueError:
        raise SystemExit(f"bench_seeds: --pairs must be seeds A,B,... (got {text!r})") from None


def _attempts(r: dict) -> str:
    """The restarts, where the first start fell under the bar: each attempt's robustness (at the round it ended)."""
    tried = r.get("attempts") or []
    return "" if len(tried) < 2 else "  attempts " + ", ".join("-" if x is None else f"{x:+.3f}" for x in tried)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="power_tower_2d4t")
    ap.add_argument("--method", default="stl")
    ap.add_argument("--seeds", default="0-19")
    ap.add_argument("--baseline", help="an earlier commit whose planner runs next to this one on the slow seeds")
    ap.add_argument("--repeat", type=int, default=1, help="passes over the seeds; each seed's median time is taken")
    ap.add_argument("--slow", type=float, default=3.0, help="a seed over this many times the median is a tail")
    ap.add_argument("--pairs", help="with --baseline: these seeds (A,B,...) side by side as well, e.g. the ones that "
                                    "were slow at the baseline")
    ap.add_argument("overrides", nargs="*")
    a = ap.parse_args()
    seeds = seed_range(a.seeds)
    pairs = _pairs(a.pairs)
    if a.repeat < 1:
        raise SystemExit(f"bench_seeds: --repeat must be >= 1 (got {a.repeat})")
    sys.path.insert(0, str(ROOT))
    from towerbench.harness.provenance import provenance

    prov = provenance()
    print(f"{a.scenario} / {a.method}, seeds {seeds[0]}-{seeds[-1]}, git {prov.get('git_sha')}"
          f"{' (dirty)' if prov.get('git_dirty') else ''}")
    print(f"machine: {prov['cpu']}, {prov['n_cpus']} CPUs, Python {prov['python']}, casadi {prov['v_casadi']}")
    env = dict(os.environ, TOWERBENCH_NLP_CACHE="off")
    rows, runs = {}, {s: [] for s in seeds}
    for rep in range(a.repeat):
        for s in seeds:
            r = run_one(ROOT, a.scenario, a.method, [f"seed={s}", *a.overrides], env)
            rows.setdefault(s, r)
            runs[s].append(r["total_s"])
            tag = f" (pass {rep + 1})" if a.repeat > 1 else ""
            print(f"seed {s:>3}{tag}: build {r['build_s'] or float('nan'):6.2f} s  "
                  f"solve {r['solve_s'] or float('nan'):6.2f} s  plan {r['total_s']:6.2f} s  {r['iters'] or 0:>5} "
                  f"iterations  robustness {r['robustness']:+.4f}  {r['status']}{_attempts(r)}", flush=True)
    times = {s: statistics.median(runs[s]) for s in seeds}
    med = statistics.median(times.values())
    slowest = max(times, key=times.get)
    worst = min(rows, key=lambda s: rows[s]["robustness"])
    print(f"\n{'seed':>4} {'plan_s':>7} {'x median':>8} {'robustness':>11}")
    for s in seeds:
        print(f"{s:>4} {times[s]:7.2f} {times[s] / med:8.2f} {rows[s]['robustness']:+11.4f}")
    ratio = times[slowest] / med
    passes = f" (each seed the median of {a.repeat} passes)" if a.repeat > 1 else ""
    print(f"\nmedian plan time {med:.2f} s{passes}; slowest seed {slowest}: {times[slowest]:.2f} s = {ratio:.2f}x the median "
          f"({'within' if ratio <= a.slow else 'OVER'} {a.slow:g}x)")
    its = {s: r["iters"] or 0 for s, r in rows.items()}
    med_it, most = statistics.median(its.values()), max(its, key=its.get)
    print(f"in IPOPT iterations: median {med_it:g}; most: seed {most}, {its[most]} = "
          f"{its[most] / med_it:.2f}x the median")
    print(f"least robustness: seed {worst}, {rows[worst]['robustness']:+.4f} "
          f"({'>=' if rows[worst]['robustness'] >= 0.95 else 'BELOW'} +0.95); "
          f"{sum(r['success'] for r in rows.values())}/{len(rows)} checked solutions")
    if a.baseline:
        slow = sorted(times, key=times.get, reverse=True)
        pick = sorted(set(slow[:3]) | {s for s in seeds if times[s] > a.slow * med} | set(pairs))
        with tempfile.TemporaryDirectory() as tmp:
            old = checkout(a.baseline, Path(tmp) / "baseline")
            print(f"\nside by side with {a.baseline} on the slowest seeds (old, then new, per seed):")
            for s in pick:
                r_old = run_one(old, a.scenario, a.method, [f"seed={s}"], env)
                r_new = run_one(ROOT, a.scenario, a.method, [f"seed={s}", *a.overrides], env)
                print(f"seed {s:>3}: {a.baseline[:8]} {r_old['total_s']:6.2f} s ({r_old['robustness']:+.4f})  current "
                      f"{r_new['total_s']:6.2f} s ({r_new['robustness']:+.4f})  ratio old / new "
                      f"{r_old['total_s'] / r_new['total_s']:.2f}x", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
