"""Sweeps in OMPL's benchmark log format, for Planner Arena:
``python -m towerbench.export_ompl <runs.csv or sweep dir> --out FILE.log``.

One experiment per scenario (OMPL's tool reads one experiment per log file, so with several
scenarios the files are FILE.<scenario>.log); every method, and every variant of one (its
``overrides``), is a planner; each run is one run of that planner, with:

- ``time`` (s): the harness's ``runtime_s`` of ``plan()``;
- ``solved``: the method returned a plan (status solved or acceptable);
- ``approximate solution``: OMPL's approximate outcome (status approximate);
- ``correct solution``: the harness's ``success``: every check passed, judged on the plan;
- ``cost``: the fleet's path length (m), the length OMPL's planners minimise by default;
- ``status`` (an enum of towerbench's statuses), ``seed``, and the metrics: exact robustness,
  min separation and clearance, energy proxy and rotor energy, mission time, and the largest per-axis speed and acceleration the positions imply;
- the progress block (Planner Arena's anytime plots), for a planner whose runs saved anytime data
  (``progress.csv``: ``report_anytime`` and ``PlanResult.progress``): ``time`` since plan() began,
  then each of ``claimed robustness``, ``best cost``, ``bound`` and ``infeasibility`` that any run
  of the planner gave (the method's own words: stl's iterates, stl_milp's incumbents and dual
  bound, rrtstar's best cost); ``nan`` (NULL in the database) where a point did not give it.

Seeds that planned the same trajectory count once (``trajectory_sha256``), as in the summary.
Then ``ompl_benchmark_statistics FILE.log -d FILE.db`` (shipped in the ompl wheel) writes the
SQLite database that Planner Arena (plannerarena.org, or ``ompl_planner_arena``) loads.
Exit 2 on bad input (no rows, an unreadable table), with nothing written.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import pandas as pd

from towerbench.report.collect import gather
from towerbench.report.frame import numeric, read_progress, replicates, succeeded, variants
from towerbench.contract import ANYTIME_FIELDS, Status
from towerbench.harness.io import atomic_write_text

STATUSES = [s.value for s in Status]
# (log property name, OMPL type, runs.csv column)
METRICS = [
    ("robustness", "REAL", "robustness"),
    ("min separation m", "REAL", "min_separation_m"),
    ("min clearance m", "REAL", "min_clearance_m"),
    ("energy proxy m2ps3", "REAL", "energy_proxy_m2ps3"),
    ("energy J", "REAL", "energy_J"),
    ("mission time s", "REAL", "mission_time_s"),
    ("max fd v mps", "REAL", "max_fd_v_mps"),
    ("max fd a mps2", "REAL", "max_fd_a_mps2"),
    ("iterations", "INTEGER", "iterations"),
]


class ExportError(ValueError):
    pass


def load_rows(source: Path) -> pd.DataFrame:
    """The rows of a runs.csv, or of the run directories under a sweep directory (verified, as collect does)."""
    if source.is_dir():
        df, warnings = gather([source], source)
        for w in warnings:
            print(f"export_ompl: warning: {w}", file=sys.stderr)
    elif source.is_file():
        try:
            df = pd.read_csv(source)
        except (pd.errors.EmptyDataError, pd.errors.ParserError, UnicodeDecodeError) as e:
            raise ExportError(f"{source} is not a runs table ({e})") from None
    else:
        raise ExportError(f"{source}: no such runs.csv or sweep directory")
    lack = [c for c in ("scenario", "method", "seed", "status", "success", "runtime_s") if c not in df]
    if df.empty or lack:
        raise ExportError(f"{source} " + (f"lacks columns {', '.join(lack)}" if lack else "has no rows"))
    return df


def _value(v, kind: str) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "nan"  # OMPL's tool stores it as NULL
    if kind == "BOOLEAN":
        return "1" if v else "0"
    if kind == "INTEGER":
        return str(int(v))
    return repr(float(v))


def planner_name(method: str, variant: str) -> str:
    """One line of OMPL's log: a method, and its variant in brackets (line breaks and tabs become spaces)."""
    name = method if not variant else f"{method} [{variant}]"
    return " ".join(name.split())


def experiment_log(scenario: str, df: pd.DataFrame, source: Path) -> str:
    """One OMPL benchmark log (one experiment) for the rows of ``scenario``."""
    import platform

    root = source if source.is_dir() else source.parent  # where the rows' run_dir are relative to

    from towerbench import __version__

    groups = [(planner_name(m, v), replicates(g.sort_values("seed")))
              for (m, v), g in df.groupby([df["method"].astype(str), variants(df)], sort=True)]
    first = df.iloc[0]
    timeout = numeric(df, "p_harness_timeout_s").max()
    host = str(first.get("host", platform.node()) or platform.node())
    commits = sorted(set(df["git_sha"].astype(str))) if "git_sha" in df else ["unknown"]
    lines = [f"towerbench version {__version__}", f"Experiment {scenario}",
             "2 experiment properties",
             f"drones INTEGER = {int(numeric(df, 'p_scenario_n_drones').max())}"
             if "p_scenario_n_drones" in df else "drones INTEGER = 0",
             f"targets INTEGER = {int(numeric(df, 'p_scenario_n_targets').max())}"
             if "p_scenario_n_targets" in df else "targets INTEGER = 0",
             f"Running on {host}",
             f"Starting at {pd.Timestamp.now(tz='UTC').strftime('%Y-%m-%d %H:%M:%S')}",
             "<<<|",
             f"towerbench sweep of scenario {scenario}, from {source}; rows made at commit(s) {', '.join(commits)}.",
             "Each planner is a method (with its variant); each run is one seed, seeds that planned the same",
             "trajectory counted once. correct solution = every harness check passed (towerbench success).",
             "|>>>",
             "<<<|",
             f"{first.get('cpu', 'unknown CPU')}, {first.get('n_cpus', '?')} CPUs",
             "|>>>",
             "0 is the random seed",
             f"{_value(timeout if math.isfinite(timeout) else 0.0, 'REAL')} seconds per run",
             "0 MB per run",
             f"{max(len(g) for _, g in groups)} runs per planner",
             f"{_value(numeric(df, 'runtime_s').sum(), 'REAL')} seconds spent to collect the data",
             "1 enum types",
             "status|" + "|".join(STATUSES),
             f"{len(groups)} planners"]
    props = [("time", "REAL"), ("solved", "BOOLEAN"), ("approximate solution", "BOOLEAN"),
             ("correct solution", "BOOLEAN"), ("cost", "REAL"), ("status", "ENUM"), ("seed", "INTEGER")]
    props += [(name, kind) for name, kind, _ in METRICS]
    for name, g in groups:
        status = g["status"].astype(str)
        cols = {
            "time": numeric(g, "runtime_s"),
            "solved": status.isin([Status.SOLVED.value, Status.ACCEPTABLE.value]),
            "approximate solution": status.eq(Status.APPROXIMATE.value),
            "correct solution": succeeded(g),
            "cost": numeric(g, "path_length_m"),
            "status": status.map(lambda s: STATUSES.index(s) if s in STATUSES else math.nan),
            "seed": numeric(g, "seed"),
            **{n: numeric(g, c) for n, _, c in METRICS},
        }
        lines += [name, "0 common properties", f"{len(props)} properties for each run"]
        lines += [f"{n} {k}" for n, k in props]
        lines.append(f"{len(g)} runs")
        for i in range(len(g)):
            vals = [_value(cols[n].iloc[i], "INTEGER" if k == "ENUM" else k) for n, k in props]
            lines.append("; ".join(vals) + "; ")
        curves = [read_progress(root, r) for r in g.to_dict("records")]
        have = [k for k in ANYTIME_FIELDS if any(c is not None and c[k].notna().any() for c in curves)]
        if have:  # OMPL's progress block: the anytime data of each run, in the runs' order
            fields = ["time_s", *have]
            lines += [f"{len(fields)} progress properties for each run", "time REAL",
                      *(f"{k.replace('_', ' ')} REAL" for k in have), f"{len(g)} runs"]
            lines += ["" if c is None else
                      "".join("".join(f"{_value(v, 'REAL')}," for v in pt) + ";" for pt in c[fields].itertuples(index=False))
                      for c in curves]
        lines.append(".")
    return "\n".join(lines) + "\n"


def export(source: str | Path, out: str | Path) -> list[Path]:
    source, out = Path(source), Path(out)
    df = load_rows(source)
    scenarios = sorted(df["scenario"].astype(str).unique())
    logs = {s: experiment_log(s, df[df["scenario"] == s], source) for s in scenarios}
    paths = [out] if len(scenarios) == 1 else [out.with_name(f"{out.stem}.{s}{out.suffix or '.log'}")
                                               for s in scenarios]
    for path, s in zip(paths, scenarios):
        atomic_write_text(path, logs[s])
    return paths


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m towerbench.export_ompl", description=__doc__.split("\n\n")[0])
    ap.add_argument("source", help="a runs.csv, or a sweep directory of run directories")
    ap.add_argument("--out", required=True, help="the log file (FILE.<scenario>.log for each of several scenarios)")
    args = ap.parse_args(argv)
    try:
        paths = export(args.source, args.out)
    except (ExportError, OSError) as e:
        print(f"export_ompl: error: {e}", file=sys.stderr)
        return 2
    for p in paths:
        print(f"wrote {p}")
    print("then: ompl_benchmark_statistics " + " ".join(map(str, paths)) + " -d benchmark.db  (for Planner Arena)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
