"""Replanning latency of the event-triggered replanner (Sec. IV-B), on seeded disturbed states.

    python benchmarks/bench_replan.py [--scenario power_tower_2d4t] [--n 60] [--seed 0]

Plans the scenario once with the STL planner, builds the replanner (its NLPs, timed apart), then
replays ``--n`` triggers: a random drone at a random time, its measured state the plan's state
displaced by 0.5 to 2 m horizontally and 0 to 2 m/s in velocity (seeded; states inside an
obstacle or outside the workspace are redrawn). Prints the latency distribution (wall time from
the trigger to a checked segment or the decision to go back to the plan), the IPOPT share and
how many triggers got a replanned segment. The paper reports < 1 s; our aim is <= 100 ms.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402
from tqdm import tqdm  # noqa: E402

import towerbench.api as tb  # noqa: E402
from towerbench.methods.stl_planner import STLPlanner  # noqa: E402
from towerbench.sim.reference import Reference  # noqa: E402
from towerbench.sim.replanner import Replanner, ReplannerConfig  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="power_tower_2d4t")
    ap.add_argument("--n", type=int, default=60)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--set", nargs="*", default=[], metavar="KEY=VALUE",
                    help="replanner options, e.g. tol=1e-4 mu_strategy=monotone")
    args = ap.parse_args(argv)
    scn = tb.scenario(args.scenario)
    res = STLPlanner().plan(scn)
    if res.trajectory is None:
        print(f"bench_replan: the plan failed ({res.solver_status})", file=sys.stderr)
        return 1
    plan = res.trajectory
    from omegaconf import OmegaConf

    # values typed as on Hydra's command line (1e-4 is a float, true a bool)
    opts = OmegaConf.to_container(OmegaConf.from_dotlist(args.set))
    cfg = ReplannerConfig.from_config({"min_lead_s": 1.5, **opts}, scn.params.Ts)
    rng = np.random.default_rng(args.seed)
    lat, solve, ok, tried = [], [], 0, []
    rp = Replanner(scn, Reference(plan), cfg)
    t0 = time.perf_counter()
    rp.prepare()
    prepare = time.perf_counter() - t0
    T = scn.params.T
    for _ in tqdm(range(args.n), desc="replans", unit="trigger", file=sys.stderr):
        rp.ref = Reference(plan)  # every trigger against the original plan
        while True:
            d = int(rng.integers(scn.n_drones))
            t = round(float(rng.uniform(2.0, T - 8.0)) / cfg.T_e) * cfg.T_e
            k = int(round(t / scn.params.Ts))
            ang = rng.uniform(0, 2 * np.pi)
            p = plan.p[d, k] + rng.uniform(0.5, 2.0) * np.array([np.cos(ang), np.sin(ang), 0.0])
            v = plan.v[d, k] + rng.uniform(0.0, 2.0) * rng.normal(size=3) / np.sqrt(3)
            inside = any(np.max(p @ o.A.T - o.b) <= 0 for o in scn.obstacles)
            if not inside and scn.workspace.signed_distance_faces(p)[0] > 0:
                break
        tr = rp.replan(d, t, p, v, plan.a[d, k], float(np.linalg.norm(p - plan.p[d, k])))
        lat.append(tr.latency_ms), solve.append(tr.solve_ms), tried.append(tr.tried)
        ok += tr.replanned
    lat, solve = np.array(lat), np.array(solve)
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} CPUs, Python {platform.python_version()}")
    print(f"scenario {args.scenario}, {args.n} triggers (seed {args.seed}), T_e {cfg.T_e} s, T_g {cfg.T_g} s, "
          f"eta {cfg.eta} m")
    print(f"prepare (build {len(rp._nlps)} NLPs before the flight): {prepare:.2f} s")
    print(f"replanner options: {args.set or 'defaults'}")
    print(f"latency ms: median {np.median(lat):.1f}, p90 {np.percentile(lat, 90):.1f}, "
          f"p99 {np.percentile(lat, 99):.1f}, max {lat.max():.1f}"
          f"  (IPOPT share: median {np.median(solve):.1f} ms)")
    print(f"replanned {ok}/{args.n}; back to plan {args.n - ok}; waypoints tried: mean {np.mean(tried):.2f}, "
          f"max {max(tried)}")
    print(f"under 1 s: {np.mean(lat < 1000):.0%}; under 100 ms: {np.mean(lat <= 100):.0%}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
