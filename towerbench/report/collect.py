"""Gather run directories into ``runs.csv`` and per-(scenario, method) summary tables.

    python -m towerbench.collect [RUNS_DIR ...] [--out results]

Every verified run directory under RUNS_DIR becomes one row (``towerbench.harness.rundir``: the
checksums in result.json match its files and itself). A directory with run files but no
result.json, or one that does not match it (partial, interrupted, damaged, edited), is
skipped with a warning naming it. Exits non-zero when no row was found.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import pandas as pd

from towerbench.harness import rundir
from towerbench.harness.io import atomic_write_text
from towerbench.harness.schema import order, spec_of
from towerbench.report.claims import compute
from towerbench.report.tables import write_tables


def _hidden(path: Path, root: Path) -> bool:
    """Staging directories, submitit's logs, sweep progress: anything under a dot-directory."""
    return any(part.startswith(".") for part in path.relative_to(root).parts)


def gather(roots: list[Path], out: Path, rejudge: bool = False) -> tuple[pd.DataFrame, list[str]]:
    """One row per verified run directory under ``roots`` (each directory once, however the roots overlap).

    A directory whose result.json is missing, unreadable or does not match its files
    (checksums, column types) is skipped with a warning naming it. With ``rejudge`` the harness's
    checks run again on every saved trajectory, and a run whose row they contradict (an edit,
    resealed) is skipped the same way, naming what it claims.
    """
    if rejudge:  # the checks build each run's scenario (SciPy, FCL): imported only for them, not for every collect
        from towerbench.harness import judge
    rows, warnings = [], []
    dirs: dict[Path, Path] = {}
    for root in roots:
        if not root.is_dir():
            warnings.append(f"{root}: not a directory, skipped")
            continue
        for f in (*rundir.VOUCHED, "result.json"):
            for p in root.rglob(f):
                if not _hidden(p.parent, root):
                    dirs.setdefault(p.parent.resolve(), p.parent)
    for real in sorted(dirs):
        d = dirs[real]
        try:
            row = judge.check(d) if rejudge else rundir.read_row(d)
        except rundir.MissingRunError:
            warnings.append(f"{d}: no result.json (partial or interrupted run), skipped")
            continue
        except rundir.DamagedRunError as e:
            warnings.append(f"{e}; skipped")
            continue
        row["trajectory_sha256"] = row.get("files", {}).get("trajectory.csv")
        for k in ("solver_info", "files", "row_sha256"):
            row.pop(k, None)
        row["run_dir"] = os.path.relpath(d, out)
        unknown = sorted(c for c in row if spec_of(c) is None)
        if unknown:
            warnings.append(f"{d}: columns not in the schema dropped: {', '.join(unknown)}")
            for c in unknown:
                row.pop(c)
        rows.append(row)
    df = pd.DataFrame(rows)
    if len(df):
        df = df[order(df.columns)].sort_values(["scenario", "method", "seed"], kind="stable")
    return df, warnings


def load_rows(path: str | os.PathLike, *, rejudge: bool = False) -> pd.DataFrame:
    """The rows of a sweep as a DataFrame, checked as ``collect`` checks them.

    ``path`` is a runs.csv, a folder holding one (``results``), or a folder of run directories
    (``runs``): then every verified run directory is a row, and one that is partial, damaged or
    edited is left out with a warning naming it (``rejudge``: the harness's checks run again on
    every saved trajectory, as ``collect --rejudge``). Raises ValueError naming the path when
    there is no row, and the columns when a CSV has columns the schema does not know.
    """
    import warnings

    path = Path(path)
    csv = path if path.is_file() else path / "runs.csv"
    if csv.is_file():
        try:
            df = pd.read_csv(csv)
        except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as e:
            raise ValueError(f"{csv}: not a runs.csv ({type(e).__name__}: {e})") from None
        unknown = sorted(c for c in df.columns if spec_of(c) is None)
        missing = [c for c in ("scenario", "method", "seed", "status", "success") if c not in df.columns]
        if unknown or missing:
            raise ValueError(f"{csv}: not a towerbench runs.csv (" + "; ".join(
                x for x in (f"columns not in the schema: {', '.join(unknown)}" if unknown else "",
                            f"missing columns: {', '.join(missing)}" if missing else "") if x) + ")")
    elif path.is_dir():
        df, problems = gather([path], path, rejudge=rejudge)
        for w in problems:
            warnings.warn(w, stacklevel=2)
        if len(df):
            df = df[order(df.columns)]
    else:
        raise ValueError(f"{path}: no such file or folder")
    if df.empty:
        raise ValueError(f"{path}: no run found (run a sweep first, e.g. towerbench experiment=smoke)")
    return df.reset_index(drop=True)


def _rows_lost(csv: Path, df: pd.DataFrame) -> str:
    """What replacing ``csv`` by ``df`` would lose ("3 of its 142 rows"), or "" when it loses nothing.

    A row is kept when ``df`` has a row of the same run (its run_dir, or else its config hash); a sweep
    that grew loses nothing, the committed results replaced by another sweep's rows lose them.
    """
    if not csv.is_file():
        return ""
    try:
        old = pd.read_csv(csv)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError):
        return "rows that are not a runs table"
    for key in ("run_dir", "config_hash"):
        if key in old.columns and key in df.columns:
            gone = int((~old[key].astype(str).isin(set(df[key].astype(str)))).sum())
            return f"{gone} of its {len(old)} rows" if gone else ""
    return f"{len(old)} rows of unknown runs" if len(old) else ""


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="gather run directories into runs.csv and summary tables")
    ap.add_argument("runs", nargs="*", default=["runs"], help="run directories to search (default: runs)")
    ap.add_argument("--out", required=True, help="where runs.csv and the tables go (results/ for the committed ones)")
    ap.add_argument("--force", action="store_true",
                    help="replace a runs.csv in --out although it holds rows of runs these do not (the committed "
                         "results, say)")
    ap.add_argument("--rejudge", action="store_true",
                    help="run the harness's checks again on every saved trajectory; refuse runs their rows contradict")
    args = ap.parse_args(argv)
    out = Path(args.out)
    df, warnings = gather([Path(r) for r in args.runs], out, rejudge=args.rejudge)
    for w in warnings:
        print(f"collect: warning: {w}", file=sys.stderr)
    if df.empty:
        print(f"collect: error: no run found under {', '.join(args.runs)}; run `towerbench experiment=smoke` "
              f"(or another sweep) first", file=sys.stderr)
        return 1
    csv = df.to_csv(index=False)
    lost = _rows_lost(out / "runs.csv", df)
    if lost and not args.force:
        print(f"collect: error: {out / 'runs.csv'} holds {lost} that these runs do not; --force replaces it "
              f"(or choose another --out)", file=sys.stderr)
        return 2
    try:
        atomic_write_text(out / "runs.csv", csv)
        written = [out / "runs.csv", *write_tables(df, out)]
        # from the file just written, so that claims.md is what `python -m towerbench.claims` computes from it
        atomic_write_text(out / "claims.md", compute(pd.read_csv(out / "runs.csv")))
    except OSError as e:  # each file is whole or absent (atomic writes)
        print(f"collect: error: {e}", file=sys.stderr)
        return 2
    written.append(out / "claims.md")
    counts = ", ".join(f"{n} {s}" for s, n in df["status"].value_counts().sort_index().items())
    print(f"collect: {len(df)} runs ({counts}) -> {', '.join(map(str, written))}")
    return 0
