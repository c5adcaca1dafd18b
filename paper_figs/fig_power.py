"""Paper Fig. 7: rotor power (and cumulative energy) against time, per drone, for several runs."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from towerbench.metrics.energy import QuadrotorEnergyModel, energy_profile  # noqa: E402
from paper_figs.registry import Rows, figure  # noqa: E402


def make(runs: dict):
    """``runs`` maps a label (e.g. "basic (eq. 3)") to a RunData of the same scenario."""
    first = next(iter(runs.values()))
    n = first.p.shape[0]
    fig, axes = plt.subplots(2, n, figsize=(5.5 * n, 6), sharex=True, squeeze=False)
    hover = QuadrotorEnergyModel().hover_power_W()
    for label, data in runs.items():
        P, E = energy_profile(data.t, data.v, data.a)
        cum = np.concatenate([np.zeros((n, 1)), np.cumsum((P[:, 1:] + P[:, :-1]) / 2 * np.diff(data.t), axis=1)], axis=1)
        for d in range(n):
            axes[0, d].plot(data.t, P[d], lw=1.1, label=f"{label}: {E[d] / 1000:.2f} kJ")
            axes[1, d].plot(data.t, cum[d] / 1000, lw=1.3, label=label)
    for d in range(n):
        axes[0, d].axhline(hover, color="k", ls=":", lw=0.8)
        axes[0, d].text(first.t[-1], hover, " hover", va="bottom", ha="right", fontsize=7)
        axes[0, d].set_title(f"drone {d + 1}", fontsize=9)
        axes[0, d].set_ylabel("rotor power [W]")
        axes[1, d].set_ylabel("energy [kJ]")
        axes[1, d].set_xlabel("t [s]")
        axes[0, d].legend(fontsize=7, loc="upper right")
    fig.suptitle(f"{first.row['scenario']}: rotor power and energy (momentum theory, DJI F450-class)", fontsize=10)
    fig.tight_layout()
    return fig


POWER_LABELS = {"basic (eq. 3)": "stl", "energy-aware (eq. 4)": "stl_energy"}


@figure("fig07_power.png", "needs successful power_tower_2d4t_ea runs of stl, stl_energy")
def draw(rows: Rows):
    """Fig. 7: the two planners on the energy-aware scenario."""
    runs = rows.runs(POWER_LABELS, "power_tower_2d4t_ea")
    return None if runs is None else make(runs)
