"""Figures of any sweep, not only the paper's: success rate and distributions per (scenario, method, variant).

``sweep_success.png``: the share of checked solutions per group, with the counts. ``sweep_distributions.png``:
plan time, exact robustness, energy proxy, path length and clearance per group (one box each, every run a
dot; a run that is not a checked solution a red cross). They are drawn from any runs.csv with rows, so
``make_all`` on a sweep of your own makes them; ``python -m towerbench.report`` shows the same in a browser.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from towerbench.report.frame import numeric, succeeded  # noqa: E402
from towerbench.report.page import MEASURES, groups  # noqa: E402
from paper_figs.registry import Rows, figure  # noqa: E402

MOST_GROUPS = 60  # beyond this the figure would be unreadable; the report page shows them all


def _grouped(rows: Rows):
    df = rows.df.copy().assign(_group=groups(rows.df), _ok=succeeded(rows.df))
    names = sorted(df["_group"].unique())
    return df, names


@figure("sweep_success.png", "any rows")
def success(rows: Rows):
    df, names = _grouped(rows)
    if len(names) > MOST_GROUPS:
        return f"{len(names)} groups (more than {MOST_GROUPS}; see python -m towerbench.report)"
    ok = [int(df.loc[df["_group"] == g, "_ok"].sum()) for g in names]
    n = [int((df["_group"] == g).sum()) for g in names]
    fig, ax = plt.subplots(figsize=(9, 1.2 + 0.28 * len(names)))
    y = np.arange(len(names))
    ax.barh(y, [100 * o / k for o, k in zip(ok, n)], color="tab:blue")
    for yi, o, k in zip(y, ok, n):
        ax.text(min(100 * o / k, 100) + 1, yi, f"{o}/{k}", va="center", fontsize=7)
    ax.set_yticks(y, names, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlim(0, 112)
    ax.set_xlabel("checked solutions (%)")
    ax.set_title(f"{len(df)} runs: {int(df['_ok'].sum())} checked solutions", fontsize=9)
    fig.tight_layout()
    return fig


@figure("sweep_distributions.png", "any rows")
def distributions(rows: Rows):
    df, names = _grouped(rows)
    if len(names) > MOST_GROUPS:
        return f"{len(names)} groups (more than {MOST_GROUPS}; see python -m towerbench.report)"
    cols = [(c, label) for c, label in MEASURES if numeric(df, c).notna().any()]
    fig, axes = plt.subplots(1, len(cols), figsize=(2.6 * len(cols) + 3, 1.2 + 0.28 * len(names)), sharey=True,
                             squeeze=False)
    rng = np.random.default_rng(0)  # the dots' vertical jitter only
    y = np.arange(len(names))
    for ax, (c, label) in zip(axes[0], cols):
        data = [numeric(df[df["_group"] == g], c) for g in names]
        ax.boxplot([d.dropna() for d in data], positions=y, vert=False, widths=0.6, showfliers=False)
        dots = {True: ([], []), False: ([], [])}  # every group's dots in one scatter per kind (not two per group)
        for yi, g, d in zip(y, names, data):
            ok = df.loc[d.index, "_ok"].to_numpy(bool)
            jitter = rng.uniform(-0.15, 0.15, len(d))
            for kind in (True, False):
                pick = ok == kind
                dots[kind][0].append(d.to_numpy(float)[pick])
                dots[kind][1].append(yi + jitter[pick])
        ax.scatter(np.concatenate(dots[True][0]), np.concatenate(dots[True][1]), s=6, color="tab:blue", zorder=3)
        ax.scatter(np.concatenate(dots[False][0]), np.concatenate(dots[False][1]), s=14, color="tab:red", marker="x",
                   zorder=3)
        if c == "runtime_s" and (numeric(df, c) > 0).all():
            ax.set_xscale("log")
        ax.set_xlabel(label, fontsize=8)
        ax.tick_params(labelsize=7)
    axes[0][0].set_yticks(y, names, fontsize=7)
    axes[0][0].invert_yaxis()
    fig.suptitle("every run a dot; a run that is not a checked solution a red cross", fontsize=9)
    fig.tight_layout()
    return fig
