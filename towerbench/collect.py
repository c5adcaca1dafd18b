"""Gather run directories into ``runs.csv`` and per-(scenario, method) summary tables.

    python -m towerbench.collect [RUNS_DIR ...] [--out results]

Every verified run directory under RUNS_DIR becomes one row (``towerbench.rundir``: the
checksums in result.json match its files and itself). A directory with run files but no
result.json, or one that does not match it (partial, interrupted, damaged, edited), is
skipped with a warning naming it. Exits non-zero when no row was found.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from towerbench import rundir
from towerbench.io import atomic_write_text
from towerbench.schema import order, spec_of

def _hidden(path: Path, root: Path) -> bool:
    """Staging directories, submitit's logs, sweep progress: anything under a dot-directory."""
    return any(part.startswith(".") for part in path.relative_to(root).parts)


def gather(roots: list[Path], out: Path) -> tuple[pd.DataFrame, list[str]]:
    """One row per verified run directory under ``roots`` (each directory once, however the roots overlap).

    A directory whose result.json is missing, unreadable or does not match its files
    (checksums, column types) is skipped with a warning naming it.
    """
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
            row = rundir.read_row(d)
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


def numeric(df, col):
    """``df[col]`` as numbers (NaN where missing or not a number), or all NaN when the column is absent."""
    return pd.to_numeric(df[col], errors="coerce") if col in df else pd.Series(np.nan, index=df.index)


def succeeded(df: pd.DataFrame, col: str = "success") -> pd.Series:
    """``df[col]`` read as booleans (True, "True" and "true" in a CSV), all False when the column is absent."""
    return df[col].astype(str).str.lower().eq("true") if col in df else pd.Series(False, index=df.index)


def variants(df: pd.DataFrame) -> pd.Series:
    """The overrides each run was made with beyond scenario, method and seed ("" for none): its variant."""
    if "overrides" not in df:
        return pd.Series("", index=df.index)
    return df["overrides"].fillna("").astype(str)


def replicates(g: pd.DataFrame) -> pd.DataFrame:
    """The rows of one group that are distinct samples: a trajectory equal to an earlier seed's is the same sample.

    Rows without a trajectory (errors, timeouts) each count once.
    """
    if "trajectory_sha256" not in g:
        return g
    sha = g["trajectory_sha256"]
    return g[sha.isna() | ~sha.duplicated(keep="first")]


def _iqr(x: pd.Series) -> float:
    return x.quantile(0.75) - x.quantile(0.25)


def summarize(df: pd.DataFrame) -> pd.DataFrame:
    """Per scenario, method and variant, over its distinct replicates: success rate, median / IQR / min.

    ``runs`` counts rows; ``replicates`` the distinct ones (seeds that planned the same
    trajectory are one sample, and every statistic is over the replicates).
    """
    out = []
    df = df.copy().assign(variant=variants(df))
    for (scn, meth, var), rows in df.groupby(["scenario", "method", "variant"], sort=True):
        g = replicates(rows)
        succ = g["success"].fillna(False).astype(bool) if "success" in g else pd.Series(False, index=g.index)
        rt = numeric(g, "runtime_s")
        statuses = ", ".join(f"{k} {v}" for k, v in g["status"].value_counts().sort_index().items())
        rob = numeric(g, "robustness")
        out.append({
            "scenario": scn, "method": meth, "variant": var or "-", "runs": len(rows), "replicates": len(g),
            "success_rate": succ.mean(),
            "runtime_median_s": rt.median(), "runtime_iqr_s": _iqr(rt),
            "robustness_median": rob.median(), "robustness_iqr": _iqr(rob),
            "robustness_min": rob.min(),
            "energy_proxy_median": numeric(g, "energy_proxy_m2ps3").median(),
            "energy_proxy_iqr": _iqr(numeric(g, "energy_proxy_m2ps3")),
            "energy_J_median": numeric(g, "energy_J").median(),
            "path_length_median_m": numeric(g, "path_length_m").median(),
            "path_length_iqr_m": _iqr(numeric(g, "path_length_m")),
            "min_separation_m": numeric(g, "min_separation_m").min(),
            "min_clearance_m": numeric(g, "min_clearance_m").min(), "statuses": statuses,
        })
    return pd.DataFrame(out)


def summarize_flights(df: pd.DataFrame) -> pd.DataFrame:
    """Per scenario, method and variant of the flown runs: tracking error, flown robustness, replanner."""
    if "flight" not in df:
        return pd.DataFrame()
    df = df[df["flight"].notna()].copy()
    df["variant"] = variants(df)
    out = []
    for (scn, meth, var), g in df.groupby(["scenario", "method", "variant"], sort=True):
        flown = g[g["flight_status"] == "flown"]
        ok = succeeded(flown, "flown_success")
        out.append({
            "scenario": scn, "method": meth, "variant": var or "-", "runs": len(g), "flown": len(flown),
            "flown_success_rate": ok.mean() if len(flown) else math.nan,
            "track_rms_median_m": numeric(flown, "track_rms_m").median(), "track_max_m": numeric(flown, "track_max_m").max(),
            "robustness_plan_median": numeric(flown, "robustness").median(),
            "robustness_flown_median": numeric(flown, "flown_robustness").median(),
            "robustness_flown_min": numeric(flown, "flown_robustness").min(),
            "max_tilt_deg": numeric(flown, "flown_max_tilt_deg").max(),
            "triggers": numeric(flown, "n_triggers").sum(), "replanned": numeric(flown, "n_replanned").sum(),
            "latency_max_ms": numeric(flown, "replan_latency_max_ms").max(),
        })
    return pd.DataFrame(out)


def _cell(v, latex=False) -> str:
    if isinstance(v, float):
        return "--" if math.isnan(v) else f"{v:.3g}" if abs(v) < 1000 else f"{v:.0f}"
    s = str(v)
    return s.replace("_", r"\_") if latex else s


def to_markdown(t: pd.DataFrame) -> str:
    cols = list(t.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(_cell(v) for v in r) + " |" for r in t.itertuples(index=False)]
    return "\n".join(lines) + "\n"


def to_latex(t: pd.DataFrame) -> str:
    cols = list(t.columns)
    lines = [r"\begin{tabular}{" + "l" * 3 + "r" * (len(cols) - 3) + "}", r"\hline",
             " & ".join(_cell(c, True) for c in cols) + r" \\", r"\hline"]
    lines += [" & ".join(_cell(v, True) for v in r) + r" \\" for r in t.itertuples(index=False)]
    lines += [r"\hline", r"\end{tabular}"]
    return "\n".join(lines) + "\n"


def write_tables(df: pd.DataFrame, out: Path) -> list[Path]:
    t = summarize(df)
    md = ("# Summary per scenario, method and variant\n\nFrom `runs.csv`; runtime is the wall time of plan(); "
          "variant is the extra overrides of the runs (- for none). `runs` counts rows, `replicates` the distinct "
          "trajectories among them: seeds that planned the same trajectory are one sample, and every statistic is "
          "over the replicates.\n\n" + to_markdown(t))
    tex = to_latex(t)
    f = summarize_flights(df)
    if len(f):
        md += ("\n## Flown runs\n\nTracking error against the plan, exact robustness of the plan and of the "
               "flown path, the event-triggered replanner's triggers and largest latency (towerbench/sim).\n\n"
               + to_markdown(f))
        tex += "\n" + to_latex(f)
    atomic_write_text(out / "summary.md", md)
    atomic_write_text(out / "summary.tex", tex)
    return [out / "summary.md", out / "summary.tex"]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="gather run directories into runs.csv and summary tables")
    ap.add_argument("runs", nargs="*", default=["runs"], help="run directories to search (default: runs)")
    ap.add_argument("--out", default="results", help="where runs.csv and the tables go (default: results)")
    args = ap.parse_args(argv)
    out = Path(args.out)
    df, warnings = gather([Path(r) for r in args.runs], out)
    for w in warnings:
        print(f"collect: warning: {w}", file=sys.stderr)
    if df.empty:
        print(f"collect: error: no run found under {', '.join(args.runs)}; run `towerbench experiment=smoke` "
              f"(or another sweep) first", file=sys.stderr)
        return 1
    atomic_write_text(out / "runs.csv", df.to_csv(index=False))
    from towerbench.claims import compute

    written = [out / "runs.csv", *write_tables(df, out)]
    # from the file just written, so that claims.md is what `python -m towerbench.claims` computes from it
    atomic_write_text(out / "claims.md", compute(pd.read_csv(out / "runs.csv")))
    written.append(out / "claims.md")
    counts = ", ".join(f"{n} {s}" for s, n in df["status"].value_counts().sort_index().items())
    print(f"collect: {len(df)} runs ({counts}) -> {', '.join(map(str, written))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
