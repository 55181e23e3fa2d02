"""The Meshcat replay in a real browser: headless Chromium (npm's
@sparticuz/chromium, SwiftShader WebGL) driven by puppeteer-core opens a
small replay written by the mission's replay code and checks what it shows
(replay_test.mjs lists the checks)."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


def _node_or_skip() -> str:
    node = shutil.which("node")
    if node is None:
        pytest.skip("node is not installed: the browser test needs Node.js >= 20.11 (e.g. apt-get install nodejs npm)")
    if not (HERE / "node_modules" / "puppeteer-core").is_dir() or not (HERE / "node_modules" / "@sparticuz").is_dir():
        pytest.skip("tests/browser has no node_modules: run `npm ci` in tests/browser (.ci/run does)")
    return node


def test_replay_opens_on_the_flight(tmp_path):
    node = _node_or_skip()
    html = tmp_path / "replay.html"
    made = subprocess.run([sys.executable, str(HERE / "make_replay.py"), str(html)], capture_output=True, text=True,
                          timeout=300)
    assert made.returncode == 0, made.stderr[-3000:]
    expect = tmp_path / "expect.json"
    expect.write_text(made.stdout.strip().splitlines()[-1])
    assert json.loads(expect.read_text())["waypoints"] == 3
    screenshot = tmp_path / "replay.png"
    run = subprocess.run([node, str(HERE / "replay_test.mjs"), str(html), str(expect), str(screenshot)],
                         cwd=HERE, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    assert "all checks passed" in run.stdout
    assert screenshot.stat().st_size > 10_000
