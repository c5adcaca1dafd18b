"""Solve time of the STL planner through the harness, optionally side by side with an earlier commit's planner.

    python benchmarks/bench_planner.py [--scenario power_tower_2d4t] [--repeat 3] [--baseline c1ec1e4]
                                       [--cache off|warm] [overrides ...]

Every repetition plans in a fresh interpreter (as the harness's worker does) and prints the time
to build the problem (our Python plus CasADi's derivative generation), IPOPT's solve time, the
total ``plan()`` wall time, IPOPT's iterations and the exact robustness the harness computes from
the trajectory. With ``--baseline COMMIT`` the package and configs of that commit (``git
archive``) plan the same scenario in the same repetition, old and new alternating, and the ratio
old / new of ``plan()`` time is printed per pair and as a median: pairs measured back to back
hold when the machine's speed drifts. ``--cache off`` (default) builds every solver from scratch
(``TOWERBENCH_NLP_CACHE=off``); ``--cache warm`` plans once to fill a fresh on-disk cache, then
measures with it. Compare with the paper: 21 s (2 drones / 4 targets), MATLAB + CasADi on an i7-8565U.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tarfile
import tempfile
from pathlib import Path

from tqdm import tqdm

ROOT = Path(__file__).resolve().parents[1]

# one plan through the harness, in whatever towerbench is first on sys.path; prints one JSON line
_ONE = r"""
import json, os, sys
os.environ.setdefault("OMP_NUM_THREADS", "1")
from hydra import compose, initialize_config_dir
if os.path.isdir(os.path.join("towerbench", "harness")):  # the layout since the re-layout (issue 23)
    from towerbench.harness.config import build_method_from_cfg, build_scenario_from_cfg
    from towerbench.harness.execute import plan_and_check
else:  # an older commit's: the harness was towerbench/run.py (an editable install would otherwise mix trees)
    from towerbench.run import build_method_from_cfg, build_scenario_from_cfg, plan_and_check
conf, scenario, method, *over = sys.argv[1:]
with initialize_config_dir(config_dir=conf, version_base="1.3"):
    cfg = compose("config", overrides=[f"scenario={scenario}", f"method={method}", *over])
scn = build_scenario_from_cfg(cfg.scenario)
res, status, m, runtime = plan_and_check(scn, build_method_from_cfg(cfg.method), int(cfg.seed))
print("RESULT " + json.dumps({"build_s": res.build_time_s, "solve_s": res.solve_time_s, "total_s": runtime,
      "iters": res.iterations, "robustness": m["robustness"], "status": status.value,
      "solver_status": res.solver_status, "success": bool(m["success"]),
      "attempts": [t["robustness"] for t in (res.info or {}).get("restarts", [])]}))
"""


def run_one(src: Path, scenario: str, method: str, overrides: list[str], env: dict) -> dict:
    env = dict(env, PYTHONPATH=str(src), OMP_NUM_THREADS="1")
    proc = subprocess.run([sys.executable, "-c", _ONE, str(src / "conf"), scenario, method, *overrides],
                          capture_output=True, text=True, env=env, cwd=str(src))
    for line in proc.stdout.splitlines():
        if line.startswith("RESULT "):
            return json.loads(line[7:])
    raise RuntimeError(f"planning with {src} failed (rc {proc.returncode}):\n{proc.stderr[-3000:]}")


def checkout(commit: str, dest: Path) -> Path:
    """The package and configs of ``commit`` (git archive), without touching the working tree."""
    with tempfile.TemporaryFile() as tf:
        subprocess.run(["git", "-C", str(ROOT), "archive", commit, "towerbench", "conf"], stdout=tf, check=True)
        tf.seek(0)
        with tarfile.open(fileobj=tf) as tar:
            tar.extractall(dest, filter="data")
    return dest


def fmt(r: dict) -> str:
    return (f"{r['build_s'] or float('nan'):8.2f} {r['solve_s'] or float('nan'):8.2f} {r['total_s']:8.2f} "
            f"{r['iters'] or 0:>6} {r['robustness']:+11.4f}  {r['status']} ({r['solver_status']}), "
            f"success={r['success']}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="power_tower_2d4t")
    ap.add_argument("--method", default="stl")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--baseline", help="an earlier commit whose planner runs next to this one")
    ap.add_argument("--cache", choices=("off", "warm"), default="off")
    ap.add_argument("overrides", nargs="*", help="extra Hydra overrides (current code only), e.g. method.tol=1e-6")
    a = ap.parse_args()
    sys.path.insert(0, str(ROOT))
    from towerbench.harness.provenance import provenance

    prov = provenance()
    print(f"{a.scenario} / {a.method}, {a.repeat} repetitions, solver cache {a.cache}, git {prov.get('git_sha')}")
    print(f"machine: {prov['cpu']}, {prov['n_cpus']} CPUs, Python {prov['python']}, casadi {prov['v_casadi']}")
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ)
        if a.cache == "off":
            env["TOWERBENCH_NLP_CACHE"] = "off"
        else:
            env["TOWERBENCH_NLP_CACHE"] = str(Path(tmp) / "nlp-cache")
            run_one(ROOT, a.scenario, a.method, a.overrides, env)  # fills the cache
        old = checkout(a.baseline, Path(tmp) / "baseline") if a.baseline else None
        print(f"{'rep':>3} {'code':>8} {'build_s':>8} {'solve_s':>8} {'total_s':>8} {'iters':>6} {'robustness':>11}  status")
        new_t, ratios = [], []
        for i in tqdm(range(a.repeat), desc="repetitions", unit="rep", file=sys.stderr):
            if old is not None:
                r_old = run_one(old, a.scenario, a.method, [], env)
                print(f"{i:>3} {a.baseline[:8]:>8} {fmt(r_old)}", flush=True)
            r_new = run_one(ROOT, a.scenario, a.method, a.overrides, env)
            print(f"{i:>3} {'current':>8} {fmt(r_new)}", flush=True)
            new_t.append(r_new["total_s"])
            if old is not None:
                ratios.append(r_old["total_s"] / r_new["total_s"])
                print(f"    ratio {a.baseline[:8]} / current plan() time: {ratios[-1]:.2f}x", flush=True)
    print(f"median plan() time (current): {statistics.median(new_t):.2f} s "
          f"(paper: 21 s for 2 drones / 4 targets, 43 s for 4 / 8)")
    if ratios:
        print(f"median ratio {a.baseline[:8]} / current: {statistics.median(ratios):.2f}x "
              f"(min {min(ratios):.2f}x, max {max(ratios):.2f}x, {len(ratios)} pairs)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
