"""paper_figs.view: one self-contained HTML file, loaded in a real headless Chromium.

The page must load without a JavaScript error and draw a 3-D scene: its screenshot is compared
with that of a blank page. Skipped, with the reason, where no Chromium is installed (.ci/run
installs Debian's package where it runs as root).
"""

import json
import re
import sys

import numpy as np
import pytest

from browser import RECORDER, chromium
from conftest import ROOT
from forked import run_py

RUN = ROOT / "results" / "runs" / "power_tower_2d4t" / "stl"
def _flown_run():
    for p in sorted(RUN.glob("seed0-*/result.json")):
        row = json.loads(p.read_text())
        if row["overrides"] == "flight=nominal":
            return p.parent
    pytest.skip("no committed flown run of power_tower_2d4t / stl")


def _view(tmp_path):
    out = tmp_path / "view.html"
    proc = run_py([sys.executable, "-m", "paper_figs.view", str(_flown_run()), "--out", str(out)], cwd=ROOT,
                  capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return out


def test_the_view_is_one_file_that_needs_no_network(tmp_path):
    html = _view(tmp_path).read_text()
    assert "<script src=" not in html and "plotly.js v" in html  # plotly.js is inlined, nothing is fetched
    for what in ("drone 1 plan", "drone 2 flown", "tower and obstacles", "targets", "homes", "t = "):
        assert what in html, what
    assert "safe_d1" in html and "sep_d1_d2" in html and "|v|" in html  # the hover: robustness, speed


def test_the_view_loads_in_chromium_without_errors_and_draws_the_scene(tmp_path):
    page = tmp_path / "page.html"
    page.write_text(_view(tmp_path).read_text().replace("<head>", "<head>" + RECORDER, 1))
    shot = tmp_path / "view.png"
    dom = chromium(tmp_path, page.as_uri(), "--dump-dom", f"--screenshot={shot}")  # one load: its DOM and its shot
    assert dom.returncode == 0, dom.stderr[-2000:]
    html_tag = re.search(r"<html[^>]*>", dom.stdout).group(0)
    assert "data-errors" not in html_tag, html_tag  # no error, no console.error
    shown = re.sub(r"<script.*?</script>", "", dom.stdout, flags=re.S)  # the page's elements, not its code
    assert "gl-container" in shown and "<canvas" in shown  # plotly built its WebGL scene
    assert "WebGL is not supported" not in shown

    import matplotlib.image

    assert shot.is_file(), dom.stderr[-2000:]
    view = matplotlib.image.imread(shot)[..., :3]
    assert view.shape == (800, 1200, 3)  # the window
    blank = np.ones_like(view)  # what a blank page shoots: white
    scene = (slice(80, 540), slice(250, 950))  # where the 3-D scene sits in the 1200 x 800 window
    differs = np.any(np.abs(view[scene] - blank[scene]) > 0.05, axis=-1)
    assert differs.mean() > 0.3, f"only {differs.mean():.0%} of the scene differs from a blank page"
    colours = np.unique((view[scene] * 255).astype(np.uint8).reshape(-1, 3), axis=0)
    assert len(colours) > 200, f"the scene has {len(colours)} colours: not a rendered 3-D view"
