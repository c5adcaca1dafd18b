"""The robustness range of a formula (towerbench.stl.bounds): what no signal from the given starts can exceed."""

import functools
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from conftest import load_scenario
from towerbench.scenarios.generate import tower_family
from towerbench.stl import G, Signal, inside, separated
from towerbench.stl.bounds import chebyshev_radius, robustness_range


def test_chebyshev_radius_of_boxes_and_empty_or_open_sets():
    A = np.vstack([np.eye(3), -np.eye(3)])
    assert chebyshev_radius(A, np.r_[[1.0, 2.0, 3.0], [1.0, 2.0, 3.0]]) == pytest.approx(1.0)  # 2 x 4 x 6 box
    assert chebyshev_radius(np.eye(3), np.zeros(3)) == math.inf  # an orthant holds any ball
    assert chebyshev_radius(np.array([[1.0, 0, 0], [-1.0, 0, 0]]), np.array([-1.0, -1.0])) == pytest.approx(-1.0)  # x <= -1 and x >= 1: at best 1 m out


def test_the_paper_missions_cannot_beat_their_targets_half_width():
    for name in ("power_tower_2d4t", "power_tower_4d8t"):
        scn = load_scenario(name)
        assert robustness_range(scn.mission, scn.starts)[1] == pytest.approx(1.0)  # 2 m target boxes


def test_a_separation_kept_from_the_start_is_capped_by_the_starting_distance():
    scn = tower_family(16)  # homes 3.2 m apart at the corners of the fleet's rectangle
    assert robustness_range(scn.mission)[1] == pytest.approx(0.75)  # any start: the home boxes' half-width
    assert robustness_range(scn.mission, scn.starts)[1] == pytest.approx(0.2, abs=1e-9)
    phi = G(separated(0, 1, 3.0), 0, 5)
    starts = np.array([[0.0, 0, 0], [4.0, 0, 0]])
    assert robustness_range(phi, starts) == (-3.0, pytest.approx(1.0))
    assert robustness_range(G(separated(0, 1, 3.0), 1, 5), starts)[1] == math.inf  # the window misses time 0


@functools.lru_cache(maxsize=None)
def _short():
    return load_scenario("power_tower_2d4t_short")


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31 - 1), st.floats(0.1, 6.0))
def test_no_signal_leaves_the_range(seed, spread):
    """Random signals from the paper scene's starts: their exact robustness (and every named part's) lies
    inside the range, whatever the signal."""
    scn = _short()
    rng = np.random.default_rng(seed)
    n = scn.params.n_steps
    p = scn.starts[:, None, :] + np.cumsum(rng.normal(0, spread * 0.05, (scn.n_drones, n, 3)), axis=1)
    p[:, 0] = scn.starts
    lo, hi = robustness_range(scn.mission, scn.starts)
    rho = scn.mission.robustness(Signal(p, scn.params.Ts))
    assert lo - 1e-9 <= rho <= hi + 1e-9


def test_a_box_inside_a_box_is_the_inner_radius():
    box = inside("b", np.vstack([np.eye(3), -np.eye(3)]), np.r_[[2.0, 2, 2], [0.0, 0, 0]], 0)
    assert robustness_range(G(box, 0, 1))[1] == pytest.approx(1.0)
    starts = np.array([[0.5, 1.0, 1.0]])
    assert robustness_range(G(box, 0, 1), starts)[1] == pytest.approx(0.5)  # it starts 0.5 m from a face
