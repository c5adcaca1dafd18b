"""``suite_difficulty.png``: per problem suite (towerbench.suite), success rate and plan time against difficulty.

One column of points per configuration of the suite (its variations, every seed pooled), ordered
from the smallest fleet to the largest and, within a fleet, from the loosest windows to the
tightest; one colour per method. Top: the share of checked solutions, with the counts. Bottom:
every run's plan time (a checked solution a dot, anything else a red cross), log scale.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from towerbench.report.frame import configurations, numeric, succeeded  # noqa: E402
from paper_figs.registry import Rows, figure  # noqa: E402

@figure("suite_difficulty.png", "rows of a problem suite (towerbench.suite)")
def difficulty(rows: Rows):
    df = rows.df
    if "suite" not in df or df["suite"].isna().all():
        return None
    suites = sorted(df["suite"].dropna().astype(str).unique())
    fig, axes = plt.subplots(2 * len(suites), 1, figsize=(11, 6.2 * len(suites)), squeeze=False)
    for i, name in enumerate(suites):
        d = df[df["suite"].astype(str) == name].copy()
        d["_ok"] = succeeded(d)
        d["_cfg"], order = configurations(d)
        methods = sorted(d["method"].astype(str).unique())
        x = {c: j for j, c in enumerate(order)}
        width = 0.8 / len(methods)
        top, bottom = axes[2 * i][0], axes[2 * i + 1][0]
        for m_i, m in enumerate(methods):
            dm = d[d["method"].astype(str) == m]
            off = (m_i - (len(methods) - 1) / 2) * width
            colour = f"C{m_i}"
            for c in order:
                g = dm[dm["_cfg"] == c]
                if g.empty:
                    continue
                rate = 100 * g["_ok"].mean()
                top.bar(x[c] + off, max(rate, 0.8), width * 0.9, color=colour, label=m if c == order[0] else None)
                top.text(x[c] + off, max(rate, 0.8) + 2, f"{int(g['_ok'].sum())}/{len(g)}", ha="center", fontsize=5.5,
                         rotation=90)
                t = numeric(g, "runtime_s")
                ok = g["_ok"].to_numpy()
                bottom.scatter(np.full(ok.sum(), x[c] + off), t[ok], s=10, color=colour, zorder=3)
                bottom.scatter(np.full((~ok).sum(), x[c] + off), t[~ok], s=18, color="tab:red", marker="x", zorder=3)
            med = dm.groupby("_cfg").apply(lambda g: numeric(g, "runtime_s").median(), include_groups=False)
            bottom.plot([x[c] + off for c in order if c in med.index], [med[c] for c in order if c in med.index],
                        color=colour, lw=0.8, alpha=0.7, label=f"{m} (median)")
        for ax in (top, bottom):
            ax.set_xticks(range(len(order)), order, rotation=40, ha="right", fontsize=7)
            ax.set_xlim(-0.6, len(order) - 0.4)
        top.set_ylim(0, 125)
        top.set_ylabel("checked solutions (%)")
        top.set_title(f"suite {name}: {len(d)} runs over {d['instance'].nunique()} instances "
                      f"(seeds pooled; w = T / T_est, k = towers, o = extra obstacles)", fontsize=9)
        top.legend(fontsize=7, ncol=len(methods), loc="upper right")
        if (numeric(d, "runtime_s") > 0).any():
            bottom.set_yscale("log")
        bottom.set_ylabel("plan time (s)")
        bottom.legend(fontsize=7, ncol=len(methods), loc="upper left")
        bottom.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    return fig
