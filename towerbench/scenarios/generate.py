"""A seeded family of tower scenarios with n drones and m targets, for scaling studies.

The scene is the power-tower one (14 x 18 x 23 m workspace, 20 m octagonal tower of radius
3 m with a camera on top). Targets are 2 m boxes on a ring around the tower (centres 5 m from
its axis, heights 8 to 20 m), drawn with ``numpy.random.default_rng(seed)`` and kept at least
4 m apart, so that drones inspecting neighbours at the same time can keep 3 m; when random
placement cannot hold that many (about 25), a staggered lattice on the ring (heights 6 to 20 m) at
least 3.6 m apart. Homes sit on
the ground, spread evenly along a rectangle 2 m inside the walls (more than 8 drones: on its
corners and evenly between them, 1 m inside, so that no two start within delta_min). Allocation is ``balanced``
by default. More than 32 targets (17 drones and up) do not fit around one tower: the family then
grows a line of towers 20 m apart with cables between them, 16 targets on each
(``towerbench.scenarios.line``). Every instance goes through the same validation as the paper
scenarios.
"""

from __future__ import annotations

import numpy as np

from towerbench.options import Range, check_value
from towerbench.scenarios.scenario import Scenario, ScenarioError, build_scenario
from towerbench.scenarios.tower import CX, CY, H, L, W, _homes, _targets


def tower_family(n_drones: int, n_targets: int | None = None, seed: int = 0, T: float = 60.0,
                 name: str | None = None, allocation: str = "balanced", params: dict | None = None) -> Scenario:
    """n drones and m targets (default m = 2 n), validated like the paper scenarios."""
    if n_targets is None and isinstance(n_drones, int) and not isinstance(n_drones, bool):
        n_targets = 2 * n_drones
    for key, v in (("n_drones", n_drones), ("n_targets", n_targets)):
        check_value(f"scenario.{key}", int, v, Range(lo=1), ScenarioError)
    if n_targets < n_drones:
        raise ScenarioError(f"scenario.n_targets = {n_targets} is fewer than n_drones = {n_drones}")
    if n_targets > 32:  # more than the lattice holds around one tower: a line of towers
        return _on_a_line(n_drones, n_targets, seed, T, name, allocation, params)
    rng = np.random.default_rng(seed)
    prm = {"Ts": 0.05, "T": T, "v_max": 3.0, "a_max": 3.0, "delta_min": 3.0, "c": 5.0, "dwell_s": 1.0}
    prm.update(params or {})
    targets = [{"name": f"tr{i + 1}", "box": {"lo": [c[0] - 1, c[1] - 1, c[2] - 1], "hi": [c[0] + 1, c[1] + 1, c[2] + 1]}}
               for i, c in enumerate(_targets(n_targets, rng))]
    homes = [{"name": f"home{k + 1}", "start": s, "box": {"lo": [s[0] - 0.75, s[1] - 0.75, 0.0],
                                                          "hi": [s[0] + 0.75, s[1] + 0.75, 2.0]}}
             for k, s in enumerate(_homes(n_drones))]
    return build_scenario(
        name=name or f"tower_{n_drones}d{n_targets}t_s{seed}",
        description=f"generated: {n_drones} drones, {n_targets} targets around the tower, seed {seed}",
        params=prm,
        workspace={"box": {"lo": [0.0, 0.0, 0.0], "hi": [W, L, H]}},
        obstacles=[{"name": "tower", "prism": {"center": [CX, CY], "apothem": 3.0, "sides": 8, "z": [0.0, 20.0]}},
                   {"name": "camera", "box": {"lo": [CX - 1, CY - 1, 20.0], "hi": [CX + 1, CY + 1, 21.5]}}],
        targets=targets, homes=homes, allocation=allocation)


def _on_a_line(n_drones: int, n_targets: int, seed: int, T: float, name: str | None, allocation: str,
               params: dict | None) -> Scenario:
    """tower_family past one tower: a line of towers 20 m apart with cables (towerbench.scenarios.line),
    16 targets on each."""
    from towerbench.scenarios.line import TARGETS_PER_TOWER, LineSpec, line_config

    towers = -(-n_targets // TARGETS_PER_TOWER)
    cfg = line_config(LineSpec(n_drones=n_drones, n_targets=n_targets, towers=towers, seed=seed, T=T),
                      name or f"tower_{n_drones}d{n_targets}t_s{seed}")
    cfg["params"].update(params or {})
    cfg["allocation"] = allocation
    cfg["description"] = (f"generated: {n_drones} drones, {n_targets} targets on a line of {towers} towers, "
                          f"seed {seed}")
    return build_scenario(**cfg)
