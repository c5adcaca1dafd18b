"""Issue 28's low findings, each through a public entry point: options refused before anything runs, no
callable but a method or a scenario builder, nothing planned read from the environment, one-line errors for
an output path under a file, a raw line break in a variant, the API's mapping arguments."""

import sqlite3
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from conftest import ROOT, tool_in_process, towerbench_cli

SHORT = "scenario=power_tower_2d4t_short"
RUN = next((ROOT / "results" / "runs" / "power_tower_2d4t" / "stl").glob("seed0-*"))


def _py(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", *map(str, args)], cwd=cwd, capture_output=True, text=True,
                          timeout=300)


@pytest.mark.parametrize("override,message", [
    ("method.mumps_pivot_order=9", "method.mumps_pivot_order must be an integer in [0, 7] (got 9)"),
    ("method.print_level=13", "method.print_level must be an integer in [0, 12] (got 13)"),
    ("method.tol=0", "method.tol must be a finite number > 0 (got 0.0)"),
    ("method.mu_strategy=fast", "method.mu_strategy must be 'adaptive' or 'monotone' (got 'fast')"),
])
def test_ipopt_options_are_refused_before_anything_runs(tmp_path, override, message, capfd, monkeypatch):
    # one case as a fresh process; the others through main() in this one
    code, _, err = towerbench_cli(override == "method.mumps_pivot_order=9", capfd, monkeypatch, SHORT, override,
                                  f"runs_dir={tmp_path}")
    assert code == 2 and err.strip() == f"towerbench: error: {message}"
    assert not list(tmp_path.rglob("result.json"))


@pytest.mark.parametrize("override,message", [
    ("method._target_=subprocess.call", "method._target_ 'subprocess.call' is no method"),
    ("scenario._target_=subprocess.call", "scenario._target_ 'subprocess.call' is no scenario builder"),
    ("scenario._target_=os.system", "scenario._target_ 'os.system' is no scenario builder"),
])
def test_a_target_must_be_a_method_or_a_scenario_builder(tmp_path, override, message, capfd, monkeypatch):
    witness = tmp_path / "pwned"
    # one case as a fresh process; the others through main() in this one
    code, _, err = towerbench_cli(override == "method._target_=subprocess.call", capfd, monkeypatch, SHORT, override,
                                  f"+{override.split('.')[0]}.args=[touch,{witness}]", f"runs_dir={tmp_path / 'runs'}")
    assert code == 2 and message in err
    assert not witness.exists()  # the callable was never called


@pytest.mark.parametrize("override", ["scenario.description='${oc.env:HOME}'", "method.linear_solver=${oc.env:HOME}",
                                      "flight=nominal flight.name='${oc.env:PATH}'"])
def test_nothing_planned_is_read_from_the_environment(tmp_path, override, capfd, monkeypatch):
    # one case as a fresh process; the others through main() in this one
    code, _, err = towerbench_cli(override.startswith("flight="), capfd, monkeypatch, SHORT, *override.split(" "),
                                  f"runs_dir={tmp_path}")
    assert code == 2 and "may not read the environment" in err
    assert not list(tmp_path.rglob("config.yaml"))


@pytest.mark.parametrize("args", [
    ["towerbench.collect", ROOT / "results" / "runs", "--out", "{f}/x"],
    ["towerbench.export", RUN, "--format", "csv", "--out", "{f}/x"],
    ["towerbench.export_ompl", ROOT / "results" / "runs.csv", "--out", "{f}/x.log"],
    ["paper_figs.view", RUN, "--out", "{f}/x.html"],
    ["paper_figs.make_run_figs", RUN, "{f}/x"],
])
def test_an_output_path_under_a_file_is_one_line(tmp_path, args, capsys):
    f = tmp_path / "a_file"
    f.write_text("x")
    argv = [str(a).replace("{f}", str(f)) for a in args]
    if argv[0] == "towerbench.collect":  # one tool as a fresh process; the others' main() in this one
        proc = _py(*argv)
        code, err = proc.returncode, proc.stderr
    else:
        code, err = tool_in_process(capsys, *argv)
    assert code == 2 and "Traceback" not in err
    assert f"{f} is a file, not a folder" in err and len(err.strip().splitlines()) == 1
    assert f.read_text() == "x"


def test_a_line_break_in_a_variant_keeps_the_planner_arena_log_readable(tmp_path):
    df = pd.read_csv(ROOT / "results" / "runs.csv")
    df = df[df["scenario"] == "power_tower_2d4t_short"].copy()
    df.loc[df.index[0], "overrides"] = "method.note=two\nlines"
    csv = tmp_path / "runs.csv"
    df.to_csv(csv, index=False)
    log = tmp_path / "tb.log"
    assert _py("towerbench.export_ompl", csv, "--out", log).returncode == 0
    text = log.read_text()
    assert "[method.note=two lines]" in text and "two\nlines" not in text
    tool = Path(sys.executable).parent / "ompl_benchmark_statistics"
    db = tmp_path / "tb.db"
    proc = subprocess.run([sys.executable, str(tool), str(log), "-d", str(db)], capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr
    names = {r[0] for r in sqlite3.connect(db).execute("SELECT name FROM plannerConfigs")}
    assert any("method.note=two lines" in n for n in names)


def test_the_apis_mapping_arguments_refuse_a_string():
    import towerbench.api as tb

    with pytest.raises(ValueError, match=r"scenario_overrides must be a mapping .* \(got 'params.T=45'\)"):
        tb.plan("power_tower_2d4t_short", scenario_overrides="params.T=45")
