"""The optimizer's encoding of a mission: one traversal whose numeric values and affine rows agree with the semantics."""

import casadi as ca
import numpy as np
import pytest

from test_stl import _all_formulas, _random_cases
from towerbench.stl import Signal
from towerbench.stl.encoding import Affine, EncodingError, MissionEncoding, nnf


def test_exact_values_are_the_exact_robustness_on_random_formulas():
    checked = 0
    for phi, pos in _random_cases(11, 150):
        try:
            enc = MissionEncoding(phi, 1.0, pos.shape[1], 5.0)
        except EncodingError:  # a negated until, or a mission decided without the trajectory
            continue
        got = enc.values(pos, exact=True)[enc.root]
        assert got == pytest.approx(phi.robustness(Signal(pos, 1.0)), abs=1e-9), str(phi)
        checked += 1
    assert checked >= 100


def test_negation_normal_form_keeps_the_robustness():
    checked = 0
    for phi, pos in _random_cases(5, 100):
        try:
            psi = nnf(phi)
        except EncodingError:
            continue
        s = Signal(pos, 1.0)
        assert psi.robustness(s) == pytest.approx(phi.robustness(s), abs=1e-12), str(phi)
        assert "!" not in str(psi).replace("!(dist", "")  # negations only on separations
        checked += 1
    assert checked >= 70


@pytest.mark.parametrize("i", range(9))
def test_lse_encoding_values_are_def2(i):
    """With LSE for mins too, every block's value is Def. 2's smooth robustness (trees split at fan_in)."""
    phi = _all_formulas()[i]
    rng = np.random.default_rng(200 + i)
    pos = rng.uniform(-1, 3, size=(2, 8, 3))
    enc = MissionEncoding(phi, 1.0, 8, 5.0, epigraph=False, fan_in=3)
    assert enc.values(pos)[enc.root] == pytest.approx(phi.smooth(Signal(pos, 1.0), 5.0), abs=1e-9)


@pytest.mark.parametrize("i", range(9))
def test_affine_rows_are_tight_at_the_block_values(i):
    """Every row holds at z = the blocks' values, an LSE row with equality, and fails when z rises."""
    phi = _all_formulas()[i]
    rng = np.random.default_rng(300 + i)
    D, M = 2, 8
    pos = rng.uniform(-1, 3, size=(D, M, 3))
    enc = MissionEncoding(phi, 1.0, M, 5.0, fan_in=4)
    z = enc.values(pos)
    asm = Affine(D, M, len(enc.blocks))
    for n in range(len(enc.blocks)):
        enc.emit(n, asm)
    p, Z = ca.MX.sym("p", asm.n_p), ca.MX.sym("z", len(enc.blocks))
    g, lb, ub = asm.build(p, Z)
    fn = ca.Function("g", [p, Z], [g])
    q = pos.transpose(0, 2, 1).reshape(-1)  # (drone, axis, sample)
    val = np.asarray(fn(q, z)).ravel()
    assert val.size == len(asm.keys) == lb.size
    assert np.all(val >= lb - 1e-9) and np.all(val <= ub + 1e-9)
    # each block has a row that is active at its own value ...
    for n in range(len(enc.blocks)):
        rows = [r for r, k in enumerate(asm.keys) if k[0] == n]
        slack = np.minimum(val[rows] - lb[rows], ub[rows] - val[rows])
        assert slack.min() == pytest.approx(0.0, abs=1e-9), n
    # ... so raising the root's value breaks one of them
    z2 = z.copy()
    z2[enc.root] += 1e-3
    val2 = np.asarray(fn(q, z2)).ravel()
    assert np.any((val2 < lb - 1e-7) | (val2 > ub + 1e-7))


def test_exact_stage_rows_bound_the_exact_robustness():
    """With every max fixed to its witness, the root's largest feasible value is the exact robustness."""
    phi = _all_formulas()[8]
    rng = np.random.default_rng(9)
    D, M = 2, 8
    pos = rng.uniform(-1, 3, size=(D, M, 3))
    enc = MissionEncoding(phi, 1.0, M, 5.0)
    wit = enc.witnesses(pos)
    z = enc.values(pos, exact=True)
    asm = Affine(D, M, len(enc.blocks))
    for n in range(len(enc.blocks)):
        enc.emit(n, asm, witness=wit)
    p, Z = ca.MX.sym("p", asm.n_p), ca.MX.sym("z", len(enc.blocks))
    g, lb, ub = asm.build(p, Z)
    fn = ca.Function("g", [p, Z], [g])
    q = pos.transpose(0, 2, 1).reshape(-1)
    assert np.all(np.asarray(fn(q, z)).ravel() >= lb - 1e-9)
    assert z[enc.root] == pytest.approx(phi.robustness(Signal(pos, 1.0)), abs=1e-12)
    z2 = z.copy()
    z2[enc.root] += 1e-6
    assert np.any(np.asarray(fn(q, z2)).ravel() < lb - 1e-9)


@pytest.mark.parametrize("i", [5, 8])
def test_a_folded_position_map_gives_the_same_rows(i):
    """build(x, z, p_map=P) is build(P x, z): the map folded into the rows' matrices (the exact stage), with
    the same bounds and row names; LSE rows (an F of an or) and pair distances (formula 8) included."""
    import scipy.sparse

    phi = _all_formulas()[i]
    rng = np.random.default_rng(400 + i)
    D, M, n_x = 2, 8, 20
    enc = MissionEncoding(phi, 1.0, M, 5.0, fan_in=4)
    asm = Affine(D, M, len(enc.blocks))
    for n in range(len(enc.blocks)):
        enc.emit(n, asm)
    P = scipy.sparse.random(asm.n_p, n_x, density=0.3, random_state=np.random.RandomState(i), format="csc")
    x, Z, p = ca.MX.sym("x", n_x), ca.MX.sym("z", len(enc.blocks)), ca.MX.sym("p", asm.n_p)
    g, lb, ub = asm.build(p, Z)
    keys = list(asm.keys)
    gf, lbf, ubf = asm.build(x, Z, p_map=P)
    assert asm.keys == keys and np.array_equal(lb, lbf) and np.array_equal(ub, ubf)
    xv, zv = rng.uniform(-1, 3, n_x), rng.uniform(-1, 1, len(enc.blocks))
    plain = np.asarray(ca.Function("g", [p, Z], [g])(P @ xv, zv)).ravel()
    folded = np.asarray(ca.Function("g", [x, Z], [gf])(xv, zv)).ravel()
    assert bool(asm.pairs) == (i == 8) and folded.size == len(keys)
    assert np.allclose(folded, plain, rtol=1e-12, atol=1e-12)


def test_an_always_over_atoms_is_one_chunk_per_atom_holding_every_sample():
    """G[0,T] over separations and keep-outs (the mission's biggest blocks): one chunk per atom with the
    window's samples, as merging one chunk per sample would give, and the exact robustness as its value;
    nested in the root, each outer sample's window is one run of samples, in order."""
    from conftest import box
    from towerbench.stl import G, outside, separated
    from towerbench.stl.encoding import Pairs

    M = 40
    phi = G(separated(0, 1, 1.0) & outside("o", *box([1.5, 0, 0], [3, 2, 2]), 0), 0, M - 1)
    enc = MissionEncoding(phi, 1.0, M, 5.0)
    root = enc.blocks[enc.root]
    assert len(root.chunks) == 2 and all(ch.ks == list(range(M)) for ch in root.chunks)
    assert any(isinstance(ch, Pairs) for ch in root.chunks)
    pos = np.random.default_rng(5).uniform(-1, 3, size=(2, M, 3))
    assert enc.values(pos, exact=True)[enc.root] == pytest.approx(phi.robustness(Signal(pos, 1.0)), abs=1e-12)
    nested = MissionEncoding(G(G(separated(0, 1, 1.0), 0, 2), 0, 5), 1.0, M, 5.0)
    assert nested.blocks[nested.root].chunks[0].ks == [kk for k in range(6) for kk in range(k, k + 3)]
