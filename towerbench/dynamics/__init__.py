"""Motion primitives: the jerk-optimal polynomial of Mueller, Hehn and D'Andrea (T-RO 2015)."""

from towerbench.dynamics.primitive import (
    EndState,
    Primitive,
    jerk_coefficients,
    sample_piecewise,
    segment_extrema,
)

__all__ = ["EndState", "Primitive", "jerk_coefficients", "sample_piecewise", "segment_extrema"]
