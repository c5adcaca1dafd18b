"""Paper Fig. 12: planned against flown positions, for several methods side by side (one column each)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from towerbench.harness.rundir import FlightData  # noqa: E402
from towerbench.scenarios.draw import drone_colour  # noqa: E402
from paper_figs.registry import Rows, figure  # noqa: E402


def make(flights: dict[str, FlightData]):
    """``flights``: column label -> flown run. Rows x, y, z (planned solid, flown dashed) and the error."""
    n = len(flights)
    fig, axes = plt.subplots(4, n, figsize=(6.2 * n, 9), sharex="col", squeeze=False)
    for c, (label, fl) in enumerate(flights.items()):
        run = fl.run
        scn = run.scenario
        t = run.t
        for d in range(run.p.shape[0]):
            col = drone_colour(d + 1, run.p.shape[0])
            for tg in scn.route(d + 1):
                for r in range(3):
                    for edge in tg.window_s:
                        axes[r, c].axvline(edge, color=col, ls=":", lw=0.8)
            for r, ax_name in enumerate("xyz"):
                ax = axes[r, c]
                ax.plot(t, run.p[d][:, r], color=col, lw=1.4, label=f"drone {d + 1} planned" if r == 0 else None)
                ax.plot(t, fl.p[d][:, r], color="k", lw=0.9, ls="--", alpha=0.8,
                        label="flown" if (r == 0 and d == 0) else None)
                ax.set_ylabel(f"{ax_name} [m]")
            err = np.linalg.norm(fl.p[d] - run.p[d], axis=1)
            axes[3, c].plot(t, 100 * err, color=col, lw=1.0, label=f"drone {d + 1}")
        axes[3, c].set_ylabel("|flown - planned| [cm]")
        axes[3, c].set_xlabel("t [s]")
        axes[3, c].legend(fontsize=7, loc="upper right")
        axes[0, c].legend(fontsize=7, loc="upper right")
        r = run.row
        axes[0, c].set_title(f"{label}\ntracking RMS {100 * r['track_rms_m']:.1f} cm, max {100 * r['track_max_m']:.1f} cm;"
                             f" flown robustness {r['flown_robustness']:+.3f} (plan {r['robustness']:+.3f})",
                             fontsize=9)
        axes[3, c].set_xlim(t[0], t[-1])
    top = max(ax.get_ylim()[1] for ax in axes[3])
    for ax in axes[3]:
        ax.set_ylim(0, top)  # one error scale for every column
    fig.suptitle("Planned (solid) against flown (dashed) positions; target window edges dotted", fontsize=10)
    fig.tight_layout()
    return fig


TRACKING_LABELS = {"kinodynamic RRT*": "rrtstar", "STL planner": "stl"}


@figure("fig12_tracking.png", "needs `towerbench experiment=flight`")
def draw(rows: Rows):
    flights = rows.flights(TRACKING_LABELS, "power_tower_2d4t", "flight=nominal")
    return None if flights is None else make(flights)
