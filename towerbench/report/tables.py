"""The summary tables per (scenario, method, variant): ``summary.md`` and ``summary.tex``."""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from towerbench.harness.io import atomic_write_text
from towerbench.report.frame import configurations, numeric, replicates, succeeded, variants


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


def summarize_suites(df: pd.DataFrame) -> pd.DataFrame:
    """Per suite, configuration (its variations, seeds pooled) and method: what ``suite_difficulty.png`` draws.

    ``solutions`` counts checked solutions among the runs; the plan times are over every run (a
    timeout counts with the time it was stopped at); the least robustness is over the solutions.
    """
    if "suite" not in df or df["suite"].isna().all():
        return pd.DataFrame()
    out = []
    for suite, d in df[df["suite"].notna()].groupby("suite", sort=True):
        d = d.copy().assign(_ok=succeeded(d))
        d["_cfg"], order = configurations(d)
        for cfg in order:
            for meth, g in d[d["_cfg"] == cfg].groupby("method", sort=True):
                rt = numeric(g, "runtime_s")
                out.append({
                    "suite": suite, "configuration": cfg, "method": meth, "instances": g["instance"].nunique(),
                    "horizons_s": "/".join(f"{t:g}" for t in sorted(numeric(g, "p_scenario_T").dropna().unique())),
                    "runs": len(g), "solutions": int(g["_ok"].sum()),
                    "runtime_median_s": rt.median(), "runtime_max_s": rt.max(),
                    "robustness_min_of_solutions": numeric(g[g["_ok"]], "robustness").min(),
                    "statuses": ", ".join(f"{k} {v}" for k, v in g["status"].value_counts().sort_index().items()),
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
    s = summarize_suites(df)
    if len(s):
        md += ("\n## Problem suites\n\nPer suite, configuration (its variations, every seed pooled: d drones, k "
               "towers, o extra obstacles, w = T / T_est) and method: checked solutions among the runs, plan time over "
               "every run (a timeout counts with the time it was stopped at), least exact robustness of the "
               "solutions.\n\n" + to_markdown(s))
        tex += "\n" + to_latex(s)
    atomic_write_text(out / "summary.md", md)
    atomic_write_text(out / "summary.tex", tex)
    return [out / "summary.md", out / "summary.tex"]
