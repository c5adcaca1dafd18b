"""Geometry validation, FCL objects, scenario validation and the scenario.json round trip."""

import copy

import numpy as np
import pytest

from conftest import load_scenario, scenario_cfg
from towerbench.scenarios import GeometryError, Region, ScenarioError, build_scenario, scenario_from_json

CUBE = {"A": [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], "b": [1, 1, 1, 1, 1, 1]}


@pytest.mark.parametrize("spec, match", [
    ({"A": CUBE["A"], "b": [1, -2, 1, 1, 1, 1]}, "is empty"),
    ({"A": CUBE["A"], "b": [1, -1, 1, 1, 1, 1]}, "is flat"),
    ({"A": CUBE["A"][:5], "b": [1, 1, 1, 1, 1]}, "unbounded along -z"),
    ({"A": CUBE["A"], "b": [1, 1, float("nan"), 1, 1, 1]}, "must be finite"),
    ({"A": CUBE["A"], "b": [1, 1, 1]}, r"A must have shape \(m, 3\) and b shape \(m,\)"),
    ({"A": [[0, 0, 0]] + CUBE["A"], "b": [1] * 7}, "row 0 of A is zero"),
    ({"vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [0.1, 0.1, 0.1]]}, "not convex"),
    ({"vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]}, "flat"),
    ({"box": {"lo": [0, 0, 0], "hi": [1, 0, 1]}}, "lo < hi"),
    ({"box": {"lo": [0, 0, 0], "hi": [1, 1, 1]}, "A": CUBE["A"]}, "exactly one of"),
])
def test_bad_regions_name_the_region_and_reason(spec, match):
    with pytest.raises(GeometryError, match=match) as e:
        Region.from_config("tr9", spec)
    assert "'tr9'" in str(e.value)


def test_boundedness_without_an_lp_is_never_wrong():
    """_bounded (six NNLS) may say True only where the six LPs find every axis bounded; it must say so for the
    scenes' boxes and prisms, or validation costs its LPs again."""
    from scipy.optimize import linprog

    from towerbench.scenarios.geometry import _bounded

    rng = np.random.default_rng(3)
    said = {True: 0, False: 0}
    for _ in range(300):
        m = int(rng.integers(3, 10))
        A = rng.normal(size=(m, 3))
        if rng.random() < 0.5:  # every normal in one half-space: often unbounded
            A[:, 2] = np.abs(A[:, 2])
        A /= np.linalg.norm(A, axis=1)[:, None]
        b = rng.uniform(0.5, 3.0, m)  # the origin inside: never empty
        lps = [linprog(c, A_ub=A, b_ub=b, bounds=[(None, None)] * 3, method="highs").status
               for c in np.vstack([np.eye(3), -np.eye(3)])]
        fast = _bounded(A)
        said[fast] += 1
        assert not fast or lps == [0] * 6, (A, b, lps)
    assert said[True] > 50 and said[False] > 50, said
    for r in (Region.from_box("box", [0, 0, 0], [2, 4, 6]), Region.from_prism("p", [7, 9], 3.0, 8, [0, 20])):
        assert _bounded(r.A)


def test_prism_and_vertices():
    r = Region.from_prism("tower", [7, 9], 3.0, 8, [0, 20])
    assert len(r.vertices) == 16
    assert r.signed_distance_faces(np.array([[7, 9, 10]]))[0] == pytest.approx(3.0)
    cube = Region.from_vertices("c", [[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)])
    assert cube.contains(np.array([[0.5, 0.5, 0.5]]))[0]
    assert not cube.contains(np.array([[1.5, 0.5, 0.5]]))[0]


def _exact_distance(region, p):
    """Signed distance by a QP (outside) or the nearest face (inside): independent of FCL."""
    from scipy.optimize import minimize

    face = region.signed_distance_faces(p[None])[0]
    if face > 0:
        return -face
    res = minimize(lambda x: np.sum((x - p) ** 2), region.center, jac=lambda x: 2 * (x - p), method="SLSQP",
                   constraints=[{"type": "ineq", "fun": lambda x: region.b - region.A @ x, "jac": lambda x: -region.A}],
                   options={"ftol": 1e-12, "maxiter": 200})
    return float(np.sqrt(res.fun))


@pytest.mark.parametrize("region", [
    Region.from_box("box", [0, 0, 0], [2, 4, 6]),
    Region.from_prism("prism", [0, 0], 2.0, 8, [0, 5]),
])
def test_fcl_objects_are_volumetric_and_exact(region):
    """FCL's signed distance is negative deep inside (a solid, not a hollow mesh) and matches a QP outside.

    Generic probes only: on exactly degenerate alignments (a point straight above the centre of
    a face of a Convex) FCL's GJK can return a vertex distance instead (seen: 17.14 for 17.0).
    """
    import fcl

    from towerbench.metrics.checks import fcl_clearance

    obj = region.fcl_object()
    assert obj.getNodeType() in (fcl.NODE_TYPE.GEOM_BOX, fcl.NODE_TYPE.GEOM_CONVEX)  # not a BVH mesh
    rng = np.random.default_rng(1)
    lo, hi = region.vertices.min(axis=0) - 4, region.vertices.max(axis=0) + 4
    pts = np.vstack([region.center + [0.013, 0.021, 0.017], rng.uniform(lo, hi, size=(60, 3))])

    class Scn:
        obstacles = [region]

    got = fcl_clearance(Scn, pts[None])[0, 0]
    want = np.array([_exact_distance(region, p) for p in pts])
    assert got[0] < -0.5  # deep inside
    assert np.allclose(got, want, atol=2e-3)


@pytest.mark.parametrize("name", ["power_tower_4d8t", "power_tower_2d4t"])
def test_the_least_clearance_is_fcls_least_answer_over_every_point(name):
    """fcl_min_clearance queries FCL only where the half-spaces allow a smaller distance: its minima are the
    very floats of the full sweep (fcl_clearance), on paths through the obstacles, along their faces at a
    constant offset (many near-ties) and through their corners."""
    from towerbench.metrics.checks import fcl_clearance, fcl_min_clearance

    scn = load_scenario(name)
    rng = np.random.default_rng(7)
    lo, hi = scn.workspace.vertices.min(axis=0), scn.workspace.vertices.max(axis=0)
    paths = [rng.uniform(lo, hi, size=(3, 80, 3))]  # anywhere, inside obstacles too
    for o in scn.obstacles:
        c, r = o.center, np.ptp(o.vertices, axis=0) / 2
        ang = np.linspace(0, 2 * np.pi, 90)
        ring = c + np.stack([(r[0] + 0.7) * np.cos(ang), (r[1] + 0.7) * np.sin(ang), np.zeros_like(ang)], axis=1)
        corners = o.vertices[rng.integers(len(o.vertices), size=90)] + rng.normal(0, 0.05, size=(90, 3))
        paths.append(np.stack([ring, corners, np.repeat(c[None], 90, axis=0) + rng.normal(0, 0.3, (90, 3))]))
    for p in paths:
        assert np.array_equal(fcl_min_clearance(scn, p), fcl_clearance(scn, p).min(axis=(0, 2)))
    with pytest.raises(ValueError, match="finite positions"):
        fcl_min_clearance(scn, np.full((1, 2, 3), np.nan))


def _cfg():
    """power_tower_2d4t with its allocation written out (drone and window_s per target and home)."""
    cfg = scenario_cfg("power_tower_2d4t")
    cfg.pop("_target_")
    assert cfg.pop("allocation") == "paper"
    for t, (d, w) in zip(cfg["targets"], [(1, [0.0, 20.0]), (1, [20.0, 40.0]), (2, [0.0, 20.0]), (2, [20.0, 40.0])]):
        t.update(drone=d, window_s=w)
    for h in cfg["homes"]:
        h["window_s"] = [40.0, 60.0]
    return cfg


@pytest.mark.parametrize("mutate, match", [
    (lambda c: c["params"].update(Ts=0.0), r"scenario.params.Ts must be a finite number > 0 \(got 0.0\)"),
    (lambda c: c["params"].update(Ts=-0.1), r"scenario.params.Ts must be a finite number > 0 \(got -0.1\)"),
    (lambda c: c["params"].update(Ts=float("nan")), r"scenario.params.Ts must be a finite number > 0 \(got nan\)"),
    (lambda c: c["params"].update(Ts="fast"), r"scenario.params.Ts must be a finite number > 0 \(got 'fast'\)"),
    (lambda c: c["params"].update(T=60.03), r"T must be a whole multiple of Ts \(got T = 60.03, Ts = 0.05\)"),
    (lambda c: c["params"].update(v_max=float("inf")), r"scenario.params.v_max must be a finite number"),
    (lambda c: c["params"].update(a_max=-3), r"scenario.params.a_max must be a finite number > 0 \(got -3.0\)"),
    (lambda c: c["params"].update(delta_min=0), r"scenario.params.delta_min must be a finite number > 0"),
    (lambda c: c["params"].update(c=0), r"scenario.params.c must be a finite number > 0"),
    (lambda c: c["homes"][0].update(start=[7.0, 9.0, 5.0]), r"home 'home1'.*inside obstacle 'tower'"),
    (lambda c: c["homes"][0].update(start=[-1.0, 2.0, 1.0]), r"home 'home1'.*outside the workspace"),
    (lambda c: c["targets"][0].update(box={"lo": [6, 8, 10], "hi": [8, 10, 12]}), r"target 'tr1' lies inside obstacle 'tower'"),
    (lambda c: c["targets"][0].update(box={"lo": [13, 3, 19], "hi": [15, 5, 21]}), r"target 'tr1' lies partly outside the workspace"),
    (lambda c: c["targets"][0].update(window_s=[20.0, 5.0]), r"tr1.window_s must satisfy 0 <= start <= end"),
    (lambda c: c["targets"][0].update(window_s=[0.0, 70.0]), r"tr1.window_s must satisfy .* T = 60.0"),
    (lambda c: c["targets"][0].update(window_s=[0.0, 10.01]), r"not on the Ts = 0.05 s grid"),
    (lambda c: c["targets"][0].update(drone=3), r"scenario.targets.tr1.drone = 3 has no home"),
    (lambda c: c["targets"][0].update(drone=1.5), r"scenario.targets.tr1.drone must be a drone id"),
    (lambda c: c["targets"][0].update(drone=float("inf")), r"scenario.targets.tr1.drone must be a drone id"),
    (lambda c: c["homes"][0].update(window_s=[30.0]), r"scenario.homes.home1.window_s must be \[start, end\]"),
    (lambda c: c["homes"].pop(), r"scenario.targets.tr2.drone = 2 has no home"),
    (lambda c: c["homes"][1].update(start=[3.5, 3.0, 1.0], box={"lo": [3, 2.5, 0], "hi": [4, 3.5, 2]}), "less than delta_min"),
])
def test_bad_scenario_values(mutate, match):
    cfg = _cfg()
    mutate(cfg)
    with pytest.raises(ScenarioError, match=match):
        build_scenario(**cfg)


def test_float_remainders_on_the_grid_are_accepted():
    cfg = _cfg()
    cfg["params"].update(T=2.0, Ts=0.1)
    cfg["mission"] = None  # the stated mission, from these windows
    for t in cfg["targets"]:
        t["window_s"] = [0.0, 1.2]
    for h in cfg["homes"]:
        h["window_s"] = [1.3, 2.0]
    scn = build_scenario(**cfg)
    assert scn.params.n_steps == 21


def test_scenario_json_round_trip(tower):
    data = tower.to_json()
    for key in ("workspace", "obstacles", "targets", "homes", "params", "mission"):
        assert key in data
    assert {t["name"]: (t["drone"], t["window_s"]) for t in data["targets"]}["tr3"] == (1, [20.0, 40.0])
    again = scenario_from_json(copy.deepcopy(data))
    assert str(again.mission) == data["mission"]
    for r in data["obstacles"]:
        A, b, V = np.array(r["A"]), np.array(r["b"]), np.array(r["vertices"])
        assert np.all(V @ A.T <= b + 1e-9)  # every vertex satisfies the H-representation


def test_mission_reads_as_the_stated_mission(tower):
    text = str(tower.mission)
    assert "F[0,19](G[0,1](in(tr1, d1)))" in text and "F[20,39](G[0,1](in(tr3, d1)))" in text
    assert "G[55,60](in(home2, d2))" in text and "G[0,60](dist(d1, d2) >= 3)" in text
    assert "out(tower, d1)" in text and "in(workspace, d2)" in text


def test_draw(tower):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    tower.draw(ax)
    # one collection per obstacle, target and home
    assert len(ax.collections) >= len(tower.obstacles) + len(tower.targets) + len(tower.homes)
    plt.close(fig)


def test_a_region_with_facets_of_different_sizes_draws_within_its_own_bounds():
    """A hexagonal prism has 6-gon caps and 4-gon sides. matplotlib 3.11 pads a ragged list of polygons with
    uninitialised memory and autoscales on it (CI once failed on infinite z limits); the faces handed over are
    one array whose every vertex is one of the region's, so the data limits are the region's box."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from towerbench.scenarios.draw import _polys, face_array
    from towerbench.scenarios.geometry import Region

    prism = Region.from_prism("hex", [1.0, 2.0], 1.5, 6, [0.5, 4.0])
    assert sorted({len(f) for f in prism.hull_faces()}) == [4, 6]
    faces = face_array(prism)
    assert faces.shape == (8, 6, 3)
    on_vertex = np.min(np.linalg.norm(faces[:, :, None, :] - prism.vertices[None, None], axis=-1), axis=-1)
    assert on_vertex.max() < 1e-12
    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    _polys(ax, prism, "tab:red", 0.2)
    lo, hi = prism.vertices.min(axis=0), prism.vertices.max(axis=0)
    assert np.allclose(ax.xy_dataLim.get_points(), [lo[:2], hi[:2]])
    assert np.allclose(ax.zz_dataLim.intervalx, [lo[2], hi[2]])
    plt.close(fig)
