"""paper_figs.animate: the fleet flying through the scene, as a GIF, with a progress bar."""

import json
import shutil
import sys

import numpy as np
import pytest
from PIL import Image

from conftest import ROOT, tool_in_process
from forked import run_py

RUN = ROOT / "results" / "runs" / "power_tower_2d4t" / "stl"


def _flown_run():
    for p in sorted(RUN.glob("seed0-*/result.json")):
        if json.loads(p.read_text())["overrides"] == "flight=nominal":
            return p.parent
    pytest.skip("no committed flown run of power_tower_2d4t / stl")


def _animate(*args):
    return run_py([sys.executable, "-m", "paper_figs.animate", *map(str, args)], cwd=ROOT,
                  capture_output=True, text=True, timeout=600)


def test_a_gif_of_the_flight_moves_and_reports_its_progress(tmp_path):
    out = tmp_path / "fleet.gif"
    proc = _animate(_flown_run(), "--out", out, "--speed", 15, "--fps", 1, "--dpi", 50)
    assert proc.returncode == 0, proc.stderr
    assert "5/5" in proc.stderr and "frame" in proc.stderr  # tqdm's bar: 60 s at 15 s per frame, and T
    gif = Image.open(out)
    assert gif.n_frames == 5
    frames = []
    for k in range(gif.n_frames):
        gif.seek(k)
        frames.append(np.asarray(gif.convert("RGB"), dtype=float))
    assert all(np.abs(a - b).mean() > 0.1 for a, b in zip(frames, frames[1:]))  # the drones move


def test_bad_output_is_refused_and_nothing_written(tmp_path, capsys):
    proc = _animate(_flown_run(), "--out", tmp_path / "fleet.avi")  # one case as a fresh process
    assert proc.returncode == 2 and "must end in .gif or .mp4" in proc.stderr
    code, err = tool_in_process(capsys, "paper_figs.animate", _flown_run(), "--out", tmp_path / "fleet.gif", "--fps", 0)
    assert code == 2 and "--fps" in err
    code, err = tool_in_process(capsys, "paper_figs.animate", _flown_run(), "--out", tmp_path / "fleet.gif", "--dpi", 0)
    assert code == 2 and "--dpi must be > 0 (got 0)" in err
    if shutil.which("ffmpeg") is None:
        code, err = tool_in_process(capsys, "paper_figs.animate", _flown_run(), "--out", tmp_path / "fleet.mp4")
        assert code == 2 and "needs ffmpeg" in err
    assert list(tmp_path.iterdir()) == []
