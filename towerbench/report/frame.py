"""The rows as a table: numbers, booleans, variants and distinct replicates, read the same way by every report."""

from __future__ import annotations

import numpy as np
import pandas as pd


def numeric(df, col):
    """``df[col]`` as numbers (NaN where missing or not a number), or all NaN when the column is absent."""
    return pd.to_numeric(df[col], errors="coerce") if col in df else pd.Series(np.nan, index=df.index)


def read_progress(root, row: dict) -> pd.DataFrame | None:
    """A run's anytime data (its ``progress.csv``), or None when it saved none or it does not parse.

    Columns: ``time_s`` and ``contract.ANYTIME_FIELDS`` as numbers (NaN where a point did not give
    one), ``phase`` as text. ``row["run_dir"]`` is relative to ``root``.
    """
    from pathlib import Path

    from towerbench.contract import ANYTIME_FIELDS

    run_dir = row.get("run_dir")
    f = Path(root) / run_dir / "progress.csv" if isinstance(run_dir, str) else None
    if f is None or not f.is_file():
        return None
    try:
        t = pd.read_csv(f, keep_default_na=False, na_values=[""])
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError):
        return None
    out = pd.DataFrame({k: numeric(t, k) for k in ("time_s", *ANYTIME_FIELDS)})
    out["phase"] = t["phase"].fillna("").astype(str) if "phase" in t else ""
    return out


def succeeded(df: pd.DataFrame, col: str = "success") -> pd.Series:
    """``df[col]`` read as booleans (True, "True" and "true" in a CSV), all False when the column is absent."""
    return df[col].astype(str).str.lower().eq("true") if col in df else pd.Series(False, index=df.index)


def variants(df: pd.DataFrame) -> pd.Series:
    """The overrides each run was made with beyond scenario, method and seed ("" for none): its variant."""
    if "overrides" not in df:
        return pd.Series("", index=df.index)
    col = df["overrides"].astype(object)  # an all-empty column is read as floats (NaN): no "" to fill it with
    return col.where(col.notna(), "").astype(str)


def replicates(g: pd.DataFrame) -> pd.DataFrame:
    """The rows of one group that are distinct samples: a trajectory equal to an earlier seed's is the same sample.

    Rows without a trajectory (errors, timeouts) each count once.
    """
    if "trajectory_sha256" not in g:
        return g
    sha = g["trajectory_sha256"]
    return g[sha.isna() | ~sha.duplicated(keep="first")]


# a suite's variations in the order a configuration is named and sorted (the fleet first, the windows last)
VARIATION_ORDER = ("n_drones", "towers", "obstacles", "homes", "targets_per_drone", "spacing_m", "T", "tightness")


def configurations(df: pd.DataFrame) -> tuple[pd.Series, list[str]]:
    """Each suite row's configuration (its variations that differ within ``df``, every seed pooled), e.g.
    ``d8 k1 w1.6``, and the labels in difficulty order: smallest fleet first, then fewer towers and
    obstacles, and within those from the loosest windows (largest tightness) to the tightest."""
    from towerbench.scenarios.line import SHORT_NAMES

    varying = [k for k in VARIATION_ORDER if f"var_{k}" in df and df[f"var_{k}"].astype(str).nunique() > 1]

    def value(v) -> str:
        return f"{float(v):g}" if isinstance(v, (int, float, np.number)) and not pd.isna(v) else str(v)

    def key(r):
        out = []
        for k in varying:
            v = r[f"var_{k}"]
            num = pd.to_numeric(pd.Series([v]), errors="coerce").iloc[0]
            out.append((0, -num if k == "tightness" else num, "") if pd.notna(num) else (1, 0.0, str(v)))
        return tuple(out)

    labels = df.apply(lambda r: " ".join(f"{'' if k == 'homes' else SHORT_NAMES[k]}{value(r[f'var_{k}'])}" for k in varying), axis=1) \
        if len(df) else pd.Series(dtype=str)
    order = sorted(set(labels), key=lambda lab: key(df[labels == lab].iloc[0]))
    return labels, order
