

def test_collect_needs_out_and_replaces_other_rows_only_with_force(tmp_path):
    """collect never overwrites committed results unless asked: --out is required, and a runs.csv there that
    holds rows of runs these do not is replaced only with --force (nothing is written otherwise); a sweep that
    grew loses nothing and is collected again without it."""
    import shutil
    import sys

    from conftest import ROOT
    from forked import run_py

    def collect(*args):
        return run_py([sys.executable, "-m", "towerbench.collect", *args], cwd=tmp_path,
                      capture_output=True, text=True, timeout=300)

    runs = tmp_path / "runs"
    shutil.copytree(ROOT / "results" / "runs" / "power_tower_2d4t" / "stl", runs / "power_tower_2d4t" / "stl")
    no_out = collect(str(runs))
    assert no_out.returncode == 2 and "--out" in no_out.stderr
    out = tmp_path / "tables"
    out.mkdir()
    (out / "runs.csv").write_text("scenario,method,seed\nmine,mine,0\n")
    refused = collect(str(runs), "--out", str(out))
    assert refused.returncode == 2 and "holds 1 rows of unknown runs that these runs do not; --force" in refused.stderr
    assert (out / "runs.csv").read_text() == "scenario,method,seed\nmine,mine,0\n"
    assert sorted(p.name for p in out.iterdir()) == ["runs.csv"]
    forced = collect(str(runs), "--out", str(out), "--force")
    assert forced.returncode == 0, forced.stderr
    assert "power_tower_2d4t" in (out / "runs.csv").read_text()
    again = collect(str(runs), "--out", str(out))  # the same rows: nothing to lose
    assert again.returncode == 0, again.stderr
    fewer = tmp_path / "fewer"
    shutil.copytree(runs, fewer)
    for extra in sorted((fewer / "power_tower_2d4t" / "stl").iterdir())[1:]:
        shutil.rmtree(extra)
    dropped = collect(str(fewer), "--out", str(out))  # would drop rows of runs it does not have: refused
    assert dropped.returncode == 2 and "that these runs do not" in dropped.stderr
    grown = collect(str(fewer), str(runs), "--out", str(out))
    assert grown.returncode == 0, grown.stderr
