"""Solve time against fleet size on the generated tower family (n drones, 2n targets, T = 60 s).

    python benchmarks/bench_scaling.py [--sizes 1 2 4 8 16 32] [--seed 0] [--out results/benchmarks/scaling.csv]
                                       [overrides ...]

Each size is planned once through the harness (exact robustness and checks computed from the
trajectory). Prints build time (our Python plus CasADi's derivatives), IPOPT's solve time, total
plan() time, iterations, time per iteration, robustness and whether every check passed; a size
that fails is a row with its status (an exception becomes status ``error`` with its message),
never a crash. Then the fitted exponent b of time ~ n^b (least squares on log-log, the successful
sizes from 2 drones up) for plan(), build and solve. ``--out`` writes the rows as CSV (written whole, then renamed), for
``paper_figs/fig_scaling.py``. The paper reports 21 s for 2 drones / 4 targets and 43 s for 4 / 8
(MATLAB + CasADi, i7-8565U).
"""

from __future__ import annotations

import argparse
import csv
import math
import os
import sys
import traceback
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

import pandas as pd  # noqa: E402
from hydra import compose, initialize_config_dir  # noqa: E402
from tqdm import tqdm  # noqa: E402

from towerbench.harness.provenance import provenance  # noqa: E402
from towerbench.harness.config import build_method_from_cfg  # noqa: E402
from towerbench.harness.execute import plan_and_check  # noqa: E402
from towerbench.scenarios.generate import tower_family  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from paper_figs.fig_scaling import fitted_exponent  # noqa: E402

CONF = Path(__file__).resolve().parents[1] / "conf"
COLUMNS = ["drones", "targets", "build_s", "solve_s", "total_s", "iters", "s_per_iter", "robustness", "status",
           "solver_status", "success", "message", "exact_stage"]


def one(n: int, seed: int, method_cfg) -> dict:
    row = {"drones": n, "targets": 2 * n}
    try:
        scn = tower_family(n, 2 * n, seed)
        res, status, m, runtime = plan_and_check(scn, build_method_from_cfg(method_cfg), seed)
        it = res.iterations or 0
        row.update(build_s=res.build_time_s, solve_s=res.solve_time_s, total_s=runtime, iters=it,
                   s_per_iter=(res.solve_time_s / it) if it and res.solve_time_s else math.nan,
                   robustness=m["robustness"], status=status.value, solver_status=res.solver_status,
                   success=bool(m["success"]), message=res.message,
                   # "skipped: ..." when the smooth plan was already at the mission's ceiling (skip_at_ceiling)
                   exact_stage=(res.info or {}).get("exact_stage", "ran" if any(
                       r.get("stage") == "exact" for r in (res.info or {}).get("rounds", [])) else "none"))
    except Exception as e:  # a size that fails is a row, not a crash
        traceback.print_exc()
        row.update(build_s=math.nan, solve_s=math.nan, total_s=math.nan, iters=math.nan, s_per_iter=math.nan,
                   robustness=math.nan, status="error", solver_status="", success=False,
                   message=f"{type(e).__name__}: {e}", exact_stage="")
    return row


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1, 2, 4, 8, 16, 32])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--method", default="stl")
    ap.add_argument("--out", type=Path)
    ap.add_argument("overrides", nargs="*")
    a = ap.parse_args()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", overrides=[f"method={a.method}", *a.overrides])
    prov = provenance()
    print(f"machine: {prov['cpu']}, {prov['n_cpus']} CPUs; casadi {prov['v_casadi']}; method {a.method}; "
          f"git {prov.get('git_sha')}; solver cache {os.environ.get('TOWERBENCH_NLP_CACHE', 'default')}")
    print(f"{'drones':>6} {'targets':>7} {'build_s':>8} {'solve_s':>8} {'total_s':>8} {'iters':>6} {'ms/iter':>8} "
          f"{'robust':>8}  status")
    rows = []
    for n in tqdm(a.sizes, desc="fleet sizes", unit="size", file=sys.stderr):
        r = one(n, a.seed, cfg.method)
        rows.append(r)
        print(f"{n:>6} {2 * n:>7} {r['build_s']:8.2f} {r['solve_s']:8.2f} {r['total_s']:8.2f} {r['iters']:>6} "
              f"{1e3 * r['s_per_iter']:8.1f} {r['robustness']:+8.3f}  {r['status']} ({r['solver_status']}), "
              f"success={r['success']} {r['message']}", flush=True)
    df = pd.DataFrame(rows)
    for col, what in (("total_s", "plan()"), ("build_s", "build"), ("solve_s", "solve")):
        fit = fitted_exponent(df, col)
        print(f"fitted exponent of {what} time against drones: "
              + ("n/a (fewer than two successful sizes from 2 drones)" if fit is None
                 else f"{fit[0]:.2f} (the successful sizes {fit[2]}-{fit[3]})"))
    if a.out:
        a.out.parent.mkdir(parents=True, exist_ok=True)
        tmp = a.out.with_suffix(".tmp")
        with open(tmp, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=COLUMNS)
            w.writeheader()
            w.writerows(rows)
        os.replace(tmp, a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
