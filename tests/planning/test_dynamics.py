"""Jerk-optimal primitive: boundary conditions, optimality conditions, extrema, chaining."""

import numpy as np
import pytest

from towerbench.dynamics import EndState, Primitive, jerk_coefficients, sample_piecewise, segment_extrema

START = dict(p0=0.3, v0=-0.8, a0=1.1)
END = dict(pf=2.0, vf=0.5, af=-0.4)
T = 1.7


def _prim(end):
    return Primitive.between(START["p0"], START["v0"], START["a0"], T, END["pf"], END["vf"], END["af"], end)


@pytest.mark.parametrize("end", list(EndState))
def test_start_state_and_the_half_in_a0_term(end):
    pr = _prim(end)
    s = pr.sample(np.array([0.0]))
    assert s["p"][0] == pytest.approx(START["p0"])
    assert s["v"][0] == pytest.approx(START["v0"])
    assert s["a"][0] == pytest.approx(START["a0"])
    # p''(0) = a0 only with the a0 t^2 / 2 term (eq. 2 of the paper prints a0 t^2)
    h = 1e-4
    p = pr.sample(np.array([0.0, h, 2 * h]))["p"]
    second = (p[2] - 2 * p[1] + p[0]) / h**2
    assert second == pytest.approx(START["a0"], abs=1e-2)
    assert abs(second - 2 * START["a0"]) > 0.5


@pytest.mark.parametrize("end", list(EndState))
def test_fixed_end_components_are_met(end):
    s = _prim(end).sample(np.array([T]))
    for comp, key in (("p", "pf"), ("v", "vf"), ("a", "af")):
        if comp in end.value:
            assert s[comp][0] == pytest.approx(END[key], abs=1e-9), comp


@pytest.mark.parametrize("end", list(EndState))
def test_free_end_components_meet_the_optimality_conditions(end):
    """Pontryagin: free a(T) -> j(T) = 0; free v(T) -> snap(T) = 0; free p(T) -> alpha = 0."""
    pr = _prim(end)
    jT = pr.alpha / 2 * T**2 + pr.beta * T + pr.gamma
    snapT = pr.alpha * T + pr.beta
    if "a" not in end.value:
        assert jT == pytest.approx(0.0, abs=1e-9)
    if "v" not in end.value:
        assert snapT == pytest.approx(0.0, abs=1e-9)
    if "p" not in end.value:
        assert pr.alpha == pytest.approx(0.0, abs=1e-12)


def _jerk_cost_numeric(pr, bump=None, eps=0.0):
    t = np.linspace(0, T, 20001)
    j = pr.sample(t)["j"]
    if bump is not None:
        j = j + eps * bump(t)
    return np.trapezoid(j**2, t)


def test_cost_closed_form_and_local_optimality():
    pr = _prim(EndState.PVA)
    assert pr.cost() == pytest.approx(_jerk_cost_numeric(pr), rel=1e-6)
    # s(t) = t^3 (T - t)^3 has p, v, a = 0 at both ends: adding it keeps every boundary condition,
    # and the optimum's cost must not drop in either direction
    s = lambda t: t**3 * (T - t) ** 3  # noqa: E731

    def sj(t):  # s''' for s = T^3 t^3 - 3 T^2 t^4 + 3 T t^5 - t^6
        return 6 * T**3 - 72 * T**2 * t + 180 * T * t**2 - 120 * t**3

    base = _jerk_cost_numeric(pr)
    for eps in (1e-2, -1e-2, 1.0, -1.0):
        assert _jerk_cost_numeric(pr, sj, eps) > base
    assert s(0.0) == 0 and s(T) == 0


def test_rest_to_rest_known_extrema():
    # rest to rest over distance 1 in 1 s: max |v| = 15/8, max |a| = 10 / sqrt(3)
    pr = Primitive.between(0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0)
    ex = segment_extrema(pr)
    assert float(ex["v"]) == pytest.approx(15 / 8)
    assert float(ex["a"]) == pytest.approx(10 / np.sqrt(3))


def test_extrema_match_dense_sampling():
    rng = np.random.default_rng(3)
    p0, v0, a0, pf, vf, af = rng.normal(size=(6, 50))
    pr = Primitive.between(p0, v0, a0, 1.3, pf, vf, af)
    ex = segment_extrema(pr)
    dense = pr.sample(np.linspace(0, 1.3, 4001)[:, None])
    assert np.allclose(ex["v"], np.abs(dense["v"]).max(axis=0), rtol=1e-5)
    assert np.allclose(ex["a"], np.abs(dense["a"]).max(axis=0), rtol=1e-5)


def test_chain_is_continuous_in_p_v_a():
    rng = np.random.default_rng(5)
    knot_t = np.arange(0.0, 6.0)
    p, v, a = rng.normal(size=(3, 3, 6))
    eps = 1e-7
    t = np.concatenate([knot_t[1:-1] - eps, knot_t[1:-1] + eps])
    s = sample_piecewise(knot_t, p, v, a, t)
    n = len(knot_t) - 2
    for comp in ("p", "v", "a"):
        assert np.allclose(s[comp][:, :n], s[comp][:, n:], atol=1e-4)
    at = sample_piecewise(knot_t, p, v, a, knot_t)
    assert np.allclose(at["p"], p) and np.allclose(at["v"], v) and np.allclose(at["a"], a)


def test_bad_duration_and_missing_end_state():
    with pytest.raises(ValueError, match="duration T must be > 0"):
        jerk_coefficients(0, 0, 0, 0.0, 1, 0, 0)
    with pytest.raises(ValueError, match="needs the end 'v'"):
        jerk_coefficients(0, 0, 0, 1.0, pf=1.0, end="pv")
