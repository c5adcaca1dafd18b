"""Figures of any fleet: the cluster palette up to eight drones (the paper's figures), one colour each past eight, and
the states figure wrapped past four drones."""

import numpy as np
import pytest
from matplotlib.colors import to_rgb

from towerbench.scenarios.draw import CLUSTER_COLOURS, drone_colour


def test_up_to_eight_drones_keep_the_cluster_palette():
    for n in (1, 2, 4, 8):
        assert [drone_colour(k, n) for k in range(1, n + 1)] == CLUSTER_COLOURS[:n]
    assert drone_colour(3) == CLUSTER_COLOURS[2]  # no fleet size given: as before


@pytest.mark.parametrize("n", [9, 12, 32, 64])
def test_past_eight_drones_no_two_share_a_colour_and_neighbours_are_far_apart(n):
    from paper_figs.view import _colour

    rgb = np.array([to_rgb(drone_colour(k, n)) for k in range(1, n + 1)])
    assert len({tuple(c) for c in rgb}) == n  # the PNG figures: one colour per drone
    assert [_colour(d, n) for d in range(n)] == [drone_colour(d + 1, n) for d in range(n)]  # the 3-D view alike
    step = np.linalg.norm(np.diff(rgb, axis=0), axis=1)
    assert step.min() > 0.3, step.min()  # drones k and k + 1, often side by side in the legend and the scene


@pytest.mark.parametrize("n, shape", [(2, (3, 2)), (5, (6, 4))])
def test_the_states_figure_wraps_past_four_drones_into_blocks_of_three_rows(n, shape):
    """Paper Figs. 10/11 put the drones side by side; a fleet past four wraps, each drone with its p, v and a."""
    import matplotlib.pyplot as plt

    from paper_figs.fig_states import make
    from towerbench.harness.rundir import RunData
    from towerbench.scenarios.generate import tower_family

    scn = tower_family(n, 2 * n, seed=3)
    t = np.arange(scn.params.n_steps) * scn.params.Ts
    p = np.repeat(scn.starts[:, None, :], t.size, axis=1)
    fig = make(RunData(None, {"scenario": scn.name, "method": "hover", "seed": 0}, scn, t, p, 0 * p, 0 * p))
    shown = [ax for ax in fig.axes if ax.get_visible()]
    grid = fig.axes[0].get_subplotspec().get_gridspec()
    assert (grid.nrows, grid.ncols) == shape and len(shown) == 3 * n
    titles = [ax.get_title() for ax in shown if ax.get_title()]
    assert titles == [f"drone {d}: windows shaded, time inside a region in grey" for d in range(1, n + 1)]
    plt.close(fig)


@pytest.mark.parametrize("n, below", [(2, False), (11, True)])
def test_past_ten_drones_the_scene_legend_leaves_the_scene_in_rows_of_eight(n, below):
    import matplotlib.pyplot as plt

    from paper_figs.fig_scene import make
    from towerbench.harness.rundir import RunData
    from towerbench.scenarios.generate import tower_family

    scn = tower_family(n, 2 * n, seed=3)
    t = np.arange(scn.params.n_steps) * scn.params.Ts
    p = np.repeat(scn.starts[:, None, :], t.size, axis=1)
    row = {"scenario": scn.name, "method": "hover", "seed": 0, "robustness": None}
    fig = make(RunData(None, row, scn, t, p, 0 * p, 0 * p))
    legend = fig.axes[0].get_legend()
    assert [x.get_text() for x in legend.get_texts()] == [f"drone {d}" for d in range(1, n + 1)]
    assert legend._ncols == (8 if below else 1)
    box = legend.get_window_extent(fig.canvas.get_renderer())
    scene = fig.axes[0].get_window_extent(fig.canvas.get_renderer())
    assert bool(box.y1 <= scene.y0 + 1) == below  # under the scene, not over it
    plt.close(fig)
