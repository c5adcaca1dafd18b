"""STL semantics: hand-computed values, conventions, smooth bounds, CasADi agreement, stlpy."""

import math

import numpy as np
import pytest

from conftest import box
from towerbench.stl import CasadiSemantics, F, G, Not, Signal, U, inside, outside, separated
from towerbench.stl.formula import And, Or

A, b = box([0, 0, 0], [2, 2, 2])  # inside robustness: distance to the nearest face


def line(xs, Ts=1.0, drones=1):
    """Signal moving along x at y = z = 1 (the box's mid-plane)."""
    xs = np.asarray(xs, float)
    p = np.stack([xs, np.ones_like(xs), np.ones_like(xs)], axis=1)
    return Signal(np.stack([p + [0, 3 * d, 0] for d in range(drones)]), Ts)


def test_polytope_inside_is_signed_face_distance():
    s = line([1.0, 0.5, -1.0, 3.0])
    phi = inside("box", A, b, 0)
    # x = 1: 1 m to every face; x = 0.5: 0.5 to the face x = 0; x = -1: 1 m outside; x = 3: 1 m outside
    assert np.allclose(phi.robustness_signal(s), [1.0, 0.5, -1.0, -1.0])
    assert np.allclose(outside("box", A, b, 0).robustness_signal(s), [-1.0, -0.5, 1.0, 1.0])
    assert np.allclose(Not(phi).robustness_signal(s), [-1.0, -0.5, 1.0, 1.0])


def test_face_distance_uses_normalised_rows():
    # the half-space 2x <= 2 is x <= 1: at x = 0 the distance is 1 m, not 2
    phi = inside("h", [[2.0, 0, 0]], [2.0], 0)
    assert phi.robustness(line([0.0])) == pytest.approx(1.0)


def test_and_or():
    s = line([0.5])
    p, q = inside("box", A, b, 0), outside("box", A, b, 0)
    assert (p & q).robustness(s) == pytest.approx(-0.5)
    assert (p | q).robustness(s) == pytest.approx(0.5)
    assert And(p, p, q).robustness(s) == pytest.approx(-0.5)
    assert Or(q, q).robustness(s) == pytest.approx(-0.5)


def test_always_eventually_windows():
    xs = [1.0, 0.2, 1.0, -2.0, 0.8]  # inside robustness: 1, 0.2, 1, -2, 0.8
    s = line(xs)
    p = inside("box", A, b, 0)
    assert G(p, 0, 2).robustness(s) == pytest.approx(0.2)
    assert G(p, 2, 4).robustness(s) == pytest.approx(-2.0)
    assert F(p, 1, 1).robustness(s) == pytest.approx(0.2)
    assert F(p, 3, 4).robustness(s) == pytest.approx(0.8)
    assert np.allclose(G(p, 0, 1).robustness_signal(s), [0.2, 0.2, -2.0, -2.0, 0.8])


def test_until_by_hand():
    # phi = inside, psi = x >= 1.8 (half-space -x <= -1.8)
    xs = [1.0, 0.5, 1.9, 0.0, 1.0]
    s = line(xs)
    phi = inside("box", A, b, 0)  # 1, 0.5, 0.1, 0, 1
    psi = inside("right", [[-1.0, 0, 0]], [-1.8], 0)  # -0.8, -1.3, 0.1, -1.8, -0.8
    # k' = 0: min(-0.8, 1) ; k' = 1: min(-1.3, 1, .5) ; k' = 2: min(0.1, 1, .5, .1) = 0.1
    assert U(phi, psi, 0, 2).robustness(s) == pytest.approx(0.1)
    # with [1, 1] only k' = 1 counts: min(-1.3, 1, 0.5)
    assert U(phi, psi, 1, 1).robustness(s) == pytest.approx(-1.3)
    # phi must hold up to and including k': starting at k = 3 phi(3) = 0 caps the value
    assert U(phi, psi, 0, 1).robustness_signal(s)[2] == pytest.approx(0.1)


def test_separation():
    s = line([0.0, 1.0], drones=2)  # drones 3 m apart in y
    assert separated(0, 1, 2.0).robustness(s) == pytest.approx(1.0)
    assert G(separated(0, 1, 3.5), 0, 1).robustness(s) == pytest.approx(-0.5)


def test_end_of_signal_convention():
    s = line([1.0, 0.5, 0.2])
    p = inside("box", A, b, 0)
    # at t = 0 the horizon must fit: F[0,5] on a 2 s signal is an error, not a silent truncation
    with pytest.raises(ValueError, match="needs 5.0 s of signal"):
        F(p, 0, 5).robustness(s)
    # robustness signals truncate windows at the end: G over [k, k+5] sees what is left
    assert np.allclose(G(p, 0, 5).robustness_signal(s), [0.2, 0.2, 0.2])
    # a window that starts past the end is empty: F is -inf, G is +inf
    sig_f = F(p, 2, 3).robustness_signal(s)
    sig_g = G(p, 2, 3).robustness_signal(s)
    assert sig_f[0] == pytest.approx(0.2) and sig_f[1] == -np.inf and sig_f[2] == -np.inf
    assert sig_g[1] == np.inf
    assert U(p, p, 2, 3).robustness_signal(s)[1] == -np.inf


@pytest.mark.parametrize("a, bb, match", [(5, 0, "reversed"), (-1, 2, "before 0"), (0, math.inf, "finite")])
def test_bad_intervals(a, bb, match):
    with pytest.raises(ValueError, match=match):
        F(inside("box", A, b, 0), a, bb)


def test_interval_off_grid():
    s = line(np.ones(11), Ts=0.1)
    with pytest.raises(ValueError, match="not on the Ts = 0.1 s grid"):
        F(inside("box", A, b, 0), 0, 0.25).robustness(s)
    # float round-off on the grid is accepted
    assert F(inside("box", A, b, 0), 0, 0.3).robustness(s) == pytest.approx(1.0)


def test_named_robustness():
    s = line([1.0, 0.2])
    phi = (G(inside("box", A, b, 0), 0, 1).named("stay") & F(outside("box", A, b, 0), 0, 1).named("leave"))
    r = phi.named_robustness(s)
    assert r == pytest.approx({"mission": -0.2, "stay": 0.2, "leave": -0.2})


def _random_formula(rng, depth, horizon):
    boxes = [box([0, 0, 0], [2, 2, 2]), box([1, 1, 0], [3, 3, 2]), box([-1, 0, 0], [1, 2, 1])]
    if depth == 0 or rng.random() < 0.25:
        Ai, bi = boxes[rng.integers(len(boxes))]
        return inside("r", Ai, bi, 0) if rng.random() < 0.5 else outside("r", Ai, bi, 0)
    op = rng.integers(6)
    kids = [_random_formula(rng, depth - 1, horizon // 2) for _ in range(2)]
    a = int(rng.integers(0, max(1, horizon // 2)))
    bb = a + int(rng.integers(0, max(1, horizon // 2)))
    return [lambda: kids[0] & kids[1], lambda: kids[0] | kids[1], lambda: G(kids[0], a, bb),
            lambda: F(kids[0], a, bb), lambda: U(kids[0], kids[1], a, bb), lambda: Not(kids[0])][op]()


def _to_stlpy(phi, neg=False):
    """The same formula in stlpy's classes (an independent evaluator of min/max over shifted times).

    stlpy only takes positive normal form, so negations are pushed to the predicates here.
    """
    from stlpy.STL import LinearPredicate, STLTree

    from towerbench.stl.formula import Always, Eventually, Polytope, Until

    AND, OR = ("or", "and") if neg else ("and", "or")
    if isinstance(phi, Polytope):
        flip = neg != (not phi.inside)  # outside is the negation of inside
        if flip:  # max_i (a_i.x - b_i)
            preds = [LinearPredicate(phi.A[i], phi.b[i]) for i in range(len(phi.b))]
            return STLTree(preds, "or", [0] * len(preds))
        preds = [LinearPredicate(-phi.A[i], -phi.b[i]) for i in range(len(phi.b))]
        return STLTree(preds, "and", [0] * len(preds))
    if isinstance(phi, Not):
        return _to_stlpy(phi.phi, not neg)
    if isinstance(phi, (And, Or)):
        kind = AND if isinstance(phi, And) else OR
        return STLTree([_to_stlpy(p, neg) for p in phi.phis], kind, [0] * len(phi.phis))
    ka, kb = int(phi.a), int(phi.b)
    if isinstance(phi, (Always, Eventually)):
        kind = AND if type(phi) is Always else OR
        child = _to_stlpy(phi.phi, neg)
        return STLTree([child] * (kb - ka + 1), kind, list(range(ka, kb + 1)))
    if isinstance(phi, Until):
        # built by hand: stlpy 0.3.0's until() starts phi at t1 instead of 0 and stops before t'
        p, q = _to_stlpy(phi.phi, neg), _to_stlpy(phi.psi, neg)
        opts = [STLTree([p] * (kp + 1) + [q], AND, list(range(kp + 1)) + [kp]) for kp in range(ka, kb + 1)]
        return STLTree(opts, OR, [0] * len(opts))
    raise TypeError(phi)


def _random_cases(seed: int, count: int):
    """``count`` random formulas, each with a random one-drone signal 3 s longer than its horizon (Ts = 1 s)."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        phi = _random_formula(rng, 3, 8)
        yield phi, rng.uniform(-1.5, 3.5, size=(1, int(phi.horizon_s) + 3, 3))


def test_exact_matches_stlpy_on_random_formulas():
    pytest.importorskip("stlpy")
    checked = 0
    for phi, pos in _random_cases(7, 120):
        ours = phi.robustness(Signal(pos, 1.0))
        theirs = _to_stlpy(phi).robustness(pos[0].T, 0)
        assert ours == pytest.approx(float(np.asarray(theirs).ravel()[0]), abs=1e-9), str(phi)
        checked += 1
    assert checked == 120


def _all_formulas():
    p = inside("box", A, b, 0)
    q = outside("o", *box([1.5, 0, 0], [3, 2, 2]), 0)
    return [p, q, p & q, p | q, G(p & q, 0, 3), F(p | q, 1, 4), U(p, q, 0, 3), Not(G(p, 0, 2)),
            F(G(p, 0, 2), 0, 3) & G(q | separated(0, 1, 1.0), 0, 5)]


@pytest.mark.parametrize("i", range(9))
def test_lse_bounds_and_convergence(i):
    phi = _all_formulas()[i]
    rng = np.random.default_rng(i)
    s = Signal(rng.uniform(-1, 3, size=(2, 8, 3)), 1.0)
    exact = phi.robustness(s)
    errs = []
    for c in (1.0, 5.0, 50.0, 500.0):
        sm = phi.smooth(s, c)
        assert np.isfinite(sm)
        errs.append(abs(sm - exact))
    assert errs[-1] < 0.05
    assert errs[-1] <= errs[0] + 1e-12


def test_lse_bounds_single_block():
    # one n-ary block: max <= LSE-max <= max + log(m)/c and min - log(m)/c <= LSE-min <= min
    xs = np.array([0.1, 0.7, -0.3, 0.69])
    s = line(1 - xs)
    p = inside("h", [[1.0, 0, 0]], [1.0], 0)  # a half-space: one leaf per sample, robustness = xs
    vals = p.robustness_signal(s)
    assert np.allclose(vals, xs)
    m, c = len(vals), 5.0
    fmax, gmin = F(p, 0, 3).smooth(s, c), G(p, 0, 3).smooth(s, c)
    assert vals.max() < fmax <= vals.max() + math.log(m) / c
    assert vals.min() - math.log(m) / c <= gmin < vals.min()


def test_lse_is_stable_for_large_c_and_long_horizons():
    s = line(np.linspace(-50, 50, 2001), Ts=0.05)
    p = inside("box", A, b, 0)
    for c in (5.0, 1e3, 1e6):
        assert np.isfinite(G(p, 0, 100).smooth(s, c))
        assert np.isfinite(F(p, 0, 100).smooth(s, c))
    assert F(p, 0, 100).smooth(s, 1e6) == pytest.approx(F(p, 0, 100).robustness(s), abs=1e-4)


@pytest.mark.parametrize("i", range(9))
def test_casadi_matches_numpy_smooth(i):
    import casadi as ca

    phi = _all_formulas()[i]
    rng = np.random.default_rng(100 + i)
    pos = rng.uniform(-1, 3, size=(2, 8, 3))
    s = Signal(pos, 1.0)
    want = phi.smooth(s, 5.0)
    numeric = CasadiSemantics(pos, 1.0, 5.0).value(phi, 0)
    X = [ca.SX.sym(f"p{d}", 3, 8) for d in range(2)]
    sym = CasadiSemantics(X, 1.0, 5.0).value(phi, 0)
    f = ca.Function("f", X, [sym])
    got = float(f(pos[0].T, pos[1].T))
    assert float(numeric) == pytest.approx(want, abs=1e-9)
    assert got == pytest.approx(want, abs=1e-9)
