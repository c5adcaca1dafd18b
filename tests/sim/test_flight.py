"""Closed-loop flight (towerbench/sim): vehicle, disturbances, reference, tracking, replanner, harness."""

import functools
import json
import math
import os
import sys

import numpy as np
import pytest

from conftest import ROOT, TEST_CONF, find_run, load_scenario, scenario_cfg
from forked import run_py
from towerbench.dynamics import sample_piecewise
from towerbench.contract import Trajectory
from towerbench.metrics.energy import QuadrotorEnergyModel
from towerbench.sim import F450, Disturbances, FlightConfig, fly, flight_metrics
from towerbench.sim.disturbance import DisturbanceError
from towerbench.sim.flight import FlightError
from towerbench.sim.reference import Reference, Segment
from towerbench.sim.replanner import Replanner, ReplannerConfig
from towerbench.sim.vehicle import hover_rotor_speed


@pytest.fixture(scope="module")
def mini():
    return load_scenario("mini_flight", TEST_CONF)


@functools.lru_cache(maxsize=None)
def mini_until(T: float):
    """mini_flight with its horizon cut to ``T`` s (its windows within it): a test whose events are over by then
    flies T/12 of the whole flight (a flight costs about half a second of CPU per simulated second)."""
    from towerbench.scenarios import build_scenario

    cfg = scenario_cfg("mini_flight", TEST_CONF)
    cfg.pop("_target_")
    cfg["params"]["T"] = T
    for tgt in cfg["targets"]:
        tgt["window_s"] = [0.0, min(tgt["window_s"][1], T)]
    for home in cfg["homes"]:
        home["window_s"] = [T - 1.0, T]
    return build_scenario(**cfg)


def leg_plan(scn, stops_t=(0.0, 4.0, 6.0, 10.0, 12.0)) -> Trajectory:
    """Home -> target centre (hold) -> home for each drone, rest to rest, on the Ts grid."""
    t = np.linspace(0.0, scn.params.T, scn.params.n_steps)
    p, v, a = [], [], []
    for d in range(scn.n_drones):
        home = scn.starts[d]
        tgt = scn.route(d + 1)[0].region.center
        pts = np.array([home, tgt, tgt, home, home]).T  # (3, K)
        zero = np.zeros_like(pts)
        s = sample_piecewise(np.array(stops_t), pts, zero, zero, t)
        p.append(s["p"].T), v.append(s["v"].T), a.append(s["a"].T)
    return Trajectory(t, np.stack(p), np.stack(v), np.stack(a))


# the pushed flight with Sec. IV-B's replanner (every checked segment flown, no hold while pushed): three tests
# look at it from different sides, so it is flown once per process and shared (xdist_group keeps them together)
PUSHED_ALWAYS = {"enabled": True,
                 "disturbances": {"pushes": [{"t": 2.0, "duration": 0.8, "force": [0, -10, 0], "drone": 1}]},
                 "replanner": {"enabled": True, "eta": 0.4, "accept": "always", "hold_force_N": None}}
_FLOWN: dict = {}


@pytest.fixture(scope="module")
def pushed():
    """mini_flight to 8 s, where the pushed flights are flown: their triggers are over by 4 s, their segments rejoin
    the plan by 6 s."""
    return mini_until(8.0)


def flown(scn, spec: dict):
    """``fly(scn, leg_plan(scn), spec)``, once per (horizon, spec) in this process; (plan, result)."""
    key = scn.params.T, json.dumps(spec, sort_keys=True)
    if key not in _FLOWN:
        plan = leg_plan(scn)
        _FLOWN[key] = plan, fly(scn, plan, FlightConfig.from_config(spec, scn, 0))
    return _FLOWN[key]


def test_f450_hover_power_agrees_with_the_energy_model():
    w = hover_rotor_speed(F450)
    assert 450 < w < 600 < F450["rotor_speed_max"]
    shaft = 4 * F450["k_m"] * w**3
    assert shaft == pytest.approx(QuadrotorEnergyModel().hover_power_W(), rel=0.15)


def test_gust_is_one_minus_cosine_and_push_is_a_window():
    d = Disturbances.from_config({"gusts": [{"t": 2.0, "duration": 2.0, "velocity": [4, 0, 0]}],
                                  "pushes": [{"t": 1.0, "duration": 0.5, "force": [0, 3, 0], "drone": 2}]},
                                 n_drones=2, T=10.0, seed=0)
    assert np.allclose(d.wind(1, 1.99), 0) and np.allclose(d.wind(1, 3.0), [4, 0, 0])
    assert np.allclose(d.wind(2, 2.5), [2, 0, 0]) and np.allclose(d.wind(1, 4.01), 0)
    assert np.allclose(d.force(2, 1.2), [0, 3, 0]) and np.allclose(d.force(1, 1.2), 0)
    assert np.allclose(d.force(2, 1.5), 0)


def test_random_disturbances_follow_the_seed():
    spec = {"random": {"gusts": 3, "pushes": 2}}
    a = Disturbances.from_config(spec, n_drones=2, T=60.0, seed=4).to_json()
    b = Disturbances.from_config(spec, n_drones=2, T=60.0, seed=4).to_json()
    c = Disturbances.from_config(spec, n_drones=2, T=60.0, seed=5).to_json()
    assert a == b and a != c
    assert len(a["gusts"]) == 3 and all(6.0 <= g["t"] <= 54.0 for g in a["gusts"])


@pytest.mark.parametrize("spec, key", [
    ({"pushes": [{"t": 1.0, "duration": 1.0, "force": [0, 1, 0], "drone": 3}]}, "pushes[0].drone"),
    ({"pushes": [{"t": 99.0, "duration": 1.0, "force": [0, 1, 0], "drone": 1}]}, "pushes[0].t"),
    ({"gusts": [{"t": 1.0, "duration": 0.0, "velocity": [1, 0, 0]}]}, "gusts[0].duration"),
    ({"gusts": [{"t": 1.0, "duration": 1.0, "velocity": [1, 0]}]}, "gusts[0].velocity"),
    ({"random": {"gusts": -1}}, "random.gusts"),
    ({"breeze": 1}, "disturbances.breeze"),
    ({"dropouts": [{"t": 1.0, "duration": 2.0, "drone": 0}]}, "dropouts[0].drone"),
    ({"dropouts": [{"t": 1.0, "duration": -2.0, "drone": 1}]}, "dropouts[0].duration"),
    ({"dropouts": [{"t": 1.0, "duration": 2.0, "drone": 1, "force": [1, 0, 0]}]}, "dropouts[0].force"),
    ({"random": {"dropouts": [1, 2], "dropout_duration_s": [5.0, 3.0]}}, "random.dropout_duration_s"),
])
def test_bad_disturbance_names_the_key(spec, key):
    with pytest.raises(DisturbanceError, match=key.replace("[", r"\[").replace("]", r"\]")):
        Disturbances.from_config(spec, n_drones=2, T=10.0, seed=0)


def test_random_dropouts_follow_the_seed_and_leave_the_pushes_alone():
    pushes = {"pushes": 2, "push_force_N": [12.0, 12.0]}
    a = Disturbances.from_config({"random": pushes}, n_drones=2, T=60.0, seed=3).to_json()
    b = Disturbances.from_config({"random": dict(pushes, dropouts=2, dropout_duration_s=[3.0, 6.0])},
                                 n_drones=2, T=60.0, seed=3).to_json()
    assert a["pushes"] == b["pushes"] and not a["dropouts"]  # a fixed count draws after the pushes
    assert len(b["dropouts"]) == 2
    assert all(6.0 <= d["t"] <= 54.0 and 3.0 <= d["duration"] <= 6.0 and d["drone"] in (1, 2)
               for d in b["dropouts"])
    c = Disturbances.from_config({"random": dict(pushes, dropouts=2)}, n_drones=2, T=60.0, seed=4).to_json()
    assert c["dropouts"] != b["dropouts"]


def test_a_dropout_holds_the_drone_where_its_link_went_and_the_replanner_waits():
    """In a dropout the drone hovers at the reference it had when the link went (no trigger reaches it);
    once the link is back it is far off its reference and the replanner is triggered."""
    mini = mini_until(4.0)  # the link is back at 3 s
    plan = leg_plan(mini)
    spec = {"enabled": True, "disturbances": {"dropouts": [{"t": 1.0, "duration": 2.0, "drone": 1}]},
            "replanner": {"enabled": True}}
    res = fly(mini, plan, FlightConfig.from_config(spec, mini, 0))
    t = res.flown.t
    held = (t >= 1.0) & (t < 3.0)
    p_at = Reference(plan).planned(0, [1.0])["p"][0]
    assert np.allclose(res.reference.p[0, held], p_at)  # the tracked reference is the position held
    settled = (t >= 2.5) & (t < 3.0)  # it brakes from its speed, then hovers there
    assert np.linalg.norm(res.flown.p[0, settled] - p_at, axis=1).max() < 0.1
    assert np.linalg.norm(plan.p[0, held][-1] - p_at) > 2.0  # while the plan moved on
    assert not [tr for tr in res.triggers if tr.drone == 1 and tr.t < 3.0]
    assert [tr for tr in res.triggers if tr.drone == 1 and 3.0 <= tr.t <= 3.5]
    d2 = (t >= 0.5) & (t < 3.0)
    assert np.allclose(res.reference.p[1, d2], plan.p[1, d2])  # the other drone's link was up


@pytest.mark.parametrize("spec, key", [
    ({"enabled": True, "rate_hz": 50}, "rate_hz"),
    ({"enabled": True, "rate_hz": 130}, "rate_hz"),
    ({"enabled": True, "replanner": {"enabled": True, "T_e": 0.07}}, "T_e"),
    ({"enabled": True, "replanner": {"enabled": True, "eta": -1}}, "eta"),
    ({"enabled": "yes"}, "enabled"),
    ({"enabled": True, "replanner": {"enabled": True, "start": "guess"}}, "start"),
    ({"enabled": True, "replanner": {"enabled": True, "budget_ms": 0}}, "budget_ms"),
])
def test_bad_flight_option_names_the_key(mini, spec, key):
    with pytest.raises(FlightError, match=key):
        FlightConfig.from_config(spec, mini, 0)


def test_reference_interpolates_the_plan_and_lays_segments_over_it(mini):
    plan = leg_plan(mini)
    ref = Reference(plan)
    s = ref.at(0, plan.t[::7])
    assert np.allclose(s["p"], plan.p[0, ::7]) and np.allclose(s["v"], plan.v[0, ::7], atol=1e-9)
    knots = np.zeros((3, 3, 2))
    knots[:, 0, 0] = knots[:, 0, 1] = [5.0, 5.0, 5.0]
    ref.add(0, Segment(np.array([2.0, 3.0]), knots))
    assert np.allclose(ref.at(0, [2.5])["p"], [[5, 5, 5]])
    assert np.allclose(ref.at(0, [3.5])["p"], ref.planned(0, [3.5])["p"])  # after the segment: the plan
    ref.add(0, Segment(np.array([2.0, 4.0]), knots))
    ref.add(0, Segment.back_to_plan(2.6))
    assert np.allclose(ref.at(0, [2.7])["p"], ref.planned(0, [2.7])["p"])


def test_nominal_flight_tracks_a_smooth_plan_closely(mini):
    plan = leg_plan(mini)
    res = fly(mini, plan, FlightConfig.from_config({"enabled": True}, mini, 0))
    m = flight_metrics(mini, plan, res)
    assert m["track_rms_m"] < 0.1 and m["track_max_m"] < 0.25
    assert m["n_triggers"] == 0 and math.isnan(m["replan_latency_max_ms"])
    assert m["flown_collision_free"] and m["flown_separated"]
    assert res.flown.p.shape == plan.p.shape
    # the flown path starts where the plan does and ends near its end
    assert np.linalg.norm(res.flown.p[:, -1] - plan.p[:, -1], axis=1).max() < 0.1
    assert 0 < m["flown_rotor_energy_J"] and m["flown_max_rotor_speed_frac"] < 1


def test_push_deviates_the_drone_and_flight_is_reproducible():
    mini = mini_until(4.0)  # the push is over at 2.8 s
    plan = leg_plan(mini)
    spec = {"enabled": True, "disturbances": {"pushes": [{"t": 2.0, "duration": 0.8, "force": [10, 0, 0],
                                                          "drone": 1}]}}
    a = fly(mini, plan, FlightConfig.from_config(spec, mini, 0))
    b = fly(mini, plan, FlightConfig.from_config(spec, mini, 0))
    assert np.array_equal(a.flown.p, b.flown.p)
    err = np.linalg.norm(a.flown.p - plan.p, axis=2)
    k = int(2.9 / mini.params.Ts)
    assert err[0, k] > 0.5 and err[1].max() < 0.25  # drone 1 pushed, drone 2 not


@pytest.mark.xdist_group("pushed_always")
def test_replanner_triggers_replans_within_bounds_and_rejoins(pushed):
    cfg = FlightConfig.from_config(PUSHED_ALWAYS, pushed, 0)
    assert (cfg.replanner.T_e, cfg.replanner.T_g, cfg.replanner.start) == (0.25, 2.0, "measured")  # the defaults
    plan, res = flown(pushed, PUSHED_ALWAYS)  # Sec. IV-B's replanner: every checked segment is flown
    trig = res.triggers
    assert trig and all(tr.drone == 1 and 2.0 <= tr.t <= 4.0 for tr in trig)
    assert all(tr.deviation_m > 0.4 for tr in trig)
    done = [tr for tr in trig if tr.replanned]
    assert done and all(tr.latency_ms < 1000 for tr in trig)
    segs = [s for s in res.reference_ref.segments[0] if s.knots is not None]
    prm = pushed.params
    for s in segs:
        dense = s.sample(np.linspace(s.t0, s.t1, 200))
        assert np.abs(dense["v"]).max() <= prm.v_max + 1e-6 and np.abs(dense["a"]).max() <= prm.a_max + 1e-6
        end = Reference(plan).planned(0, [s.t1])
        assert np.allclose(dense["p"][-1], end["p"][0], atol=1e-6)  # rejoins the plan's state
        assert np.allclose(dense["v"][-1], end["v"][0], atol=1e-6)
    assert done[-1].rejoined is True and done[-1].rejoin_error_m <= 0.4
    m = flight_metrics(pushed, plan, res)
    assert m["n_replanned"] == len(done) and m["replan_latency_max_ms"] == max(tr.latency_ms for tr in trig)


def test_unreachable_waypoint_sends_the_drone_back_to_the_plan(mini):
    plan = leg_plan(mini)
    ref = Reference(plan)
    rp = Replanner(mini, ref, ReplannerConfig(min_lead_s=0.5, lookahead=0, T_g=1.0, accept="always"))
    far = np.array([9.0, 1.0, 5.0])  # 8 m from the plan with one second to get back: beyond v_max
    tr = rp.replan(0, 3.0, far, np.zeros(3), np.zeros(3), 8.0)
    assert not tr.replanned and tr.action == "back_to_plan" and math.isnan(tr.rejoin_t)
    assert ref.active(0, 3.5) is None
    # predicted (accept=better): the controller's return from 8 m asks more thrust than the vehicle has, so the
    # drone stops and holds instead (tried again at the next check)
    held = Replanner(mini, Reference(plan), ReplannerConfig(min_lead_s=0.5, lookahead=0, T_g=1.0))
    assert held.replan(0, 3.0, far, np.zeros(3), np.zeros(3), 8.0).action == "hold"


def _app(*args, env=None):
    return run_py([sys.executable, "-m", "towerbench", "--config-dir", str(ROOT / "tests" / "conf"), *args],
                  capture_output=True, text=True, cwd=ROOT, timeout=600,
                  env=None if env is None else {**os.environ, **env})


def test_cli_flight_run_writes_flight_columns_and_files(tmp_path):
    r = _app("scenario=mini_flight", "method=stl", "flight=nominal", f"runs_dir={tmp_path}",
             env={"TOWERBENCH_HEARTBEAT_S": "0.25"})
    assert r.returncode in (0, 3), r.stderr
    # while it flies, the heartbeat says how far the flight is, not the planner's last line
    beats = [x.split("): ", 1)[-1] for x in r.stderr.splitlines() if "still running after" in x]
    flying = [b for b in beats if b.startswith("flight nominal: ")]
    assert flying and all(b.endswith("s flown, 0 trigger(s)") for b in flying), r.stderr
    assert beats.index(flying[0]) == len(beats) - len(flying)  # never a planner's line after the flight began
    run = next(tmp_path.rglob("flown.csv")).parent
    row = json.loads((run / "result.json").read_text())
    assert row["overrides"] == "flight=nominal" and run.name == f"seed0-{row['config_hash']}"
    assert row["flight"] == "nominal" and row["flight_status"] == "flown"
    assert 0 < row["track_rms_m"] < 0.2 and isinstance(row["flown_robustness"], float)
    assert (run / "flight.json").is_file()
    figs = run_py([sys.executable, "-m", "paper_figs.make_run_figs", str(run), str(tmp_path / "figs")],
                  capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert figs.returncode == 0, figs.stderr
    assert all((tmp_path / "figs" / f"{n}.png").stat().st_size > 10_000 for n in ("flight", "tracking"))
    from towerbench.harness.schema import spec_of

    assert sorted(c for c in row if spec_of(c) is None) == ["files", "row_sha256", "solver_info"]
    assert set(row["files"]) == {"config.yaml", "scenario.json", "trajectory.csv", "progress.csv", "flown.csv", "flight.json"}
    plain = _app("scenario=mini_flight", "method=stl", f"runs_dir={tmp_path}")
    assert plain.returncode in (0, 3)
    plain_row = json.loads((find_run(tmp_path, "mini_flight", "stl") / "result.json").read_text())
    assert plain_row["config_hash"] != row["config_hash"] and "flight" not in plain_row


def test_cli_bad_flight_option_exits_2_and_writes_nothing(tmp_path):
    r = _app("scenario=mini_flight", "method=stl", "flight=nominal", "+flight.replanner.T_e=0.07",
             f"runs_dir={tmp_path}")
    assert r.returncode == 2 and "flight.replanner.T_e" in r.stderr and "0.07" in r.stderr
    assert not any(tmp_path.rglob("*.json"))


def test_a_trigger_stops_trying_when_its_budget_is_spent(mini):
    plan = leg_plan(mini)
    ref = Reference(plan)
    rp = Replanner(mini, ref, ReplannerConfig(min_lead_s=0.5, lookahead=3, T_g=1.0, budget_ms=1.0))
    tr = rp.replan(0, 3.0, np.array([9.0, 1.0, 5.0]), np.zeros(3), np.zeros(3), 8.0)
    # at most one candidate within 1 ms (none when building the detour, which the budget counts, takes longer on
    # a loaded machine: seen once in make test); the 8 m return is beyond the vehicle
    assert tr.action == "hold" and tr.tried <= 1 and "budget" in tr.solver_status, tr
    free = Replanner(mini, Reference(leg_plan(mini)), ReplannerConfig(min_lead_s=0.5, lookahead=3, T_g=1.0,
                                                                      budget_ms=1e4))
    more = free.replan(0, 3.0, np.array([9.0, 1.0, 5.0]), np.zeros(3), np.zeros(3), 8.0)
    assert more.tried > 1 and "budget" not in more.solver_status, more  # without the limit it tries every candidate


def test_collect_summarizes_flown_runs_apart():
    import pandas as pd

    from towerbench.report.tables import summarize_flights

    rows = [{"scenario": "s", "method": "stl", "seed": k, "run_dir": f"runs/s/stl/seed{k}/flight=nominal",
             "flight": "nominal", "flight_status": "flown", "flown_success": k == 0, "track_rms_m": 0.1 * (k + 1),
             "track_max_m": 0.3, "robustness": 1.0, "flown_robustness": 0.5 - k, "n_triggers": k,
             "n_replanned": k, "replan_latency_max_ms": 20.0 * k if k else float("nan")} for k in range(2)]
    rows.append({"scenario": "s", "method": "stl", "seed": 0, "run_dir": "runs/s/stl/seed0", "robustness": 1.0})
    t = summarize_flights(pd.DataFrame(rows))
    assert len(t) == 1
    r = t.iloc[0]
    assert r["runs"] == 2 and r["flown_success_rate"] == 0.5 and r["track_rms_median_m"] == pytest.approx(0.15)
    assert r["robustness_flown_min"] == -0.5 and r["triggers"] == 1 and r["latency_max_ms"] == 20.0


@pytest.mark.xdist_group("pushed_always")
@pytest.mark.parametrize("start", ["measured", "position"])
def test_replanned_segment_starts_where_the_option_says(pushed, start):
    spec = {**PUSHED_ALWAYS, "replanner": {**PUSHED_ALWAYS["replanner"], "start": start}}
    plan, res = flown(pushed, PUSHED_ALWAYS if start == "measured" else spec)  # measured: the default
    first = next(tr for tr in res.triggers if tr.replanned)
    seg = next(s for s in res.reference_ref.segments[0] if s.knots is not None)
    i = int(round(first.t / pushed.params.Ts))
    assert seg.t0 == pytest.approx(first.t)
    assert np.allclose(seg.knots[:, 0, 0], res.flown.p[0, i])  # always the measured position
    v_ref = Reference(plan).planned(0, [first.t])["v"][0]
    v_meas = np.clip(res.flown.v[0, i], -0.999 * pushed.params.v_max, 0.999 * pushed.params.v_max)
    assert np.allclose(seg.knots[:, 1, 0], v_meas if start == "measured" else v_ref)
    assert not np.allclose(v_meas, v_ref, atol=0.1)  # the two options differ here


def test_hold_force_waits_for_the_push_to_end():
    mini = mini_until(6.0)  # the push is over at 2.8 s, the first trigger after it at 3 s
    plan = leg_plan(mini)
    spec = {"enabled": True,
            "disturbances": {"pushes": [{"t": 2.0, "duration": 0.8, "force": [0, -10, 0], "drone": 1}]},
            "replanner": {"enabled": True, "eta": 0.4, "hold_force_N": 3.0}}
    res = fly(mini, plan, FlightConfig.from_config(spec, mini, 0))
    assert res.n_held > 0 and res.triggers
    assert all(tr.t >= 2.8 for tr in res.triggers)  # none while the 10 N push acts
    calm = fly(mini, plan, FlightConfig.from_config({"enabled": True, "replanner": {"enabled": True,
                                                                                      "hold_force_N": 3.0}}, mini, 0))
    assert calm.n_held == 0 and not calm.triggers  # still air: the force estimate stays under 3 N


def test_the_reference_at_many_times_is_the_reference_at_each(mini):
    """Reference.at over a grid (vectorised) gives what it gives one time at a time, segments and returns included."""
    plan = leg_plan(mini)
    ref = Reference(plan)
    t0 = 3.0
    kn = np.stack([np.stack([np.linspace(plan.p[0, 60, j], plan.p[0, 80, j], 3), np.zeros(3), np.zeros(3)])
                   for j in range(3)])
    ref.add(0, Segment(np.array([t0, t0 + 0.5, t0 + 1.0]), kn))
    ref.add(0, Segment.back_to_plan(3.6))
    ref.add(0, Segment(np.array([5.0, 5.5, 6.0]), kn))
    grid = np.linspace(0.0, mini.params.T, mini.params.n_steps)
    many = ref.at(0, grid)
    one = [ref.at(0, [t]) for t in grid]
    for k in ("p", "v", "a", "j"):
        assert np.array_equal(many[k], np.concatenate([o[k] for o in one])), k
    seg_t = (grid >= 5.0) & (grid <= 6.0)
    assert not np.allclose(many["p"][seg_t], ref.planned(0, grid[seg_t])["p"])  # the segment is used there


@pytest.mark.xdist_group("pushed_always")
@pytest.mark.parametrize("accept", ["better", "always"])
def test_a_segment_is_flown_only_when_it_is_predicted_to_beat_the_controller(pushed, accept):
    _, res = flown(pushed, {**PUSHED_ALWAYS, "replanner": {**PUSHED_ALWAYS["replanner"], "accept": accept}})
    assert res.triggers
    margin = ReplannerConfig().accept_margin_m
    for tr in res.triggers:
        if accept == "always":
            assert math.isnan(tr.predicted_segment_m) and math.isnan(tr.predicted_return_m)
            continue
        if tr.replanned:  # flown because its mission robustness beat the controller's return by the margin
            assert tr.predicted_segment_m > tr.predicted_return_m + margin
        elif not math.isnan(tr.predicted_segment_m):  # checked, scored, and not better: the plan again
            assert tr.predicted_segment_m <= tr.predicted_return_m + margin
            # it says so, unless the trigger's wall-time budget ran out on the next waypoints first (a loaded
            # machine: the scored one still was not flown)
            assert "predicted as good" in tr.solver_status or "budget of" in tr.solver_status, tr.solver_status
    if accept == "better":
        assert any(not math.isnan(tr.predicted_return_m) for tr in res.triggers)  # the decision was scored


def test_the_controllers_return_is_predicted_from_its_gains(mini):
    """With no deviation the predicted return is the plan itself; a deviation decays as the PD loop's error."""
    plan = leg_plan(mini)
    rp = Replanner(mini, Reference(plan), ReplannerConfig(), gains=([6.5] * 3, [4.0] * 3))
    p3, v3 = Reference(plan).planned(0, [3.0])["p"][0], Reference(plan).planned(0, [3.0])["v"][0]
    flat = rp._judge(0, 3.0, p3, v3)
    seg = Segment(np.array([3.0, 4.0]), np.stack([np.stack([Reference(plan).planned(0, [3.0, 4.0])[c][:, j]
                                                             for c in ("p", "v", "a")]) for j in range(3)]))
    s, r = flat(seg)
    assert s == pytest.approx(r, abs=1e-6)  # the plan's own piece against the plan: a tie
    off = rp._judge(0, 3.0, p3 + np.array([0.0, -1.0, 0.0]), v3)
    s2, r2 = off(seg)
    assert r2 < r + 1e-9  # being 1 m off the plan can only cost robustness until the loop brings it back
    assert not flat.beyond and not off.beyond
    # 8 m off, the PD law asks for 6.5 x 8 = 52 m/s^2, past the F450's 24 m/s^2 of thrust: not trusted
    far = rp._judge(0, 3.0, p3 + np.array([0.0, -8.0, 0.0]), v3)
    assert far.beyond and far(seg)[1] == -math.inf and far(seg)[0] == pytest.approx(s, abs=1e-6)
    assert far.missed == {"reach_t1"} and off.missed == set()  # beyond: every target not reached yet
    # 3 m off it asks for about 20 m/s^2 with gravity: within the F450's thrust, not within 15 m/s^2
    three = p3 + np.array([0.0, -3.0, 0.0])
    assert not rp._judge(0, 3.0, three, v3).beyond
    weak = Replanner(mini, Reference(plan), ReplannerConfig(), gains=([6.5] * 3, [4.0] * 3), thrust_accel=15.0)
    assert weak._judge(0, 3.0, three, v3).beyond


def test_a_missed_target_gets_a_detour_that_visits_it():
    """The flown past never entered drone 1's target and the controller's return leaves it before the
    dwell is done: the judge names the target missed, and the flown segment is a detour that holds inside
    it for the dwell, checked, and predicted better than the return. Without ``recover``, no detour."""
    from towerbench.scenarios import build_scenario

    cfg = scenario_cfg("mini_flight", TEST_CONF)
    cfg.pop("_target_")
    cfg["params"]["T"] = 21.0  # time to come back home after the detour (2T/3 on the Ts grid)
    cfg["targets"][0]["window_s"] = [0.0, 10.0]
    scn = build_scenario(**cfg)
    plan = leg_plan(scn)  # drone 1 at its target's centre from 4 s to 6 s, home at 10 s
    gains = ([6.5] * 3, [4.0] * 3)
    t, p = 6.0, np.array([1.5, 4.0, 2.0])  # 3.5 m short of the centre, at rest, as the plan leaves
    grid = np.linspace(0.0, scn.params.T, scn.params.n_steps)
    ref = Reference(plan)
    past = np.stack([ref.planned(k, grid[grid <= t + 1e-9])["p"] for k in range(2)])
    past[0] = p  # drone 1 was held away from its target (a link dropout)
    # a budget no loaded machine runs out of: the default 500 ms of wall time ran out once in CI before the
    # detour was checked (the trigger then holds), and this test is about the detour, not the budget
    rp = Replanner(scn, ref, ReplannerConfig(budget_ms=1e4), gains=gains)
    assert rp._judge(0, t, p, np.zeros(3), past).missed == {"reach_t1"}
    on_plan = ref.planned(0, [t])
    assert rp._judge(0, t, on_plan["p"][0], on_plan["v"][0]).missed == set()  # on the plan: nothing missed
    tr = rp.replan(0, t, p, np.zeros(3), np.zeros(3), 3.5, past=past)
    assert tr.replanned and tr.detour == "reach_t1", tr
    assert tr.predicted_segment_m > 0 > tr.predicted_return_m
    seg = ref.active(0, t + 1e-6)
    inside = scn.route(1)[0].region.contains(seg.sample(np.arange(seg.t0, seg.t1, scn.params.Ts))["p"])
    assert inside.sum() * scn.params.Ts >= scn.params.dwell_s  # it holds inside the target for the dwell
    assert rp.check(0, seg) and seg.t1 <= 21.0
    off = Replanner(scn, Reference(plan), ReplannerConfig(recover=False, budget_ms=1e4), gains=gains)
    assert off.replan(0, t, p, np.zeros(3), np.zeros(3), 3.5, past=past).detour == ""


def crossing_plan(scn) -> Trajectory:
    """Drone 1 as leg_plan; drone 2 from (8.5, 2, 1.5) at rest until 2 s, to (4, 2, 1.5) by 6 s, back by 10 s:
    it comes to 2.5 m of where drone 1's reference is at 1 s."""
    base = leg_plan(scn)
    t = base.t
    pts = np.array([[8.5, 2.0, 1.5], [8.5, 2.0, 1.5], [4.0, 2.0, 1.5], [4.0, 2.0, 1.5], [8.5, 2.0, 1.5]]).T
    zero = np.zeros_like(pts)
    s = sample_piecewise(np.array([0.0, 2.0, 6.0, 7.0, 10.0]), pts, zero, zero, t)
    p, v, a = base.p.copy(), base.v.copy(), base.a.copy()
    p[1], v[1], a[1] = s["p"].T, s["v"].T, s["a"].T
    return Trajectory(t, p, v, a)


def test_a_linked_drone_gives_way_to_a_silent_one(mini):
    """Drone 1's link is down and it hovers where its reference was; drone 2's reference would come within
    delta_min + margin of that point in the next yield_horizon_s: a conflict, which the plan itself does not
    have and which is gone with no silent drone. Giving way stops drone 2 at rest clear of the point, checked."""
    plan = crossing_plan(mini)
    ref = Reference(plan)
    rp = Replanner(mini, ref, ReplannerConfig(), gains=([6.5] * 3, [4.0] * 3))
    hover = ref.planned(0, [1.0])["p"][0]
    t = 3.0
    assert not rp.conflict(1, t)  # nobody silent
    rp.silent = {0: hover}
    assert rp.conflict(1, t) and rp.conflict(1, t, planned=True)
    assert not rp.conflict(1, 0.5)  # drone 2 is still at rest, 4 s away from the point
    now = ref.at(1, [t])
    tr = rp.give_way(1, t, now["p"][0], now["v"][0], now["a"][0], 0.0)
    assert tr.action == "give_way" and not tr.replanned, tr
    seg = ref.active(1, t + 1e-6)
    assert rp.check(1, seg) and math.isclose(seg.t1, min(mini.params.T, t + rp.longest()))
    s = seg.sample(np.arange(seg.t0, seg.t1, mini.params.Ts))
    assert np.linalg.norm(s["p"] - hover, axis=1).min() >= mini.params.delta_min
    assert np.abs(s["v"][-1]).max() < 1e-9 and np.abs(s["v"][0] - now["v"][0]).max() < 1e-9  # from its state to rest
    assert not rp.conflict(1, t + 1.0)  # its reference now holds clear of the point


@pytest.mark.parametrize("give_way", [True, False])
def test_a_flight_keeps_its_separation_from_a_silent_drone_only_by_giving_way(give_way):
    mini = mini_until(8.0)  # the link is back at 7 s
    plan = crossing_plan(mini)
    spec = {"enabled": True, "disturbances": {"dropouts": [{"t": 1.0, "duration": 6.0, "drone": 1}]},
            "replanner": {"enabled": True, "yield_to_silent": give_way}}
    res = fly(mini, plan, FlightConfig.from_config(spec, mini, 0))
    sep = np.linalg.norm(res.flown.p[0] - res.flown.p[1], axis=1)
    ways = [tr for tr in res.triggers if tr.action == "give_way"]
    if give_way:
        assert sep.min() >= mini.params.delta_min and ways and all(tr.drone == 2 and tr.t < 7.0 for tr in ways)
        after = [tr for tr in res.triggers if tr.drone == 2 and tr.t >= 7.0]
        assert after and after[0].deviation_m > 0.5  # on again once the link is back: drone 2 is off its plan
    else:
        assert sep.min() < mini.params.delta_min and not ways


def test_a_return_beyond_the_vehicle_with_nothing_checked_stops_and_holds(mini):
    """Drone 1 is 5 m off its plan at rest: the PD return asks more thrust than the F450 has. With no budget for
    a candidate, it stops where it is (a checked segment to rest) instead of that chase; with a budget, a
    checked reconnection is flown; the paper's replanner (accept=always, no prediction) goes back to the plan."""
    plan = leg_plan(mini)
    t, p, rest = 5.0, np.array([1.5, 2.5, 2.0]), np.zeros(3)
    assert np.linalg.norm(p - Reference(plan).planned(0, [t])["p"][0]) > 4.9
    gains = ([6.5] * 3, [4.0] * 3)
    ref = Reference(plan)
    rp = Replanner(mini, ref, ReplannerConfig(budget_ms=1e-3), gains=gains)
    assert rp._judge(0, t, p, rest).beyond
    tr = rp.replan(0, t, p, rest, rest, 5.0)
    assert tr.action == "hold" and not tr.replanned and tr.tried == 0, tr
    seg = ref.active(0, t + 1e-6)
    s = seg.sample(np.arange(seg.t0, seg.t1, mini.params.Ts))
    assert rp.check(0, seg) and np.linalg.norm(s["p"] - p, axis=1).max() < 1e-6 and np.abs(s["v"]).max() < 1e-9
    assert Replanner(mini, Reference(plan), ReplannerConfig(budget_ms=1e4), gains=gains).replan(0, t, p, rest, rest,
                                                                                                5.0).replanned
    paper = Replanner(mini, Reference(plan), ReplannerConfig(budget_ms=1e-3, accept="always"), gains=gains)
    assert paper.replan(0, t, p, rest, rest, 5.0).action == "back_to_plan"


def test_a_segment_predicted_to_fail_is_not_flown_for_a_return_beyond_the_vehicle(mini):
    """Drone 1 never left home (its link was down): at 6.5 s it is there at rest, about 6 m from its plan, and
    no segment can reach t1 for its 1 s dwell before t1's window closes at 8 s. The return to the plan is beyond
    the vehicle, so it is not predicted (-inf); every checked candidate is predicted to fail the mission, and
    none is flown in its place: the controller pulls the drone back to the plan, as it would with no replanner."""
    plan = leg_plan(mini)
    ref = Reference(plan)
    t = 6.5
    past = plan.p[:, : int(round(t / mini.params.Ts)) + 1].copy()
    home, rest = mini.starts[0], np.zeros(3)
    past[0] = home
    dev = float(np.linalg.norm(home - ref.planned(0, [t])["p"][0]))
    assert dev > 5.0
    rp = Replanner(mini, ref, ReplannerConfig(budget_ms=1e4), gains=([6.5] * 3, [4.0] * 3))
    judge = rp._judge(0, t, home, rest, past)
    assert judge.beyond and judge.missed == {"reach_t1"}
    tr = rp.replan(0, t, home, rest, rest, dev, past=past)
    assert tr.action == "back_to_plan" and not tr.replanned, tr
    assert tr.tried >= 2 and tr.predicted_segment_m < 0 and tr.predicted_return_m == -math.inf, tr  # checked
    assert "predicted to fail the mission" in tr.solver_status, tr.solver_status
    assert ref.active(0, t + 1e-6) is None  # the plan again
    paper = Replanner(mini, Reference(plan), ReplannerConfig(budget_ms=1e4, accept="always"), gains=([6.5] * 3,
                                                                                                  [4.0] * 3))
    assert paper.replan(0, t, home, rest, rest, dev, past=past).replanned  # Sec. IV-B flies the first checked


def test_a_held_drone_is_tried_again_at_the_next_check():
    """Drone 1's link is down from 1 s to 4 s; back, it is over 5 m off a plan that reached its target. With no
    budget it holds, and every check tries it again (one trigger per check) until the plan comes back near."""
    spec = {"enabled": True, "disturbances": {"dropouts": [{"t": 1.0, "duration": 3.0, "drone": 1}]},
            "replanner": {"enabled": True, "budget_ms": 1e-3}}
    mini = mini_until(8.0)  # the link is back at 4 s; the checks looked at end at 4.75 s, with waypoints ahead
    res = fly(mini, leg_plan(mini), FlightConfig.from_config(spec, mini, 0))
    mine = [tr for tr in res.triggers if tr.drone == 1]
    assert [tr.t for tr in mine[:3]] == [4.0, 4.25, 4.5] and all(tr.action == "hold" for tr in mine[:3]), mine[:3]
    t = res.flown.t
    held = (t >= 4.0) & (t <= 4.75)
    at_4 = res.flown.p[0, np.argmin(np.abs(t - 4.0))]
    assert np.linalg.norm(res.flown.p[0, held] - at_4, axis=1).max() < 0.2  # it stayed, where the chase would go
