"""towerbench.api: the README's example runs as written, and goes through the CLI's code paths."""

import json
import os
import re
import sys

import pytest

from conftest import ROOT
from forked import run_py

pytestmark = pytest.mark.slow


def _readme_examples() -> list[str]:
    """Every python block of the README (they are all in its Python API section)."""
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    section = text[text.index("## Python API"):text.index("## Looking at a run")]
    assert len(blocks) == len(re.findall(r"```python\n(.*?)```", section, flags=re.S)) == 2
    return blocks


def test_the_readme_examples_run_and_save_the_run_the_cli_would_make(tmp_path):
    proc = run_py([sys.executable, "-c", _readme_examples()[0]], cwd=tmp_path, capture_output=True, text=True,
                  timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert "success=True" in proc.stdout
    assert "method.lazy must be true or false (got 'false')" in proc.stdout
    (result,) = (tmp_path / "runs" / "api").rglob("result.json")
    row = json.loads(result.read_text())
    assert row["success"] and row["flight_status"] == "flown"
    assert row["p_scenario_delta_min"] == 3.0
    assert row["overrides"] == "flight=nominal,scenario.params.delta_min=3.0"
    # the CLI, given the same choices, finds that very run: same config hash, whole checksums
    cli = run_py([sys.executable, "-m", "towerbench", "scenario=power_tower_2d4t_short", "method=stl", "seed=0",
                  "scenario.params.delta_min=3.0", "flight=nominal", f"runs_dir={tmp_path / 'runs' / 'api'}"],
                 cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert cli.returncode == 0, cli.stderr
    assert f"cached (same config, force=true to repeat): solved -> {result.parent}" in cli.stdout
    collect = run_py([sys.executable, "-m", "towerbench.collect", str(tmp_path / "runs"), "--out",
                      str(tmp_path / "tables")], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert collect.returncode == 0 and "skip" not in collect.stderr.lower(), collect.stderr
    # the second example (a mission scored, a saved run loaded) runs beside the first one's runs, as a reader would
    proc = run_py([sys.executable, "-c", _readme_examples()[1]], cwd=tmp_path, capture_output=True, text=True,
                  timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert "Scenario('power_tower_2d4t_short': 2 drones, 4 targets, 6 obstacles" in proc.stdout
    assert "Score(robustness=+" in proc.stdout and "satisfied=True" in proc.stdout
    assert "power_tower_2d4t_short" in proc.stdout.splitlines()[-1] or "solved" in proc.stdout


def test_bad_choices_are_the_clis_errors():
    import towerbench.api as tb

    with pytest.raises(ValueError, match=r"scenario.params.T must be a finite number > 0 \(got -3.0\)"):
        tb.scenario("power_tower_2d4t_short", **{"params.T": -3})
    with pytest.raises(ValueError, match=r"scenario=no_such_tower: no such scenario; options: power_tower_2d4t, "):
        tb.plan("no_such_tower")
    with pytest.raises(ValueError, match=r"method=stll: no such method \(did you mean stl or stl_milp\?\)"):
        tb.plan("power_tower_2d4t_short", method="stll")  # the CLI's words for the CLI's mistakes
    with pytest.raises(ValueError, match="seed must be an integer"):
        tb.plan("power_tower_2d4t_short", seed=-1)


def test_a_mission_of_your_own_is_planned_and_named_in_the_row():
    import towerbench.api as tb

    mission = dict(tb.scenario("power_tower_2d4t_short").mission_text)
    mission["reach_tr1"] = "F[0,11](G[0,2](in(tr1)))"
    res = tb.plan("power_tower_2d4t_short", mission=mission)
    assert res.scenario.mission_text == mission and any(a.startswith("++scenario.mission=") for a in res.args)
    m = res.metrics
    assert m["success"] and m["runtime_s"] == res.runtime_s > 0 and m["robustness_reach_tr1"] > 0
    plain = tb.plan("power_tower_2d4t_short")
    assert plain.metrics["config_hash"] != m["config_hash"]  # another mission, another run directory
    # the scenario's own mission asks for 1 s in tr1; the score of this plan under it is another number
    assert tb.robustness(res.scenario, res).robustness == pytest.approx(m["robustness"], abs=1e-12)
    with pytest.raises(ValueError, match="mission must be a formula or a mapping"):
        tb.plan("power_tower_2d4t_short", mission={"a": 3})
    with pytest.raises(ValueError, match=r"scenario.mission.reach_tr1: .*no_such_target"):
        tb.plan("power_tower_2d4t_short", mission={**mission, "reach_tr1": "F[0,11](in(no_such_target))"})


def test_robustness_of_a_saved_run_is_the_rows_and_a_resampled_log_scores_alike(tmp_path):
    import numpy as np
    import pandas as pd

    import towerbench.api as tb
    from towerbench.harness.rundir import read_row

    rows = tb.load(ROOT / "results")
    pick = rows[(rows.scenario == "power_tower_2d4t") & (rows.method == "stl") & rows.flight.isna()].iloc[0]
    run = ROOT / "results" / pick["run_dir"]
    row = read_row(run)
    score = tb.robustness("power_tower_2d4t", run / "trajectory.csv")  # 9 digits: the row's value to 1e-7
    assert score.robustness == pytest.approx(row["robustness"], abs=1e-7)
    assert set(score.parts) == {k[len("robustness_"):] for k in row if k.startswith("robustness_")}
    for name, rho in score.parts.items():
        assert rho == pytest.approx(row[f"robustness_{name}"], abs=1e-7), name
    # the same positions at 100 Hz (linear between the 20 Hz samples) score the same on the Ts grid
    traj = pd.read_csv(run / "trajectory.csv")
    fine = np.round(np.arange(0.0, 60.0 + 1e-9, 0.01), 6)
    log = pd.concat([pd.DataFrame({"t": fine, "drone": d, **{c: np.interp(fine, g.t, g[c]) for c in "xyz"}})
                     for d, g in traj.groupby("drone")])
    assert tb.robustness("power_tower_2d4t", log).robustness == pytest.approx(score.robustness, abs=1e-9)
    with pytest.raises(ValueError, match=r"drone 1 covers t in \[0, 30\] s; the mission needs \[0, 60\] s"):
        tb.robustness("power_tower_2d4t", log[log.t <= 30])
    with pytest.raises(ValueError, match=r"has drones \[1\]; power_tower_2d4t has drones 1..2"):
        tb.robustness("power_tower_2d4t", log[log.drone == 1])
    with pytest.raises(ValueError, match="lacks the columns z"):
        tb.robustness("power_tower_2d4t", log.drop(columns="z"))


def test_load_reads_results_runs_and_refuses_what_is_not_rows(tmp_path):
    import towerbench.api as tb

    committed = tb.load(ROOT / "results")
    assert len(committed) == len(tb.load(ROOT / "results" / "runs.csv")) > 100
    with pytest.raises(ValueError, match="no run found"):
        tb.load(tmp_path)
    bad = tmp_path / "runs.csv"
    bad.write_text("scenario,method,seed,status,success,colour\na,b,0,solved,True,red\n")
    with pytest.raises(ValueError, match="columns not in the schema: colour"):
        tb.load(bad)
    with pytest.raises(ValueError, match="no such file or folder"):
        tb.load(tmp_path / "nowhere")


def test_lists_and_the_one_screen_repr():
    import towerbench.api as tb

    for listed, group in ((tb.scenarios(), "scenario"), (tb.methods(), "method"), (tb.flights(), "flight")):
        assert set(listed) == {p.stem for p in (ROOT / "conf" / group).glob("*.yaml")}
        assert all(listed.values())
    text = repr(tb.scenario("power_tower_4d8t"))
    assert "\n" not in text and len(text) < 300 and "4 drones, 8 targets" in text and "(" in text


def test_a_planner_and_a_scenario_of_ones_own_from_python_are_the_clis_runs(tmp_path, monkeypatch):
    """conf=: one's own config folders, as hydra.searchpath is to the CLI (the example planner, a scenario file)."""
    import towerbench.api as tb

    example = ROOT / "examples" / "waypoints"
    monkeypatch.syspath_prepend(str(example))
    mine = tmp_path / "mine" / "scenario"
    mine.mkdir(parents=True)
    (mine / "short_copy.yaml").write_text("defaults:\n  - power_tower_2d4t_short\n  - _self_\nname: short_copy\n")
    res = tb.plan("short_copy", method="waypoints", conf=[example / "conf", tmp_path / "mine"])
    assert res.scenario.name == "short_copy" and res.cfg.method.name == "waypoints"
    assert res.args[0] == f"hydra.searchpath=[file://{example / 'conf'},file://{tmp_path / 'mine'}]"
    assert res.variant == ""  # the search path is where configs are found, not a variant of the run
    assert tb.scenario("short_copy", conf=tmp_path / "mine").to_json() == res.scenario.to_json()
    run = res.save(tmp_path / "runs")
    cli = run_py([sys.executable, "-m", "towerbench", *res.args, f"runs_dir={tmp_path / 'runs'}"], cwd=tmp_path,
                 capture_output=True, text=True, timeout=300, env={**os.environ, "PYTHONPATH": str(example)})
    assert cli.returncode in (0, 3), cli.stderr
    assert f"cached (same config, force=true to repeat)" in cli.stdout and str(run) in cli.stdout
    with pytest.raises(ValueError, match=r"conf must be a folder or a list of folders of configs \(got .*nowhere"):
        tb.plan("short_copy", conf=tmp_path / "nowhere")
    with pytest.raises(ValueError, match=r"scenario=short_copy: no such scenario"):
        tb.plan("short_copy")  # without its folder
