"""End to end: the main job on a reduced default scenario (slow)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


@pytest.mark.slow
def test_acdc_run_produces_a_safe_flight_and_footage(tmp_path):
    out = tmp_path / "run"
    overrides = (
        "{output_dir: '%s', refinement: {iterations: 3}, render: {width: 320, height: 240},"
        " execution: {footage_fps: 10.0}, visualization: {show_traversability: false},"
        " reconstruction: {scan: {rate_hz: 3.0}}}" % out
    )
    proc = subprocess.run(
        [sys.executable, "-m", "acdc_drake", "run", "--no_meshcat", "--scenario_text", overrides],
        capture_output=True, text=True, cwd=REPO, timeout=3600,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    summary = json.loads((out / "summary.json").read_text())
    assert len(summary["refined_waypoints"]) >= 2
    assert summary["plan"]["violation_ratio"] == 0.0
    flight = summary["flight"]
    assert flight["collisions"] == 0 and flight["min_clearance_m"] > 0.0
    assert flight["rmse_m"] < 0.1
    assert summary["footage_frames"] >= 10 * summary["plan"]["duration_s"] * 0.9
    for key in ("footage", "waypoint_map", "plan_figure", "tracking_figure", "trajectory_csv", "meshcat_html"):
        assert Path(summary["files"][key]).stat().st_size > 1000, key
    # A line per stage as it ends, and the table at the end.
    for stage in ("reconstruction", "direction", "refinement", "planning", "flight and footage"):
        assert f"[acdc] {stage}: done in " in proc.stderr, stage
    table = proc.stdout[proc.stdout.index("time by stage:"):].splitlines()
    assert any(row.split()[0] == "total" for row in table[1:])
