"""Drawing a scenario on a matplotlib 3-D axes (used by the figure scripts)."""

from __future__ import annotations

import functools

import numpy as np

CLUSTER_COLOURS = ["tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:cyan", "tab:olive", "tab:brown", "tab:pink"]


def drone_colour(drone: int, n_drones: int = 0) -> str:
    """Drone ``drone``'s (1-based) colour in a fleet of ``n_drones``: the eight cluster colours up to eight
    drones, and past eight one colour of ``many_colours`` each, so that no two drones share one."""
    if n_drones <= len(CLUSTER_COLOURS):
        return CLUSTER_COLOURS[(drone - 1) % len(CLUSTER_COLOURS)]
    return many_colours(n_drones)[drone - 1]


def drone_legend(ax, n_drones: int, fontsize: float = 8) -> None:
    """The drones' legend: in the upper left corner up to ten drones, past ten in rows of eight under the scene
    (a column of 32 names covers a third of it)."""
    if n_drones <= 10:
        ax.legend(loc="upper left", fontsize=fontsize)
    else:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=8, fontsize=fontsize - 2, frameon=False,
                  handlelength=1.2, columnspacing=0.8)


@functools.lru_cache(maxsize=16)  # asked once per drone, target and frame of a figure or view
def many_colours(n: int) -> tuple[str, ...]:
    """``n`` distinct colours (hex) for a fleet past the eight cluster colours: ``n`` evenly spaced hues of turbo
    (its dark ends left out), dealt so that drones k and k + 1 lie half the map apart."""
    from matplotlib import colormaps
    from matplotlib.colors import to_hex

    turbo = colormaps["turbo"]
    half = (n + 1) // 2
    spots = [i // 2 + (half if i % 2 else 0) for i in range(n)]  # 0, half, 1, half + 1, ...
    return tuple(to_hex(turbo(0.06 + 0.88 * s / max(1, n - 1))) for s in spots)


def face_array(region) -> np.ndarray:
    """The region's facets as one (faces, most vertices, 3) array, a shorter facet padded with its last vertex.

    matplotlib 3.11 pads a ragged list of polygons with uninitialised memory and autoscales on it, which
    at random gives infinite axis limits ("Axis limits cannot be NaN or Inf"); a padded vertex repeats
    the last one, so the polygon drawn is the same.
    """
    faces = region.hull_faces()
    most = max(len(f) for f in faces)
    return np.stack([np.vstack([f, np.repeat(f[-1:], most - len(f), axis=0)]) for f in faces])


def _polys(ax, region, colour, alpha, edge="k", lw=0.3):
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    pc = Poly3DCollection(face_array(region), facecolor=colour, edgecolor=edge, linewidths=lw, alpha=alpha)
    ax.add_collection3d(pc)
    return pc


def draw_scenario(scn, ax, *, alpha: float = 0.25):
    ws = scn.workspace
    lo, hi = ws.vertices.min(axis=0), ws.vertices.max(axis=0)
    for poly in ws.hull_faces():
        closed = np.vstack([poly, poly[:1]])
        ax.plot(closed[:, 0], closed[:, 1], closed[:, 2], color="0.6", lw=0.5)
    for o in scn.obstacles:
        _polys(ax, o, "tab:red", alpha)
    for t in scn.targets:
        _polys(ax, t.region, drone_colour(t.drone, scn.n_drones), min(1.0, alpha + 0.2))
        c = t.region.vertices.mean(axis=0)
        ax.text(c[0], c[1], c[2] + 1.3, t.region.name, fontsize=7, ha="center")
    for h in scn.homes:
        _polys(ax, h.region, "magenta", alpha)
        ax.scatter(*h.start, color="magenta", s=20, depthshade=False)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(lo[2], hi[2])
    ax.set_box_aspect(hi - lo)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    return ax
