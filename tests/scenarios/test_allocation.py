"""Target allocation and the generated scenario family."""

import numpy as np
import pytest

from conftest import scenario_cfg
from towerbench.scenarios import ScenarioError, build_scenario
from towerbench.scenarios.allocation import _route_length, allocate, distance, distances, windows
from towerbench.scenarios.generate import tower_family


def test_paper_clustering_splits_the_list_in_order():
    homes = np.zeros((2, 3))
    targets = np.arange(12.0).reshape(4, 3)
    assert allocate(homes, targets, "paper") == [[0, 1], [2, 3]]


def test_balanced_assignment_beats_the_paper_split_on_distance():
    homes = np.array([[0.0, 0, 0], [10, 0, 0]])
    targets = np.array([[0.0, 1, 0], [10, 1, 0], [0, 2, 0], [10, 2, 0]])  # interleaved sides
    paper = allocate(homes, targets, "paper")
    bal = allocate(homes, targets, "balanced")
    assert sorted(map(sorted, bal)) == [[0, 2], [1, 3]]
    total = lambda routes: sum(_route_length(homes[d], targets, r) for d, r in enumerate(routes))  # noqa: E731
    assert total(bal) < total(paper)
    assert all(len(r) == 2 for r in bal)


def test_distances_are_the_same_bits_on_every_machine():
    """The allocation compares distances that often tie (a closed route and its reverse): they are computed as
    sqrt(dx*dx + dy*dy + dz*dz), rounded step by step in that order, never through a CPU-dependent kernel. The
    matrix form gives the same bits as the scalar one, and both the bits of that formula."""
    import math

    rng = np.random.default_rng(7)
    P, Q = rng.uniform(-30, 30, (9, 3)), rng.uniform(-30, 30, (11, 3))
    D = distances(P, Q)
    for i, p in enumerate(P):
        for j, q in enumerate(Q):
            dx, dy, dz = (float(a) - float(b) for a, b in zip(p, q))
            want = math.sqrt(dx * dx + dy * dy + dz * dz)
            assert distance(p, q) == want and D[i, j] == want


def test_balanced_sizes_differ_by_at_most_one():
    rng = np.random.default_rng(0)
    routes = allocate(rng.uniform(size=(3, 3)), rng.uniform(size=(7, 3)), "balanced")
    assert sorted(map(len, routes)) == [2, 2, 3]
    assert sorted(i for r in routes for i in r) == list(range(7))


def test_windows_cover_two_thirds_then_home():
    wins, home = windows(3, 60.0, 0.25)
    assert wins[0][0] == 0.0 and wins[-1][1] == 40.0 and home == (40.0, 60.0)
    assert all(a < b for a, b in wins) and all(w1[1] == w2[0] for w1, w2 in zip(wins, wins[1:]))
    wins, home = windows(2, 110.0, 0.25)
    assert home[0] == 73.25 and all(abs(x / 0.25 - round(x / 0.25)) < 1e-9 for w in wins for x in w)


def test_bad_allocation_values():
    cfg = scenario_cfg("power_tower_4d8t")
    cfg.pop("_target_")
    cfg["allocation"] = "greedy"
    with pytest.raises(ScenarioError, match="scenario.allocation must be one of paper, balanced"):
        build_scenario(**cfg)
    cfg = scenario_cfg("power_tower_4d8t")
    cfg.pop("_target_")
    cfg["targets"][0]["drone"] = 1
    with pytest.raises(ScenarioError, match="tr1.drone is set, but scenario.allocation"):
        build_scenario(**cfg)


@pytest.mark.parametrize("alloc", ["paper", "balanced"])
def test_4d8t_allocations_are_complete(alloc):
    cfg = scenario_cfg("power_tower_4d8t")
    cfg.pop("_target_")
    cfg["allocation"] = alloc
    s = build_scenario(**cfg)
    assert s.n_drones == 4 and len(s.targets) == 8
    assert sorted(t.drone for t in s.targets) == [1, 1, 2, 2, 3, 3, 4, 4]
    assert "reach_tr8" in s.mission_text and "sep_d3_d4" in s.mission_text


@pytest.mark.parametrize("n", [1, 2, 4, 8])
def test_generated_family_validates(n):
    s = tower_family(n, 2 * n, seed=3)
    assert s.n_drones == n and len(s.targets) == 2 * n
    c = np.array([t.region.center for t in s.targets])
    gaps = np.linalg.norm(c[:, None] - c[None], axis=2) + np.eye(len(c)) * 99
    assert gaps.min() >= 4.0 - 1e-9
    assert tower_family(n, 2 * n, seed=3).to_json() == s.to_json()  # seeded: the same instance


def test_generated_family_bad_sizes():
    with pytest.raises(ScenarioError, match="n_drones must be an integer >= 1"):
        tower_family(0, 2)
    with pytest.raises(ScenarioError, match="fewer than n_drones"):
        tower_family(4, 2)
