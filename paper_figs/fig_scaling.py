"""Planner time against fleet size (log-log), from results/benchmarks/scaling.csv, with the paper's two points.

    python -m paper_figs.fig_scaling [results/benchmarks/scaling.csv] [--out results/benchmarks/scaling.png]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from towerbench.harness.io import atomic_save_figure  # noqa: E402
from towerbench.report.frame import succeeded  # noqa: E402

PAPER = {2: 21.0, 4: 43.0}  # Silano et al. 2021, Sec. V: MATLAB + CasADi on an i7-8565U


def fitted_exponent(df: pd.DataFrame, col: str = "total_s", min_drones: int = 2) -> tuple[float, float, int, int] | None:
    """(b, a, n_lo, n_hi) of the least-squares line log t = log a + b log n over the successful sizes with
    at least ``min_drones`` drones (the smallest sizes are start-up, not growth), n_lo..n_hi the sizes fitted;
    None with fewer than two sizes."""
    ok = df[succeeded(df) & (df.drones >= min_drones) & (df[col] > 0)]
    if ok.drones.nunique() < 2:
        return None
    b, log_a = np.polyfit(np.log(ok.drones.astype(float)), np.log(ok[col].astype(float)), 1)
    return float(b), float(np.exp(log_a)), int(ok.drones.min()), int(ok.drones.max())


def make(df: pd.DataFrame):
    fig, ax = plt.subplots(figsize=(5.5, 4.0))
    ok = df[succeeded(df)]
    bad = df[~succeeded(df)]
    ax.loglog(df.drones, df.total_s, "-", color="tab:blue", alpha=0.5)
    ax.loglog(ok.drones, ok.total_s, "o", color="tab:blue", label="towerbench stl: plan() (success)")
    if len(bad):
        ax.loglog(bad.drones, bad.total_s, "x", color="tab:red", ms=9, label="towerbench stl: not a solution")
    ax.loglog(df.drones, df.build_s, "s--", color="tab:gray", ms=4, label="of which build")
    ax.loglog(list(PAPER), list(PAPER.values()), "D", color="black", label="paper (MATLAB, i7-8565U)")
    fit = fitted_exponent(df)
    if fit is not None:
        b, a, lo, hi = fit
        n = np.array([lo, hi], float)
        ax.loglog(n, a * n**b, ":", color="tab:blue", lw=1.2,
                  label=f"fit over the successes, {lo}-{hi} drones: plan() ~ n^{b:.2f}")
    for _, r in bad[bad.total_s.isna()].iterrows():  # no time to draw: say what happened where it would be
        ax.axvline(r.drones, color="tab:red", ls=":", lw=1)
        ax.text(r.drones, ax.get_ylim()[0] * 1.5, f" {int(r.drones)}d/{int(r.targets)}t: {r.status}\n {str(r.message)[:40]}",
                color="tab:red", fontsize=6, ha="right", rotation=90, va="bottom")
    for _, r in df[df.total_s.notna()].iterrows():
        # the smooth plan was already at the mission's ceiling: no exact stage (skip_at_ceiling)
        skipped = str(r.get("exact_stage", "")).startswith("skipped")
        ax.annotate(f"{int(r.drones)}d/{int(r.targets)}t" + ("\n(at the ceiling:\nno exact stage)" if skipped else ""),
                    (r.drones, r.total_s), textcoords="offset points", xytext=(4, -10 if not skipped else -24),
                    fontsize=7)
    ax.set_xlabel("drones (targets = 2 x drones)")
    ax.set_ylabel("wall time (s)")
    ax.set_xticks(sorted(df.drones.unique()))
    ax.set_xticklabels([str(int(x)) for x in sorted(df.drones.unique())])
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title("STL planner at fleet scale (tower family, T = 60 s, 2 cores)", fontsize=9)
    fig.tight_layout()
    return fig


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", nargs="?", default="results/benchmarks/scaling.csv", type=Path)
    ap.add_argument("--out", type=Path)
    a = ap.parse_args()
    out = a.out or a.csv.with_suffix(".png")
    fig = make(pd.read_csv(a.csv))
    atomic_save_figure(out, fig, dpi=130)
    print(out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
