"""Check a collected runs.csv: ``python -m towerbench.check_runs RUNS_CSV --expect N [--all-success]``.

Fails (exit 1, one line per problem) if the row count differs, a column is not in the
schema, a key is missing, or a status is ``crashed``/``error``; with --all-success any row,
with --must-succeed M1,M2 any row of those methods, that is not a checked success. Used by
CI on the smoke sweep.
"""

from __future__ import annotations

import argparse
import sys

import pandas as pd

from towerbench.schema import spec_of

STATUSES = {"solved", "acceptable", "approximate", "iteration_limit", "timeout", "infeasible", "invalid_output", "error", "crashed"}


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


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("csv")
    ap.add_argument("--expect", type=int, default=None)
    ap.add_argument("--all-success", action="store_true")
    ap.add_argument("--must-succeed", default="", help="comma-separated methods whose rows must all succeed")
    a = ap.parse_args(argv)
    df = pd.read_csv(a.csv)
    found = problems(df, a.expect, a.all_success, tuple(m for m in a.must_succeed.split(",") if m))
    for p in found:
        print(f"check_runs: {p}", file=sys.stderr)
    if not found:
        print(f"check_runs: {len(df)} rows ok ({', '.join(f'{n} {s}' for s, n in df['status'].value_counts().items())})")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
