"""Distributions over the seeds of the paper sweep: box plots per (scenario, method) from saved rows.

One column per metric (plan time, exact robustness, path length, energy proxy), one box per
method within each scenario, over the distinct replicates of the runs made with the method's
configured options (``overrides`` empty); every replicate is also drawn as a dot, and a run that
is not a checked solution as a red cross. Success rates are in the x labels.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from towerbench.report.frame import numeric, replicates, succeeded, variants  # noqa: E402
from paper_figs.registry import Rows, figure  # noqa: E402

METRICS = [("runtime_s", "plan time (s)", True), ("robustness", "exact robustness", False),
           ("path_length_m", "path length (m)", False), ("energy_proxy_m2ps3", "energy proxy (m$^2$/s$^3$)", False)]
SCENARIOS = ("power_tower_2d4t", "power_tower_4d8t")
METHODS = ("stl", "stl_energy", "rrtstar")


def groups(df: pd.DataFrame, scenario: str) -> list[tuple[str, pd.DataFrame]]:
    base = df[(df["scenario"] == scenario) & (variants(df) == "")]
    return [(m, replicates(base[base["method"] == m])) for m in METHODS if (base["method"] == m).any()]


def make(df: pd.DataFrame):
    scenarios = [s for s in SCENARIOS if (df["scenario"] == s).any()]
    if not scenarios:
        return "no rows of power_tower_2d4t or power_tower_4d8t"
    fig, axes = plt.subplots(len(scenarios), len(METRICS), figsize=(3.2 * len(METRICS), 3.2 * len(scenarios)),
                             squeeze=False)
    rng = np.random.default_rng(0)  # the dots' horizontal jitter only
    for r, scenario in enumerate(scenarios):
        gs = groups(df, scenario)
        for c, (col, label, log) in enumerate(METRICS):
            ax = axes[r, c]
            data = [numeric(g, col).dropna().to_numpy() for _, g in gs]
            ax.boxplot(data, widths=0.5, showfliers=False)
            for i, (_, g) in enumerate(gs, start=1):
                y = numeric(g, col)
                ok = succeeded(g)
                x = i + rng.uniform(-0.12, 0.12, len(g))
                ax.plot(x[ok.to_numpy()], y[ok], "o", ms=3, color="tab:blue", alpha=0.7)
                ax.plot(x[~ok.to_numpy()], y[~ok], "x", ms=5, color="tab:red")
            ax.set_xticks(range(1, len(gs) + 1))
            ax.set_xticklabels([f"{m}\n{succeeded(g).sum()}/{len(g)} ok"
                                for m, g in gs], fontsize=8)
            if log:
                ax.set_yscale("log")
            ax.set_title(f"{scenario}: {label}" if c == 0 else label, fontsize=9)
            ax.grid(alpha=0.3)
    fig.suptitle("Over the seeds of experiment=paper, and rrtstar20 for rrtstar (distinct replicates; blue: checked solution, red x: not)",
                 fontsize=10)
    fig.tight_layout()
    return fig


@figure("fig_distributions.png", "needs rows of power_tower_2d4t or power_tower_4d8t")
def draw(rows: Rows):
    return make(rows.df)
