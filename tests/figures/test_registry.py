"""Figures register themselves (a name, the rows they need, how they draw); make_all draws every one whose
rows exist and names each one it skips with the reason."""

import shutil
import sys

import pandas as pd

from conftest import ROOT
from forked import run_py
from paper_figs.registry import REGISTRY, Rows, discover, figure

PAPER_FIGURES = {"fig03_scene_stl.png", "fig04_scene_stl_4d8t.png", "fig05_scene_stl_energy.png",
                 "fig06_disturbances.png", "fig06b_disturbances_hold.png", "fig07_power.png", "fig08_scene_rrtstar.png",
                 "fig08b_states_rrtstar.png", "fig10_states_stl.png", "fig11_states_stl_energy.png",
                 "fig12_tracking.png", "fig_distributions.png", "fig_energy_tradeoff.png", "fleet_2d4t.gif"}
SWEEP_FIGURES = {"sweep_success.png", "sweep_distributions.png"}  # any sweep's
SUITE_FIGURES = {"suite_difficulty.png"}  # any suite's (tests/harness/test_suite.py draws it)


def test_every_paper_figure_is_registered_once_by_its_own_module():
    entries = discover()
    assert {e.name for e in entries} == PAPER_FIGURES | SWEEP_FIGURES | SUITE_FIGURES
    assert all(e.needs for e in entries)
    assert {e.draw.__module__ for e in entries} >= {"paper_figs.fig_scene", "paper_figs.fig_states", "paper_figs.animate"}


def test_a_second_figure_of_one_name_is_refused():
    import pytest

    @figure("test_only_figure.png", "needs nothing")
    def one(rows):
        return None

    try:
        with pytest.raises(ValueError, match="registered twice"):
            @figure("test_only_figure.png", "needs nothing")
            def other(rows):
                return None
    finally:
        REGISTRY.pop("test_only_figure.png")


def test_a_figure_whose_rows_are_missing_is_skipped_with_its_reason(tmp_path):
    """Only the 2d4t / stl rows: its scene and states figures are drawn, every other figure is named as skipped."""
    copy = tmp_path / "results"
    shutil.copytree(ROOT / "results", copy, ignore=shutil.ignore_patterns("figures", "ladder"))
    df = pd.read_csv(copy / "runs.csv")
    keep = df[(df["scenario"] == "power_tower_2d4t") & (df["method"] == "stl") & df["flight"].isna()]
    keep.to_csv(copy / "runs.csv", index=False)
    rows = Rows(keep, copy)
    assert rows.pick_run("power_tower_2d4t", "stl") is not None and rows.pick_run("power_tower_4d8t", "stl") is None
    proc = run_py([sys.executable, "-m", "paper_figs.make_all", str(copy)], cwd=ROOT, capture_output=True,
                  text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    made = {p.name for p in (copy / "figures").iterdir()}
    assert made == {"fig03_scene_stl.png", "fig10_states_stl.png", "fig_distributions.png"} | SWEEP_FIGURES
    assert "skipped fig07_power.png (needs successful power_tower_2d4t_ea runs of stl, stl_energy)" in proc.stderr
    assert "skipped fleet_2d4t.gif (needs `towerbench experiment=flight`)" in proc.stderr
    skipped = {line.split("skipped ")[1].split(" ")[0] for line in proc.stderr.splitlines() if "skipped" in line}
    assert skipped == (PAPER_FIGURES | SUITE_FIGURES) - made
    assert "skipped suite_difficulty.png (rows of a problem suite (towerbench.suite))" in proc.stderr
