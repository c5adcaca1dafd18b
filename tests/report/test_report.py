"""towerbench.report: one self-contained page of any sweep, loaded in headless Chromium like the viewer."""

import json
import re
import sys

import pytest

from browser import RECORDER, chromium
from conftest import ROOT, TEST_CONF
from forked import run_py



def _run(*args, cwd=ROOT, env=None):
    import os

    return run_py([sys.executable, *args], cwd=cwd, capture_output=True, text=True, timeout=600,
                  env={**os.environ, **(env or {})})


def _rows(page: str) -> list[dict]:
    return json.loads(re.search(r"<script type='application/json' id='rows'>(.*?)</script>", page, re.S).group(1))


def test_the_committed_sweep_is_one_page_with_every_run_and_its_failed_checks(tmp_path):
    out = tmp_path / "report.html"
    proc = _run("-m", "towerbench.report", str(ROOT / "results"), "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    page = out.read_text()
    assert "<script src=" not in page and "plotly.js v" in page  # offline: plotly.js is inlined, once
    assert page.count("plotly.js v") == 1
    rows = _rows(page)
    committed = [r for r in open(ROOT / "results" / "runs.csv")][1:]
    assert len(rows) == len(committed) == 143
    bad = [r for r in rows if not r["success"]]
    assert bad and all(r["failed"] for r in bad) and all(not r["failed"] for r in rows if r["success"])
    assert {"stl_satisfied"} & {c for r in bad for c in r["failed"].split(", ")}
    for title in ("Success rate", "Distribution: plan time (s)", "Distribution: exact robustness",
                  "Distribution: energy proxy", "Distribution: path length (m)", "Distribution: min clearance (m)",
                  "Against p_method_energy_weight", "Against p_scenario_n_drones"):
        assert f"<h2>{title}" in page, title
    groups = dict(re.findall(r"<tr class='[a-z]*'><td class='l'>([^<]+)</td><td>\d+</td><td>([^<]+)</td>", page))
    assert groups["power_tower_2d4t / stl"] == "10/10 (100 %)" and groups["power_tower_2d4t / rrtstar"] == "20/20 (100 %)"
    assert groups["power_tower_4d8t / stl_milp"] == "1/2 (50 %)"  # the time-limit run: counted, never a gap


def test_a_sweep_of_your_own_gets_anytime_curves_and_linked_views(tmp_path):
    runs = tmp_path / "runs"
    env = {"PYTHONPATH": str(ROOT / "tests")}
    for method in ("claiming_hover", "hover"):
        proc = _run("-m", "towerbench", "--config-dir", str(TEST_CONF), "scenario=power_tower_2d4t_short",
                    f"method={method}", f"runs_dir={runs}", env=env)
        assert proc.returncode in (0, 3), proc.stderr
    (run_dir,) = (runs / "power_tower_2d4t_short" / "claiming_hover").glob("seed0-*")
    view = _run("-m", "paper_figs.view", str(run_dir))
    assert view.returncode == 0, view.stderr
    out = tmp_path / "pages" / "report.html"
    proc = _run("-m", "towerbench.report", str(runs), "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    page = out.read_text()
    # one plot per quantity claiming_hover reported (report_anytime and PlanResult.progress)
    for what in ("claimed robustness", "best cost so far", "proven bound of the robustness",
                 "largest constraint violation of the iterate"):
        assert f"<h2>Anytime: {what} over time" in page, what
    rows = {r["method"]: r for r in _rows(page)}
    assert rows["claiming_hover"]["view"] == "../runs/power_tower_2d4t_short/claiming_hover/" + run_dir.name + \
        "/figures/view.html"
    assert rows["hover"]["view"] == ""  # no view was made of it: no link
    assert (out.parent / rows["claiming_hover"]["view"]).is_file()


def test_an_empty_missing_or_foreign_input_is_one_line_and_nothing_written(tmp_path):
    out = tmp_path / "report.html"
    for src, message in ((tmp_path / "empty", "no run found"), (tmp_path / "nowhere", "no such file or folder"),
                         (tmp_path / "foreign.csv", "not a towerbench runs.csv")):
        if src.name == "empty":
            src.mkdir()
        if src.suffix == ".csv":
            src.write_text("a,b\n1,2\n")
        proc = _run("-m", "towerbench.report", str(src), "--out", str(out))
        assert proc.returncode == 2 and message in proc.stderr, proc.stderr
        assert len(proc.stderr.strip().splitlines()) == 1
        assert not out.exists()


def test_the_page_loads_in_chromium_without_errors_and_draws_its_plots(tmp_path):
    out = tmp_path / "report.html"
    assert _run("-m", "towerbench.report", str(ROOT / "results"), "--out", str(out)).returncode == 0
    page = tmp_path / "page.html"
    page.write_text(out.read_text().replace("<head>", "<head>" + RECORDER, 1))
    dom = chromium(tmp_path, page.as_uri(), "--dump-dom")
    assert dom.returncode == 0, dom.stderr[-2000:]
    html_tag = re.search(r"<html[^>]*>", dom.stdout).group(0)
    assert "data-errors" not in html_tag, html_tag
    shown = re.sub(r"<script.*?</script>", "", dom.stdout, flags=re.S)
    plots = len(re.findall(r"<h2>(Success|Distribution|Against|Anytime)", shown))
    assert shown.count('class="main-svg"') >= plots >= 8  # plotly drew every plot
    runs_table = shown[shown.index('id="runs-body"'):]
    assert len(re.findall(r"<tr class=", runs_table)) == 143  # the table script filled every run in
    assert "143 of 143 runs" in shown
