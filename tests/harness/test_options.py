"""Options state their type and range once, where they are declared; one checker names the key and the value."""

import dataclasses
import math
import re
from pathlib import Path

import pytest

from towerbench.harness.config import ConfigError, Harness, Top
from towerbench.methods.rrtstar import KinodynamicRRTStar
from towerbench.methods.stl_milp import STLMILPPlanner
from towerbench.methods.stl_planner import STLPlanner
from towerbench.options import check_fields, range_of
from towerbench.scenarios import ScenarioError
from towerbench.scenarios.scenario import Params
from towerbench.sim.flight import FlightConfig
from towerbench.sim.replanner import ReplannerConfig, ReplannerError

ROOT = Path(__file__).resolve().parents[2]
CLASSES = [(STLPlanner, "method", ValueError), (STLMILPPlanner, "method", ValueError),
           (KinodynamicRRTStar, "method", ValueError), (Harness, "harness", ConfigError), (Top, "", ConfigError),
           (ReplannerConfig, "flight.replanner", ReplannerError), (Params, "scenario.params", ScenarioError),
           (FlightConfig, "flight", ValueError)]


def _outside(rng, is_int):
    """Values just outside the range, on each bounded side."""
    step = 1 if is_int else 1e-3
    out = []
    if rng.lo is not None:
        out.append(rng.lo if rng.lo_open else rng.lo - step)
        out[-1] = out[-1] if is_int else float(out[-1])
    if rng.hi is not None:
        out.append(rng.hi if rng.hi_open else rng.hi + step)
        out[-1] = out[-1] if is_int else float(out[-1])
    return out


CASES = [(cls, prefix, err, f.name, v)
         for cls, prefix, err in CLASSES for f in dataclasses.fields(cls) if f.init
         for v in _outside(range_of(f), f.type in ("int", int))]


def test_every_class_declares_ranges():
    for cls, _, _ in CLASSES:
        assert any(range_of(f).lo is not None or range_of(f).hi is not None for f in dataclasses.fields(cls)), cls


@pytest.mark.parametrize("cls,prefix,err,key,value", CASES, ids=[f"{c[0].__name__}.{c[3]}={c[4]}" for c in CASES])
def test_a_value_outside_its_declared_range_is_refused_by_config_and_by_the_api(cls, prefix, err, key, value):
    name = f"{prefix}.{key}" if prefix else key
    with pytest.raises(err) as e:
        check_fields(cls, {key: value}, prefix, err)
    assert str(e.value).startswith(f"{name} must be ") and f"(got {value!r})" in str(e.value)
    if cls is not Top and cls is not FlightConfig:  # FlightConfig and Top are checked from config only
        with pytest.raises(err, match=re.escape(f"{name} must be ")):
            cls(**{key: value})


@pytest.mark.parametrize("value", [math.nan, math.inf, "1", True])
def test_a_float_option_is_a_finite_number_never_a_string_or_a_bool(value):
    with pytest.raises(ValueError, match=re.escape(f"method.knot_dt must be a finite number > 0 (got {value!r})")):
        check_fields(STLPlanner, {"knot_dt": value}, "method")


def test_the_message_states_the_whole_range():
    with pytest.raises(ValueError) as e:
        STLMILPPlanner(heuristic_effort=1.5)
    assert str(e.value) == "method.heuristic_effort must be a finite number in [0, 1] (got 1.5)"
    with pytest.raises(ValueError) as e:
        STLPlanner(mu_strategy="fast")
    assert str(e.value) == "method.mu_strategy must be 'adaptive' or 'monotone' (got 'fast')"
    with pytest.raises(ValueError) as e:
        STLPlanner(mumps_pivot_order=9)
    assert str(e.value) == "method.mumps_pivot_order must be an integer in [0, 7] (got 9)"


def test_mu_max_reaches_ipopt_and_null_leaves_ipopts_own():
    assert STLPlanner()._ipopt_options()["ipopt.mu_max"] == 1e-3
    assert "ipopt.mu_max" not in STLPlanner(mu_max=None)._ipopt_options()
    with pytest.raises(ValueError) as e:
        STLPlanner(mu_max=0)
    assert str(e.value) == "method.mu_max must be a finite number > 0 or null (got 0)"


def test_no_module_checks_a_range_by_hand():
    """The checker writes "must be a finite number ..." and "must be an integer >= ..."; nobody else does."""
    pattern = re.compile(r"must be (a finite number [<>]|an integer >=|a number in)")
    offenders = [f"{p.relative_to(ROOT)}:{i}" for p in (ROOT / "towerbench").rglob("*.py") if p.name != "options.py"
                 for i, line in enumerate(p.read_text().splitlines(), 1) if pattern.search(line)]
    assert offenders == []
