"""Signal Temporal Logic: one formula tree, three semantics (exact, smooth LSE, smooth on CasADi symbols)."""

from towerbench.stl.formula import (
    Always,
    And,
    Eventually,
    Formula,
    Not,
    Or,
    Polytope,
    Separation,
    Signal,
    Until,
    F,
    G,
    U,
    conjunction,
    inside,
    outside,
    separated,
)
from towerbench.stl.casadi_semantics import CasadiSemantics

__all__ = [
    "Always", "And", "CasadiSemantics", "Eventually", "F", "Formula", "G", "Not", "Or", "Polytope",
    "Separation", "Signal", "U", "Until", "conjunction", "inside", "outside", "separated",
]
