"""towerbench's own --help and --version, and one-line errors with "did you mean" for misspelt names (exit 2)."""

import subprocess
import sys

import pytest

from conftest import ROOT, towerbench_cli
from towerbench.harness import cli


def _app(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", "towerbench", *args], cwd=cwd, capture_output=True, text=True,
                          timeout=300)


def test_help_is_towerbenchs_own_and_lists_every_option_of_every_group():
    proc = _app("--help")
    assert proc.returncode == 0, proc.stderr
    out = proc.stdout
    assert "powered by Hydra" not in out and "usage: towerbench" in out
    for group in ("scenario", "method", "flight", "experiment"):
        for option in (ROOT / "conf" / group).glob("*.yaml"):
            line = next((x for x in out.splitlines() if x.strip().startswith(option.stem + " ")), None)
            assert line is not None, f"{group}={option.stem} is not in the help"
            assert len(line.split(None, 1)) == 2, f"{group}={option.stem} has no description"
    assert "The STL planner of Silano et al. (eq. 3)" in out
    assert "exit codes:" in out and "  2  bad input" in out and "seed=N" in out
    assert len(out.splitlines()) < 80


def test_version_names_towerbench_and_its_solvers():
    from importlib.metadata import version

    proc = _app("--version")
    assert proc.returncode == 0
    assert proc.stdout.strip() == (f"towerbench {__import__('towerbench').__version__}, casadi {version('casadi')}, "
                                   f"ompl {version('ompl')}, highspy {version('highspy')}")


@pytest.mark.parametrize("args, line", [
    (["method=stll"], "towerbench: error: method=stll: no such method (did you mean stl or stl_milp?); options: "
                      "rrtstar, stl, stl_energy, stl_milp"),
    (["scenario=power_tower_4d8"], "towerbench: error: scenario=power_tower_4d8: no such scenario (did you mean "
                                   "power_tower_4d8t"),
    (["experiment=smok"], "towerbench: error: experiment=smok: no such experiment (did you mean smoke?)"),
    (["sed=3"], "towerbench: error: sed: no such key at the top (did you mean seed?)"),
    (["method.max_iterr=5"], "towerbench: error: method.max_iterr: no such key under method (did you mean max_iter?)"),
    (["method=rrtstar", "method.goal_bais=0.1"], "towerbench: error: method.goal_bais: no such key under method "
                                                 "(did you mean goal_bias"),
    (["method=rrtstar", "method.zzz=1"], "towerbench: error: method.zzz: no such key under method; keys under method: "
                                         "_target_, check_dt_s,"),
    (["scenario.params.TT=3"], "towerbench: error: scenario.params.TT: no such key under scenario.params"),
    # Hydra's own words kept to what to type instead: the argument, and how to quote or sweep it
    (["scenario.mission.reach_tr1=F[0,11](in(tr9))"], "towerbench: error: scenario.mission.reach_tr1=F[0,11](in(tr9)): "
     "Hydra cannot read this override (mismatched input '[' expecting <EOF>); quote a value that holds brackets"),
    (["seed=0,1"], "towerbench: error: seed=0,1: several values in one run; to sweep over them: towerbench -m "
                   "seed=0,1; a list: seed=[0,1]; text: seed='0,1'"),
    (["scenario.mission.reach_tr1='F[0,11](in(tr9))'"], "towerbench: error: scenario.mission.reach_tr1: no such key "
     "under scenario.mission: this scenario's mission is generated from its targets and homes, not written in its "
     "config; a mission of one's own is written whole and replaces it: +scenario.mission.NAME=\"FORMULA\""),
])
def test_a_misspelt_name_is_one_line_with_the_nearest_names_and_exit_2(tmp_path, args, line, capfd, monkeypatch):
    # one case as a fresh process; the others through the same entry point in this one
    code, _, err = towerbench_cli(args[0] == "method=stll", capfd, monkeypatch, *args, f"runs_dir={tmp_path / 'runs'}")
    assert code == 2, err
    assert err.strip().startswith(line), err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert not (tmp_path / "runs").exists()


def test_a_name_far_from_every_option_gets_no_guess():
    assert cli.did_you_mean("zzzz", ["stl", "rrtstar"]) == ""
    assert cli.did_you_mean("rrtsar", ["stl", "rrtstar"]) == " (did you mean rrtstar?)"


def test_descriptions_end_at_the_sentence_not_at_an_abbreviation(tmp_path):
    f = tmp_path / "x.yaml"
    f.write_text("# @package _global_\n# A case of Silano et al. (Fig. 4): more words\n# on a second line.\nname: x\n")
    assert cli.describe(f) == "A case of Silano et al. (Fig. 4)"
    f.write_text("# The first sentence. The second one.\n")
    assert cli.describe(f) == "The first sentence"
