"""The mission language: parse, print, parse again; errors with line:column and reason."""

import numpy as np
import pytest

from conftest import box, load_scenario, scenario_cfg
from test_stl import _random_formula
from towerbench.scenarios import ScenarioError, build_scenario
from towerbench.stl import Signal
from towerbench.stl.parse import MissionSyntaxError, Names, parse_mission

A, b = box([0, 0, 0], [2, 2, 2])
NAMES = Names({"r": (A, b, None), "tr1": (A, b, 1), "workspace": (*box([-9] * 3, [9] * 3), None),
               "tower": (*box([5, 5, 0], [6, 6, 9]), None)}, 2, ["tower"], Ts=0.05, T=60.0)


@pytest.mark.parametrize("text, message", [
    ("F[0,40](in(tr1)", "1:16: expected ')', got end of text"),
    ("F[0,4](in(tr9))", "1:11: unknown region 'tr9'"),
    ("F[5,0](in(tr1))", "1:1: interval [5, 0] is reversed"),
    ("F[-1,2](in(tr1))", "1:1: interval [-1, 2] starts before 0"),
    ("F[0,70](in(tr1))", "1:1: interval [0, 70] goes past the horizon T = 60 s"),
    ("F[0,0.33](in(tr1))", "1:1: interval [0, 0.33] is off the Ts = 0.05 s grid"),
    ("", "1:1: empty mission"),
    ("   ", "1:4: empty mission"),
    ("G[0,60](in(r))", "1:12: in(r) needs a drone: write in(r, d1)"),
    ("in(r, d3)", "1:7: unknown drone 'd3' (the scenario has d1..d2)"),
    ("dist(d1, d1) >= 3", "dist needs two different drones"),
    ("in(tr1) &", "1:10: expected a formula, got end of text"),
    ("in(tr1) in(tr1)", "1:9: unexpected 'in' after a complete formula"),
    ("F[0,4](in(tr1)) $", "1:17: unexpected character '$'"),
    ("foo(tr1)", "1:1: unknown name 'foo'"),
    ("G[0,1](in(tr1))\n  & F[0,2](in(tr1)", "2:19: expected ')', got end of text"),
])
def test_errors_name_position_and_reason(text, message):
    with pytest.raises(MissionSyntaxError) as e:
        parse_mission(text, NAMES)
    assert message in str(e.value)


def test_precedence_and_shorthands():
    f = parse_mission("in(tr1) | in(r, d2) & !out(tower, d1)", NAMES)
    assert str(f) == "(in(tr1, d1) | (in(r, d2) & !(out(tower, d1))))"
    s = parse_mission("safe(d2)", NAMES)
    assert str(s) == "(in(workspace, d2) & out(tower, d2))"
    u = parse_mission("in(r, d1) U[0,2] in(tr1) & in(r, d2)", NAMES)
    assert str(u).startswith("((in(r, d1) U[0,2] in(tr1, d1)) &")


def test_printer_output_parses_back_to_the_same_formula():
    from towerbench.stl.formula import Polytope

    rng = np.random.default_rng(11)
    for _ in range(100):
        f = _random_formula(rng, 3, 8)
        regions = {}
        for node in f.walk():  # give each distinct box its own name, as a scenario would
            if isinstance(node, Polytope):
                key = (node.A.tobytes(), node.b.tobytes())
                node.region = regions.setdefault(key, (f"r{len(regions)}", node.A, node.b))[0]
        names = Names({n: (A_, b_, None) for n, A_, b_ in regions.values()}, 1, [])
        g = parse_mission(str(f), names)
        assert str(g) == str(f)
        sig = Signal(rng.uniform(-1, 3, size=(1, int(f.horizon_s) + 2, 3)), 1.0)
        assert g.robustness(sig) == pytest.approx(f.robustness(sig), abs=1e-12)


def test_scenario_states_its_mission_and_exports_it(tower):
    assert tower.mission_text["reach_tr1"] == "F[0,19](G[0,1](in(tr1)))"
    data = tower.to_json()
    assert data["mission_parts"] == tower.mission_text
    assert parse_mission(data["mission"], tower.names()).__str__() == data["mission"]


@pytest.mark.parametrize("part, text, message", [
    ("reach_tr1", "F[0,19](G[0,1](in(tr9)))", "scenario.mission.reach_tr1: 1:19: unknown region 'tr9'"),
    ("reach_tr1", "F[0,19](G[0,1](in(tr1))", "scenario.mission.reach_tr1: 1:24: expected ')', got end of text"),
    ("home_d1", "F[60,40](in(home1))", "scenario.mission.home_d1: 1:1: interval [60, 40] is reversed"),
    ("home_d1", "", "scenario.mission.home_d1: 1:1: empty mission"),
])
def test_bad_mission_in_a_scenario(part, text, message):
    cfg = scenario_cfg("power_tower_2d4t")
    cfg.pop("_target_")
    cfg["mission"] = {part: text}
    with pytest.raises(ScenarioError) as e:
        build_scenario(**cfg)
    assert message in str(e.value)


def test_every_paper_scenario_mission_matches_the_stated_one():
    for name in ("power_tower_2d4t", "power_tower_2d4t_short", "power_tower_2d4t_ea", "power_tower_4d8t"):
        s = load_scenario(name)
        assert s.mission_text == s.stated_mission_text(), name
        assert "mission" not in scenario_cfg(name), name  # one source of truth: generated, not restated


def test_missions_name_the_scenario_params_instead_of_restating_them(tower):
    import dataclasses

    s = dataclasses.replace(tower, mission_text={
        "home": "F[2*T/3, T](in(home1))", "sep": "G[0,T](dist(d1, d2) >= delta_min)",
        "reach": "F[0, 20 - dwell_s](G[0, dwell_s](in(tr1)))", "neg": "F[T - (T - 1), 2](in(tr1))"})
    assert str(s.mission) == ("(F[40,60](in(home1, d1)) & G[0,60](dist(d1, d2) >= 3) & F[0,19](G[0,1](in(tr1, d1))) "
                              "& F[1,2](in(tr1, d1)))")
    with pytest.raises(ScenarioError, match=r"scenario.mission.sep: dist\(d1, d2\) >= 2 disagrees with "
                                            r"scenario.params.delta_min = 3; write '>= delta_min'"):
        dataclasses.replace(tower, mission_text={"sep": "G[0,60](dist(d1, d2) >= 2)"})
    with pytest.raises(ScenarioError, match="scenario.mission.x: 1:7: division by zero"):
        dataclasses.replace(tower, mission_text={"x": "F[0,1/0](in(tr1))"})
    with pytest.raises(ScenarioError, match="expected a number or T, Ts, delta_min, dwell_s, got 'v_max'"):
        dataclasses.replace(tower, mission_text={"x": "F[0,v_max](in(tr1))"})


def test_the_mission_ends_at_home_and_stays():
    """Issue 12: back inside the home region in the home window, a drone stays there until T."""
    from towerbench.stl import Signal

    s = load_scenario("power_tower_2d4t_short")
    home = s.home_of(1)
    Ts = s.params.Ts
    t = np.arange(s.params.n_steps) * Ts
    inside, outside = home.start, home.start + np.array([0.0, 0.0, 3.0])  # 2 m above the home box
    cases = {
        "back at 30 s, then stays": (np.where((t >= 30)[:, None], inside, outside), True),
        "touches home, then hovers above it": (np.where(((t >= 26) & (t < 30))[:, None], inside, outside), False),
        "back, leaves at 34 s, back at the very end": (np.where((((t >= 26) & (t < 34)) | (t >= 35.9))[:, None],
                                                                 inside, outside), False),
    }
    for what, (p, ok) in cases.items():
        sig = Signal(np.stack([p, np.repeat(s.home_of(2).start[None], t.size, axis=0)]), Ts)
        rho = s.mission.named_robustness(sig)["home_d1"]
        assert (rho > 0) is ok, (what, rho)
    assert s.mission_text["home_d1"] == "G[33,36](in(home1))"  # 24 + 3 (36 - 24) / 4
