"""The solver cache: a problem with the same structure reuses its solver; a different one cannot."""

import casadi as ca
import numpy as np
import pytest

from conftest import load_scenario
from towerbench.optim import nlp as nlpmod
from towerbench.methods.stl_planner import STLPlanner
from towerbench.metrics.checks import evaluate_plan


def _toy(scale: float):
    b = nlpmod.NLPBuilder()
    x = b.add_vars("x", 2, -10, 10, [1.0, 1.0])
    b.add_constraints("disc", ca.sumsqr(x), -np.inf, 4.0)
    b.add_cost("lin", -scale * x[0] - x[1])
    return b


def test_key_follows_content_and_options():
    opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes"}
    k1 = nlpmod.problem_key(_toy(1.0).problem(), opts)
    assert k1 == nlpmod.problem_key(_toy(1.0).problem(), opts)
    assert k1 != nlpmod.problem_key(_toy(2.0).problem(), opts)  # a constant changed
    assert k1 != nlpmod.problem_key(_toy(1.0).problem(), dict(opts, **{"ipopt.tol": 1e-3}))


def test_disk_cache_round_trip_and_damaged_file(tmp_path, monkeypatch):
    monkeypatch.setenv("TOWERBENCH_NLP_CACHE", str(tmp_path))
    monkeypatch.setattr(nlpmod, "_MEMORY", type(nlpmod._MEMORY)())
    opts = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes"}
    b = _toy(1.0)
    s1, hit1 = b.solver(opts)
    files = list(tmp_path.glob("*.casadi"))
    assert not hit1 and len(files) == 1
    nlpmod._MEMORY.clear()
    s2, hit2 = b.solver(opts)  # from disk
    assert hit2
    bnd = b.bounds()
    x1 = np.asarray(s1(x0=bnd["x0"], lbx=bnd["lbx"], ubx=bnd["ubx"], lbg=bnd["lbg"], ubg=bnd["ubg"])["x"]).ravel()
    x2 = np.asarray(s2(x0=bnd["x0"], lbx=bnd["lbx"], ubx=bnd["ubx"], lbg=bnd["lbg"], ubg=bnd["ubg"])["x"]).ravel()
    assert np.allclose(x1, x2) and np.allclose(x1, np.array([1.0, 1.0]) * np.sqrt(2), atol=1e-5)
    files[0].write_bytes(b"not a casadi file")  # damaged: rebuilt, not trusted
    nlpmod._MEMORY.clear()
    s3, hit3 = b.solver(opts)
    assert not hit3
    assert files[0].stat().st_size > 100


@pytest.mark.slow
def test_second_plan_of_the_same_problem_builds_no_derivatives(tmp_path, monkeypatch):
    monkeypatch.setenv("TOWERBENCH_NLP_CACHE", "off")
    monkeypatch.setattr(nlpmod, "_MEMORY", type(nlpmod._MEMORY)())
    scn = load_scenario("power_tower_2d4t_short")
    first = STLPlanner().plan(scn, seed=0)
    second = STLPlanner().plan(scn, seed=0)  # another seed starts elsewhere: other working sets
    assert first.info["cached_solvers"] == 0
    assert second.info["cached_solvers"] == len(second.info["rounds"])
    assert np.array_equal(first.trajectory.p, second.trajectory.p)
    _, m = evaluate_plan(scn, second)
    assert m["success"]
    # a different problem (another separation) gets solvers of its own
    other = STLPlanner(reg_weight=2e-4).plan(scn, seed=0)
    assert other.info["cached_solvers"] == 0
