"""Paper Fig. 6: the flown paths with the disturbances, the triggers and the replanned segments."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from towerbench.harness.rundir import FlightData  # noqa: E402
from towerbench.scenarios.draw import drone_colour  # noqa: E402
from towerbench.sim.reference import Segment  # noqa: E402
from paper_figs.registry import Rows, figure  # noqa: E402


def _idx(t: np.ndarray, when: float) -> int:
    return int(np.clip(np.searchsorted(t, when), 0, t.size - 1))


def make(fl: FlightData):
    run = fl.run
    scn = run.scenario
    fig = plt.figure(figsize=(13, 6.5))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax2 = fig.add_subplot(1, 2, 2)
    scn.draw(ax3, alpha=0.12)
    for o in scn.obstacles:  # top view: obstacle footprints
        v = o.vertices
        from scipy.spatial import ConvexHull

        hull = v[ConvexHull(v[:, :2]).vertices]
        ax2.fill(hull[:, 0], hull[:, 1], color="tab:red", alpha=0.25, lw=0.5, ec="k")
    for d in range(run.p.shape[0]):
        col = drone_colour(d + 1, run.p.shape[0])
        for ax, dims in ((ax3, (0, 1, 2)), (ax2, (0, 1))):
            ax.plot(*(run.p[d][:, k] for k in dims), color="0.55", lw=1.0, ls="--",
                    label="planned" if d == 0 else None)
            ax.plot(*(fl.p[d][:, k] for k in dims), color=col, lw=1.6, label=f"drone {d + 1} flown")
    ev = fl.events
    for i, s in enumerate(ev.get("segments", [])):
        seg = Segment(np.array(s["knot_t"]), np.array(s["knots"]))
        P = seg.sample(np.linspace(seg.t0, seg.t1, 60))["p"]
        for ax, dims in ((ax3, (0, 1, 2)), (ax2, (0, 1))):
            ax.plot(*(P[:, k] for k in dims), color="tab:purple", lw=2.4, alpha=0.8,
                    label="replanned segment" if i == 0 else None)
    span = float(np.ptp(scn.workspace.vertices[:, :2], axis=0).max())
    for i, pu in enumerate(ev.get("disturbances", {}).get("pushes", [])):
        d = pu["drone"] - 1
        k0, k1 = _idx(run.t, pu["t"]), _idx(run.t, pu["t"] + pu["duration"])
        P = fl.p[d][k0:k1 + 1]
        f = np.array(pu["force"])
        arrow = f / max(np.linalg.norm(f), 1e-9) * 0.12 * span
        for ax, dims in ((ax3, (0, 1, 2)), (ax2, (0, 1))):
            ax.plot(*(P[:, k] for k in dims), color="k", lw=3.0, label="while pushed" if i == 0 else None)
        ax2.annotate("", xy=P[0, :2] + arrow[:2], xytext=P[0, :2],
                     arrowprops={"arrowstyle": "-|>", "color": "k", "lw": 1.5})
        ax2.text(*(P[0, :2] + 1.15 * arrow[:2]), f"{np.linalg.norm(f):.0f} N, {pu['duration']:g} s\nt = {pu['t']:g} s",
                 fontsize=7, ha="center")
    for j, g in enumerate(ev.get("disturbances", {}).get("gusts", [])):
        ax2.text(0.01, 0.01 + 0.04 * j, f"gust t = {g['t']:.1f} s, {np.linalg.norm(g['velocity']):.1f} m/s",
                 transform=ax2.transAxes, fontsize=7)
    for i, tr in enumerate(ev.get("triggers", [])):
        d = tr["drone"] - 1
        p = fl.p[d][_idx(run.t, tr["t"])]
        mk = "o" if tr["replanned"] else "X"
        ax2.scatter(p[0], p[1], marker=mk, s=28, color="tab:orange", edgecolor="k", zorder=5,
                    label=("trigger (o replanned, X back to plan)" if i == 0 else None))
        ax3.scatter(*p, marker=mk, s=22, color="tab:orange", edgecolor="k", depthshade=False)
    lo, hi = scn.workspace.vertices.min(axis=0), scn.workspace.vertices.max(axis=0)
    ax2.set_xlim(lo[0], hi[0])
    ax2.set_ylim(lo[1], hi[1])
    ax2.set_aspect("equal")
    ax2.set_xlabel("x [m]")
    ax2.set_ylabel("y [m]")
    ax2.set_title("top view", fontsize=9)
    ax2.legend(loc="upper left", fontsize=7)
    ax3.view_init(elev=28, azim=-60)
    r = run.row
    trig = ev.get("triggers", [])
    lat = max((t["latency_ms"] for t in trig), default=float("nan"))
    fig.suptitle(f"{run.label}, {run.path.name.replace('flight.', '')}: flown robustness {r.get('flown_robustness', float('nan')):+.3f}"
                 f" (plan {r.get('robustness', float('nan')):+.3f}), min clearance flown "
                 f"{r.get('flown_min_clearance_m', float('nan')):.2f} m\n{len(trig)} triggers, "
                 f"{sum(t['replanned'] for t in trig)} replanned, largest latency {lat:.0f} ms", fontsize=10)
    fig.tight_layout()
    return fig


def _disturbances(name: str, variants: tuple[str, ...], experiment: str) -> None:
    @figure(name, f"needs `towerbench experiment={experiment}`")
    def draw(rows: Rows):
        flight = rows.flight("power_tower_2d4t", "stl", variants)
        return None if flight is None else make(flight)


# Fig. 6 of the paper (replanner off or on), and the replanner with a force threshold on hold
_disturbances("fig06_disturbances.png",
              ("flight=paper_disturbances", "flight.replanner.enabled=True,flight=paper_disturbances"), "disturbance")
_disturbances("fig06b_disturbances_hold.png", ("flight.replanner.hold_force_N=3.0,flight=paper_disturbances",),
              "replanner_hold")
