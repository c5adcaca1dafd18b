"""The energy-aware planner's trade-off: energy weight against rotor energy, robustness and clearance."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from towerbench.report.frame import succeeded  # noqa: E402
from paper_figs.registry import Rows, figure  # noqa: E402
from towerbench.report.claims import tradeoff_rows  # noqa: E402


def make(sweep: pd.DataFrame, basic: pd.Series | None = None):
    """``sweep``: rows of stl_energy runs (one scenario) with p_method_energy_weight; ``basic``: the eq. (3) row."""
    s = sweep.sort_values("p_method_energy_weight")
    w = s["p_method_energy_weight"].astype(float)
    fig, axes = plt.subplots(1, 4, figsize=(17, 3.8))
    for ax, col, label in ((axes[3], "energy_proxy_m2ps3", "energy proxy: sum of int ||a||^2 dt"),
                           (axes[0], "energy_J", "rotor energy, both drones [kJ]"),
                           (axes[1], "robustness", "exact robustness [m]"),
                           (axes[2], "min_clearance_m", "min clearance to obstacles [m]")):
        y = s[col].astype(float) / (1000 if col == "energy_J" else 1)
        ok = succeeded(s)
        ax.plot(w, y, "o-", color="tab:green", label="energy-aware (eq. 4)")
        ax.plot(w[~ok], y[~ok], "x", color="tab:red", ms=9, label="not a checked success")
        if basic is not None:
            ax.axhline(float(basic[col]) / (1000 if col == "energy_J" else 1), color="tab:blue", ls="--",
                       label="basic (eq. 3)")
        ax.set_xscale("log")
        ax.set_xlabel("energy weight")
        ax.set_ylabel(label)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"{s['scenario'].iloc[0]}: energy-aware planner, weight sweep (seed 0)", fontsize=10)
    fig.tight_layout()
    return fig


@figure("fig_energy_tradeoff.png", "needs the energy_tradeoff sweep")
def draw(rows: Rows):
    sweep = tradeoff_rows(rows.df, "power_tower_2d4t_ea")
    return make(sweep, rows.pick_run("power_tower_2d4t_ea", "stl")) if len(sweep) >= 2 else None
