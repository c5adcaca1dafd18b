"""Rebuild every paper figure and table from saved results: ``python -m paper_figs.make_all [RESULTS]``.

Reads RESULTS/runs.csv (default ``results``) and the run directories it points to; never
plans. Writes RESULTS/figures/*.png and RESULTS/summary.{md,tex}. With no results it says
which commands to run first and exits non-zero.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd

from paper_figs import fig_power, fig_scene, fig_states, fig_tradeoff
from paper_figs.rundata import MissingRunError, load_run
from towerbench.collect import write_tables
from towerbench.io import atomic_save_figure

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


def _default_options(g: pd.DataFrame) -> pd.DataFrame:
    """Runs made with the method's configured options (no extra overrides in the run directory)."""
    parts = g["run_dir"].astype(str).str.rstrip("/").str.split("/")
    return g[parts.str[-1].str.startswith("seed")]


def pick_run(df: pd.DataFrame, scenario: str, method: str) -> pd.Series | None:
    """The lowest-seed successful run of (scenario, method) with default options, else None.

    A run that is not a checked success is never drawn as a plan.
    """
    g = _default_options(df[(df["scenario"] == scenario) & (df["method"] == method)])
    ok = g[g["success"].astype(str).str.lower() == "true"] if "success" in g else g.iloc[0:0]
    return ok.sort_values("seed").iloc[0] if len(ok) else None


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    root = Path(argv[0]) if argv else Path("results")
    csv = root / "runs.csv"
    if not csv.is_file():
        print(f"make_all: error: {csv} not found; run first: {FIRST}", file=sys.stderr)
        return 2
    df = pd.read_csv(csv)
    if df.empty:
        print(f"make_all: error: {csv} has no rows; run first: {FIRST}", file=sys.stderr)
        return 2
    made, missing = [], []
    for name, mod, scenario, method in FIGURES:
        row = pick_run(df, scenario, method)
        if row is None:
            missing.append(f"{name} (no successful {scenario}/{method} run)")
            continue
        try:
            data = load_run(root / row["run_dir"])
        except MissingRunError as e:
            missing.append(f"{name} ({e})")
            continue
        fig = mod.make(data)
        atomic_save_figure(root / "figures" / name, fig, dpi=130)
        plt.close(fig)
        made.append(root / "figures" / name)
    name, scenario, labels = POWER
    runs = {}
    for label, method in labels.items():
        row = pick_run(df, scenario, method)
        if row is not None:
            runs[label] = load_run(root / row["run_dir"])
    if len(runs) == len(labels):
        fig = fig_power.make(runs)
        atomic_save_figure(root / "figures" / name, fig, dpi=130)
        plt.close(fig)
        made.append(root / "figures" / name)
    else:
        missing.append(f"{name} (needs successful {scenario} runs of {', '.join(labels.values())})")
    name, scenario = TRADEOFF
    sweep = df[(df["scenario"] == scenario) & (df["method"] == "stl_energy")
               & df["run_dir"].astype(str).str.contains("energy_weight")]
    if len(sweep) >= 2:
        fig = fig_tradeoff.make(sweep, pick_run(df, scenario, "stl"))
        atomic_save_figure(root / "figures" / name, fig, dpi=130)
        plt.close(fig)
        made.append(root / "figures" / name)
    else:
        missing.append(f"{name} (needs the energy_tradeoff sweep)")
    made += write_tables(df, root)
    for m in made:
        print(f"wrote {m}")
    for m in missing:
        print(f"make_all: warning: skipped {m}", file=sys.stderr)
    return 0 if len(made) > 2 else 2


if __name__ == "__main__":
    sys.exit(main())
