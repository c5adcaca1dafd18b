"""towerbench.api: the README's example runs as written, and goes through the CLI's code paths."""

import json
import re
import subprocess
import sys

import pytest

from conftest import ROOT

pytestmark = pytest.mark.slow


def _readme_example() -> str:
    text = (ROOT / "README.md").read_text()
    section = text[text.index("## Python API"):text.index("## Running")]
    (code,) = re.findall(r"```python\n(.*?)```", section, flags=re.S)
    return code


def test_the_readme_example_runs_and_saves_the_run_the_cli_would_make(tmp_path):
    proc = subprocess.run([sys.executable, "-c", _readme_example()], cwd=tmp_path, capture_output=True, text=True,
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
    cli = subprocess.run([sys.executable, "-m", "towerbench", "scenario=power_tower_2d4t_short", "method=stl", "seed=0",
                          "scenario.params.delta_min=3.0", "flight=nominal", f"runs_dir={tmp_path / 'runs' / 'api'}"],
                         cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert cli.returncode == 0, cli.stderr
    assert f"cached (same config, force=true to repeat): solved -> {result.parent}" in cli.stdout
    collect = subprocess.run([sys.executable, "-m", "towerbench.collect", str(tmp_path / "runs"), "--out",
                              str(tmp_path / "tables")], cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert collect.returncode == 0 and "skip" not in collect.stderr.lower(), collect.stderr


def test_bad_choices_are_the_clis_errors():
    import towerbench.api as tb

    with pytest.raises(ValueError, match=r"scenario.params.T must be a finite number > 0 \(got -3.0\)"):
        tb.scenario("power_tower_2d4t_short", **{"params.T": -3})
    with pytest.raises(ValueError, match="Could not find 'scenario/no_such_tower'"):
        tb.plan("no_such_tower")
    with pytest.raises(ValueError, match="seed must be an integer"):
        tb.plan("power_tower_2d4t_short", seed=-1)
