"""Rebuild every registered figure and the tables from saved results: ``python -m paper_figs.make_all [RESULTS]``.

Reads RESULTS/runs.csv (default ``results``) and the run directories it points to; never
plans. The figures are the ones registered in ``paper_figs.registry`` by the ``fig_*`` modules
(and ``animate``); each one whose rows are missing is named with the reason. Writes
RESULTS/figures/*.png, the fleet animation RESULTS/figures/fleet_2d4t.gif and
RESULTS/summary.{md,tex}. With no results it says which commands to run first and exits non-zero.
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd

from paper_figs import animate
from paper_figs.registry import Entry, Rows, discover
from towerbench.harness.io import atomic_save_figure
from towerbench.harness.rundir import DamagedRunError, MissingRunError
from towerbench.report.tables import write_tables

FIRST = ("towerbench experiment=paper hydra/launcher=joblib, then "
         "python -m towerbench.collect results/runs --out results")


def read_rows(root: Path) -> tuple[pd.DataFrame | None, str]:
    """RESULTS/runs.csv as a table, or (None, why not)."""
    csv = root / "runs.csv"
    if not csv.is_file():
        return None, f"{csv} not found"
    try:
        df = pd.read_csv(csv)
    except (pd.errors.EmptyDataError, pd.errors.ParserError, UnicodeDecodeError) as e:
        return None, f"{csv} is not a runs table ({e})"
    lack = [c for c in ("scenario", "method", "seed", "status", "run_dir") if c not in df.columns]
    if df.empty or lack:
        return None, f"{csv} " + ("has no rows" if not lack else f"lacks columns {', '.join(lack)}")
    return df, ""


def draw(entry: Entry, rows: Rows) -> Path | str | None:
    """Draw and write one registered figure: its path, the reason it was skipped (str), or None."""
    out = rows.root / "figures" / entry.name
    made = entry.draw(rows)
    if made is None or isinstance(made, str):  # a figure may say more precisely what it lacks
        return made or entry.needs
    if entry.kind == "animation":
        fig, movie = made
        animate.write(movie, out)
    else:
        fig = made
        atomic_save_figure(out, fig, dpi=130)
    plt.close(fig)
    return out


def main(argv: list[str] | None = None) -> int:
    """Every registered figure whose rows exist, then the tables; a damaged or missing run skips only its figure.

    Exits 0 when every figure was made or skipped for want of rows, 1 when some could not be
    (each named), 2 without data.
    """
    import argparse

    ap = argparse.ArgumentParser(prog="python -m paper_figs.make_all", description=__doc__.split("\n\n")[0])
    ap.add_argument("results", nargs="?", default="results", help="a folder with runs.csv (default results)")
    root = Path(ap.parse_args(sys.argv[1:] if argv is None else argv).results)
    df, why = read_rows(root)
    if df is None:
        print(f"make_all: error: {why}; run first: {FIRST}", file=sys.stderr)
        return 2
    rows = Rows(df, root)
    made, missing, failed = [], [], []
    for entry in discover():
        try:
            out = draw(entry, rows)
        except (MissingRunError, DamagedRunError) as e:
            failed.append(f"{entry.name}: {e}")
            continue
        (missing.append(f"{entry.name} ({out})") if isinstance(out, str) else made.append(out))
    made += write_tables(df, root)
    for m in made:
        print(f"wrote {m}")
    for m in missing:
        print(f"make_all: warning: skipped {m}", file=sys.stderr)
    for m in failed:
        print(f"make_all: error: {m}", file=sys.stderr)
    if failed:
        return 1
    return 0 if len(made) > 2 else 2


if __name__ == "__main__":
    sys.exit(main())
