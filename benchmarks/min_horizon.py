"""Shortest horizon T with a checked plan, for one drone against a fleet on the same targets.

    python benchmarks/min_horizon.py [--case 4|8] [--drones 1 2] [--lo 20] [--hi 260] [--tol 5]

The paper reports that inspecting the tower took 60 s with several drones and 255 s with one
(Gazebo). Here: the targets and homes of power_tower_2d4t (case 4) or power_tower_4d8t
(case 8), the first n homes, balanced allocation, windows rescaled with T (targets inside
[0, 2T/3], home inside [2T/3, T]); bisection on T (whole seconds) for the shortest T whose
plan passes every harness check (exact robustness > 0, collision-free, separated, bounds).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")

from omegaconf import OmegaConf  # noqa: E402

from towerbench.methods.stl_planner import STLPlanner  # noqa: E402
from towerbench.harness.execute import plan_and_check  # noqa: E402
from towerbench.scenarios import build_scenario  # noqa: E402

CONF = Path(__file__).resolve().parents[1] / "conf" / "scenario"


def _base(case: int) -> dict:
    raw = OmegaConf.to_container(OmegaConf.load(CONF / "power_tower_2d4t.yaml"))
    if case == 8:
        extra = OmegaConf.to_container(OmegaConf.load(CONF / "power_tower_4d8t.yaml"))
        raw["targets"], raw["homes"] = extra["targets"], extra["homes"]
    raw.pop("_target_", None)
    raw.pop("mission", None)
    raw.pop("allocation", None)  # the bisection allocates its own (balanced) for each fleet size
    for t in raw["targets"]:
        t.pop("drone", None), t.pop("window_s", None)
    for h in raw["homes"]:
        h.pop("drone", None), h.pop("window_s", None)
    return raw


def feasible(case: int, n: int, T: float) -> tuple[bool, float, float]:
    cfg = _base(case)
    cfg["homes"] = cfg["homes"][:n]
    cfg["params"]["T"] = float(T)
    cfg["name"] = f"min_horizon_{case}t_{n}d_T{T:g}"
    scn = build_scenario(**cfg, allocation="balanced")
    res, status, m, runtime = plan_and_check(scn, STLPlanner(), 0)
    return bool(m["success"]), float(m["robustness"]), runtime


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", type=int, choices=(4, 8), default=4)
    ap.add_argument("--drones", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--lo", type=float, default=20.0)
    ap.add_argument("--hi", type=float, default=260.0)
    ap.add_argument("--tol", type=float, default=5.0)
    a = ap.parse_args()
    for n in a.drones:
        lo, hi = a.lo, a.hi
        ok, rob, rt = feasible(a.case, n, hi)
        print(f"{a.case} targets, {n} drone(s): T = {hi:g} s -> {'ok' if ok else 'no plan'} "
              f"(robustness {rob:+.3f}, {rt:.1f} s)", flush=True)
        if not ok:
            print(f"  no checked plan even at T = {hi:g} s; raise --hi", flush=True)
            continue
        while hi - lo > a.tol:
            mid = math.floor((lo + hi) / 2)
            ok, rob, rt = feasible(a.case, n, mid)
            print(f"  T = {mid:g} s -> {'ok' if ok else 'no plan'} (robustness {rob:+.3f}, {rt:.1f} s)", flush=True)
            lo, hi = (lo, mid) if ok else (mid, hi)
        print(f"{a.case} targets, {n} drone(s): shortest horizon with a checked plan in ({lo:g}, {hi:g}] s", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
