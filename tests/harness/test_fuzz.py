"""Property-based fuzzing (Hypothesis) of what a user types: mission text, scenario values, overrides.

Every generated input must end in a result or in the one-line error the CLI prints with exit 2
(a ValueError naming the key), never another exception, and within a bounded time per case.
The number of cases each test ran is printed at the end of the session (``-s`` or the summary
line ``fuzz: ...``), and stated in the README.
"""

import copy
import dataclasses
import math
import time
from datetime import timedelta

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from omegaconf import OmegaConf

from conftest import CONF, load_scenario, scenario_cfg
from towerbench.stl import Signal

CASES: dict[str, int] = {}
PER_CASE = timedelta(seconds=5)
FUZZ = settings(deadline=PER_CASE, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
                derandomize=True, max_examples=200)


@pytest.fixture(scope="module")
def short():
    return load_scenario("power_tower_2d4t_short")


@pytest.fixture(scope="session", autouse=True)
def _report():
    yield
    if CASES:
        print("\nfuzz: " + ", ".join(f"{k}: {n}" for k, n in CASES.items()))


def _count(name):
    CASES[name] = CASES.get(name, 0) + 1


def _one_line_naming(err: Exception, *keys: str) -> None:
    msg = str(err)
    assert isinstance(err, ValueError), f"{type(err).__name__}: {msg}"
    assert msg and "\n" not in msg.strip(), msg
    assert any(k in msg for k in keys), msg


# ------------------------------------------------------------------------------------------
# mission text
NUMBERS = st.one_of(st.integers(-5, 80).map(str), st.sampled_from(["0.05", "1e308", "-0", "nan", "inf", "36", "35.99",
                                                                   "1e-9", "99999999999999999999"]))
TOKENS = st.one_of(
    st.sampled_from(["G", "F", "U", "[", "]", "(", ")", ",", "&", "|", "!", " ", "in", "out", "safe", "dist",
                     "tr1", "tr2", "home1", "tower", "camera", "workspace", "d1", "d2", "d3", ">=", "<=", ">", "<",
                     "true", "false", "\n", "#", "é", "\x00"]),
    NUMBERS)
FORMULAS = st.recursive(
    st.sampled_from(["in(tr1)", "out(tower, d1)", "safe(d2)", "dist(d1, d2) >= 3", "in(home1)", "in(tr2)"]),
    lambda inner: st.one_of(
        st.tuples(st.sampled_from(["G", "F"]), NUMBERS, NUMBERS, inner).map(lambda t: f"{t[0]}[{t[1]},{t[2]}]({t[3]})"),
        st.tuples(inner, st.sampled_from(["&", "|", "U[0,5]", "U[3,1]"]), inner).map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
        inner.map(lambda f: f"!{f}")),
    max_leaves=12)
MISSIONS = st.one_of(FORMULAS, st.lists(TOKENS, max_size=40).map("".join), st.text(max_size=60),
                     st.integers(1, 400).map(lambda n: "(" * n + "in(tr1)" + ")" * n))


@FUZZ
@given(text=MISSIONS)
def test_mission_text_gives_a_formula_or_a_named_error(short, text):
    from towerbench.scenarios import ScenarioError

    _count("mission")
    t0 = time.perf_counter()
    try:
        scn = dataclasses.replace(short, mission_text={"fuzz": text})
    except ScenarioError as e:
        _one_line_naming(e, "scenario.mission.fuzz")
        return
    # a mission that parses is evaluated, exactly, on a signal
    p = np.random.default_rng(0).uniform(0, 15, (scn.n_drones, scn.params.n_steps, 3))
    rho = scn.mission.robustness(Signal(p, scn.params.Ts))
    assert isinstance(rho, float) and not math.isnan(rho)
    assert time.perf_counter() - t0 < PER_CASE.total_seconds()


# ------------------------------------------------------------------------------------------
# scenario values
ODD = st.one_of(st.none(), st.booleans(), st.integers(-10**20, 10**20), st.floats(allow_nan=True),
                st.sampled_from([0, -1, 1e308, -1e308, 1e-300, "abc", "3", "", [], [1.0], [1, 2, 3], {}, {"lo": 1}]),
                st.lists(st.floats(-50, 50), max_size=4))
SCENARIO_KEYS = ["params.Ts", "params.T", "params.v_max", "params.a_max", "params.delta_min", "params.c",
                 "params.dwell_s", "workspace.box.lo", "workspace.box.hi", "obstacles.0.prism.sides",
                 "obstacles.0.prism.apothem", "obstacles.0.prism.center", "obstacles.0.prism.z",
                 "obstacles.1.box.lo", "targets.0.drone", "targets.0.window_s", "targets.1.box", "homes.0.start",
                 "homes.0.window_s", "homes.1.drone", "homes.0.box.hi", "name", "mission", "targets", "homes",
                 "obstacles.0", "obstacles"]


def _set(d, key, value):
    *path, last = key.split(".")
    node = d
    for k in path:
        node = node[int(k)] if isinstance(node, list) else node[k]
    if isinstance(node, list):
        node[int(last)] = value
    else:
        node[last] = value


@FUZZ
@given(changes=st.lists(st.tuples(st.sampled_from(SCENARIO_KEYS), ODD), min_size=1, max_size=3))
def test_scenario_values_give_a_scenario_or_a_named_error(changes):
    from towerbench.scenarios import build_scenario

    _count("scenario")
    cfg = scenario_cfg("power_tower_2d4t_short")
    cfg.pop("_target_")
    for key, value in changes:
        try:
            _set(cfg, key, value)
        except (KeyError, IndexError, TypeError, ValueError):  # an earlier change removed the parent
            pass
    t0 = time.perf_counter()
    try:
        build_scenario(**cfg)
    except ValueError as e:
        _one_line_naming(e, "scenario", "region '", "home", "target", "drone")
    assert time.perf_counter() - t0 < PER_CASE.total_seconds()


# ------------------------------------------------------------------------------------------
# command-line overrides, through the validation the CLI runs before anything is written
OVERRIDE_KEYS = ["scenario.params.Ts", "scenario.params.T", "scenario.params.v_max", "scenario.params.delta_min",
                 "scenario.targets.0.drone", "scenario.homes.0.window_s", "scenario.obstacles.0.prism.sides",
                 "method.knot_dt", "method.eval_dt", "method.lazy", "method.max_iter", "method.c", "method.tol",
                 "method.linear_solver", "method.hull_splits", "method.energy_weight", "method.mu_strategy",
                 "flight.rate_hz", "flight.replanner.enabled", "flight.replanner.T_e", "flight.replanner.eta",
                 "flight.disturbances.pushes", "flight.disturbances.steady_wind", "harness.timeout_s",
                 "harness.isolate", "seed", "force", "runs_dir"]
VALUES = st.one_of(st.sampled_from(["true", "false", "'false'", "maybe", "null", "1e308", "-1e308", "nan", "inf",
                                    "-1", "0", "0.0", "1.5", "2", "[1,2]", "[30.0]", "[0,1,2]", "{a: 1}", "abc",
                                    "''", "99999999999999999999", "0.0001", "mumps", "bogus", "monotone"]),
                   st.integers(-1000, 10**6).map(str), st.floats(-1e6, 1e6, allow_nan=False).map(lambda x: f"{x:.6g}"))


GROUPS = ("scenario", "method", "flight")


@pytest.fixture(scope="module")
def compose():
    """Hydra's compose, as the CLI calls it, with the part that does not depend on the fuzzed values done once.

    A compose (about 0.3 s) parses the overrides, builds the defaults list from the group choices (scenario=,
    method=, flight=), reads and merges every file of it, and then applies the value overrides (``key=value``,
    none of which names a config group) to the merged config, in ``ConfigLoaderImpl._apply_overrides_to_config``.
    Only that last step and the parsing depend on the fuzzed values. So each combination of group choices is
    composed once by Hydra (nine in all), and each case parses its value overrides with Hydra's parser and
    applies them, with Hydra's own function, to a copy of that config. Every tenth case is also composed in
    full by Hydra's ``compose`` (with each config file read once for the module, and each compose given its
    own copy of it), and the two must give the same config or the same error."""
    from hydra import compose as hydra_compose
    from hydra import initialize_config_dir
    from hydra._internal.config_loader_impl import ConfigLoaderImpl
    from hydra._internal.config_repository import ConfigRepository
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.types import RunMode

    read = ConfigRepository.load_config
    seen, bases = {}, {}

    def once(repo, config_path):
        key = (tuple((type(src).__name__, src.path) for src in repo.sources), config_path)  # a new repo per compose
        if key not in seen:
            seen[key] = read(repo, config_path)
        return copy.deepcopy(seen[key])  # a compose changes what it loaded: each gets its own

    def quick(config_name, overrides):
        groups = tuple(o for o in overrides if o.split("=", 1)[0] in GROUPS)
        parsed = OverridesParser.create().parse_overrides([o for o in overrides if o not in groups])
        ConfigLoaderImpl.validate_sweep_overrides_legal(overrides=parsed, run_mode=RunMode.RUN, from_shell=False)
        if groups not in bases:
            bases[groups] = hydra_compose(config_name=config_name, overrides=list(groups))
        cfg = copy.deepcopy(bases[groups])
        ConfigLoaderImpl._apply_overrides_to_config(parsed, cfg)
        return cfg

    def outcome(fn, *args):
        try:
            return OmegaConf.to_container(fn(*args), resolve=False)
        except Exception as e:  # noqa: BLE001 - compared, then raised again by the caller's compose
            return type(e), str(e)

    calls = []

    def checked(config_name, overrides):
        calls.append(1)
        if len(calls) % 10 == 1:
            assert outcome(quick, config_name, overrides) == outcome(hydra_compose, config_name, overrides), overrides
            _count("overrides also composed in full by Hydra")
        return quick(config_name, overrides)

    with pytest.MonkeyPatch.context() as mp, initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        mp.setattr(ConfigRepository, "load_config", once)
        yield checked


@FUZZ
@given(flight=st.sampled_from(["none", "nominal", "paper_disturbances"]),
       method=st.sampled_from(["stl", "stl_energy", "rrtstar"]),
       overrides=st.lists(st.tuples(st.sampled_from(OVERRIDE_KEYS), VALUES), min_size=1, max_size=3))
def test_overrides_validate_or_give_a_named_error(compose, flight, method, overrides):
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    from towerbench.harness.config import validate

    _count("overrides")
    args = ["scenario=power_tower_2d4t_short", f"method={method}", f"flight={flight}",
            *(f"{k}={v}" for k, v in dict(overrides).items())]
    try:
        cfg = compose("config", args)
    except (HydraException, OmegaConfBaseException):
        _count("overrides refused by Hydra")
        return  # Hydra's own one-line error about the override itself (exit 1 in the CLI)
    t0 = time.perf_counter()
    try:
        validate(cfg)
        _count("overrides valid")
    except ValueError as e:
        _count("overrides rejected by towerbench")
        _one_line_naming(e, *{k.split(".")[-1] for k, _ in overrides}, "scenario", "region '", "method.", "flight.",
                         "seed", "harness", "force", "runs_dir")
    assert time.perf_counter() - t0 < PER_CASE.total_seconds()
