"""The reference a drone's controller tracks: the plan, with replanned segments laid over it.

The plan is a trajectory on the Ts grid with position, velocity and acceleration. Between two
samples the reference is the fixed-end jerk-optimal primitive through both samples' states:
a quintic Hermite interpolant, exact for the STL planner's own quintic segments. A replanned
segment (a knot chain of such primitives from the trigger time to the rejoin time) replaces
the plan on its interval; after it the plan resumes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from towerbench.dynamics import sample_piecewise
from towerbench.contract import Trajectory


@dataclass(frozen=True)
class Segment:
    """A replanned piece of one drone's reference: knots (3 axes, 3 comps p/v/a, K) at times knot_t."""

    knot_t: np.ndarray
    knots: np.ndarray | None  # None: a return to the original plan from knot_t[0] on

    @classmethod
    def back_to_plan(cls, t: float) -> "Segment":
        return cls(np.array([t, t]), None)

    @property
    def t0(self) -> float:
        return float(self.knot_t[0])

    @property
    def t1(self) -> float:
        return float(self.knot_t[-1])

    def sample(self, t) -> dict[str, np.ndarray]:
        """p, v, a, j at times t in [t0, t1], each shaped (len(t), 3)."""
        t = np.clip(np.atleast_1d(np.asarray(t, float)), self.t0, self.t1)
        s = sample_piecewise(self.knot_t, self.knots[:, 0], self.knots[:, 1], self.knots[:, 2], t)
        return {k: v.T for k, v in s.items()}


@dataclass
class Reference:
    plan: Trajectory
    segments: list[list[Segment]] = field(default_factory=list)  # per drone, in the order they were made

    def __post_init__(self):
        if not self.segments:
            self.segments = [[] for _ in range(self.plan.n_drones)]

    def add(self, drone: int, seg: Segment) -> None:
        """Lay ``seg`` over drone ``drone`` (0-based) from seg.t0; earlier segments end there."""
        self.segments[drone].append(seg)

    def active(self, drone: int, t: float) -> Segment | None:
        """The replanned segment tracked at t, or None where the original plan is."""
        for seg in reversed(self.segments[drone]):
            if seg.t0 <= t:
                # the latest segment started before t: tracked until it ends, then the plan resumes
                return seg if seg.knots is not None and t <= seg.t1 else None
        return None

    def planned(self, drone: int, t) -> dict[str, np.ndarray]:
        """The original plan (no replanned segments) at times t."""
        pl = self.plan
        t = np.clip(np.atleast_1d(np.asarray(t, float)), pl.t[0], pl.t[-1])
        s = sample_piecewise(pl.t, pl.p[drone].T, pl.v[drone].T, pl.a[drone].T, t)
        return {k: v.T for k, v in s.items()}

    def at(self, drone: int, t, planned: dict | None = None) -> dict[str, np.ndarray]:
        """The reference being tracked at times t (a replanned segment where one is active).

        ``planned``: ``self.planned(drone, t)`` when the caller has it already (a flight samples the plan at
        every control step once, vectorised: the same numbers); it is copied, not changed."""
        t = np.atleast_1d(np.asarray(t, float))
        out = self.planned(drone, t) if planned is None else {k: v.copy() for k, v in planned.items()}
        segs = self.segments[drone]
        if not segs:
            return out
        # the latest segment that started at or before each time owns it (as ``active``)
        owner = np.full(t.shape, -1)
        for i, seg in enumerate(segs):
            owner[t >= seg.t0] = i
        for i in np.unique(owner[owner >= 0]):
            seg = segs[i]
            if seg.knots is None:
                continue
            sel = (owner == i) & (t <= seg.t1)
            if sel.any():
                s = seg.sample(t[sel])
                for k in out:
                    out[k][sel] = s[k]
        return out


def flat_output(sample: dict) -> dict:
    """RotorPy's flat outputs (position and its derivatives, yaw held at 0) from one ``Reference.at`` sample."""
    return {"x": sample["p"][0], "x_dot": sample["v"][0], "x_ddot": sample["a"][0], "x_dddot": sample["j"][0],
            "x_ddddot": np.zeros(3), "yaw": 0.0, "yaw_dot": 0.0}
