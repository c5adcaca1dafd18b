"""Solve time of the STL planner on a scenario (default power_tower_2d4t), through the harness.

    python benchmarks/bench_planner.py [--scenario power_tower_2d4t] [--repeat 3]

Prints, per repetition, the time to build the problem (our Python plus CasADi's derivative
generation), IPOPT's solve time, the total ``plan()`` wall time, IPOPT's iterations and the
exact robustness the harness computes from the trajectory; then the median and the machine.
Compare with the paper: 21 s (2 drones / 4 targets), MATLAB + CasADi on an i7-8565U.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

from hydra import compose, initialize_config_dir  # noqa: E402

from towerbench.provenance import provenance  # noqa: E402
from towerbench.run import build_method_from_cfg, build_scenario_from_cfg, plan_and_check  # noqa: E402

CONF = Path(__file__).resolve().parents[1] / "conf"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="power_tower_2d4t")
    ap.add_argument("--method", default="stl")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("overrides", nargs="*", help="extra Hydra overrides, e.g. method.reg_weight=1e-5")
    args = ap.parse_args()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", overrides=[f"scenario={args.scenario}", f"method={args.method}", *args.overrides])
    scn = build_scenario_from_cfg(cfg.scenario)
    prov = provenance()
    print(f"{args.scenario} / {args.method}: {scn.n_drones} drones, {len(scn.targets)} targets, T = {scn.params.T} s")
    print(f"machine: {prov['cpu']}, {prov['n_cpus']} CPUs, Python {prov['python']}, casadi {prov['v_casadi']}")
    print(f"{'rep':>3} {'build_s':>8} {'solve_s':>8} {'total_s':>8} {'iters':>6} {'robustness':>11}  status")
    totals, solves = [], []
    for i in range(args.repeat):
        method = build_method_from_cfg(cfg.method)
        result, status, m, runtime = plan_and_check(scn, method, int(cfg.seed))
        b = result.build_time_s if result.build_time_s is not None else float("nan")
        s = result.solve_time_s if result.solve_time_s is not None else float("nan")
        totals.append(runtime)
        solves.append(s)
        print(f"{i:>3} {b:8.2f} {s:8.2f} {runtime:8.2f} {result.iterations or 0:>6} {m['robustness']:+11.3f}  "
              f"{status.value} ({result.solver_status}), success={m['success']}")
    print(f"median: solve {statistics.median(solves):.2f} s, total plan() {statistics.median(totals):.2f} s "
          f"(paper: 21 s for 2 drones / 4 targets, 43 s for 4 / 8)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
