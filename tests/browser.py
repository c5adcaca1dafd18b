"""Headless Chromium for the page tests (the viewer, the report): load a file, record its errors, dump or shoot it."""

import shutil
import subprocess

import pytest

CHROMIUM = next((p for p in map(shutil.which, ("chromium", "chromium-browser", "google-chrome")) if p), None)
# records every error and console.error of the page into <html data-errors>, read back with --dump-dom
RECORDER = ("<script>window.__e=[];function __r(m){window.__e.push(String(m));"
            "document.documentElement.setAttribute('data-errors',window.__e.join(' | '));}"
            "window.addEventListener('error',function(e){__r(e.message)});"
            "window.addEventListener('unhandledrejection',function(e){__r(e.reason)});"
            "var __ce=console.error;console.error=function(){__r([].join.call(arguments,' '));__ce.apply(console,arguments)};"
            "</script>")


def chromium(tmp_path, url, *args):
    """Chromium on ``url`` with ``args`` (--dump-dom, --screenshot=...); skips the test where none is installed."""
    if CHROMIUM is None:
        pytest.skip("no Chromium (apt-get install chromium; .ci/run does where it is root)")
    cmd = [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
           "--use-angle=swiftshader", "--disable-background-networking", "--disable-component-update",
           "--disable-sync", "--no-first-run", f"--user-data-dir={tmp_path / 'profile'}", "--window-size=1200,800",
           "--virtual-time-budget=20000", *args, url]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=180)
