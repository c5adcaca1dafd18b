"""The lazy-rounds loop shared by the NLP and MILP planners: solve on a working set of rows, check the rows
left out against the solution, add the violated ones, and solve again.

Leaving rows out relaxes the problem, so a round's optimum bounds the next one's; the loop ends
when a solution violates none of the rows left out (it is then a solution of the whole
problem), when a round gives nothing usable, or when the rounds run out.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Generic, TypeVar

T = TypeVar("T")


@dataclass(frozen=True)
class Rounds(Generic[T]):
    """What the loop ended with."""

    solution: T | None  # the last round's result that was kept (None: no round kept one)
    exhausted: bool  # every round was spent while rows were still being added
    discarded: bool = False  # the loop ended on a round that ``solve`` discarded


def solve_lazily(n_rounds: int, solve: Callable[[int], T | None], usable: Callable[[T], bool],
                 grow: Callable[[T, int], bool]) -> Rounds[T]:
    """Run at most ``n_rounds`` rounds.

    ``solve(rnd)`` solves round ``rnd`` on the current working set; None discards the round
    (the solution kept so far stands) and ends the loop. ``usable(sol)``: the solution can be
    checked (False keeps it and ends the loop). ``grow(sol, rnd)`` adds the violated rows (or
    otherwise changes the problem) and says whether another round is needed.
    """
    kept = None
    for rnd in range(n_rounds):
        sol = solve(rnd)
        if sol is None:
            return Rounds(kept, False, discarded=True)
        kept = sol
        if not usable(sol) or not grow(sol, rnd):
            return Rounds(kept, False)
    return Rounds(kept, True)
