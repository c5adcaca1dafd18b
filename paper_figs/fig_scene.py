"""Paper Figs. 3/4/5/8: the 3-D scene with the planned paths."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from towerbench.harness.rundir import RunData  # noqa: E402
from towerbench.scenarios.draw import drone_colour, drone_legend  # noqa: E402
from paper_figs.registry import one_run_figure  # noqa: E402


def make(data: RunData, *, elev: float = 28, azim: float = -60):
    fig = plt.figure(figsize=(7.5, 8))
    ax = fig.add_subplot(projection="3d")
    data.scenario.draw(ax, alpha=0.18)
    for d in range(data.p.shape[0]):
        p = data.p[d]
        c = drone_colour(d + 1, data.p.shape[0])
        ax.plot(p[:, 0], p[:, 1], p[:, 2], color=c, lw=2, label=f"drone {d + 1}")
        ax.scatter(*p[-1], color=c, marker="x", s=30)
    ax.view_init(elev=elev, azim=azim)
    r = data.row
    rob = r.get("robustness")
    ax.set_title(f"{data.label}\nexact robustness {rob:+.3f}, min separation {r.get('min_separation_m', float('nan')):.2f} m,"
                 f" min clearance {r.get('min_clearance_m', float('nan')):.2f} m" if rob is not None else data.label,
                 fontsize=9)
    drone_legend(ax, data.p.shape[0])
    fig.tight_layout()
    return fig


# Figs. 3, 5, 4 and 8 of the paper: one saved run each
for _name, _scenario, _method in (("fig03_scene_stl.png", "power_tower_2d4t", "stl"),
                                  ("fig05_scene_stl_energy.png", "power_tower_2d4t_ea", "stl_energy"),
                                  ("fig04_scene_stl_4d8t.png", "power_tower_4d8t", "stl"),
                                  ("fig08_scene_rrtstar.png", "power_tower_2d4t", "rrtstar")):
    one_run_figure(_name, _scenario, _method, make)
