"""Figures register themselves: a name, the rows it needs, and how it draws from them.

A figure module calls ``figure(name, needs)`` on a function ``draw(rows) -> Figure | str | None``;
``None`` means the rows it needs are not in this results folder, and ``needs`` says which
(``make_all`` prints it as the reason for the skip); a string is a more precise reason. ``make_all`` imports every
``paper_figs.fig_*`` module (and ``animate``), so a new figure is one module and nothing else
to edit. ``Rows`` is what a figure may read: the runs table and the saved run directories it
points to; a figure never plans.
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import pandas as pd

from towerbench.harness.rundir import FlightData, RunData, load_flight, load_run
from towerbench.report.frame import succeeded, variants


@dataclass(frozen=True)
class Entry:
    name: str  # the file written under RESULTS/figures/
    needs: str  # the rows it draws from, in words: the reason given when they are not there
    draw: Callable[["Rows"], Any]  # a matplotlib Figure (for kind "animation": paper_figs.animate's (figure, Movie))
    kind: str = "png"  # "png": saved with savefig; "animation": written by paper_figs.animate.write


REGISTRY: dict[str, Entry] = {}


def figure(name: str, needs: str, kind: str = "png"):
    """Register ``draw(rows)`` as the figure ``name``; a second figure of the same name is a bug."""
    def register(draw):
        prev = REGISTRY[name].draw if name in REGISTRY else None
        if prev is not None and (prev.__module__, prev.__qualname__) != (draw.__module__, draw.__qualname__):
            raise ValueError(f"figure {name!r} is registered twice ({REGISTRY[name].draw.__qualname__}, "
                             f"{draw.__qualname__})")
        REGISTRY[name] = Entry(name, needs, draw, kind)
        return draw
    return register


def one_run_figure(name: str, scenario: str, method: str, make) -> None:
    """Register ``make(run)`` as the figure ``name`` of the saved run ``Rows.run(scenario, method)`` picks."""
    def draw(rows: "Rows"):
        run = rows.run(scenario, method)
        return None if run is None else make(run)
    draw.__module__ = make.__module__  # the figure is its module's, as if it had written draw itself
    figure(name, f"no successful {scenario}/{method} run")(draw)


def discover() -> list[Entry]:
    """Every registered figure, after importing every ``paper_figs.fig_*`` module and ``animate``."""
    import paper_figs

    for m in pkgutil.iter_modules(paper_figs.__path__):
        if m.name.startswith("fig_") or m.name == "animate":
            importlib.import_module(f"paper_figs.{m.name}")
    return list(REGISTRY.values())


@dataclass
class Rows:
    """A results folder as figures read it: ``df`` (its runs.csv) and the run directories under ``root``."""

    df: pd.DataFrame
    root: Path

    def pick_run(self, scenario: str, method: str) -> pd.Series | None:
        """The lowest-seed successful run of (scenario, method) with default options, else None.

        A run that is not a checked success is never drawn as a plan.
        """
        df = self.df
        g = df[(df["scenario"] == scenario) & (df["method"] == method)]
        g = g[variants(g) == ""]
        ok = g[succeeded(g)]
        return ok.sort_values("seed").iloc[0] if len(ok) else None

    def pick_flight(self, scenario: str, method: str, variant) -> pd.Series | None:
        """The lowest-seed flown run of (scenario, method) whose plan is a checked success, made with ``variant``
        (the runs' ``overrides``, or a tuple of equivalent ones)."""
        df = self.df
        wanted = (variant,) if isinstance(variant, str) else tuple(variant)
        if "flight_status" not in df:
            return None
        g = df[(df["scenario"] == scenario) & (df["method"] == method) & (variants(df).isin(wanted))
               & (df["flight_status"] == "flown") & succeeded(df)]
        return g.sort_values("seed").iloc[0] if len(g) else None

    def run(self, scenario: str, method: str) -> RunData | None:
        """The saved run ``pick_run`` chooses, loaded (checksums verified), or None."""
        row = self.pick_run(scenario, method)
        return None if row is None else load_run(self.root / row["run_dir"])

    def flight(self, scenario: str, method: str, variant) -> FlightData | None:
        """The saved flight ``pick_flight`` chooses, loaded (checksums verified), or None."""
        row = self.pick_flight(scenario, method, variant)
        return None if row is None else load_flight(self.root / row["run_dir"])

    def runs(self, labels: dict[str, str], scenario: str) -> dict[str, RunData] | None:
        """{label: run} for every (label, method) of ``labels``, or None when one of them is missing."""
        out = {label: self.run(scenario, method) for label, method in labels.items()}
        return None if any(v is None for v in out.values()) else out

    def flights(self, labels: dict[str, str], scenario: str, variant) -> dict[str, FlightData] | None:
        out = {label: self.flight(scenario, method, variant) for label, method in labels.items()}
        return None if any(v is None for v in out.values()) else out
