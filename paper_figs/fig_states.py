"""Paper Figs. 10/11: position, velocity and acceleration against time, bounds and target windows shaded."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from towerbench.harness.rundir import RunData  # noqa: E402
from towerbench.scenarios.draw import drone_colour  # noqa: E402
from paper_figs.registry import one_run_figure  # noqa: E402

AXIS_COLOURS = {"x": "tab:red", "y": "tab:green", "z": "tab:blue"}
COLUMNS = 4  # drones side by side


def make(data: RunData):
    scn = data.scenario
    n = data.p.shape[0]
    cols = min(n, COLUMNS)  # past COLUMNS drones the columns wrap: a block of three rows per COLUMNS drones
    blocks = -(-n // cols)
    fig, grid = plt.subplots(3 * blocks, cols, figsize=(5.2 * cols, 7.5 * blocks), sharex=True, squeeze=False)
    for d in range(n, blocks * cols):  # the last block's empty places
        for row in range(3):
            grid[3 * (d // cols) + row, d % cols].set_visible(False)
    prm = scn.params
    for d in range(n):
        axes = grid[3 * (d // cols):3 * (d // cols) + 3, d % cols]  # this drone's p, v and a
        windows = [(tg.region.name, tg.window_s, tg.region) for tg in scn.route(d + 1)]
        home = scn.home_of(d + 1)
        windows.append((home.region.name, home.window_s, home.region))
        for row, (key, unit, bound) in enumerate((("p", "m", None), ("v", "m/s", prm.v_max), ("a", "m/s$^2$", prm.a_max))):
            ax = axes[row]
            arr = getattr(data, key)[d]
            for i, (name, (wa, wb), region) in enumerate(windows):
                ax.axvspan(wa, wb, color=drone_colour(d + 1, scn.n_drones) if name != home.region.name else "magenta",
                           alpha=0.08 + 0.06 * (i % 2), lw=0)
                if row == 0:
                    inside = region.contains(data.p[d])
                    ax.fill_between(data.t, 0, 1, where=inside, transform=ax.get_xaxis_transform(),
                                    color="k", alpha=0.25, lw=0, step="mid")
                    ax.text((wa + wb) / 2, 0.97, name, transform=ax.get_xaxis_transform(), ha="center",
                            va="top", fontsize=8)
            for j, a in enumerate("xyz"):
                ax.plot(data.t, arr[:, j], color=AXIS_COLOURS[a], lw=1.2, label=a)
            if bound is not None:
                for s in (1, -1):
                    ax.axhline(s * bound, color="k", ls="--", lw=0.8)
                ax.set_ylim(-1.15 * bound, 1.15 * bound)
            ax.set_ylabel(f"{key} [{unit}]")
            if row == 0:
                ax.set_title(f"drone {d + 1}: windows shaded, time inside a region in grey", fontsize=9)
                ax.legend(loc="center right", fontsize=7)
        axes[-1].set_xlabel("t [s]")
        axes[-1].set_xlim(data.t[0], data.t[-1])
    fig.suptitle(f"{data.label}: states against time, bounds dashed", fontsize=10)
    # a tall figure of several blocks: keep the top 0.4 in for the title (tight_layout alone lets the first
    # row's titles run into it)
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.4 / (7.5 * blocks)) if blocks > 1 else None)
    return fig


# Figs. 10, 11 and 8b of the paper: one saved run each
for _name, _scenario, _method in (("fig10_states_stl.png", "power_tower_2d4t", "stl"),
                                  ("fig11_states_stl_energy.png", "power_tower_2d4t_ea", "stl_energy"),
                                  ("fig08b_states_rrtstar.png", "power_tower_2d4t", "rrtstar")):
    one_run_figure(_name, _scenario, _method, make)
