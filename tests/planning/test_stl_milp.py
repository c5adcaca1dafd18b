"""The mixed-integer STL planner (method=stl_milp): options, the soundness of its encoding, HiGHS's own words."""

import json
import math
import sys

import numpy as np
import pytest

from conftest import ROOT, TEST_CONF, load_scenario, scenario_cfg
from forked import run_py
from towerbench.methods.stl_milp import STLMILPPlanner, _Encoder

MAST_ONLY = {"obstacles": [{"name": "mast", "box": {"lo": [3.0, 3.5, 0.0], "hi": [4.0, 4.5, 12.0]}}]}


@pytest.mark.parametrize("key,value,msg", [
    ("knot_dt", 0.0, "method.knot_dt must be a finite number > 0 (got 0.0)"),
    ("time_limit_s", -1, "method.time_limit_s must be a finite number > 0 (got -1)"),
    ("lazy_rounds", 0, "method.lazy_rounds must be an integer >= 1 (got 0)"),
    ("rest_at_end", "yes", "method.rest_at_end must be true or false (got 'yes')"),
    ("big_m", -3.0, "method.big_m must be a finite number > 0 or null (got -3.0)"),
])
def test_bad_options_name_the_key_and_the_value(key, value, msg):
    with pytest.raises(ValueError) as e:
        STLMILPPlanner(**{key: value})
    assert str(e.value) == msg


def test_grids_that_do_not_fit_the_horizon_are_refused():
    import towerbench.api as tb

    with pytest.raises(ValueError, match=r"method.knot_dt must divide the horizon T = 60.0 \(got 7.0\)"):
        STLMILPPlanner(knot_dt=7.0).validate(tb.scenario("power_tower_2d4t"))


def test_the_hull_values_never_exceed_the_sampled_values():
    """What the lazy rows bound (every control point of a segment) is at most the atom's value at any
    sample of that segment, and the separation's infinity norm is at most the Euclidean distance:
    so a MILP solution's rho is a lower bound of the exact robustness."""
    import towerbench.api as tb
    from towerbench.stl.formula import Polytope, Separation

    scn = tb.scenario("power_tower_2d4t")
    enc = _Encoder(scn, STLMILPPlanner())
    rng = np.random.default_rng(3)
    x = np.zeros(enc.n_cols)
    lo, hi = enc.box
    for d in range(enc.D):
        for axis in range(3):
            x[enc.col(d, axis, 0, 0):enc.col(d, axis, 0, 0) + enc.K] = rng.uniform(lo[axis], hi[axis], enc.K)
            x[enc.col(d, axis, 1, 0):enc.col(d, axis, 1, 0) + enc.K] = rng.uniform(-3, 3, enc.K)
            x[enc.col(d, axis, 2, 0):enc.col(d, axis, 2, 0) + enc.K] = rng.uniform(-3, 3, enc.K)
    CP, P = enc.control_points(x), enc.positions(x)
    atoms = [n for n in enc.formula.walk() if isinstance(n, (Polytope, Separation))]
    assert any(isinstance(a, Separation) for a in atoms) and any(not getattr(a, "inside", True) for a in atoms)
    for atom in atoms:
        hull = enc._hull_values(atom, CP)
        if isinstance(atom, Polytope):
            dist = atom.b[:, None] - atom.A @ P[atom.drone].T
            sampled = dist.min(axis=0) if atom.inside else (-dist).max(axis=0)
        else:
            sampled = np.linalg.norm(P[atom.i] - P[atom.j], axis=1) - atom.d
        for seg in range(enc.K - 1):
            ks = slice(seg * enc.seg_steps, (seg + 1) * enc.seg_steps + 1)
            assert hull[seg] <= sampled[ks].min() + 1e-9, (str(atom), seg)


@pytest.mark.slow
def test_a_milp_plan_is_optimal_sound_and_passes_the_harness():
    import towerbench.api as tb

    res = tb.plan("power_tower_2d4t_short", method="stl_milp", seed=0, scenario_overrides=MAST_ONLY)
    info = res.plan.info
    assert res.plan.solver_status == "Optimal"  # HiGHS's words, verbatim
    assert res.status.value == "solved" and res.success
    assert info["rounds"][-1]["added"] == 0  # every left-out row holds: the full problem's solution
    assert 0 <= info["mip_gap"] <= STLMILPPlanner().mip_rel_gap
    # the MILP's rho is a lower bound of the exact robustness the harness computes
    assert res.metrics["robustness"] >= info["solver_robustness"] - 1e-6
    assert info["solver_robustness"] > 0.9  # the targets are 2 m boxes: 1 m is the most there is
    # the claims travel in the contract's fields (the harness reads only these)
    assert res.plan.claimed_robustness == info["solver_robustness"] and res.plan.gap == info["mip_gap"]
    # anytime data: each better incumbent and each round's end, with HiGHS's dual bound (report_anytime)
    pts = res.plan.anytime
    times = [p.time_s for p in pts]
    assert times == sorted(times) and times[0] > 0
    ends = [p for p in pts if ": " in p.phase]
    assert [p.phase.split(":")[0] for p in ends] == [f"lazy round {r['round']}" for r in info["rounds"]]
    assert any("incumbent" in p.phase for p in pts)
    assert ends[-1].claimed_robustness == info["solver_robustness"]
    assert all(p.bound is not None and p.bound >= p.claimed_robustness - 1e-9 for p in pts)
    assert res.metrics["within_bounds"] and res.metrics["min_separation_m"] >= 3.0


def test_a_lazy_round_starts_from_the_last_rounds_binaries():
    """carry_incumbent: every round's model names each binary by what it chooses (a disjunction's rank, an atom's
    key), never by its column, so the last round's binaries are the next round's partial MIP start."""
    import highspy

    from towerbench.stl import Signal

    scn = load_scenario("mini_flight", TEST_CONF)
    enc = _Encoder(scn, STLMILPPlanner())
    enc.model(highspy)
    first = list(enc.bin_keys)
    enc.model(highspy)
    assert enc.bin_keys == first  # the same rows: the same names in the same order
    enc.active.update((key, seg) for key in enc._atoms for seg in range(enc.K - 1))
    enc.model(highspy)
    grown = enc.bin_keys
    assert len(grown) > len(first) and len(set(grown)) == len(grown)
    assert [k for k in grown if k in set(first)] == first  # every binary of before, in its order, among new ones
    res = STLMILPPlanner(carry_incumbent=True, stl_start=False).plan(scn, seed=0)
    rounds = res.info["rounds"]
    assert len(rounds) >= 2 and rounds[0]["carried_binaries"] == 0
    assert all(r["carried_binaries"] == p["binaries"] for p, r in zip(rounds, rounds[1:]))
    assert res.solver_status == "Optimal" and rounds[-1]["added"] == 0
    exact = scn.mission.robustness(Signal(res.trajectory.p, scn.params.Ts))
    assert exact >= res.info["solver_robustness"] - 1e-6  # sound, as without the start
    plain = STLMILPPlanner(carry_incumbent=False, stl_start=False).plan(scn, seed=0)  # the same optimum, within the gap
    assert res.info["solver_robustness"] == pytest.approx(plain.info["solver_robustness"], rel=2e-3)


def test_the_repaired_start_meets_every_row_of_the_grown_model():
    """carry_incumbent: the start a round gets is complete and feasible for that round's model (every row and
    column bound, every binary 0 or 1), its rho is what its binaries' rows allow, and the round ends no worse."""
    import highspy

    scn = load_scenario("mini_flight", TEST_CONF)
    enc = _Encoder(scn, STLMILPPlanner())
    h = enc.model(highspy)
    h.setOptionValue("output_flag", False)
    h.setOptionValue("threads", 1)  # as the planner's: the process's thread pool keeps its first size
    h.run()
    x = np.asarray(h.getSolution().col_value)
    last = {key: float(round(v)) for key, v in zip(enc.bin_keys, x[enc.n_cont:])}
    before = set(enc.active)
    assert enc.add_violated(x) > 0  # the first round leaves rows out that its solution comes near
    CP = enc.control_points(x)  # x itself, with the best face of each new atom, keeps this rho: the LP's floor
    keep = min([float(x[enc.rho])] + [float(enc._hull_values(enc._atoms[a], CP)[seg])
                                      for a, seg in enc.active - before])
    enc.model(highspy)
    start = enc.repaired_start(highspy, last, x, 60.0)
    assert start is not None and start.size == enc.n_cols
    A, lo_r, hi_r, _ = enc._arrays
    ax = A @ start
    assert np.all(ax >= lo_r - 1e-6) and np.all(ax <= hi_r + 1e-6)
    lp = enc._lp(highspy)
    assert np.all(start >= np.asarray(lp.col_lower_) - 1e-9) and np.all(start <= np.asarray(lp.col_upper_) + 1e-9)
    assert set(np.unique(start[enc.n_cont:])) <= {0.0, 1.0}
    assert all(start[enc.n_cont + i] == v for i, k in enumerate(enc.bin_keys) if k in last for v in [last[k]])
    assert keep - 1e-6 <= start[enc.rho] <= x[enc.rho] + 1e-6  # more rows: rho can only go down
    res = STLMILPPlanner(carry_incumbent=True, stl_start=False).plan(scn, seed=0)
    later = res.info["rounds"][1:]
    assert later and all(r["start_robustness"] is not None and r["objective"] >= r["start_robustness"] - 1e-6
                         for r in later)


def test_a_chain_is_read_off_a_trajectory_and_moved_onto_the_motion_model():
    """stl_start's parts: the knot states read off a trajectory are the chain that made it; a chain that meets
    the motion model is its own projection; one that does not (twice as fast) is moved until it does."""
    import highspy

    scn = load_scenario("mini_flight", TEST_CONF)
    enc = _Encoder(scn, STLMILPPlanner())
    h = enc.model(highspy)
    h.setOptionValue("output_flag", False)
    h.setOptionValue("threads", 1)
    h.run()
    x = np.asarray(h.getSolution().col_value)[:enc.n_cont]
    knots = slice(enc.x0, enc.x0 + enc.n_knots)
    np.testing.assert_allclose(enc.knots_of(enc.trajectory(x))[knots], x[knots], atol=1e-9)
    np.testing.assert_allclose(enc.project(highspy, x, 30.0)[knots], x[knots], atol=1e-6)
    fast = x.copy()
    fast[knots] *= 2.0  # velocities and accelerations doubled (and positions outside the start's)
    F = enc.fixed.matrix(enc.n_cont)
    assert np.any(F @ fast > np.asarray(enc.fixed.hi) + 1e-6) or np.any(F @ fast < np.asarray(enc.fixed.lo) - 1e-6)
    moved = enc.project(highspy, fast, 30.0)
    assert moved is not None
    ax = F @ moved
    assert np.all(ax <= np.asarray(enc.fixed.hi) + 1e-6) and np.all(ax >= np.asarray(enc.fixed.lo) - 1e-6)
    assert np.all(moved >= enc.col_lo - 1e-9) and np.all(moved <= enc.col_hi + 1e-9)


def test_the_stl_plan_starts_every_round_and_the_optimum_is_the_same():
    """stl_start: the stl plan, moved onto the MILP's chain and completed with its best binaries, is a start
    HiGHS takes in every round (no round ends below its start), and the optimum is the one found without it."""
    scn = load_scenario("mini_flight", TEST_CONF)
    res = STLMILPPlanner(stl_start=True, carry_incumbent=False).plan(scn, seed=0)
    info = res.info
    assert info["stl_start"]["status"] == "solved" and info["stl_start"]["moved_m"] < 1.0
    assert all(r["start_robustness"] is not None and r["objective"] >= r["start_robustness"] - 1e-6
               for r in info["rounds"])
    assert res.solver_status == "Optimal" and info["plan_from"] in ("HiGHS", "stl start")
    plain = STLMILPPlanner(stl_start=False, carry_incumbent=False).plan(scn, seed=0)
    assert info["solver_robustness"] == pytest.approx(plain.info["solver_robustness"], rel=2e-3)


def test_the_a_priori_bound_is_the_depth_of_what_the_mission_must_be_inside():
    """rho_bound: an inside atom bounds rho by its polytope's depth (a 2 m box: 1 m; a 2 m by 6 m box: 1 m), a
    conjunction by the least of its operands, a disjunction by the largest; an outside atom, a separation and a G
    whose window is past the horizon (which asks nothing) bound nothing. The paper scenes' bound is their 2 m
    targets' 1 m, and the mini scene's optimum is the same with the bound as with rho_cap alone."""
    import highspy

    import towerbench.api as tb
    from towerbench.methods.stl_milp import _UpperBound
    from towerbench.stl.formula import And, F, G, Or, inside, outside, separated

    def box(lo, hi):
        return np.vstack([np.eye(3), -np.eye(3)]), np.r_[hi, -np.asarray(lo, float)]

    scn = tb.scenario("power_tower_2d4t")
    enc = _Encoder(scn, STLMILPPlanner())
    assert enc.rho_bound == pytest.approx(1.0) and enc.rho_hi == pytest.approx(1.0)
    small, flat = inside("s", *box([0, 0, 0], [2, 2, 2]), 0), inside("f", *box([0, 0, 0], [6, 2, 6]), 0)
    big = inside("b", *box([0, 0, 0], [4, 4, 4]), 0)
    ub = _UpperBound(enc)
    assert ub.visit(small, 0) == pytest.approx(1.0) and ub.visit(flat, 0) == pytest.approx(1.0)
    assert ub.visit(And(big, small), 0) == pytest.approx(1.0) and ub.visit(Or(big, small), 0) == pytest.approx(2.0)
    assert ub.visit(F(G(small, 0, 1), 0, 5), 0) == pytest.approx(1.0)
    assert ub.visit(outside("o", *box([0, 0, 0], [2, 2, 2]), 0), 0) == np.inf
    assert ub.visit(separated(0, 1, 3.0), 0) == np.inf
    assert ub.visit(G(small, 0, 1), enc.N) == np.inf  # nothing asked at or past the horizon
    mini = load_scenario("mini_flight", TEST_CONF)
    optimum = {}
    for bounded in (True, False):
        e = _Encoder(mini, STLMILPPlanner())
        if not bounded:
            e.rho_hi = e.cfg.rho_cap
        assert e.rho_hi < e.cfg.rho_cap or not bounded
        h = e.model(highspy)
        h.setOptionValue("output_flag", False)
        h.setOptionValue("threads", 1)
        h.run()
        optimum[bounded] = h.getInfo().objective_function_value
    assert optimum[True] == pytest.approx(optimum[False], abs=2e-3)


def test_the_polished_stl_chain_meets_every_row_and_proves_the_full_2d4t():
    """polish: the stl chain, improved in the whole model, meets every row there (the lazy ones included) at the
    rho the search reports, no lower than the chain's own; on the full 2d4t that rho is the a-priori bound, so
    the first round is proven optimal from that start (the issue-27 bar: a gap <= 1e-3 within 300 s, one thread)
    and the plan passes the harness with an exact robustness no lower than the MILP's rho."""
    import highspy

    from towerbench.metrics.checks import evaluate_plan
    from towerbench.methods.stl_planner import STLPlanner

    scn = load_scenario("power_tower_2d4t")
    enc = _Encoder(scn, STLMILPPlanner())
    chain = enc.project(highspy, enc.knots_of(STLPlanner().plan(scn, seed=1).trajectory), 60.0)
    enc._encode()
    polished, rho, info = enc.polished(highspy, chain, 60.0)
    assert rho >= info["from"] - 1e-4 and info["to"] == round(rho, 4)
    enc.active = {(key, seg) for key, segs in enc._atom_segs.items() for seg in segs}
    x = enc.completed(highspy, polished, 60.0)
    A, lo_r, hi_r, _ = enc._arrays
    ax = A @ x
    assert np.all(ax >= lo_r - 1e-6) and np.all(ax <= hi_r + 1e-6) and enc.violated_count(x) == 0
    assert x[enc.rho] >= rho - 1e-6
    res = STLMILPPlanner().plan(scn, seed=1)
    assert res.solver_status == "Optimal" and res.gap <= 1e-3, res.message
    assert res.info["stl_start"]["polish"][0]["to"] >= 1.0 - 1e-3 and len(res.info["stl_start"]["polish"]) == 1
    status, m = evaluate_plan(scn, res)
    assert status.value == "solved" and m["success"] and m["robustness"] >= res.info["solver_robustness"] - 1e-6


def test_short_of_the_bound_more_stl_plans_are_polished_and_each_replicate_has_its_own():
    """polish_starts: while the polished chain stays short of rho's bound, the stl plans of more initial routes are
    polished in turn, up to polish_starts, seeded from the run's seed (so two replicates share none of them); each
    polish ends no lower than it began. Here t1's window (1 s) is too short to reach it: no chain meets the bound."""
    from towerbench.scenarios import build_scenario

    cfg = scenario_cfg("mini_flight", TEST_CONF)
    cfg.pop("_target_", None)
    cfg["targets"][0]["window_s"] = [0.0, 1.0]
    scn = build_scenario(**cfg)
    seeds = {}
    for seed in (0, 1):
        res = STLMILPPlanner(carry_incumbent=False).plan(scn, seed=seed)
        tries = res.info["stl_start"]["polish"]
        assert [t["status"] for t in tries] and len(tries) == 3 and tries[0]["seed"] == seed
        assert all(t["to"] >= t["from"] - 1e-4 and t["to"] < 0 for t in tries)
        seeds[seed] = {t["seed"] for t in tries}
    assert len(seeds[0]) == len(seeds[1]) == 3 and not seeds[0] & seeds[1]
    one = STLMILPPlanner(carry_incumbent=False, polish_starts=1).plan(scn, seed=0)
    assert len(one.info["stl_start"]["polish"]) == 1


@pytest.mark.slow
def test_a_time_limit_is_a_timeout_row_with_highs_words(tmp_path):
    # without the stl start (polished, it proves 2d4t in a few seconds) HiGHS searches from nothing
    proc = run_py([sys.executable, "-m", "towerbench", "scenario=power_tower_2d4t", "method=stl_milp",
                   "method.time_limit_s=3", "method.stl_start=false", f"runs_dir={tmp_path}"],
                  cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 3, proc.stderr[-2000:]  # a run that is not a solution
    row = json.loads(next(tmp_path.glob("power_tower_2d4t/stl_milp/seed0-*/result.json")).read_text())
    assert row["status"] == "timeout" and row["success"] is False
    assert "Time limit reached" in row["solver_status"]
    assert row["mip_gap"] is None or (isinstance(row["mip_gap"], float) and not math.isnan(row["mip_gap"]))
