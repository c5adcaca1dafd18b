"""Check a collected runs.csv: ``python -m towerbench.check_runs RUNS_CSV --expect N [--all-success]``.

Fails (exit 1, one line per problem) if the row count differs, a column is not in the
schema, a key is missing, or a status is ``crashed``/``error``; with --all-success any row,
with --must-succeed M1,M2 any row of those methods, that is not a checked success; with
--clean (or --clean-at SHA) any row not made by one commit (SHA) from a clean tree. Used by CI
on the smoke sweep and on the committed results, and by ``make paper``. --rejudge judges each row's
saved trajectory again, on --jobs worker processes (default: every core this process may use).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import pandas as pd

from towerbench.harness.schema import spec_of

STATUSES = {"solved", "acceptable", "approximate", "iteration_limit", "timeout", "infeasible", "invalid_output", "error", "crashed"}


def provenance_problems(df: pd.DataFrame, at: str | None = None) -> list[str]:
    """Rows not made by one clean commit (``at`` when given): a dirty tree, several commits, another commit."""
    out = []
    if "git_sha" not in df or "git_dirty" not in df:
        return ["columns git_sha / git_dirty are missing: provenance unknown"]
    dirty = df[df["git_dirty"].astype(str).str.lower() != "false"]
    if len(dirty):
        out.append(f"{len(dirty)} of {len(df)} rows were not made from a clean tree (git_dirty not false), e.g. "
                   f"{dirty.iloc[0]['run_dir'] if 'run_dir' in dirty else dirty.iloc[0]['scenario']}")
    shas = sorted(set(df["git_sha"].astype(str)))
    if len(shas) > 1:
        out.append(f"rows come from {len(shas)} commits ({', '.join(s[:10] for s in shas)}): mixed provenance")
    if at is not None and shas and any(not s.startswith(at) and not at.startswith(s) for s in shas):
        out.append(f"rows come from {', '.join(s[:10] for s in shas)}, not from {at[:10]}")
    return out


def problems(df: pd.DataFrame, expect: int | None, all_success: bool, must_succeed=()) -> list[str]:
    out = []
    if expect is not None and len(df) != expect:
        out.append(f"expected {expect} rows, found {len(df)}")
    out += [f"column {c!r} is not in the schema" for c in df.columns if spec_of(c) is None]
    for key in ("scenario", "method", "seed", "status", "robustness", "runtime_s", "git_sha"):
        if key not in df.columns:
            out.append(f"column {key!r} is missing")
        elif key != "robustness" and df[key].isna().any():
            out.append(f"column {key!r} has empty values")
    if "status" in df:
        for s in sorted(set(df["status"]) - STATUSES):
            out.append(f"unknown status {s!r}")
        for _, r in df[df["status"].isin(["crashed", "error"])].iterrows():
            out.append(f"{r['scenario']}/{r['method']}/seed{r['seed']}: status {r['status']}: {r.get('message', '')}")
    if (all_success or must_succeed) and "success" in df:
        bad = df[df["success"].astype(str).str.lower() != "true"]
        if not all_success:
            bad = bad[bad["method"].isin(must_succeed)]
        for _, r in bad.iterrows():
            out.append(f"{r['scenario']}/{r['method']}/seed{r['seed']}: not a checked success (status {r['status']})")
    if "flight_status" in df:  # a flight that failed is a defect; a plan without a trajectory is not flown
        flown = df[df["flight"].notna()] if "flight" in df else df.iloc[0:0]
        for _, r in flown[flown["flight_status"] == "error"].iterrows():
            out.append(f"{r['scenario']}/{r['method']}/seed{r['seed']}: flight {r['flight']} failed: "
                       f"{r.get('flight_message', '')}")
        for _, r in flown[(flown["flight_status"] == "flown") & flown["track_rms_m"].isna()].iterrows():
            out.append(f"{r['scenario']}/{r['method']}/seed{r['seed']}: flown but no tracking metrics")
    return out


def rejudge_problems(df: pd.DataFrame, root: Path, jobs: int = 1) -> list[str]:
    """Rows whose run directory (relative to ``root``) the judge contradicts, or that cannot be read."""
    from towerbench.harness import judge

    return [v for v in judge.verdicts([root / str(d) for d in df["run_dir"]], jobs) if v is not None]


def _usable_cores() -> int:
    """The cores this process may run on (its affinity where the OS has one, as on Linux; else every core)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # macOS, Windows
        return os.cpu_count() or 1


def _jobs(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise argparse.ArgumentTypeError(f"--jobs must be a whole number >= 1 (got {text!r})")
    return n


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="check_runs")
    ap.add_argument("csv", help="a runs.csv (collect's), or a folder holding one")
    ap.add_argument("--expect", type=int, default=None)
    ap.add_argument("--all-success", action="store_true")
    ap.add_argument("--must-succeed", default="", help="comma-separated methods whose rows must all succeed")
    ap.add_argument("--clean", action="store_true", help="every row made by one commit from a clean tree")
    ap.add_argument("--clean-at", default=None, metavar="SHA", help="--clean, and that commit is SHA")
    ap.add_argument("--rejudge", action="store_true",
                    help="run the harness's checks again on each row's saved trajectory and compare the verdicts")
    ap.add_argument("--jobs", type=_jobs, default=_usable_cores(), metavar="N",
                    help="worker processes for --rejudge (default: the cores this process may use)")
    a = ap.parse_args(argv)
    if Path(a.csv).is_dir() and (Path(a.csv) / "runs.csv").is_file():  # a folder holding one (results)
        a.csv = str(Path(a.csv) / "runs.csv")
    try:
        df = pd.read_csv(a.csv)
    except FileNotFoundError:
        ap.error(f"{a.csv}: no such file; give the runs.csv that `python -m towerbench.collect` wrote")
    except (OSError, pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as e:
        ap.error(f"{a.csv}: not a readable runs table ({type(e).__name__}: {str(e).strip() or 'empty'})")
    found = problems(df, a.expect, a.all_success, tuple(m for m in a.must_succeed.split(",") if m))
    if a.rejudge:
        found += rejudge_problems(df, Path(a.csv).parent, a.jobs)
    if a.clean or a.clean_at:
        found += provenance_problems(df, a.clean_at)
    for p in found:
        print(f"check_runs: {p}", file=sys.stderr)
    if not found:
        print(f"check_runs: {len(df)} rows ok ({', '.join(f'{n} {s}' for s, n in df['status'].value_counts().items())})")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
