"""The end-to-end bench's own arithmetic: the profile summary and the
waypoint comparison (the runs themselves are the bench's job)."""

import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "analysis"))

import bench_e2e  # noqa: E402


def test_profile_summary_counts_own_and_inclusive_samples(tmp_path):
    raw = tmp_path / "profile.txt"
    raw.write_text(
        "<module> (acdc_drake/__main__.py:1);run (acdc_drake/mission.py:10);embed (acdc_drake/perception/lit.py:5) 6\n"
        "<module> (acdc_drake/__main__.py:1);run (acdc_drake/mission.py:10);solve (/x/site-packages/drake/a.py:3) 3\n"
        "<module> (acdc_drake/__main__.py:1) 1\n")
    summary = bench_e2e.summarise_profile(raw)
    assert summary["samples"] == 10
    assert summary["top_own"][0] == {"function": "embed (acdc_drake/perception/lit.py:5)", "share": 0.6, "samples": 6}
    assert summary["top_own"][1]["function"] == "solve (site-packages/drake/a.py:3)"
    inclusive = {r["function"]: r["share"] for r in summary["top_inclusive_acdc"]}
    assert inclusive == {"run (acdc_drake/mission.py:10)": 0.9, "embed (acdc_drake/perception/lit.py:5)": 0.6}


def test_waypoint_shift_and_reconstruction_targets():
    a = [{"x": 0.0, "y": 0.0, "z": 1.0, "yaw_deg": 179.0}]
    b = [{"x": 0.3, "y": 0.4, "z": 1.0, "yaw_deg": -179.0}]
    assert bench_e2e.waypoint_shift(a, b) == {"same_count": True, "max_position_m": 0.5, "max_yaw_deg": 2.0}
    assert not bench_e2e.waypoint_shift(a, a + b)["same_count"]
    good = {"registered_fraction": 0.98, "ate_rmse_m": 0.023, "map_iou": 0.92, "doorways_passable_fraction": 1.0}
    assert bench_e2e.reconstruction_met({"scans": {"cottage_0": good}})
    assert not bench_e2e.reconstruction_met({"scans": {"cottage_0": dict(good, ate_rmse_m=0.06)}})
    assert not bench_e2e.reconstruction_met({})
