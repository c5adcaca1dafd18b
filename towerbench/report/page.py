"""Any sweep in a browser: ``python -m towerbench.report RUNS_DIR_OR_CSV --out report.html``.

One self-contained HTML page (plotly.js inlined once; it opens offline) of any set of rows, for
each group (scenario, method, variant):

- the success rate with its counts;
- the distributions of plan time, exact robustness, energy proxy, path length and clearance;
- success rate and median plan time against every variation column (a scenario or method
  parameter that takes several values in the rows, such as ``p_scenario_n_drones``);
- the anytime curves a method saved (``progress.csv``), one plot for each quantity some run gave:
  its claimed robustness, best cost, bound and iterate infeasibility over time, each point named
  by its seed and phase;
- a table of every run, sortable (click a heading) and filterable (the box above it), that
  names each failed check and links each run's 3-D view where ``python -m paper_figs.view``
  wrote one.

It reads rows as ``collect`` does (``load_rows``, as ``towerbench.api.load``: checksums verified, or a runs.csv)
and never plans. Exit 2, one line, for an empty, damaged or missing input.
"""

from __future__ import annotations

import html
import json
import os
from pathlib import Path

import numpy as np
import pandas as pd

from towerbench.metrics.checks import failed_checks
from towerbench.report.frame import numeric, read_progress, succeeded, variants

# (column, label) of the distributions
MEASURES = (("runtime_s", "plan time (s)"), ("robustness", "exact robustness"),
            ("energy_proxy_m2ps3", "energy proxy (m^2/s^3)"), ("path_length_m", "path length (m)"),
            ("min_clearance_m", "min clearance (m)"))
TABLE_COLUMNS = ("scenario", "method", "variant", "seed", "status", "success", "failed", "robustness", "runtime_s",
                 "energy_proxy_m2ps3", "path_length_m", "min_clearance_m", "min_separation_m")
_NOT_VARIATIONS = ("p_harness_timeout_s",)


def groups(df: pd.DataFrame) -> pd.Series:
    """Each row's group label: ``scenario / method`` (a suite's instance: ``suite NAME / method``) and its variant."""
    v = variants(df)
    where = df["scenario"].astype(str)
    if "suite" in df:
        where = where.where(df["suite"].isna(), "suite " + df["suite"].astype(str))
    base = where + " / " + df["method"].astype(str)
    return base.where(v == "", base + " [" + v + "]")


def variation_columns(df: pd.DataFrame, most: int = 40) -> list[str]:
    """The parameter columns that take several values (at most ``most``) among one method's rows: a variation.

    A method option that only one method has is no variation of the others; numbers first.
    """
    out = []
    for c in df.columns:
        if not c.startswith(("p_scenario_", "p_method_", "suite_", "var_")) or c in _NOT_VARIATIONS:
            continue
        per_method = df.groupby("method")[c].agg(lambda s: s.dropna().astype(str).nunique())
        if per_method.max() > 1 and df[c].dropna().astype(str).nunique() <= most:
            out.append(c)
    return sorted(out, key=lambda c: (numeric(df, c).isna().all(), c))


def _progress(root: Path, df: pd.DataFrame) -> dict[str, list[pd.DataFrame]]:
    """{group: [progress table per run]} of the runs that saved one (``read_progress``)."""
    out: dict[str, list[pd.DataFrame]] = {}
    if "run_dir" not in df:
        return out
    for label, row in zip(groups(df), df.to_dict("records")):
        t = read_progress(root, row)
        if t is not None and len(t):
            out.setdefault(label, []).append(t.assign(_seed=row.get("seed")))
    return out


# the anytime plots: (column of progress.csv, axis title), one plot for each that some run gave
ANYTIME_PLOTS = (("claimed_robustness", "claimed robustness (the method's own)"),
                 ("best_cost", "best cost so far (the method's own objective)"),
                 ("bound", "proven bound of the robustness (the method's own)"),
                 ("infeasibility", "largest constraint violation of the iterate"))


def figures(df: pd.DataFrame, root: Path) -> list[tuple[str, object]]:
    """(title, plotly Figure) of every plot of the page."""
    import plotly.graph_objects as go

    df = df.copy().assign(_group=groups(df), _ok=succeeded(df))
    out = []
    summary = df.groupby("_group", sort=True).agg(n=("_ok", "size"), ok=("_ok", "sum"))
    rate = 100.0 * summary["ok"] / summary["n"]
    tall = dict(height=140 + 22 * len(summary), margin=dict(l=10, r=10, t=30, b=40),
                yaxis=dict(automargin=True, autorange="reversed", tickfont=dict(size=10)))
    out.append(("Success rate", go.Figure(
        go.Bar(y=list(summary.index), x=list(rate), orientation="h",
               text=[f"{o}/{n}" for o, n in zip(summary["ok"], summary["n"])], textposition="outside",
               hovertemplate="%{y}<br>%{x:.0f} %% (%{text})<extra></extra>"),
        layout=dict(xaxis=dict(title="checked solutions (%)", range=[0, 115]), **tall))))
    for col, label in MEASURES:
        vals = numeric(df, col)
        if vals.notna().sum() == 0:
            continue
        fig = go.Figure(layout=dict(xaxis=dict(title=label), showlegend=False, **tall))
        for g, sub in df.groupby("_group", sort=True):
            fig.add_trace(go.Box(x=list(numeric(sub, col)), name=g, orientation="h", boxpoints="all", jitter=0.3,
                                 pointpos=0, text=[f"seed {s}" for s in sub["seed"]],
                                 hovertemplate="%{text}: %{x}<extra></extra>"))
        out.append((f"Distribution: {label}", fig))
    for var in variation_columns(df):
        x_num = numeric(df, var)
        x = x_num if x_num.notna().all() else df[var].astype(str)
        fig = go.Figure(layout=dict(xaxis=dict(title=var), yaxis=dict(title="checked solutions (%)", range=[0, 105]),
                                    yaxis2=dict(title="median plan time (s)", overlaying="y", side="right",
                                                type="log"), height=420))
        for m, sub in df.assign(_x=x).groupby("method", sort=True):
            per = sub.groupby("_x").agg(ok=("_ok", "mean"), t=("runtime_s", "median"), n=("_ok", "size"))
            fig.add_trace(go.Scatter(x=list(per.index), y=list(100 * per["ok"]), mode="lines+markers",
                                     name=f"{m}: success", text=[f"n={n}" for n in per["n"]]))
            fig.add_trace(go.Scatter(x=list(per.index), y=list(per["t"]), mode="lines+markers", yaxis="y2",
                                     line=dict(dash="dot"), name=f"{m}: median time"))
        out.append((f"Against {var}", fig))
    curves = _progress(root, df)
    import plotly.colors

    palette = plotly.colors.qualitative.Plotly
    for col, label in ANYTIME_PLOTS:
        some = {g: [t[t[col].notna()] for t in tables] for g, tables in sorted(curves.items())}
        some = {g: [t for t in tables if len(t)] for g, tables in some.items()}
        some = {g: tables for g, tables in some.items() if tables}
        if not some:
            continue
        fig = go.Figure(layout=dict(xaxis=dict(title="time since plan() began (s)"), yaxis=dict(title=label),
                                    height=420))
        for g, tables in some.items():
            color = palette[sorted(curves).index(g) % len(palette)]  # one colour per group, whatever the runs
            for k, t in enumerate(tables):
                fig.add_trace(go.Scatter(
                    x=list(t["time_s"]), y=list(t[col]), mode="lines+markers", line=dict(shape="hv", color=color),
                    marker=dict(color=color, size=4), name=g,
                    legendgroup=g, showlegend=k == 0, text=[f"seed {s}: {p}" for s, p in zip(t["_seed"], t["phase"])],
                    hovertemplate="%{text}<br>%{x:.3f} s: %{y}<extra></extra>"))
        out.append((f"Anytime: {label.split(' (')[0]} over time", fig))
    return out


def table_rows(df: pd.DataFrame, root: Path, out_dir: Path) -> list[dict]:
    """The runs table: one dict per row, the failed checks named, and the link to the run's 3-D view if it exists."""
    rows = []
    var = variants(df)
    for (_, r), v in zip(df.iterrows(), var):
        d = r.to_dict()
        item = {c: d.get(c) for c in TABLE_COLUMNS if c not in ("variant", "failed")}
        item["variant"] = v
        item["failed"] = ", ".join(failed_checks(d))
        item["success"] = bool(succeeded(pd.DataFrame([d])).iloc[0])
        view = root / str(d.get("run_dir", "")) / "figures" / "view.html" if isinstance(d.get("run_dir"), str) else None
        item["view"] = os.path.relpath(view, out_dir) if view is not None and view.is_file() else ""
        rows.append({k: (None if isinstance(x, float) and not np.isfinite(x) else x) for k, x in item.items()})
    return rows


_STYLE = """
body{font-family:system-ui,sans-serif;margin:1.5em;color:#222}h1{font-size:1.4em}h2{font-size:1.1em;margin-top:2em}
table{border-collapse:collapse;font-size:12px}th,td{border:1px solid #ccc;padding:2px 6px;text-align:right}
th{cursor:pointer;background:#f3f3f3;position:sticky;top:0}td.l,th.l{text-align:left}tr.bad td{background:#fff3f3}
#filter{width:40em;margin:0.5em 0;padding:3px}.plot{max-width:1100px}
"""

_SCRIPT = """
(function(){
  var rows = JSON.parse(document.getElementById('rows').textContent);
  var cols = JSON.parse(document.getElementById('cols').textContent);
  var body = document.getElementById('runs-body'), box = document.getElementById('filter');
  var key = null, asc = true;
  function cell(r, c){
    var v = r[c];
    if (c === 'view') return v ? '<a href="' + encodeURI(v) + '">3-D</a>' : '';
    if (v === null || v === undefined) return '';
    if (typeof v === 'number') return Math.abs(v) >= 1000 || Number.isInteger(v) ? String(v) : v.toPrecision(4);
    return String(v).replace(/[&<>]/g, function(ch){return {'&':'&amp;','<':'&lt;','>':'&gt;'}[ch];});
  }
  function draw(){
    var q = box.value.toLowerCase().split(/\\s+/).filter(Boolean);
    var shown = rows.filter(function(r){
      var text = cols.map(function(c){return String(r[c] === null ? '' : r[c]);}).join(' ').toLowerCase();
      return q.every(function(w){return text.indexOf(w) >= 0;});
    });
    if (key) shown.sort(function(a, b){
      var x = a[key], y = b[key];
      if (x === y) return 0; if (x === null) return 1; if (y === null) return -1;
      return (x < y ? -1 : 1) * (asc ? 1 : -1);
    });
    body.innerHTML = shown.map(function(r){
      return '<tr class="' + (r.success ? '' : 'bad') + '">' + cols.map(function(c){
        return '<td class="' + (typeof r[c] === 'number' ? '' : 'l') + '">' + cell(r, c) + '</td>';
      }).join('') + '</tr>';
    }).join('');
    document.getElementById('shown').textContent = shown.length + ' of ' + rows.length + ' runs';
  }
  Array.prototype.forEach.call(document.querySelectorAll('#runs th'), function(th){
    th.addEventListener('click', function(){
      var c = th.getAttribute('data-col'); asc = key === c ? !asc : true; key = c; draw();
    });
  });
  box.addEventListener('input', draw);
  draw();
})();
"""


def _groups_table(df: pd.DataFrame) -> str:
    """Per group: runs, checked solutions (the rate with its counts), median plan time and exact robustness."""
    d = df.assign(_group=groups(df), _ok=succeeded(df), _t=numeric(df, "runtime_s"), _r=numeric(df, "robustness"))
    lines = ["<table id='groups'><thead><tr><th class='l'>scenario / method [variant]</th><th>runs</th>"
             "<th>checked solutions</th><th>median plan time (s)</th><th>median exact robustness</th></tr></thead><tbody>"]
    for g, sub in d.groupby("_group", sort=True):
        ok, n = int(sub["_ok"].sum()), len(sub)
        t, r = sub["_t"].median(), sub["_r"].median()
        lines.append(f"<tr class='{'' if ok == n else 'bad'}'><td class='l'>{html.escape(g)}</td><td>{n}</td>"
                     f"<td>{ok}/{n} ({100 * ok / n:.0f} %)</td><td>{'' if pd.isna(t) else f'{t:.3g}'}</td>"
                     f"<td>{'' if pd.isna(r) else f'{r:+.3f}'}</td></tr>")
    return "<h2>Groups</h2>" + "".join(lines) + "</tbody></table>"


def render(df: pd.DataFrame, root: Path, out: Path, title: str) -> str:
    """The page's HTML."""
    import plotly.io as pio
    from plotly.offline import get_plotlyjs

    plots = figures(df, root)
    ok = int(succeeded(df).sum())
    parts = [f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>",
             f"<style>{_STYLE}</style><script>{get_plotlyjs()}</script></head><body>",
             f"<h1>{html.escape(title)}</h1>",
             f"<p>{len(df)} runs, {ok} checked solutions, {groups(df).nunique()} groups (scenario / method "
             f"[variant]). Every number is the harness's own check of each saved plan.</p>"]
    parts.append(_groups_table(df))
    for k, (name, fig) in enumerate(plots):
        parts.append(f"<h2>{html.escape(name)}</h2><div class='plot'>"
                     + pio.to_html(fig, include_plotlyjs=False, full_html=False, div_id=f"plot{k}") + "</div>")
    cols = [c for c in TABLE_COLUMNS] + ["view"]
    parts.append("<h2 id='runs-title'>Runs</h2><p>Click a heading to sort; type to filter (every word must match). "
                 "<span id='shown'></span></p><input id='filter' placeholder='filter, e.g. rrtstar separated'>")
    parts.append("<table id='runs'><thead><tr>" + "".join(
        f"<th data-col='{c}' class='{'l' if c in ('scenario', 'method', 'variant', 'status', 'failed', 'view') else ''}'>"
        f"{html.escape(c)}</th>" for c in cols) + "</tr></thead><tbody id='runs-body'></tbody></table>")
    data = json.dumps(table_rows(df, root, out.parent), default=str).replace("</", "<\\/")
    parts.append(f"<script type='application/json' id='rows'>{data}</script>")
    parts.append(f"<script type='application/json' id='cols'>{json.dumps(cols)}</script>")
    parts.append(f"<script>{_SCRIPT}</script></body></html>")
    return "".join(parts)


def main(argv: list[str] | None = None) -> int:
    import argparse
    import sys

    from towerbench.harness.io import atomic_write_text
    from towerbench.report.collect import load_rows

    ap = argparse.ArgumentParser(prog="python -m towerbench.report", description=__doc__.split("\n\n")[0])
    ap.add_argument("rows", help="a folder of run directories (runs), a results folder, or a runs.csv")
    ap.add_argument("--out", default="report.html", help="the HTML file to write (default report.html)")
    ap.add_argument("--title", default=None)
    args = ap.parse_args(argv)
    src = Path(args.rows)
    try:
        import warnings

        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            df = load_rows(src)
        for w in caught:
            print(f"report: warning: {w.message}", file=sys.stderr)
    except ValueError as e:
        print(f"report: error: {e}", file=sys.stderr)
        return 2
    root = src.parent if src.is_file() else src
    out = Path(args.out)
    try:
        atomic_write_text(out, render(df, root, out.resolve(), args.title or f"towerbench report: {src}"))
    except OSError as e:
        print(f"report: error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {out} ({len(df)} runs)")
    return 0
