"""Solve time against fleet size on the generated tower family (n drones, 2n targets, T = 60 s).

    python benchmarks/bench_scaling.py [--sizes 1 2 4 8] [--seed 0] [overrides ...]

Each size is planned once through the harness (exact robustness and checks computed from the
trajectory). Prints build time (our Python plus CasADi's derivatives), IPOPT's solve time,
total plan() time, iterations, robustness and whether every check passed; then the machine.
The paper reports 43 s for 4 drones / 8 targets (MATLAB + CasADi, i7-8565U).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

from hydra import compose, initialize_config_dir  # noqa: E402

from towerbench.provenance import provenance  # noqa: E402
from towerbench.run import build_method_from_cfg, plan_and_check  # noqa: E402
from towerbench.scenarios.generate import tower_family  # noqa: E402

CONF = Path(__file__).resolve().parents[1] / "conf"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1, 2, 4, 8])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--method", default="stl")
    ap.add_argument("overrides", nargs="*")
    a = ap.parse_args()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", overrides=[f"method={a.method}", *a.overrides])
    prov = provenance()
    print(f"machine: {prov['cpu']}, {prov['n_cpus']} CPUs; casadi {prov['v_casadi']}; method {a.method}")
    print(f"{'drones':>6} {'targets':>7} {'build_s':>8} {'solve_s':>8} {'total_s':>8} {'iters':>6} {'robust':>8}  status")
    for n in a.sizes:
        scn = tower_family(n, 2 * n, a.seed)
        res, status, m, runtime = plan_and_check(scn, build_method_from_cfg(cfg.method), a.seed)
        print(f"{n:>6} {2 * n:>7} {res.build_time_s or float('nan'):8.2f} {res.solve_time_s or float('nan'):8.2f} "
              f"{runtime:8.2f} {res.iterations or 0:>6} {m['robustness']:+8.3f}  {status.value} "
              f"({res.solver_status}), success={m['success']}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
