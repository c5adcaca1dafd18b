"""Rebuild every paper figure and table from saved results: ``python -m paper_figs.make_all [RESULTS]``.

Reads RESULTS/runs.csv (default ``results``) and the run directories it points to; never
plans. Writes RESULTS/figures/*.png, the fleet animation RESULTS/figures/fleet_2d4t.gif and
RESULTS/summary.{md,tex}. With no results it says
which commands to run first and exits non-zero.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd

from paper_figs import animate, fig_disturbances, fig_distributions, fig_power, fig_scene, fig_states, fig_tracking, fig_tradeoff
from towerbench.harness.rundir import DamagedRunError, MissingRunError, load_flight, load_run
from towerbench.report.claims import tradeoff_rows
from towerbench.report.frame import succeeded, variants
from towerbench.report.tables import write_tables
from towerbench.harness.io import atomic_save_figure

FIRST = ("towerbench experiment=paper hydra/launcher=joblib, then "
         "python -m towerbench.collect results/runs --out results")

# (file name, figure module, scenario, method): paper figures of one saved run each
FIGURES = [
    ("fig03_scene_stl.png", fig_scene, "power_tower_2d4t", "stl"),
    ("fig10_states_stl.png", fig_states, "power_tower_2d4t", "stl"),
    ("fig05_scene_stl_energy.png", fig_scene, "power_tower_2d4t_ea", "stl_energy"),
    ("fig11_states_stl_energy.png", fig_states, "power_tower_2d4t_ea", "stl_energy"),
    ("fig04_scene_stl_4d8t.png", fig_scene, "power_tower_4d8t", "stl"),
    ("fig08_scene_rrtstar.png", fig_scene, "power_tower_2d4t", "rrtstar"),
    ("fig08b_states_rrtstar.png", fig_states, "power_tower_2d4t", "rrtstar"),
]
# Fig. 7 compares the two planners on the energy-aware scenario
POWER = ("fig07_power.png", "power_tower_2d4t_ea", {"basic (eq. 3)": "stl", "energy-aware (eq. 4)": "stl_energy"})
TRADEOFF = ("fig_energy_tradeoff.png", "power_tower_2d4t_ea")
# flown runs: (file, scenario, {column label: method}, variant: the runs' `overrides`)
TRACKING = ("fig12_tracking.png", "power_tower_2d4t", {"kinodynamic RRT*": "rrtstar", "STL planner": "stl"},
            "flight=nominal")
DISTURBANCES = [
    ("fig06_disturbances.png", "power_tower_2d4t", "stl",
     ("flight=paper_disturbances", "flight.replanner.enabled=True,flight=paper_disturbances"), "disturbance"),
    ("fig06b_disturbances_hold.png", "power_tower_2d4t", "stl",
     ("flight.replanner.hold_force_N=3.0,flight=paper_disturbances",), "replanner_hold"),
]
# the README's animation of the main result: (file, scenario, method, variant), paper_figs.animate
ANIMATION = ("fleet_2d4t.gif", "power_tower_2d4t", "stl", "flight=nominal")


def pick_flight(df: pd.DataFrame, scenario: str, method: str, variant) -> pd.Series | None:
    """The lowest-seed flown run of (scenario, method) whose plan is a checked success, made with ``variant``
    (the runs' ``overrides``, or a tuple of equivalent ones)."""
    wanted = (variant,) if isinstance(variant, str) else tuple(variant)
    if "flight_status" not in df:
        return None
    g = df[(df["scenario"] == scenario) & (df["method"] == method) & (variants(df).isin(wanted))
           & (df["flight_status"] == "flown") & succeeded(df)]
    return g.sort_values("seed").iloc[0] if len(g) else None


def _default_options(g: pd.DataFrame) -> pd.DataFrame:
    """Runs made with the method's configured options (no overrides beyond scenario, method and seed)."""
    return g[variants(g) == ""]


def pick_run(df: pd.DataFrame, scenario: str, method: str) -> pd.Series | None:
    """The lowest-seed successful run of (scenario, method) with default options, else None.

    A run that is not a checked success is never drawn as a plan.
    """
    g = _default_options(df[(df["scenario"] == scenario) & (df["method"] == method)])
    ok = g[succeeded(g)]
    return ok.sort_values("seed").iloc[0] if len(ok) else None


def main(argv: list[str] | None = None) -> int:
    """Every figure it can make, then the tables; a damaged or missing run skips only its figure.

    Exits 0 when every figure was made, 1 when some could not be (each named), 2 without data.
    """
    argv = sys.argv[1:] if argv is None else argv
    root = Path(argv[0]) if argv else Path("results")
    csv = root / "runs.csv"
    if not csv.is_file():
        print(f"make_all: error: {csv} not found; run first: {FIRST}", file=sys.stderr)
        return 2
    try:
        df = pd.read_csv(csv)
    except (pd.errors.EmptyDataError, pd.errors.ParserError, UnicodeDecodeError) as e:
        print(f"make_all: error: {csv} is not a runs table ({e}); run first: {FIRST}", file=sys.stderr)
        return 2
    lack = [c for c in ("scenario", "method", "seed", "status", "run_dir") if c not in df.columns]
    if df.empty or lack:
        why = "has no rows" if not lack else f"lacks columns {', '.join(lack)}"
        print(f"make_all: error: {csv} {why}; run first: {FIRST}", file=sys.stderr)
        return 2
    made, missing, failed = [], [], []

    def save(name: str, fig) -> Path:
        atomic_save_figure(root / "figures" / name, fig, dpi=130)
        plt.close(fig)
        return root / "figures" / name

    def attempt(name: str, build) -> None:
        """Make one figure; a run that is missing or damaged skips this figure only."""
        try:
            fig = build()
        except (MissingRunError, DamagedRunError) as e:
            failed.append(f"{name}: {e}")
            return
        if isinstance(fig, str):
            missing.append(f"{name} ({fig})")
        else:
            made.append(save(name, fig))

    def several(labels: dict, pick, load) -> dict:
        """{label: loaded run} for every (label, method) whose run ``pick(method)`` finds."""
        rows = {label: pick(method) for label, method in labels.items()}
        return {label: load(root / row["run_dir"]) for label, row in rows.items() if row is not None}

    for name, mod, scenario, method in FIGURES:
        def one(mod=mod, scenario=scenario, method=method):
            row = pick_run(df, scenario, method)
            return f"no successful {scenario}/{method} run" if row is None else mod.make(load_run(root / row["run_dir"]))
        attempt(name, one)

    name, scenario, labels = POWER

    def power():
        runs = several(labels, lambda m: pick_run(df, scenario, m), load_run)
        return (fig_power.make(runs) if len(runs) == len(labels)
                else f"needs successful {scenario} runs of {', '.join(labels.values())}")
    attempt(name, power)

    attempt("fig_distributions.png", lambda: fig_distributions.make(df))

    name, scenario = TRADEOFF

    def tradeoff():
        sweep = tradeoff_rows(df, scenario)
        return fig_tradeoff.make(sweep, pick_run(df, scenario, "stl")) if len(sweep) >= 2 else \
            "needs the energy_tradeoff sweep"
    attempt(name, tradeoff)

    name, scenario, labels, var = TRACKING

    def tracking():
        flights = several(labels, lambda m: pick_flight(df, scenario, m, var), load_flight)
        return fig_tracking.make(flights) if len(flights) == len(labels) else "needs `towerbench experiment=flight`"
    attempt(name, tracking)

    for name, scenario, method, var, experiment in DISTURBANCES:
        def dist(scenario=scenario, method=method, var=var, experiment=experiment):
            row = pick_flight(df, scenario, method, var)
            return (f"needs `towerbench experiment={experiment}`" if row is None
                    else fig_disturbances.make(load_flight(root / row["run_dir"])))
        attempt(name, dist)

    name, scenario, method, var = ANIMATION
    row = pick_flight(df, scenario, method, var)
    if row is None:
        missing.append(f"{name} (needs `towerbench experiment=flight`)")
    else:
        try:
            flight = load_flight(root / row["run_dir"])
            fig, anim, n = animate.build(flight.run, flight, speed=6.0, fps=10.0, dpi=70)
            animate.write(anim, n, root / "figures" / name, fps=10.0, dpi=70)
            plt.close(fig)
            made.append(root / "figures" / name)
        except (MissingRunError, DamagedRunError) as e:
            failed.append(f"{name}: {e}")

    made += write_tables(df, root)
    for m in made:
        print(f"wrote {m}")
    for m in missing:
        print(f"make_all: warning: skipped {m}", file=sys.stderr)
    for m in failed:
        print(f"make_all: error: {m}", file=sys.stderr)
    if failed:
        return 1
    return 0 if len(made) > 2 else 2


if __name__ == "__main__":
    sys.exit(main())
