"""End to end: the STL planner on the reduced-horizon scenario, checked by the harness."""

import hashlib
import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from conftest import ROOT, find_run, load_scenario
from forked import run_py
from towerbench.contract import Status
from towerbench.methods.stl_planner import STLPlanner
from towerbench.metrics.checks import evaluate_plan
from towerbench.scenarios import scenario_from_json
from towerbench.stl import Signal

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def short():
    return load_scenario("power_tower_2d4t_short")


@pytest.fixture(scope="module")
def planned(short):
    return STLPlanner().plan(short, seed=0)


def test_plan_meets_the_mission_and_every_check(short, planned):
    assert planned.status is Status.SOLVED, planned.solver_status
    assert planned.solver_status == "Solve_Succeeded"
    assert planned.iterations > 0 and planned.solve_time_s > 0
    status, m = evaluate_plan(short, planned)
    assert m["robustness"] > 0 and m["stl_satisfied"]
    assert m["collision_free"] and m["min_clearance_m"] > 0
    assert m["min_separation_m"] >= short.params.delta_min
    assert m["in_workspace"] and m["within_bounds"]
    assert m["success"]
    for name in ("reach_tr1", "reach_tr3", "reach_tr2", "reach_tr4", "home_d1", "home_d2"):
        assert m[f"robustness_{name}"] > 0


def test_anytime_data_is_every_ipopt_iterate_and_leaves_the_plan_as_it_is(short, planned):
    from towerbench.harness.execute import _timed_plan

    recorded, _ = _timed_plan(short, STLPlanner(), 0)  # as the harness plans: report_anytime recorded
    assert np.array_equal(recorded.trajectory.p, planned.trajectory.p)  # the callback only watches
    pts = recorded.anytime
    rounds = recorded.info["rounds"]
    # IPOPT calls back at its start point and after every iteration, in each solve
    assert len(pts) == recorded.iterations + len(rounds)
    assert [p.time_s for p in pts] == sorted(p.time_s for p in pts)
    assert {p.phase for p in pts} == {f"{r['stage']} round {k}" for r in rounds
                                      for k in [1 + sum(q["stage"] == r["stage"] for q in rounds[:rounds.index(r)])]}
    assert all(p.infeasibility is not None and p.infeasibility >= 0 for p in pts)
    # the last iterate's robustness variable is the exact stage's lower bound at the plan: the exact robustness
    _, m = evaluate_plan(short, recorded)
    assert pts[-1].claimed_robustness == pytest.approx(m["robustness"], abs=1e-3)
    assert pts[-1].infeasibility < 1e-6
    off, _ = _timed_plan(short, STLPlanner(anytime=False), 0)
    assert off.anytime == () and np.array_equal(off.trajectory.p, planned.trajectory.p)


def test_bounds_hold_between_samples(short, planned):
    """The Bernstein hull bounds |v| and |a| on the whole chain: check 20x denser than Ts."""
    tr = planned.trajectory
    t = np.linspace(0, short.params.T, 20 * (short.params.n_steps - 1) + 1)
    # resample the exported Ts trajectory's underlying chain through its knots (every knot_dt)
    from towerbench.dynamics import sample_piecewise

    k = np.round(np.arange(0, short.params.T + 1e-9, 1.0) / short.params.Ts).astype(int)
    for d in range(tr.n_drones):
        s = sample_piecewise(tr.t[k], tr.p[d].T[:, k], tr.v[d].T[:, k], tr.a[d].T[:, k], t)
        assert np.abs(s["v"]).max() <= short.params.v_max + 1e-6
        assert np.abs(s["a"]).max() <= short.params.a_max + 1e-6
        # the chain through the exported knots reproduces the exported samples
        assert np.allclose(s["p"][:, ::20].T, tr.p[d], atol=1e-9)


def test_smooth_objective_is_not_the_verdict(short, planned):
    """The exact robustness is recomputed from the trajectory; it differs from the solver's value."""
    exact = short.mission.robustness(Signal(planned.trajectory.p, short.params.Ts))
    assert exact != pytest.approx(planned.info["objective_smooth"], abs=1e-6)


def test_bounds_are_judged_on_what_the_positions_imply(short, planned):
    """Issue 12: a trajectory whose v and a its positions do not have fails a named check."""
    import dataclasses

    from towerbench.metrics.checks import evaluate_plan

    tr = planned.trajectory
    status, m = evaluate_plan(short, planned)
    assert m["success"] and m["consistent"] and m["within_bounds"]
    assert m["max_fd_v_mps"] <= max(m[f"max_abs_v{a}_mps"] for a in "xyz") + 1e-3  # averages of the true v
    # the same positions with velocities claimed zero: every other check still passes
    still = dataclasses.replace(planned, trajectory=dataclasses.replace(tr, v=np.zeros_like(tr.v)))
    _, m = evaluate_plan(short, still)
    assert m["stl_satisfied"] and m["collision_free"] and m["separated"] and m["within_bounds"]
    assert not m["consistent"] and not m["success"] and m["consistency_p_m"] > 0.05
    # a stop from cruise in one step (RRT*'s defect in issue 12) while the exported v and a stay in bounds
    k = int(np.argmax(np.linalg.norm(tr.v[0], axis=1)))
    p = tr.p.copy()
    p[0, k:] = p[0, k]
    _, m = evaluate_plan(short, dataclasses.replace(planned, trajectory=dataclasses.replace(tr, p=p)))
    assert max(m[f"max_abs_a{a}_mps2"] for a in "xyz") <= short.params.a_max  # the exports say nothing
    assert m["max_fd_a_mps2"] > 10 * short.params.a_max and not m["within_bounds"]
    assert not m["consistent"] and not m["success"]


def test_app_writes_a_consistent_run_directory(tmp_path):
    proc = subprocess.run(
        [sys.executable, "-m", "towerbench", "scenario=power_tower_2d4t_short", "method=stl", "seed=0",
         f"runs_dir={tmp_path}"], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    run = find_run(tmp_path, "power_tower_2d4t_short", "stl")
    assert "SUCCESS" in proc.stdout and str(run) in proc.stdout
    for f in ("config.yaml", "result.json", "trajectory.csv", "scenario.json", "progress.csv"):
        assert (run / f).is_file(), f
    row = json.loads((run / "result.json").read_text())
    assert run.name == f"seed0-{row['config_hash']}" and row["overrides"] == ""
    # result.json vouches for every file by its SHA-256 (progress.csv: the IPOPT iterates, anytime data)
    assert row["files"] == {f: hashlib.sha256((run / f).read_bytes()).hexdigest()
                            for f in ("config.yaml", "trajectory.csv", "progress.csv", "scenario.json")}
    for key in ("scenario", "method", "seed", "status", "solver_status", "robustness", "git_sha", "v_casadi",
                "host", "cpu", "p_scenario_T", "p_method_knot_dt", "runtime_s"):
        assert key in row, key
    # recompute from the exported files alone: the row must agree with what they show
    scn = scenario_from_json(json.loads((run / "scenario.json").read_text()))
    df = pd.read_csv(run / "trajectory.csv")
    assert list(df.columns) == ["t", "drone", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"]
    assert len(df) == scn.n_drones * scn.params.n_steps
    p = np.stack([df[df.drone == d][["x", "y", "z"]].to_numpy() for d in (1, 2)])
    assert scn.mission.robustness(Signal(p, scn.params.Ts)) == pytest.approx(row["robustness"], abs=1e-6)
    sep = np.linalg.norm(p[0] - p[1], axis=1).min()
    assert sep == pytest.approx(row["min_separation_m"], abs=1e-6)
    assert df[["vx", "vy", "vz"]].abs().to_numpy().max() == pytest.approx(
        max(row[f"max_abs_v{a}_mps"] for a in "xyz"), abs=1e-6)
    # the figures rebuild from the saved run without planning
    figs = run_py([sys.executable, "-m", "paper_figs.make_run_figs", str(run)], cwd=ROOT,
                  capture_output=True, text=True, timeout=300)
    assert figs.returncode == 0, figs.stderr
    for name in ("scene.png", "states.png"):
        assert (run / "figures" / name).stat().st_size > 10_000


def test_iteration_limit_is_its_own_status_and_not_a_solution(short):
    res = STLPlanner(max_iter=2).plan(short, seed=0)
    assert res.status is Status.ITERATION_LIMIT
    assert res.solver_status == "Maximum_Iterations_Exceeded"
    status, m = evaluate_plan(short, res)
    assert status is Status.ITERATION_LIMIT and not m["success"]
    assert res.info["attempts"] == 1  # limits are not retried


@pytest.mark.parametrize("override, check", [
    ("scenario.params.delta_min=5", "sep"),
    ("scenario.params.T=45", "horizon"),
])
def test_a_param_changed_at_the_entry_point_moves_the_plan_and_the_score(tmp_path, override, check):
    """Issue 12: the mission is a function of the scenario, so one override changes what is planned and judged."""
    proc = run_py([sys.executable, "-m", "towerbench", "scenario=power_tower_2d4t", override,
                   f"runs_dir={tmp_path}"], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    row = json.loads(next(tmp_path.rglob("result.json")).read_text())
    scn = scenario_from_json(json.loads(next(tmp_path.rglob("scenario.json")).read_text()))
    if check == "sep":
        assert row["p_scenario_delta_min"] == 5.0 and row["separated"] and row["min_separation_m"] >= 5.0
        # the separation conjunct is scored against 5 m: its robustness is the margin over 5
        assert row["robustness_sep_d1_d2"] == pytest.approx(row["min_separation_m"] - 5.0, abs=1e-9)
        assert "dist(d1, d2) >= 5" in scn.mission_text["sep_d1_d2"]
    else:
        assert row["p_scenario_T"] == 45.0 and row["success"]
        assert scn.mission_text["safe_d1"] == "G[0,45](safe(d1))"
        assert scn.mission_text["home_d1"] == "G[41,45](in(home1))"  # 30 + 3 (45 - 30) / 4 = 41.25, on 0.5 s


@pytest.fixture(scope="module")
def full():
    return load_scenario("power_tower_2d4t")


def test_a_start_that_falls_under_the_ceiling_is_planned_again(full):
    """An attempt whose smooth stage has a round under the bar is ended there, and the planner plans again from
    a start drawn from (seed, 1); the plan kept is the finished one, and the work of both is counted.

    The bar here is the mission's ceiling itself (restart_below=restart_early_below=1): the smooth robustness is
    always under the exact one, which no plan lifts above the ceiling, so the first attempt falls under it on any
    machine. (With the default 0.95, 2d4t seed 102 fell to a local optimum near +0.53 from its own start on a
    Zen 2/3 machine, and reached +1.00 without a restart on an AVX-512 one: which start sinks depends on the last
    bits of the arithmetic. benchmarks/bench_seeds.py prints the attempts of every seed.)"""
    res = STLPlanner(restarts=1, restart_below=1.0, restart_early_below=1.0).plan(full, seed=102)
    tried = res.info["restarts"]
    assert tried[0]["ended_early"] and tried[0]["robustness"] < res.info["restart_bar"] == pytest.approx(1.0)
    assert len(tried) == 2 and not tried[1]["ended_early"]
    status, m = evaluate_plan(full, res)
    assert status is Status.SOLVED and m["robustness"] >= 0.95
    assert m["robustness"] == pytest.approx(tried[1]["robustness"], abs=1e-6)
    assert res.iterations == sum(t["iterations"] for t in tried)  # every attempt's work is counted
    assert res.solve_time_s + res.build_time_s == pytest.approx(sum(t["plan_s"] for t in tried), abs=1e-3)


def test_a_smooth_round_under_the_finish_bar_but_over_the_early_one_is_finished_first(full):
    """restart_early_below: a smooth round ends an attempt only under that (lower) bar; over it the attempt
    goes through its exact stage, and is planned again only if the finished plan is under restart_below.
    With the finish bar at the ceiling and the early one at half of it, 2d4t seed 102's first attempt is
    finished (its exact robustness is under the ceiling, as every plan's is), then planned again."""
    res = STLPlanner(restarts=1, restart_below=1.0, restart_early_below=0.5).plan(full, seed=102)
    tried = res.info["restarts"]
    assert len(tried) == 2 and not tried[0]["ended_early"] and not tried[1]["ended_early"]
    assert res.info["restart_early_bar"] == pytest.approx(0.5) and res.info["restart_bar"] == pytest.approx(1.0)
    assert 0.5 <= tried[0]["robustness"] < 1.0  # the finished first plan's exact robustness, under the bar
    status, m = evaluate_plan(full, res)
    assert status is Status.SOLVED
    assert m["robustness"] == pytest.approx(max(t["robustness"] for t in tried), abs=1e-6)  # the most robust kept
    with pytest.raises(ValueError, match=r"method\.restart_early_below must be at most method\.restart_below = 0\.9 "
                                         r"\(got 0\.95\)"):
        STLPlanner(restart_below=0.9, restart_early_below=0.95)


def test_trust_region_moves_do_not_pull_every_row_in(full):
    """2d4t seed 109: the exact stage re-centres its trust region several times. Those rounds used to count
    as lazy rounds, so the last-but-one added all 38 k candidate rows and one solve took 15 s; they are
    counted apart now, and the working set stays a small part of the candidates. A trust region of 1 cm
    makes the exact stage move on any machine (with the default 0.5 m and mu_max it no longer had to here;
    with IPOPT's own mu_max it moved three times)."""
    res = STLPlanner(restarts=0, trust_m=0.01).plan(full, seed=109)
    exact = [r for r in res.info["rounds"] if r["stage"] == "exact"]
    assert sum(r["trust_recentred"] for r in exact) >= 3
    assert max(r["rows"] for r in exact) < 0.25 * res.info["n_candidate_rows"]
    status, m = evaluate_plan(full, res)
    assert status is Status.SOLVED and m["robustness"] >= 0.95


def test_the_last_adding_round_can_stop_short_of_every_row(short):
    """last_margin_m: the round that would add every row left out adds only those within the margin of their
    block's value. With two rounds a stage and a small lazy margin, the first round leaves binding rows out and
    the first adding round is that one: with last_margin_m=None every candidate row is in the smooth stage's
    second solve, with the default (1 m) only some; its plan still starts the exact stage, and both plans are
    checked solutions."""
    def smooth_rows(res):
        return [r["rows"] for r in res.info["rounds"] if r["stage"] == "smooth"]

    kw = dict(lazy_rounds=2, restarts=0, lazy_margin_m=0.01)
    every = STLPlanner(**kw, last_margin_m=None).plan(short, seed=0)
    near = STLPlanner(**kw).plan(short, seed=0)
    assert STLPlanner().last_margin_m == 1.0
    assert len(smooth_rows(every)) == len(smooth_rows(near)) == 2
    assert smooth_rows(every)[0] == smooth_rows(near)[0]  # the same first round
    assert smooth_rows(near)[1] < 0.8 * smooth_rows(every)[1]
    assert any(r["stage"] == "exact" for r in near.info["rounds"])
    for res in (every, near):
        status, m = evaluate_plan(short, res)
        assert status is Status.SOLVED and m["success"]


def test_the_last_adding_round_can_leave_the_slack_hull_rows_out(short):
    """last_hull_frac: of the velocity / acceleration hull rows left out, the last adding round adds only
    those beyond that fraction of their bound (on 4d8t it added 10.6 k hull rows, none within 5 % of its
    bound). With two rounds a stage that round is the first: with last_hull_frac=None every hull row is in
    the smooth stage's second solve, with 0.25 fewer; the plans are checked solutions all the same (the
    harness checks the dynamic limits on the trajectory, not on the rows)."""
    def smooth_rows(res):
        return [r["rows"] for r in res.info["rounds"] if r["stage"] == "smooth"]

    kw = dict(lazy_rounds=2, restarts=0, lazy_margin_m=0.01)
    every = STLPlanner(**kw, last_hull_frac=None).plan(short, seed=0)
    slack = STLPlanner(**kw, last_hull_frac=0.25).plan(short, seed=0)
    assert smooth_rows(every)[0] == smooth_rows(slack)[0]  # the same first round
    assert smooth_rows(slack)[1] < 0.6 * smooth_rows(every)[1]
    for res in (every, slack):
        status, m = evaluate_plan(short, res)
        assert status is Status.SOLVED and m["success"] and m["within_bounds"]


def test_a_warm_start_can_be_made_to_meet_every_row(short):
    """warm_meets_rows: a re-solve's start has each block's value lowered to what its positions give over every
    candidate row, so that every epigraph row (z <= leaf), the left-out ones included, holds there; values
    already met stay as they are; positions are not moved. With it the planner still plans a checked solution."""
    from towerbench.methods.stl_planner import Problem
    from towerbench.stl.encoding import MIN

    prob = Problem(short, STLPlanner(lazy_margin_m=0.01))
    zi = prob.n_x + prob.n_q
    high = prob.w0.copy()
    high[zi:] += 5.0  # values maximised without rows that the positions violate
    met = prob.meeting_every_row(high)
    assert np.array_equal(met[:zi], high[:zi]) and np.all(met[zi:] <= high[zi:])
    P, z = prob.positions(met), met[zi:]
    mins = [n for n, blk in enumerate(prob.enc.blocks) if blk.kind == MIN and blk.epigraph]
    assert mins
    for n in mins:
        for v in prob.enc.blocks[n].leaf_values(P, z):
            assert np.all(v >= z[n] - 1e-9), n
    raised = [n for n in mins if min(float(np.min(v)) for v in prob.enc.blocks[n].leaf_values(P, high[zi:]))
              < high[zi + n]]
    assert raised  # the raised start did violate rows, which the lowered one meets
    assert np.allclose(prob.meeting_every_row(prob.w0), prob.w0)  # the first start meets its rows already
    res = STLPlanner(restarts=0, warm_meets_rows=True).plan(short, seed=0)
    status, m = evaluate_plan(short, res)
    assert status is Status.SOLVED and m["success"]


def test_a_smooth_plan_at_the_ceiling_skips_the_exact_stage():
    """skip_at_ceiling: two drones that start 3.1 m apart under a 3 m separation keep at most 0.1 m of it
    (the mission's ceiling, set at t = 0). The smooth stage's plan meets every row with exactly that exact
    robustness, so no exact stage could raise it and none runs; with the option off the exact stage runs and
    ends at the same robustness. On mini_flight itself (starts 9.9 m apart) the ceiling is out of reach and
    the exact stage runs; with an energy term it always does."""
    from conftest import TEST_CONF, scenario_cfg
    from towerbench.scenarios import build_scenario
    from towerbench.stl.bounds import robustness_range

    cfg = scenario_cfg("mini_flight", TEST_CONF)
    cfg.pop("_target_")
    free = build_scenario(**cfg)
    cfg["homes"][1].update(start=[4.6, 1.5, 1.0], box={"lo": [3.6, 0.5, 0.0], "hi": [5.6, 2.5, 2.0]})
    capped = build_scenario(**cfg)
    ceiling = robustness_range(capped.mission, capped.starts)[1]
    assert ceiling == pytest.approx(0.1)

    def stages(res):
        return [r["stage"] for r in res.info["rounds"]]

    skipped = STLPlanner(restarts=0).plan(capped, seed=0)
    assert stages(skipped) == ["smooth"] * len(stages(skipped)) and "ceiling" in skipped.info["exact_stage"]
    status, m = evaluate_plan(capped, skipped)
    assert status is Status.SOLVED and m["success"] and m["robustness"] == pytest.approx(ceiling, abs=1e-12)
    polished = STLPlanner(restarts=0, skip_at_ceiling=False).plan(capped, seed=0)
    assert "exact" in stages(polished) and "exact_stage" not in polished.info
    assert evaluate_plan(capped, polished)[1]["robustness"] == pytest.approx(ceiling, abs=1e-6)
    for res in (STLPlanner(restarts=0).plan(free, seed=0),
                STLPlanner(restarts=0, energy_weight=0.1).plan(capped, seed=0)):
        assert "exact" in stages(res) and "exact_stage" not in res.info
