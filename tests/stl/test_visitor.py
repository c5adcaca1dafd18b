"""One visitor base over the formula nodes: every walker is a subclass of it, and G and F are siblings."""

import numpy as np
import pytest

import towerbench.methods.stl_milp  # noqa: F401  (its walkers register as Visitor subclasses)
import towerbench.stl.casadi_semantics  # noqa: F401
import towerbench.stl.encoding  # noqa: F401
from towerbench.stl import Always, Eventually, F, G, Not, Polytope, Separation
from towerbench.stl.encoding import nnf
from towerbench.stl.formula import Formula
from towerbench.stl.visitor import OPS, Drones, Visitor

BOX = (np.vstack([np.eye(3), -np.eye(3)]), np.array([1.0, 1, 1, 1, 1, 1]))


def _walkers():
    out, todo = [], list(Visitor.__subclasses__())
    while todo:
        cls = todo.pop()
        out.append(cls)
        todo.extend(cls.__subclasses__())
    return out


class Release(Formula):  # an operator none of the walkers knows
    op = "release"


def test_every_formula_node_names_its_operator_and_the_base_names_every_operator():
    nodes = [Polytope("r", *BOX, 0), Separation(0, 1, 3.0), Not(Separation(0, 1, 3.0)),
             Polytope("r", *BOX, 0) & Polytope("r", *BOX, 1), Polytope("r", *BOX, 0) | Polytope("r", *BOX, 1),
             G(Polytope("r", *BOX, 0), 0, 1), F(Polytope("r", *BOX, 0), 0, 1)]
    from towerbench.stl import U
    nodes.append(U(Polytope("r", *BOX, 0), Polytope("r", *BOX, 1), 0, 1))
    assert sorted(n.op for n in nodes) == sorted(OPS)
    for op in OPS:
        assert callable(getattr(Visitor, f"visit_{op}"))


def test_the_walkers_are_visitors_and_an_unknown_operator_fails_loudly_in_each():
    names = {c.__name__ for c in _walkers()}
    assert {"_NNF", "MissionEncoding", "CasadiSemantics", "_Encoder", "_Encodable", "_LazyAtoms", "_LowerBound",
            "Drones"} <= names
    with pytest.raises(TypeError, match="Release is no formula node"):
        Drones().visit(Release())
    with pytest.raises(TypeError, match="Release is no formula node"):
        nnf(Release())


def test_a_rule_a_walker_lacks_is_refused_with_its_own_error():
    from towerbench.methods.stl_milp import _check_encodable
    from towerbench.stl import U
    from towerbench.stl.encoding import EncodingError

    with pytest.raises(EncodingError, match="stl_milp has no encoding for Until"):
        _check_encodable(U(Polytope("r", *BOX, 0), Polytope("r", *BOX, 1), 0, 1))


def test_always_and_eventually_are_siblings_and_nnf_swaps_them_under_a_negation():
    assert not issubclass(Eventually, Always) and not issubclass(Always, Eventually)
    p = Polytope("r", *BOX, 0)
    not_f, not_g = nnf(Not(F(p, 0, 2))), nnf(Not(G(p, 0, 2)))
    assert type(not_f) is Always and type(not_g) is Eventually  # !F p = G !p, !G p = F !p
    assert not_f.phi.inside is False and not_g.phi.inside is False
    assert type(nnf(F(p, 0, 2))) is Eventually and type(nnf(G(p, 0, 2))) is Always


def test_drones_names_the_drones_a_formula_speaks_of():
    phi = G(Polytope("r", *BOX, 2) & Not(Separation(0, 1, 3.0)), 0, 1)
    assert Drones().visit(phi) == {0, 1, 2}
