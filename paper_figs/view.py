"""Interactive 3-D view of one saved run: ``python -m paper_figs.view RUN_DIR [--out FILE.html]``.

Writes one self-contained HTML file (plotly, its JavaScript inlined: it opens offline), by
default RUN_DIR/figures/view.html. It shows:

- the workspace, the tower and the obstacles as polytopes, targets and homes (translucent);
- every drone's planned path in its own colour, and, for a flown run, the flown path beside it
  (dotted);
- a time slider and a play button that move the drones along their paths;
- on hover over a path: the drone, t, its speed, and the exact robustness, at that t, of each
  named sub-formula that concerns the drone (its safety, targets, home and separations), as
  the harness computes it (Def. 1, evaluated from that t).

It reads the run through ``towerbench.harness.rundir`` (checksums verified) and never plans. Exit 2
when the run cannot be read.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from towerbench.harness.io import atomic_write_text
from towerbench.harness.rundir import DamagedRunError, MissingRunError, load_run_and_flight
from towerbench.stl.formula import Signal
from towerbench.stl.visitor import Drones

COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"]
MAX_HOVER_POINTS = 600  # per drone: the path is drawn from every sample, hover points are thinned to this
FRAME_STEP_S = 1.0  # the slider's step


def _colour(d: int, n_drones: int = 0) -> str:
    """Drone ``d``'s (0-based) colour: COLOURS up to eight drones, past eight one of many_colours each."""
    if n_drones <= len(COLOURS):
        return COLOURS[d % len(COLOURS)]
    from towerbench.scenarios.draw import many_colours

    return many_colours(n_drones)[d]


def _mesh(go, region, colour: str, opacity: float, group: str, show_legend: bool):
    from scipy.spatial import ConvexHull

    v = np.asarray(region.vertices, float)
    hull = ConvexHull(v)
    i, j, k = hull.simplices.T
    return go.Mesh3d(x=v[:, 0], y=v[:, 1], z=v[:, 2], i=i, j=j, k=k, color=colour, opacity=opacity,
                     flatshading=True, name=group, legendgroup=group, showlegend=show_legend,
                     hovertext=region.name, hoverinfo="text")


def _edges(go, region, colour: str, name: str):
    """The polytope's edges (pairs of vertices on two common faces) as one line trace."""
    v = np.asarray(region.vertices, float)
    A, b = np.asarray(region.A, float), np.asarray(region.b, float)
    on = np.abs(v @ A.T - b) < 1e-6  # (n_vertices, n_faces): which faces each vertex lies on
    xs, ys, zs = [], [], []
    for p in range(len(v)):
        for q in range(p + 1, len(v)):
            if np.count_nonzero(on[p] & on[q]) >= 2:
                for arr, c in ((xs, 0), (ys, 1), (zs, 2)):
                    arr += [v[p, c], v[q, c], None]
    return go.Scatter3d(x=xs, y=ys, z=zs, mode="lines", line=dict(color=colour, width=2), name=name,
                        hoverinfo="skip")


def concerns(node) -> set[int]:
    """The 0-based drones a (sub-)formula speaks of."""
    return Drones().visit(node)


def robustness_at_every_t(scn, p: np.ndarray) -> dict[str, tuple[set[int], np.ndarray]]:
    """For each named sub-formula: the drones it concerns and its exact robustness from each Ts sample."""
    sig = Signal(p, scn.params.Ts)
    return {n.name: (concerns(n), n.robustness_signal(sig)) for n in scn.mission.walk() if n.name}


def make(data, flight=None):
    """The plotly Figure of a RunData (and its FlightData, when flown)."""
    import plotly.graph_objects as go

    scn, t, p, v = data.scenario, data.t, data.p, data.v
    rho = robustness_at_every_t(scn, p)
    traces = [_edges(go, scn.workspace, "#888888", "workspace")]
    for n, ob in enumerate(scn.obstacles):
        traces.append(_mesh(go, ob, "#7f7f7f", 0.55, "tower and obstacles", n == 0))
    for n, tg in enumerate(scn.targets):
        traces.append(_mesh(go, tg.region, _colour(tg.drone - 1, scn.n_drones), 0.25, "targets", n == 0))
    for n, hm in enumerate(scn.homes):
        traces.append(_mesh(go, hm.region, _colour(hm.drone - 1, scn.n_drones), 0.12, "homes", n == 0))
    stride = max(1, int(np.ceil(t.size / MAX_HOVER_POINTS)))
    for d in range(scn.n_drones):
        speed = np.linalg.norm(v[d], axis=1)
        mine = [(name, sig) for name, (drones, sig) in rho.items() if d in drones]
        idx = np.arange(0, t.size, stride)
        text = [f"<b>drone {d + 1}</b>  t = {t[k]:.2f} s  |v| = {speed[k]:.2f} m/s<br>"
                + "<br>".join(f"{name}: {sig[k]:+.3f}" for name, sig in mine) for k in idx]
        traces.append(go.Scatter3d(x=p[d, :, 0], y=p[d, :, 1], z=p[d, :, 2], mode="lines",
                                   line=dict(color=_colour(d, scn.n_drones), width=5), name=f"drone {d + 1} plan",
                                   legendgroup=f"d{d}", hoverinfo="skip"))
        traces.append(go.Scatter3d(x=p[d, idx, 0], y=p[d, idx, 1], z=p[d, idx, 2], mode="markers",
                                   marker=dict(size=2, color=_colour(d, scn.n_drones), opacity=0.0), text=text,
                                   hovertemplate="%{text}<extra></extra>", name=f"drone {d + 1} (hover)",
                                   legendgroup=f"d{d}", showlegend=False))
        if flight is not None:
            f = flight.p[d]
            traces.append(go.Scatter3d(x=f[:, 0], y=f[:, 1], z=f[:, 2], mode="lines",
                                       line=dict(color=_colour(d, scn.n_drones), width=3, dash="dot"),
                                       name=f"drone {d + 1} flown", legendgroup=f"d{d}", hoverinfo="skip"))
    # the drones at time t: the one trace the frames move
    steps = np.unique(np.round(np.arange(0.0, t[-1] + 1e-9, FRAME_STEP_S) / scn.params.Ts).astype(int))
    steps = steps[steps < t.size]

    def at(k: int):
        return go.Scatter3d(x=p[:, k, 0], y=p[:, k, 1], z=p[:, k, 2], mode="markers+text",
                            marker=dict(size=6, color=[_colour(d, scn.n_drones) for d in range(scn.n_drones)],
                                        line=dict(color="black", width=1)),
                            text=[f"d{d + 1}" for d in range(scn.n_drones)], textposition="top center",
                            name="drones at t", hoverinfo="skip")

    traces.append(at(0))
    moving = len(traces) - 1
    frames = [go.Frame(data=[at(k)], traces=[moving], name=f"{t[k]:.1f}") for k in steps]
    slider = dict(active=0, currentvalue=dict(prefix="t = ", suffix=" s"), pad=dict(t=40), ticklen=0,
                  font=dict(size=9), steps=[dict(method="animate", label=fr.name,
                              args=[[fr.name], dict(mode="immediate", frame=dict(duration=0, redraw=True),
                                                    transition=dict(duration=0))]) for fr in frames])
    play = dict(type="buttons", showactive=False, x=0.0, y=0.0, xanchor="left", yanchor="top",
                buttons=[dict(label="play", method="animate",
                              args=[None, dict(frame=dict(duration=60, redraw=True), fromcurrent=True,
                                               transition=dict(duration=0))]),
                         dict(label="pause", method="animate",
                              args=[[None], dict(mode="immediate", frame=dict(duration=0, redraw=False))])])
    row = data.row
    rob = row.get("robustness")
    title = (f"{data.label}: {row['status']}, {'a checked solution' if row.get('success') else 'not a solution'}"
             + (f", robustness {rob:+.3f}" if isinstance(rob, (int, float)) else "")
             + (" (flown: dotted)" if flight is not None else ""))
    fig = go.Figure(data=traces, frames=frames)
    fig.update_layout(title=title, sliders=[slider], updatemenus=[play], margin=dict(l=0, r=0, t=50, b=0), height=800,
                      scene=dict(aspectmode="data", xaxis_title="x (m)", yaxis_title="y (m)", zaxis_title="z (m)"),
                      legend=dict(itemsizing="constant"))
    return fig


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m paper_figs.view", description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", default=None, help="the HTML file (default RUN_DIR/figures/view.html)")
    args = ap.parse_args(argv)
    try:
        data, flight = load_run_and_flight(args.run_dir)
    except (MissingRunError, DamagedRunError) as e:
        print(f"view: error: {e}", file=sys.stderr)
        return 2
    out = Path(args.out) if args.out else data.path / "figures" / "view.html"
    try:
        atomic_write_text(out, make(data, flight).to_html(include_plotlyjs=True, full_html=True, auto_play=False))
    except OSError as e:
        print(f"view: error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
