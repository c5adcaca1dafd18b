"""Problem suites (towerbench.suite): a spec made into a dataset folder with a manifest, run as a sweep, refused
when its files do not match the manifest; spec errors name the key and the value (exit 2)."""

import hashlib
import json
import os
import sys

import pandas as pd
import pytest
import yaml

from conftest import ROOT
from forked import run_py

EXAMPLE = ROOT / "examples" / "waypoints"
SPEC = {"name": "mini", "seeds": "0-1", "cases": [{"n_drones": 1, "tightness": 2.0},
                                                 {"n_drones": 2, "towers": 2, "tightness": [1.6]},
                                                 {"n_drones": 10, "homes": "block"}]}


def _py(*args, cwd, env=None, timeout=900):
    return run_py([sys.executable, "-m", *args], cwd=cwd, capture_output=True, text=True, timeout=timeout,
                  env=dict(os.environ, **(env or {})))


def _make(tmp_path, spec=SPEC, *extra):
    (tmp_path / "spec.yaml").write_text(yaml.safe_dump(spec))
    return _py("towerbench.suite", "make", "spec.yaml", "--out", "suite", *extra, cwd=tmp_path)


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("suite")
    proc = _make(tmp)
    assert proc.returncode == 0, proc.stderr
    return tmp, proc


def test_make_writes_every_instance_with_its_digests_and_lists_the_rejected_with_their_reason(made):
    tmp, proc = made
    m = json.loads((tmp / "suite" / "manifest.json").read_text())
    names = [i["name"] for i in m["instances"]]
    assert names == ["mini_d1_w2_s0", "mini_d1_w2_s1", "mini_d2_k2_w1.6_s0", "mini_d2_k2_w1.6_s1"]
    assert m["spec"] == SPEC and m["seeds"] == [0, 1] and m["generator_version"]
    for i in m["instances"]:
        data = (tmp / "suite" / i["file"]).read_bytes()
        assert hashlib.sha256(data).hexdigest() == i["yaml_sha256"]
        assert i["variation"]["n_drones"] in (1, 2)
    # the instance that cannot be posed is listed with its reason, not dropped
    assert [(r["name"], "holds at most 8 homes in a block" in r["reason"]) for r in m["rejected"]] == \
        [("mini_d10_hblock_s0", True), ("mini_d10_hblock_s1", True)]
    assert "4 instances, 2 rejected" in proc.stdout and "rejected mini_d10_hblock_s0:" in proc.stdout
    # show checks the folder and lists every instance with its seed and what sets it apart
    show = _py("towerbench.suite", "show", "suite", cwd=tmp)
    assert show.returncode == 0, show.stderr
    lines = show.stdout.splitlines()
    assert lines[0].startswith("suite mini: 4 instances, 2 rejected, in suite")
    listed = [ln.split() for ln in lines[1:5]]
    assert [x[:3] for x in listed] == [[n, "seed", s] for n, s in zip(names, ("0", "1", "0", "1"))]
    assert all(any(w.startswith("n_drones=") for w in x) for x in listed) and lines[5].startswith("  rejected ")


def test_the_committed_ladder_is_what_its_spec_makes_today(tmp_path):
    """results/ladder holds the suite its rows were planned on; a change of the generator that alters it fails
    here, and the ladder must be made again (make ladder)."""
    from towerbench.suite import make, read_spec

    make(read_spec(ROOT / "conf" / "suite" / "ladder.yaml"), tmp_path / "ladder")
    committed = ROOT / "results" / "ladder" / "runs" / "suites" / "ladder" / "manifest.json"
    assert (tmp_path / "ladder" / "manifest.json").read_bytes() == committed.read_bytes()


def test_the_same_spec_makes_the_same_suite_and_other_seeds_make_new_instances(made, tmp_path):
    tmp, _ = made
    again = _make(tmp_path)
    assert again.returncode == 0
    assert (tmp_path / "suite" / "manifest.json").read_bytes() == (tmp / "suite" / "manifest.json").read_bytes()
    other = _py("towerbench.suite", "make", "spec.yaml", "--out", "other", "--seeds", "7-8", cwd=tmp_path)
    assert other.returncode == 0, other.stderr
    m = json.loads((tmp_path / "other" / "manifest.json").read_text())
    assert [i["name"] for i in m["instances"]][:2] == ["mini_d1_w2_s7", "mini_d1_w2_s8"]
    digests = {i["scenario_json_sha256"] for i in m["instances"]}
    assert len(digests) == 4 and not digests & {i["scenario_json_sha256"] for i in json.loads(
        (tmp / "suite" / "manifest.json").read_text())["instances"]}


@pytest.mark.parametrize("spec, message", [
    ({**SPEC, "colour": 1}, "suite spec key 'colour' is unknown"),
    ({**SPEC, "cases": [{"drones": 2}]}, "cases[0].drones: no such variation; variations: n_drones"),
    ({**SPEC, "cases": [{"n_drones": [2, 0]}]}, "cases[0].n_drones must be"),
    ({**SPEC, "cases": [{"tightness": "tight"}]}, "cases[0].tightness must be"),
    ({**SPEC, "cases": [{"homes": "ring"}]}, "cases[0].homes must be one of perimeter, block (got 'ring')"),
    ({**SPEC, "seeds": "9-3"}, "seeds = '9-3': the range ends before it starts"),
    ({**SPEC, "name": "a b"}, "name must be letters"),
    ({**SPEC, "cases": []}, "cases must be a non-empty list"),
])
def test_a_spec_error_names_the_key_and_the_value_and_writes_nothing(tmp_path, spec, message):
    proc = _make(tmp_path, spec)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1 and message in proc.stderr, proc.stderr
    assert not (tmp_path / "suite").exists()


def test_make_refuses_a_folder_that_is_no_suite(tmp_path):
    (tmp_path / "suite").mkdir()
    (tmp_path / "suite" / "notes.txt").write_text("mine")
    proc = _make(tmp_path)
    assert proc.returncode == 2 and "exists and is no suite folder" in proc.stderr
    assert (tmp_path / "suite" / "notes.txt").read_text() == "mine"


def _edit_first(folder, change):
    m = json.loads((folder / "manifest.json").read_text())
    p = folder / m["instances"][0]["file"]
    cfg = yaml.safe_load(p.read_text())
    change(cfg)
    p.write_text(yaml.safe_dump(cfg))
    return m, p


@pytest.mark.parametrize("damage, message", [
    ("edit", "does not match its SHA-256 in manifest.json"),
    ("extra", "is not in manifest.json"),
    ("missing", "is listed in manifest.json but missing"),
    ("manifest", "manifest.json is damaged"),
])
def test_a_suite_folder_that_does_not_match_its_manifest_is_refused(made, tmp_path, damage, message):
    import shutil

    folder = tmp_path / "suite"
    shutil.copytree(made[0] / "suite", folder)
    if damage == "edit":
        _edit_first(folder, lambda c: c["params"].update(v_max=9.0))
    elif damage == "extra":
        (folder / "scenario" / "mine.yaml").write_text("name: mine\n")
    elif damage == "missing":
        next((folder / "scenario").glob("*.yaml")).unlink()
    else:
        (folder / "manifest.json").write_text("{")
    proc = _py("towerbench", "-m", f"suite={folder}", "method=stl", f"runs_dir={tmp_path / 'runs'}", cwd=tmp_path)
    assert proc.returncode == 2 and message in proc.stderr and proc.stderr.count("\n") == 1, proc.stderr
    assert not (tmp_path / "runs").exists()


def test_an_edited_instance_with_a_resealed_manifest_is_still_caught_by_its_scenario_digest(made, tmp_path):
    """Recomputing the YAML's SHA-256 is not enough: the instance records the scenario.json it must build."""
    import shutil

    folder = tmp_path / "suite"
    shutil.copytree(made[0] / "suite", folder)
    m, p = _edit_first(folder, lambda c: c["params"].update(a_max=9.0))
    m["instances"][0]["yaml_sha256"] = hashlib.sha256(p.read_bytes()).hexdigest()
    (folder / "manifest.json").write_text(json.dumps(m))
    proc = _py("towerbench", f"suite={folder}", f"scenario={m['instances'][0]['name']}", "method=stl",
               f"runs_dir={tmp_path / 'runs'}", cwd=tmp_path)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "builds a scenario.json other than its suite recorded" in proc.stderr


@pytest.mark.parametrize("args, message", [
    (["scenario=mini_d1_w3_s0"], "scenario=mini_d1_w3_s0: no such instance in suite mini (did you mean mini_d1_w2_s0"),
    ([], "has 4 instances: a suite runs as a sweep (add -m)"),
])
def test_picking_from_a_suite_is_checked(made, args, message):
    tmp, _ = made
    proc = _py("towerbench", f"suite={tmp / 'suite'}", "method=stl", *args, f"runs_dir={tmp / 'never'}", cwd=tmp)
    assert proc.returncode == 2 and message in proc.stderr, proc.stderr


def test_a_spec_file_runs_as_a_suite_made_under_the_runs_folder(tmp_path):
    (tmp_path / "tiny.yaml").write_text("name: tiny\nseeds: 5\ncases:\n  - {n_drones: 1, tightness: 3.0}\n")
    proc = _py("towerbench", "suite=tiny.yaml", "method=stl", "runs_dir=r", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "r" / "suites" / "tiny" / "manifest.json").is_file()
    assert (tmp_path / "r" / "tiny_d1_w3_s5" / "stl").is_dir()


def test_an_unknown_suite_name_says_which_there_are(tmp_path):
    proc = _py("towerbench", "-m", "suite=ladr", "method=stl", f"runs_dir={tmp_path}", cwd=tmp_path)
    assert proc.returncode == 2
    assert "suite=ladr: no such suite (did you mean ladder?)" in proc.stderr


@pytest.mark.slow
def test_a_suite_runs_as_a_sweep_beside_the_example_planner_and_its_rows_carry_the_variations(made, tmp_path):
    """The open benchmark end to end: a planner of one's own beside stl on a suite, resumable, collected."""
    tmp, _ = made
    runs = tmp_path / "runs"
    args = ("towerbench", "-m", f"suite={tmp / 'suite'}", f"hydra.searchpath=[file://{EXAMPLE / 'conf'}]",
            "method=stl,waypoints", f"runs_dir={runs}")
    env = {"PYTHONPATH": str(EXAMPLE)}
    sweep = _py(*args, cwd=tmp_path, env=env)
    assert sweep.returncode == 0, sweep.stderr
    assert "sweep finished: 8 runs:" in sweep.stdout
    again = _py(*args, cwd=tmp_path, env=env)  # resumable: every run is found, none is planned again
    assert again.returncode == 0 and again.stdout.count("cached (same config") == 8, again.stdout
    collect = _py("towerbench.collect", str(runs), "--out", str(tmp_path / "t"), cwd=tmp_path)
    assert collect.returncode == 0, collect.stderr
    df = pd.read_csv(tmp_path / "t" / "runs.csv")
    assert len(df) == 8 and set(df["method"]) == {"stl", "waypoints"}
    assert (df["suite"] == "mini").all() and (df["instance"] == df["scenario"]).all()
    assert sorted(df["var_n_drones"].unique()) == [1, 2] and set(df["var_towers"]) == {1, 2}
    assert set(df["instance_seed"]) == {0, 1}
    # every scenario.json the harness wrote is the one the manifest promised
    m = {i["name"]: i["scenario_json_sha256"] for i in json.loads((tmp / "suite" / "manifest.json").read_text())["instances"]}
    for _, r in df.iterrows():
        written = (tmp_path / "t" / r["run_dir"] / "scenario.json").read_bytes()
        assert hashlib.sha256(written).hexdigest() == m[r["scenario"]]
    stl = df[df["method"] == "stl"]
    assert stl["success"].all(), stl[["scenario", "status", "robustness"]]
    # the suite's figures and its page, drawn from the rows alone
    figs = _py("paper_figs.make_all", str(tmp_path / "t"), cwd=ROOT)
    assert figs.returncode == 0, figs.stderr
    assert {"suite_difficulty.png", "sweep_success.png"} <= {p.name for p in (tmp_path / "t" / "figures").glob("*.png")}
    page = _py("towerbench.report", str(tmp_path / "t" / "runs.csv"), "--out", str(tmp_path / "r.html"), cwd=tmp_path)
    assert page.returncode == 0, page.stderr
    html = (tmp_path / "r.html").read_text()
    assert "suite mini / stl" in html and "suite mini / waypoints" in html and "var_n_drones" in html
    # the suite's table: one row per configuration and method, seeds pooled
    summary = (tmp_path / "t" / "summary.md").read_text()
    table = summary.split("## Problem suites")[1]
    assert "| mini | d1 k1 w2 | stl | 2 | " in table and "| mini | d2 k2 w1.6 | waypoints | 2 | " in table
