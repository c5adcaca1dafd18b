"""A drone's colour: the cluster palette up to eight drones (the paper's figures), one colour each past eight."""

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
