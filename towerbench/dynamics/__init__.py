"""Motion primitives: the jerk-optimal polynomial of Mueller, Hehn and D'Andrea (T-RO 2015)."""

from towerbench.dynamics.knots import (
    bernstein_weights,
    hull_weights,
    jerk_weights,
    per_segment,
    sample_chain,
    sample_map,
    segment_columns,
    segment_weights,
    to_dm,
)
from towerbench.dynamics.primitive import (
    EndState,
    Primitive,
    jerk_coefficients,
    sample_piecewise,
    segment_extrema,
)

__all__ = ["EndState", "Primitive", "bernstein_weights", "hull_weights", "jerk_coefficients", "jerk_weights",
           "per_segment", "sample_chain", "sample_map", "sample_piecewise", "segment_columns", "segment_extrema", "segment_weights",
           "to_dm"]
