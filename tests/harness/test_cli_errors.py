"""Bad input through the public entry points: a clear message, a non-zero exit, nothing lost."""

import json
import sys

import pytest

from conftest import ROOT, towerbench_cli
from forked import run_py


def _app(*args, cwd=ROOT):
    return run_py([sys.executable, "-m", "towerbench", *args], cwd=cwd, capture_output=True, text=True,
                  timeout=300)


@pytest.fixture()
def earlier_run(tmp_path):
    """A previous run directory at the path a bad run would write to."""
    run = tmp_path / "power_tower_2d4t" / "stl" / "seed0"
    run.mkdir(parents=True)
    (run / "result.json").write_text(json.dumps({"robustness": 0.5}))
    (run / "trajectory.csv").write_text("t,drone\n0,1\n")
    return tmp_path, _files(tmp_path)


def _files(root):
    return {str(p.relative_to(root)): p.read_bytes() for p in root.rglob("*") if p.is_file()}


@pytest.mark.parametrize("override, message", [
    ("scenario.params.Ts=-0.1", "scenario.params.Ts must be a finite number > 0 (got -0.1)"),
    ("scenario.params.Ts=0", "scenario.params.Ts must be a finite number > 0 (got 0.0)"),
    ("scenario.params.Ts=nan", "scenario.params.Ts must be a finite number > 0 (got nan)"),
    ("scenario.params.Ts=abc", "scenario.params.Ts must be a finite number > 0 (got 'abc')"),
    ("scenario.params.T=60.01", "T must be a whole multiple of Ts (got T = 60.01, Ts = 0.05)"),
    ("scenario.params.v_max=0", "scenario.params.v_max must be a finite number > 0 (got 0.0)"),
    ("scenario.params.a_max=inf", "scenario.params.a_max must be a finite number > 0 (got inf)"),
    ("scenario.params.delta_min=-3", "scenario.params.delta_min must be a finite number > 0 (got -3.0)"),
    ("scenario.params.c=0", "scenario.params.c must be a finite number > 0 (got 0.0)"),
    ("method.knot_dt=0.7", "method.knot_dt must divide the horizon T = 60.0 (got 0.7)"),
    # the generated windows of T = 40 end at 12.25 s, off the smooth stage's 0.5 s grid: which grid, and one that fits
    ("scenario.params.T=40", "scenario.mission: end of interval [0, 12.25] in F = 12.25 s is not on the "
                             "method.eval_dt = 0.5 s grid (stl evaluates the mission on method.eval_dt = 0.5 s in its "
                             "smooth stage); method.eval_dt=0.25 fits this mission"),
    ("+method.bogus=1", "method.bogus is not an option of STLPlanner (got 1; options: anytime, c, cruise_mps,"),
    ("seed=abc", "seed must be an integer in [0, 4294967295] (got 'abc')"),
    # issue 14: typed values, options checked before anything runs, no tracebacks
    ("method.lazy='false'", "method.lazy must be true or false (got 'false')"),
    ("scenario.params.v_max=true", "scenario.params.v_max must be a finite number > 0 (got True)"),
    ("scenario.params.v_max='3'", "scenario.params.v_max must be a finite number > 0 (got '3')"),
    ("method.max_iter=2.5", "method.max_iter must be an integer >= 1 (got 2.5)"),
    ("flight=nominal flight.replanner.enabled='false'", "flight.replanner.enabled must be true or false (got 'false')"),
    ("flight=nominal flight.replanner.enabled=maybe", "flight.replanner.enabled must be true or false (got 'maybe')"),
    ("method.linear_solver=bogus", "method.linear_solver = 'bogus' cannot be used by this IPOPT"),
    ("method=rrtstar seed=99999999999999999999", "seed must be an integer in [0, 4294967295] (got 99999999999999999999)"),
    ("seed=-1", "seed must be an integer in [0, 4294967295] (got -1)"),
    ("harness.timeout_s=-1", "harness.timeout_s must be a finite number in (0, 1000000] (got -1.0)"),
    ("harness.isolate=yes", "harness.isolate must be true or false (got 'yes')"),
    ("force=1", "force must be true or false (got 1)"),
    ("scenario.params.T=1e308", "scenario.params.T / Ts must be at most 100000 samples (got T = 1e+308"),
    ("scenario.params.Ts=0.0001", "scenario.params.T / Ts must be at most 100000 samples"),
    ("scenario.homes.0.drone=inf", "scenario.homes.home1.drone must be a drone id 1, 2, ... (got inf)"),
    ("+scenario.targets.0.drone=1", "scenario.targets.tr1.drone is set, but scenario.allocation = 'paper' computes it"),
    ("+scenario.homes.0.window_s=[30.0]", "scenario.homes.home1.window_s is set, but scenario.allocation = 'paper' "
                                          "computes it"),
    ("flight=paper_disturbances flight.disturbances.pushes=5", "flight.disturbances.pushes must be a list of pushes (got 5)"),
    ("flight=nominal flight.rate_hz=20000", "flight.rate_hz must be a finite number in [100, 2000] (got 20000.0)"),
    ("scenario.obstacles.0.prism.sides=100000", "region 'tower': prism sides must be an integer in 3..256 (got 100000)"),
    ("+scenario.mission.reach_tr1='" + "(" * 3000 + "in(tr1)" + ")" * 3000 + "'",
     "scenario.mission.reach_tr1: 1:101: formula nested deeper than 100 levels"),
])
def test_bad_value_is_rejected_and_nothing_is_lost(earlier_run, override, message, capfd, monkeypatch):
    runs, before = earlier_run
    code, out, err = towerbench_cli(override in THROUGH_A_PROCESS, capfd, monkeypatch, *override.split(" "),
                                    f"runs_dir={runs}")
    assert code == 2, (out, err)
    assert message in err
    assert err.strip().count("\n") == 0  # one line
    assert _files(runs) == before  # nothing written anywhere, earlier results untouched


# these go through a fresh `python -m towerbench` as a user types them (the exit status is the process's);
# the other cases call the same entry point, towerbench.__main__.main, in the test's process (a process's start
# and imports cost about 2 s each, the validation a tenth of that): the same parsing, checks, message and exit code
THROUGH_A_PROCESS = {"scenario.params.Ts=-0.1", "method.knot_dt=0.7", "seed=abc", "method.linear_solver=bogus",
                     "flight=nominal flight.rate_hz=20000", "scenario.obstacles.0.prism.sides=100000",
                     "+scenario.mission.reach_tr1='" + "(" * 3000 + "in(tr1)" + ")" * 3000 + "'"}


def test_unknown_scenario_is_a_hydra_error(tmp_path):
    proc = _app("scenario=nope", f"runs_dir={tmp_path}")
    assert proc.returncode != 0
    assert "nope" in proc.stderr


def test_figure_script_without_a_run_says_what_to_run(tmp_path):
    proc = run_py([sys.executable, "-m", "paper_figs.make_run_figs", str(tmp_path / "none")], cwd=ROOT,
                  capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    assert "run `towerbench` (or `make run`) first" in proc.stderr
    assert not (tmp_path / "none").exists()
