"""The rows as a table: numbers, booleans, variants and distinct replicates, read the same way by every report."""

from __future__ import annotations

import numpy as np
import pandas as pd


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
