"""The README's result numbers, generated from runs.csv: ``python -m towerbench.claims RESULTS [--readme README.md]``.

Writes RESULTS/claims.md: every number the README states about results, each computed here
from the collected rows (medians, IQRs and minima over distinct replicates, counts of
successes), next to the paper's number where it has one, and one section that lists plainly
where our data disagree with the paper. ``--readme`` copies the file between the README's
``<!-- claims:begin -->`` and ``<!-- claims:end -->`` markers; a test checks that both equal
what this module computes from the committed runs.csv.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from towerbench.report.frame import numeric, replicates, succeeded, variants
from towerbench.harness.io import atomic_write_text

BEGIN, END = "<!-- claims:begin -->", "<!-- claims:end -->"
PAPER_RUNTIME_S = {("power_tower_2d4t", "stl"): 21.0, ("power_tower_4d8t", "stl"): 43.0,
                   ("power_tower_2d4t", "rrtstar"): 8.0}  # Sec. V; MATLAB + CasADi, i7-8565U


def _f(v: float, fmt: str = "{:.3g}") -> str:
    return "n/a" if v is None or (isinstance(v, float) and math.isnan(v)) else fmt.format(v)


def _med(g, col, fmt="{:.3g}") -> str:
    x = numeric(g, col).dropna()
    if x.empty:
        return "n/a"
    if len(x) == 1:
        return _f(float(x.iloc[0]), fmt)
    return f"{_f(float(x.median()), fmt)} [{_f(float(x.quantile(0.25)), fmt)}, {_f(float(x.quantile(0.75)), fmt)}]"


def _group(df, scenario, method, overrides="") -> pd.DataFrame:
    """The unflown runs of (scenario, method) made with exactly ``overrides``, one row per replicate."""
    unflown = df["flight"].isna() if "flight" in df else pd.Series(True, index=df.index)
    g = df[(df["scenario"] == scenario) & (df["method"] == method) & (variants(df) == overrides) & unflown]
    return replicates(g.sort_values("seed"))


def tradeoff_rows(df: pd.DataFrame, scenario: str = "power_tower_2d4t_ea") -> pd.DataFrame:
    """Seed 0 of stl_energy on ``scenario`` at every energy weight it was run with, by weight.

    The default weight's run has no override (it is the same config as ``method=stl_energy``),
    so runs are selected on the p_method_energy_weight column, never on the overrides.
    """
    unflown = df["flight"].isna() if "flight" in df else pd.Series(True, index=df.index)
    ov = variants(df)
    g = df[(df["scenario"] == scenario) & (df["method"] == "stl_energy") & unflown & (df["seed"] == 0)
           & ((ov == "") | ov.str.fullmatch(r"method\.energy_weight=[^,]+"))]
    if "p_method_energy_weight" not in g:
        return g.iloc[0:0]
    w = pd.to_numeric(g["p_method_energy_weight"], errors="coerce").sort_values(kind="stable")
    return g.loc[w.drop_duplicates().index]


def _table(header: list[str], rows: list[list[str]]) -> list[str]:
    return ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)] + ["| " + " | ".join(r) + " |" for r in rows]


def _provenance(df: pd.DataFrame) -> list[str]:
    if "git_sha" not in df or "git_dirty" not in df:
        return []
    sha = df["git_sha"].astype(str)
    installed = sha.isin(["unknown", "nan", ""])  # run from an installed towerbench, not a git checkout
    said = []
    if (~installed).any():
        git = df[~installed]
        shas = sorted(set(git["git_sha"].astype(str)))
        clean = bool((git["git_dirty"].astype(str).str.lower() == "false").all())
        said.append(f"The {len(git)} rows{' of a git checkout' if installed.any() else ''} were made at "
                    f"commit{'s' if len(shas) > 1 else ''} {', '.join(f'`{x[:12]}`' for x in shas)}, "
                    f"{'every one from a clean tree' if clean else 'NOT all from a clean tree'}.")
    if installed.any():
        ver = df.loc[installed, "v_towerbench"] if "v_towerbench" in df else pd.Series(dtype=str)
        known = sorted(set(ver.dropna().astype(str)))
        said.append(f"The {int(installed.sum())} rows{' of an install' if (~installed).any() else ''} were made by "
                    f"an installed towerbench, not a git checkout"
                    + (f" (version{'s' if len(known) > 1 else ''} {', '.join(known)})" if known else
                       " (no version recorded)") + ": they name no commit.")
    return [" ".join(said), ""]


SEEDS_TABLE = Path("disturbance_seeds") / "runs.csv"  # beside runs.csv: make disturbance-seeds


def load(results: str | Path) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """RESULTS/runs.csv, and RESULTS/disturbance_seeds/runs.csv where it exists (else None)."""
    results = Path(results)
    seeds = results / SEEDS_TABLE
    return pd.read_csv(results / "runs.csv"), (pd.read_csv(seeds) if seeds.is_file() else None)


def compute(df: pd.DataFrame, seeds: pd.DataFrame | None = None) -> str:
    """claims.md from a runs table (collect's runs.csv) and the seeded-disturbance pairs' (``seeds``):
    one section per experiment, then where we (dis)agree."""
    df = df.copy()
    out = ["# Results, computed from runs.csv", "",
           "Generated by `python -m towerbench.claims` from `runs.csv`; do not edit. Each cell is the median "
           "[25th, 75th percentile] over the distinct replicates (seeds that planned the same trajectory count "
           "once), or the value of the single run.", ""]
    out += _provenance(df)
    disagree: list[str] = []
    agree: list[str] = []
    out += _paper_sweep(df, disagree, agree)
    out += _milp(df)
    out += _energy(df, disagree, agree)
    out += _energy_weight(df)
    out += _flights(df, disagree, agree)
    if seeds is not None and len(seeds):
        out += _seeded(seeds, disagree, agree)
    out += ["## Where our data disagree with the paper", ""]
    out += [f"- {d}" for d in disagree] if disagree else ["- nowhere in these rows."]
    out += ["", "## Where they agree", ""]
    out += [f"- {d}" for d in agree] if agree else ["- nowhere in these rows."]
    return "\n".join(out) + "\n"


def _paper_sweep(df: pd.DataFrame, disagree: list[str], agree: list[str]) -> list[str]:
    """The paper sweep: every method on both paper scenarios over the seeds."""
    out: list[str] = []
    out += ["## The paper sweep (`experiment=paper`; rrtstar's seeds 10-19 from `experiment=rrtstar20`)", ""]
    rows, tails = [], []
    for scn in ("power_tower_2d4t", "power_tower_4d8t"):
        for meth in ("stl", "stl_energy", "rrtstar"):
            g = _group(df, scn, meth)
            if g.empty:
                continue
            ok = succeeded(g)
            paper = PAPER_RUNTIME_S.get((scn, meth))
            rows.append([scn, meth, f"{int(ok.sum())}/{len(g)}", _med(g, "runtime_s"), _slowest(g, tails, scn, meth),
                         _f(paper, "{:g}") if paper else "-", _med(g, "robustness", "{:+.3f}"),
                         _f(float(numeric(g, "robustness").min()), "{:+.3f}"), _med(g, "energy_proxy_m2ps3"),
                         _med(g, "min_clearance_m"), _med(g, "path_length_m")])
            if meth == "rrtstar":
                (disagree if ok.mean() < 0.9 else agree).append(
                    f"The paper's kinodynamic RRT* plans the fleet ("
                    f"{'it reports 8 s' if paper else 'its one time, 8 s, names no scenario; the table sets it beside power_tower_2d4t'}"
                    f"); ours is a checked solution in "
                    f"{int(ok.sum())} of {len(g)} replicates on {scn}, in {_f(float(numeric(g, 'runtime_s').median()))}"
                    f" s (median) on this machine.")
            if paper and meth == "stl":
                disagree.append(f"The paper's STL planner takes {paper:g} s on {scn} (MATLAB, i7-8565U); ours takes "
                                f"{_f(float(numeric(g, 'runtime_s').median()))} s (median) on this machine, Python and "
                                f"CasADi: a faster number, on other hardware.")
    out += _table(["scenario", "method", "successes / replicates", "plan time (s)", "slowest seed (s, robustness)",
                   "paper (s)", "exact robustness", "worst robustness", "energy proxy (m^2/s^3)", "min clearance (m)",
                   "path length (m)"], rows) + [""]
    out += [f"- {t}" for t in tails] or [f"- No slowest seed takes over {TAIL_RATIO:g}x its median."]
    return out + [""]


TAIL_RATIO = 3.0  # a slowest seed this many times the median is a tail the claims name


def _slowest(g: pd.DataFrame, notes: list[str], scn: str, meth: str) -> str:
    """The slowest replicate of ``g`` as "seed S: T s, +R"; a sentence in ``notes`` when it is a tail."""
    t = numeric(g, "runtime_s")
    if t.notna().sum() == 0:
        return "n/a"
    i = t.idxmax()
    seed, slow, rob, med = int(g.loc[i, "seed"]), float(t[i]), float(numeric(g, "robustness")[i]), float(t.median())
    if med > 0 and slow > TAIL_RATIO * med:
        notes.append(f"A tail: on {scn}, {meth}'s seed {seed} takes {slow:.3g} s, {slow / med:.1f}x the median of "
                     f"{med:.3g} s, and ends at exact robustness {_f(rob, '{:+.3f}')} (the column's worst is "
                     f"{_f(float(numeric(g, 'robustness').min()), '{:+.3f}')}); a median hides it.")
    return f"seed {seed}: {_f(slow)} s, {_f(rob, '{:+.3f}')}"


def _milp(df: pd.DataFrame) -> list[str]:
    """The exact mixed-integer planner against the smooth one, where stl_milp rows exist."""
    from towerbench.metrics.checks import CHECKS

    out: list[str] = []
    rows, notes, rel_gaps = [], [], set()
    for scn in ("power_tower_2d4t_short", "power_tower_2d4t", "power_tower_4d8t"):
        for meth in ("stl", "stl_milp"):
            g = _group(df, scn, meth)
            if g.empty or not len(_group(df, scn, "stl_milp")):
                continue
            words, limit = "(IPOPT)", "-"
            if meth == "stl_milp":
                status = g["solver_status"].astype(str)
                gaps = numeric(g, "mip_gap")
                rel_gaps |= {f"{x:g}" for x in numeric(g, "p_method_mip_rel_gap").dropna()}
                words = "; ".join(f"{w} (gap {_f(float(gaps[status == w].max()), '{:.1e}')})" if w.startswith("Optimal")
                                  else w for w in sorted(set(status)))
                # a time-limit incumbent that passes every check: a plan, though its row stays a timeout
                late = g[g["status"].astype(str) == "timeout"]
                passed = late[[c for c in CHECKS if c in late]].apply(lambda col: succeeded(late, col.name)).all(axis=1) \
                    if len(late) else pd.Series(dtype=bool)
                limit = f"{int(passed.sum())} of {len(late)}" if len(late) else "-"
                solved = g[g["status"].astype(str) == "solved"]
                below = (numeric(solved, "solver_robustness") - numeric(solved, "robustness")).dropna()
                if len(below):
                    worst = float(below.max())
                    notes.append(
                        f"On {scn}, in the {len(below)} solved row(s), the exact robustness is below the MILP's rho by "
                        f"up to {worst:.1e} m: rho bounds it from below only within HiGHS's MIP feasibility "
                        f"tolerance (mip_feasibility_tolerance, 1e-6 by default; its tolerances were not tightened), not exactly."
                        if worst > 0 else
                        f"On {scn}, in the {len(below)} solved row(s), the exact robustness is at least the MILP's rho.")
                stl = numeric(_group(df, scn, "stl"), "robustness").dropna()
                if len(solved) and len(stl):  # the proven optimum against the smooth planner
                    rho, gap = numeric(solved, "solver_robustness"), numeric(solved, "mip_gap")
                    best, top = float(rho.max()), float((rho + gap * rho.abs()).max())
                    notes.append(
                        f"On {scn}, stl_milp proves the optimum of its restricted problem in {len(solved)} of {len(g)} "
                        f"row(s): {best:+.4f} (no plan of that problem above {top:+.4f}, its dual bound). stl's median "
                        f"exact robustness is {float(stl.median()):+.4f}, {float(stl.median()) - best:+.1e} from it.")
            rows.append([scn, meth, f"{int(succeeded(g).sum())}/{len(g)}", _med(g, "runtime_s"),
                         _med(g, "robustness", "{:+.3f}"), _med(g, "solver_robustness", "{:+.3f}"),
                         _med(g, "mip_gap", "{:.2g}"), words, limit])
    if rows:
        out += ["## The exact MILP planner against the smooth one (`experiment=milp`, `experiment=milp_4d8t`)", "",
                "`stl_milp`'s time limit is 300 s (HiGHS, one thread); its model robustness is the MILP's rho, a "
                "lower bound of the exact robustness when every lazy row holds (within HiGHS's tolerances, below). "
                f"\"Optimal\" is HiGHS's word for a relative gap within `mip_rel_gap` ({', '.join(sorted(rel_gaps)) or 'n/a'}), "
                "stated with the "
                "largest gap it stopped at; the MIP gap is the returned plan's, to the last round's dual bound. \"Checked at the limit\" counts the time-limit rows whose incumbent "
                "passes every check of ours: a plan, though the row stays a timeout. `stl` rows of 2d4t and 4d8t "
                "are the paper sweep's.", ""]
        out += _table(["scenario", "method", "successes / replicates", "plan time (s)", "exact robustness",
                       "MILP robustness", "MIP gap", "HiGHS status", "checked at the limit"], rows) + [""]
        out += [f"- {n}" for n in notes] + ([""] if notes else [])
    return out

def _energy(df: pd.DataFrame, disagree: list[str], agree: list[str]) -> list[str]:
    """The energy-aware planner against the plain one (Sec. IV-C)."""
    out: list[str] = []
    out += ["## Energy-aware against plain (Sec. IV-C; paper: lower energy, lower robustness, closer to obstacles)",
            ""]
    rows = []
    for scn in ("power_tower_2d4t", "power_tower_4d8t", "power_tower_2d4t_ea"):
        a, b = _group(df, scn, "stl"), _group(df, scn, "stl_energy")
        if a.empty or b.empty:
            continue
        med = {k: (float(numeric(a, k).median()), float(numeric(b, k).median()))
               for k in ("energy_proxy_m2ps3", "energy_J", "robustness", "min_clearance_m")}
        fmts = {"energy_proxy_m2ps3": "{:.3g}", "energy_J": "{:.0f}", "robustness": "{:+.3f}",
                "min_clearance_m": "{:.3f}"}
        rows.append([scn, f"{len(a)} / {len(b)}"] + [f"{_f(x, fmts[k])} -> {_f(y, fmts[k])}"
                                                      for k, (x, y) in med.items()])
        for key, what, want in (("energy_proxy_m2ps3", "acceleration energy (proxy)", "lower"),
                                ("energy_J", "rotor energy", "lower"), ("robustness", "robustness", "lower"),
                                ("min_clearance_m", "clearance", "lower")):
            x, y = med[key]
            rel = f", {100 * (y - x) / abs(x):+.2g} %" if x else ""
            if y < x:
                agree.append(f"On {scn} the energy-aware plan has lower {what} than the plain one "
                             f"({_f(x, fmts[key])} -> {_f(y, fmts[key])}{rel}), as the paper says.")
            else:
                disagree.append(f"On {scn} the energy-aware plan has {'equal' if y == x else 'higher'} {what} than "
                                f"the plain one ({_f(x, fmts[key])} -> {_f(y, fmts[key])}{rel}); the paper says "
                                f"{want}.")
    out += _table(["scenario", "replicates (plain / energy-aware)", "energy proxy (m^2/s^3)", "rotor energy (J)",
                   "exact robustness", "min clearance (m)"], rows) + [""]
    return out

def _energy_weight(df: pd.DataFrame) -> list[str]:
    """The energy weight's sweep (experiment=energy_tradeoff)."""
    out: list[str] = []
    g = tradeoff_rows(df)
    if len(g) > 1:
        out += ["### Energy weight (`experiment=energy_tradeoff`, power_tower_2d4t_ea, seed 0)", ""]
        rows = []
        for _, h in g.iterrows():
            h = h.to_frame().T
            rows.append([_f(float(h["p_method_energy_weight"].iloc[0]), "{:g}"), _med(h, "energy_proxy_m2ps3"),
                         _med(h, "robustness", "{:+.3f}"), _med(h, "min_clearance_m"), _med(h, "runtime_s"),
                         "yes" if succeeded(h).all() else "no"])
        out += _table(["energy weight", "energy proxy (m^2/s^3)", "exact robustness", "min clearance (m)",
                       "plan time (s)", "checked success"], rows) + [""]
    return out

def _flights(df: pd.DataFrame, disagree: list[str], agree: list[str]) -> list[str]:
    """The flown runs: tracking, flown robustness, the replanner's triggers and latency."""
    out: list[str] = []
    fl = df[df["flight"].notna()] if "flight" in df else df.iloc[0:0]
    if len(fl):
        out += ["## Flights (`towerbench/sim`: RotorPy quadrotors, SE(3) controller)", ""]
        rows = []
        keys = fl.assign(variant=variants(fl)).groupby(["scenario", "method", "variant"], sort=True)
        for (scn, meth, ov), h in keys:
            h = replicates(h.sort_values("seed"))
            flown = h[h["flight_status"] == "flown"]
            rows.append([scn, meth, ov or "-", str(len(h)), _med(flown, "track_rms_m", "{:.3f}"),
                         _med(flown, "robustness", "{:+.3f}"), _med(flown, "flown_robustness", "{:+.3f}"),
                         _f(float(numeric(flown, "flown_robustness").min()), "{:+.3f}"),
                         _f(float(numeric(flown, "n_triggers").sum()), "{:.0f}"),
                         _f(float(numeric(flown, "replan_latency_max_ms").max()), "{:.0f}")])
        out += _table(["scenario", "method", "variant", "replicates", "tracking RMS (m)", "plan robustness",
                       "flown robustness", "worst flown", "triggers", "max replan latency (ms)"], rows) + [""]
        lat = float(numeric(fl, "replan_latency_max_ms").max())
        if math.isfinite(lat):
            (disagree if lat >= 1000 else agree).append(
                f"The paper replans in under 1 s; our slowest replanned segment in these flights took {lat:.0f} ms.")
    return out

def _paired_ci(d: np.ndarray, n_boot: int = 10_000, seed: int = 0) -> tuple[float, float]:
    """A percentile bootstrap 95 % interval of the median of the paired differences ``d`` (seeded)."""
    rng = np.random.default_rng(seed)
    meds = np.median(d[rng.integers(0, d.size, (n_boot, d.size))], axis=1)
    return float(np.quantile(meds, 0.025)), float(np.quantile(meds, 0.975))


SAME_M = 1e-3  # paired flown robustness within this is "the same"


def _seeded(df: pd.DataFrame, disagree: list[str], agree: list[str]) -> list[str]:
    """The seeded-disturbance pairs: every seed flown with the replanner on and off, the same pushes."""
    fl = df[df["flight_status"] == "flown"] if "flight_status" in df else df.iloc[0:0]
    out = ["## Seeded disturbances: the replanner on and off (`make disturbance-seeds`)", ""]
    out += _provenance(df)
    out += ["Each seed draws its disturbances and a seeded plan, and is flown twice, with the replanner on and off: "
            "one or two 12 N pushes of 1 s (`flight=random_pushes`), or one or two link dropouts of 3-6 s in which "
            "the drone hovers where its link went and no reference reaches it (`flight=random_dropouts`). A flight "
            "satisfies the mission when its flown path's exact "
            "robustness is > 0, it is collision-free, in the workspace and separated (`flown_success`). The "
            "difference is on minus off, per seed; its median has a seeded bootstrap 95 % interval (10,000 "
            f"resamples); pairs within {SAME_M:g} m are the same.", ""]
    rows = []
    on_col = fl["p_flight_replanner_enabled"].astype(str).str.lower() if "p_flight_replanner_enabled" in fl else None
    by = ["scenario", "method", "flight"] if "flight" in fl else ["scenario", "method"]
    for key, g in (fl.groupby(by, sort=True) if on_col is not None else []):
        scn, meth, flight = (*key, "") if len(key) == 2 else key
        off_all = g[on_col[g.index] == "false"].set_index("seed")
        arms = g[on_col[g.index] == "true"]
        for who, on_all in arms.groupby(_replanner_kind(arms), sort=True):
            rows += _pair(scn, meth, who, on_all.set_index("seed"), off_all, disagree, agree, flight)
    if rows:
        out += _table(["scenario", "method", "flight", "replanner", "seeds", "satisfied (on)", "satisfied (off)",
                       "flown robustness (on)", "flown robustness (off)", "median difference [95 % CI]",
                       "better / same / worse", "recovered / lost", "triggers", "replanned",
                       "slowest trigger (ms)"], rows) + [""]
    return out


def _replanner_kind(rows: pd.DataFrame) -> pd.Series:
    """Which replanner flew a row: the paper's (every checked segment, no hold) or ours (the defaults)."""
    acc = rows["p_flight_replanner_accept"].astype(str) if "p_flight_replanner_accept" in rows else \
        pd.Series("always", index=rows.index)
    hold = numeric(rows, "p_flight_replanner_hold_force_N")
    return pd.Series([f"accept={a}, " + (f"hold {h:g} N" if h == h else "no hold") for a, h in zip(acc, hold)],
                     index=rows.index)


def _pair(scn: str, meth: str, who: str, on: pd.DataFrame, off: pd.DataFrame, disagree: list[str],
          agree: list[str], flight: str = "") -> list[list[str]]:
    """One table row (and one sentence) for the flights of one replanner against the same seeds flown without."""
    seeds = sorted(set(on.index) & set(off.index))
    if not seeds:
        return []
    on, off = on.loc[seeds], off.loc[seeds]
    ok_on, ok_off = succeeded(on, "flown_success"), succeeded(off, "flown_success")
    r_on, r_off = numeric(on, "flown_robustness"), numeric(off, "flown_robustness")
    d = (r_on - r_off).to_numpy(float)
    lo, hi = _paired_ci(d)
    better, worse = int((d > SAME_M).sum()), int((d < -SAME_M).sum())
    rescued = int((ok_on & ~ok_off).sum())
    lost = int((~ok_on & ok_off).sum())
    row = [scn, meth, flight, who, str(len(seeds)), f"{int(ok_on.sum())}/{len(seeds)}", f"{int(ok_off.sum())}/{len(seeds)}",
           _f(float(r_on.median()), "{:+.3f}"), _f(float(r_off.median()), "{:+.3f}"),
           f"{np.median(d):+.3f} [{lo:+.3f}, {hi:+.3f}]", f"{better} / {len(seeds) - better - worse} / {worse}",
           f"{rescued} / {lost}", _f(float(numeric(on, "n_triggers").sum()), "{:.0f}"),
           _f(float(numeric(on, "n_replanned").sum()), "{:.0f}"),
           _f(float(numeric(on, "replan_latency_max_ms").max()), "{:.0f}")]
    failed_off = int((~ok_off).sum())
    holds = ok_on.sum() >= ok_off.sum() and np.median(d) >= 0
    kind = {"random_pushes": "pushes", "random_dropouts": "link dropouts"}.get(flight, "disturbances")
    what = (f"On {scn} / {meth} with {kind} (`flight={flight}`) and the replanner {who}, over {len(seeds)} "
            f"seeded flights, {int(ok_on.sum())} "
            f"satisfy the mission with the replanner on and {int(ok_off.sum())} with it off; the median paired "
            f"difference of flown robustness is {np.median(d):+.3f} m (95 % CI [{lo:+.3f}, {hi:+.3f}]), {better} "
            f"better, {worse} worse")
    if failed_off == 0:
        (agree if lost == 0 and worse == 0 else disagree).append(
            f"{what}. The controller alone never failed on these {kind}, so the paper's claim that replanning "
            f"recovers the mission is not tested here; the replanner " +
            ("did no harm." if lost == 0 and worse == 0 else
             f"lost {lost} flight(s) and made {worse} worse." if lost else f"made {worse} flight(s) worse."))
    elif holds and rescued > 0:
        d_fail = d[(~ok_off).to_numpy(bool)]
        agree.append(f"{what}. It recovered {rescued} of the {failed_off} flights the controller alone failed and "
                     f"raised the flown robustness in {int((d_fail > SAME_M).sum())} of them (median difference "
                     f"{np.median(d_fail):+.3f} m there), as the paper claims" +
                     (f"; it lost {lost} flight(s) the controller alone kept." if lost else "."))
    else:
        disagree.append(f"{what}. It recovered {rescued} of the {failed_off} flights the controller alone failed "
                        f"and lost {lost}: the paper's claim that replanning recovers the mission does not hold.")
    return [row]


def readme_block(text: str) -> str:
    """claims.md without its title, its headings one level down (they sit under the README's Results)."""
    body = text.split("\n", 1)[1].lstrip()
    body = "\n".join("#" + line if line.startswith("##") else line for line in body.split("\n"))
    return f"{BEGIN}\n{body}{END}"


def splice(readme: str, claims: str) -> str:
    """The README with its claims block replaced by ``claims`` (without the file's title)."""
    if BEGIN not in readme or END not in readme:
        raise ValueError(f"the README has no {BEGIN} ... {END} block")
    head, rest = readme.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    return head + readme_block(claims) + tail


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description="the README's result numbers, from runs.csv")
    ap.add_argument("results", nargs="?", default="results")
    ap.add_argument("--readme", default=None, help="also copy the claims into this README's claims block")
    a = ap.parse_args(argv)
    try:
        df, seeds = load(a.results)
    except (OSError, pd.errors.EmptyDataError) as e:
        print(f"claims: error: {a.results}: {e}", file=sys.stderr)
        return 2
    text = compute(df, seeds)
    atomic_write_text(Path(a.results) / "claims.md", text)
    print(f"claims: wrote {Path(a.results) / 'claims.md'}")
    if a.readme:
        try:
            new = splice(Path(a.readme).read_text(), text)
        except (OSError, ValueError) as e:
            print(f"claims: error: {e}", file=sys.stderr)
            return 2
        atomic_write_text(a.readme, new)
        print(f"claims: updated {a.readme}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
