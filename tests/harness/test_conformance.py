"""python -m towerbench.check_method: every built-in method and the example planner keep the contract; methods
that break it are told which check failed."""

import os
import sys

import pytest

from conftest import ROOT, TEST_CONF
from forked import run_py

EXAMPLE = ROOT / "examples" / "waypoints"
# the built-in methods and the broken ones are checked on the tests' small scene (2 drones, one target each, T = 12 s):
# the contract is the same on every scene, the plans are cheaper; the example planner keeps check_method's default
MINI = [f"hydra.searchpath=[file://{TEST_CONF}]", "scenario=mini_flight"]


def _check(*args, pythonpath=()):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(map(str, pythonpath)))
    return run_py([sys.executable, "-m", "towerbench.check_method", *args], cwd=ROOT, capture_output=True,
                  text=True, timeout=1200, env=env)


def _lines(proc):
    return {line[6:].split(":")[0]: line[:4].strip() for line in proc.stdout.splitlines()
            if line[:4].strip() in ("ok", "FAIL", "skip")}


CHECKS = ("the config builds and validate accepts it", "validate refuses an unknown option, naming it",
          "validate refuses a number option given as text, naming it", "plan returns a PlanResult on the Ts grid",
          "the same seed gives the same trajectory", "a method that raises is an error row",
          "a method that hangs is a timeout row within harness.timeout_s=5", "a NaN in its output is an invalid_output row")


@pytest.mark.slow
# rrtstar and stl_milp on smaller budgets than their defaults: the contract is the same, the plans cheaper
@pytest.mark.parametrize("args", [["method=stl"], ["method=stl_energy"], ["method=rrtstar", "method.motion_checks_per_leg=300"],
                                  ["method=stl_milp", "method.time_limit_s=15"]], ids=lambda a: a[0])
def test_every_built_in_method_keeps_the_contract(args):
    proc = _check(*MINI, *args)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    seen = _lines(proc)
    assert set(seen) == set(CHECKS), seen
    skipped = {k for k, v in seen.items() if v == "skip"}
    assert skipped == ({"the same seed gives the same trajectory"} if args[0] == "method=stl_milp" else set())
    assert proc.stdout.strip().endswith("the method keeps the contract")


@pytest.mark.slow
def test_the_example_planner_outside_the_package_keeps_the_contract():
    proc = _check(f"hydra.searchpath=[file://{EXAMPLE / 'conf'}]", "method=waypoints", pythonpath=[EXAMPLE])
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert set(_lines(proc).values()) == {"ok"} and len(_lines(proc)) == len(CHECKS)


@pytest.mark.parametrize("method, failing", [("off_grid", "plan returns a PlanResult on the Ts grid"),
                                             ("unseeded", "the same seed gives the same trajectory"),
                                             ("untyped", "validate refuses a number option given as text, naming it")])
def test_a_method_that_breaks_the_contract_is_told_which_check_failed(method, failing):
    proc = _check(*MINI, f"method={method}", pythonpath=[ROOT / "tests"])
    assert proc.returncode == 1, proc.stdout + proc.stderr
    seen = _lines(proc)
    assert [k for k, v in seen.items() if v == "FAIL"] == [failing], proc.stdout + proc.stderr
    assert proc.stdout.strip().endswith("1 checks failed")
    if method == "off_grid":
        assert "p has shape (2, 240, 3), not (2, 241, 3)" in proc.stdout
    if method == "untyped":  # and what to do about it
        assert "accepted height='many'; make the options fields of the method's dataclass with " \
               "towerbench.options.option" in proc.stdout


def test_a_config_that_does_not_build_is_the_first_and_only_check():
    proc = _check("method=stl", "method.knot_dt=0.7")
    assert proc.returncode == 1
    assert "FAIL  the config builds and validate accepts it: ConfigError" in proc.stdout or \
        "FAIL  the config builds and validate accepts it: ValueError" in proc.stdout
    assert "must divide the horizon" in proc.stdout


@pytest.mark.slow
def test_the_example_planner_runs_in_a_sweep_beside_stl_and_is_judged_the_same_way(tmp_path):
    """The README's "Benchmark your own planner" commands: a sweep of stl and the example, collected."""
    import pandas as pd

    runs = tmp_path / "runs"
    env = dict(os.environ, PYTHONPATH=str(EXAMPLE))
    sweep = run_py([sys.executable, "-m", "towerbench", "-m", f"hydra.searchpath=[file://{EXAMPLE / 'conf'}]",
                    "scenario=power_tower_2d4t,power_tower_2d4t_short", "method=stl,waypoints", "seed=0",
                    f"runs_dir={runs}"], cwd=tmp_path, capture_output=True, text=True, timeout=1200, env=env)
    assert sweep.returncode == 0, sweep.stderr
    assert "sweep finished: 4 runs:" in sweep.stdout
    collect = run_py([sys.executable, "-m", "towerbench.collect", str(runs), "--out", str(tmp_path / "t")],
                     cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert collect.returncode == 0, collect.stderr
    df = pd.read_csv(tmp_path / "t" / "runs.csv").set_index(["scenario", "method"])
    assert len(df) == 4
    mine = df.loc[("power_tower_2d4t", "waypoints")]
    # judged by the harness's own checks, like stl: the same columns, real numbers
    assert mine["status"] == "solved" and mine["robustness"] > 0 and mine["max_abs_vx_mps"] <= 3.0
    assert pd.notna(mine["min_clearance_m"]) and pd.notna(df.loc[("power_tower_2d4t", "stl"), "min_clearance_m"])
    assert mine["p_method_dwell_s"] == 1.5
