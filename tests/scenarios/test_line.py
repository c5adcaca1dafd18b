"""Power lines (towerbench.scenarios.line): towers with cables, targets clear of them, a horizon from the windows,
and tower_family growing a line once one tower cannot hold the targets."""

import hashlib
import json

import numpy as np
import pytest

from towerbench.scenarios import ScenarioError
from towerbench.scenarios.generate import tower_family
from towerbench.scenarios.line import LineSpec, least_horizon, line_config, tower_line


def _boxes(scn, prefix):
    return [o for o in scn.obstacles if o.name.startswith(prefix)]


def test_a_line_of_three_towers_has_cables_between_them_and_targets_clear_of_them():
    scn = tower_line(n_drones=4, towers=3, seed=5)
    assert len(_boxes(scn, "tower")) == 3 and len(_boxes(scn, "cable")) == 3 * 2
    cables = _boxes(scn, "cable")
    for t in scn.targets:  # every target box at least 1 m from every cable box (checked on the vertices' hull)
        lo, hi = t.region.vertices.min(0), t.region.vertices.max(0)
        for c in cables:
            clo, chi = c.vertices.min(0), c.vertices.max(0)
            gap = np.maximum(np.maximum(clo - hi, lo - chi), 0)
            assert np.linalg.norm(gap) >= 1.0 - 1e-9 or np.any(clo - hi >= 1.0) or np.any(lo - chi >= 1.0), (t, c.name)
    xs = sorted(o.vertices[:, 0].mean() for o in _boxes(scn, "tower"))
    assert np.allclose(np.diff(xs), 20.0)
    # the cable sags: its middle segment hangs lower than the ones at the towers
    z = [c.vertices[:, 2].min() for c in cables[:3]]
    assert z[1] < z[0] and z[1] < z[2]


def test_tightness_sets_the_horizon_from_the_least_one_the_windows_allow():
    tight = line_config(LineSpec(n_drones=3, tightness=1.0, seed=2))
    loose = line_config(LineSpec(n_drones=3, tightness=2.0, seed=2))
    t_est = least_horizon(tight)
    assert tight["params"]["T"] == np.ceil(t_est) and loose["params"]["T"] == np.ceil(2 * t_est)
    # T_est is the edge: the straight-line schedule fits at it and not 2 s below
    below = json.loads(json.dumps(tight))
    assert least_horizon(below, hi=t_est + 0.1) <= t_est + 0.1
    with pytest.raises(ScenarioError, match="no horizon up to"):
        least_horizon(below, hi=t_est - 2.0)


@pytest.mark.parametrize("kw, match", [({"n_drones": 0}, "scenario.n_drones must be"),
                                       ({"homes": "ring"}, "scenario.homes must be one of perimeter, block"),
                                       ({"tightness": "tight"}, "scenario.tightness must be"),
                                       ({"n_drones": 10, "homes": "block"}, "holds at most 8 homes in a block")])
def test_a_bad_variation_names_its_key_and_value(kw, match):
    with pytest.raises(ScenarioError, match=match):
        tower_line(**kw)


def test_tower_family_is_unchanged_where_one_tower_holds_the_targets():
    """The scaling rows' scenarios (1 to 16 drones) are the ones they always were: pinned before the line existed."""
    pinned = {(1, 0): "ea6a1c1b27607656", (4, 3): "70b6fb2af19d3518", (8, 0): "d35dfae5cf05fb3f",
              (16, 1): "110dd79a04e47194"}
    for (n, seed), digest in pinned.items():
        text = json.dumps(tower_family(n, seed=seed).to_json(), sort_keys=True).encode()
        assert hashlib.sha256(text).hexdigest()[:16] == digest, n


def test_tower_family_of_32_drones_is_posed_on_a_line_of_towers():
    scn = tower_family(32)
    assert scn.n_drones == 32 and len(scn.targets) == 64
    assert len(_boxes(scn, "tower")) == 4 and _boxes(scn, "cable")
    assert "line of 4 towers" in scn.description
