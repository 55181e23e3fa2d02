"""`acdc sweep` end to end with the real pipeline on a local Ray instance:
one point flies and is judged, one fails on its output folder and is
recorded, and the table says so (minutes; a cold cache scans the cottage
first)."""

import csv
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_a_sweep_runs_the_pipeline_per_point_and_records_the_failing_one(tmp_path):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("""
base: {refinement: {iterations: 2, progress: false}, execution: {footage_fps: 2}}
axes:
  prompts: ["Show the kitchen and the bedroom"]
  disturbance_draws: [0, 1]
""")
    out = tmp_path / "out"
    (out / "points" / "p0001").mkdir(parents=True)
    (out / "points" / "p0001" / "notes.txt").write_text("not a run's")
    done = subprocess.run([sys.executable, "-m", "acdc_drake", "sweep", "--sweep_file", str(sweep), "--out", str(out),
                           "--workers", "2"], cwd=REPO, capture_output=True, text=True, timeout=3600)
    assert done.returncode == 0, done.stderr[-2000:]
    with open(out / "results.csv") as f:
        rows = list(csv.DictReader(f))
    assert [(r["point"], r["status"]) for r in rows] == [("p0000", "ok"), ("p0001", "input_error")]
    ok = rows[0]
    assert ok["disturbance_draw"] == "0" and float(ok["subject_screen_time"]) >= 0.0
    assert int(ok["collisions"]) == 0 and float(ok["min_clearance_m"]) > 0.2
    assert (out / "points" / "p0000" / "footage.mp4").is_file() and (out / "summary.png").is_file()
    assert "already holds files" in rows[1]["error"]
