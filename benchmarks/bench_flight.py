"""A flight with the scalar quadrotor derivative and controller (towerbench/sim/rigid_body.py, se3_control.py)
against the same flight with RotorPy's own ``Multirotor._s_dot_fn`` and ``SE3Control.update``, pair by pair.

    python benchmarks/bench_flight.py [--pairs 3] [--scenario power_tower_2d4t] [--seed 0] [--flight nominal]

The plan is made once (``towerbench.api.plan``); each pair flies it both ways in this process, in turn, and
prints both wall times and their ratio, then the medians and the median ratio (pairs measured side by side
hold when the machine's speed drifts). Both ways must fly the same path: the script prints the largest
difference of the flown positions (m) and of the run's flight metrics (not its clocks), and fails above 1e-9.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time

import numpy as np


TIMES = ("flight_wall_s", "replan_prepare_s", "replan_latency_max_ms", "replan_latency_median_ms")  # clocks


def flown(res, flight: str, scalar: bool) -> tuple[float, np.ndarray, dict]:
    """Wall seconds, flown positions and flight metrics of ``res``'s plan flown under ``flight``."""
    from rotorpy.controllers.quadrotor_control import SE3Control

    import towerbench.sim.flight as flight_mod
    from towerbench.sim.rigid_body import pushed_multirotor

    keep = flight_mod.pushed_multirotor, flight_mod.scalar_se3_control
    if not scalar:
        flight_mod.pushed_multirotor = lambda: pushed_multirotor(scalar=False)
        flight_mod.scalar_se3_control = lambda: SE3Control
    try:
        t0 = time.perf_counter()
        out = res.fly(flight)
        wall = time.perf_counter() - t0
    finally:
        flight_mod.pushed_multirotor, flight_mod.scalar_se3_control = keep
    return wall, out.flight.flown.p, out.flight_metrics


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--pairs", type=int, default=3)
    ap.add_argument("--scenario", default="power_tower_2d4t")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--flight", default="nominal")
    args = ap.parse_args()
    import towerbench.api as tb

    res = tb.plan(args.scenario, method="stl", seed=args.seed)
    print(f"bench_flight: {args.scenario} / stl / seed {args.seed}, flight={args.flight}, {args.pairs} pairs")
    scalar_s, rotorpy_s, worst_p, worst_m = [], [], 0.0, 0.0
    for i in range(args.pairs):
        a_s, a_p, a_m = flown(res, args.flight, scalar=True)
        b_s, b_p, b_m = flown(res, args.flight, scalar=False)
        scalar_s.append(a_s), rotorpy_s.append(b_s)
        worst_p = max(worst_p, float(np.max(np.abs(a_p - b_p))))
        for k, v in b_m.items():
            if isinstance(v, float) and math.isfinite(v) and k not in TIMES:
                worst_m = max(worst_m, abs(a_m[k] - v) / max(1.0, abs(v)))
        print(f"  pair {i + 1}: scalar {a_s:6.2f} s   rotorpy {b_s:6.2f} s   ratio {b_s / a_s:4.2f}x")
    print(f"median: scalar {statistics.median(scalar_s):.2f} s, rotorpy {statistics.median(rotorpy_s):.2f} s, "
          f"median ratio {statistics.median(b / a for a, b in zip(scalar_s, rotorpy_s)):.2f}x")
    print(f"largest difference: flown positions {worst_p:.2e} m, flight metrics {worst_m:.2e} (relative)")
    if worst_p > 1e-9 or worst_m > 1e-9:
        raise SystemExit("bench_flight: the two ways flew different paths")


if __name__ == "__main__":
    main()
