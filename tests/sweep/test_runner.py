"""The sweep on a real local Ray instance (2 CPUs).  `acdc_drake.pipeline.run`
is replaced inside the workers by a quick stand-in that writes a point's
outputs the way a run does (the boundary these tests are about is the
sweep's, not the pipeline's); a point set up to fail goes through the real
`pipeline.run`, which refuses its output folder.  The real pipeline under
the sweep is tests/sweep/test_sweep_slow.py."""

import _thread
import csv
import json
import os
import signal
import sys
import threading
import time
from pathlib import Path

import pytest

ray = pytest.importorskip("ray")

from acdc_drake.sweep.config import expand, load_sweep_file  # noqa: E402
from acdc_drake.sweep.results import read_manifest  # noqa: E402
from acdc_drake.sweep.runner import ATTEMPTS, SweepOptions, run_point, run_sweep  # noqa: E402

SWEEP = """
base: {refinement: {iterations: 2}}
axes:
  prompts: ["Show the kitchen and the bedroom"]
  disturbance_draws: [0, 1, 2]
"""


def stand_in_runner(point, out_dir, cache_dir=None):
    """run_point with pipeline.run replaced by a quick stand-in, unless the
    point's folder already holds someone's files (then the real run refuses
    it).  A file `slow_<id>` in out_dir makes the stand-in wait."""
    import acdc_drake.pipeline as pipeline
    from acdc_drake.core.outputs import run_folder

    real = pipeline.run

    def stand_in(scenario, serve_meshcat=True):
        final = Path(scenario.output_dir)
        if final.exists():
            return real(scenario, serve_meshcat)
        while (Path(out_dir) / f"slow_{point.id}").exists():
            time.sleep(0.1)
        with run_folder(final) as staged:
            (staged / "summary.json").write_text(json.dumps({
                "flight": {"min_clearance_m": 0.3 + 0.01 * scenario.execution.disturbance_draw, "rmse_m": 0.02},
                "plan": {"violation_ratio": 0.0}}))
            (staged / "metrics.json").write_text(json.dumps({"subject_screen_time": 0.5}))
        return pipeline.RunOutputs(final, {}, {"total": 0.1})

    pipeline.run = stand_in
    try:
        return run_point(point, out_dir, cache_dir)
    finally:
        pipeline.run = real


ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])


def _points(tmp_path, out):
    path = tmp_path / "sweep.yaml"
    path.write_text(SWEEP)
    return expand(load_sweep_file(path), tmp_path, out)


def _attempts(out: Path, point_id: str) -> list[Path]:
    return sorted((out / ATTEMPTS).glob(f"{point_id}.*"))


def _rows(out: Path) -> list[dict]:
    with open(out / "results.csv") as f:
        return list(csv.DictReader(f))


def test_a_failing_point_is_recorded_and_a_killed_worker_is_retried(tmp_path):
    out = tmp_path / "out"
    points = _points(tmp_path, out)
    # p0001's folder holds files no run wrote: its run refuses it.
    (out / "points" / "p0001").mkdir(parents=True)
    (out / "points" / "p0001" / "notes.txt").write_text("mine")
    # p0000 waits until its worker is killed; the retry runs through.
    (out / f"slow_{points[0].id}").write_text("")

    def kill_first_attempt():
        deadline = time.time() + 120
        while time.time() < deadline and not _attempts(out, "p0000"):
            time.sleep(0.1)
        pid = int(_attempts(out, "p0000")[0].read_text().split()[1])
        time.sleep(0.5)  # inside the run, its temporary folder made
        os.kill(pid, signal.SIGKILL)
        (out / "slow_p0000").unlink()  # the retry need not wait

    killer = threading.Thread(target=kill_first_attempt)
    killer.start()
    outcome = run_sweep(points, SweepOptions(out_dir=out, workers=2, max_retries=2, progress_every_s=5),
                        point_runner=stand_in_runner)
    killer.join()
    rows = {r["point"]: r for r in _rows(out)}
    assert [r["status"] for r in rows.values()] == ["ok", "input_error", "ok"]
    assert "already holds files that an acdc run did not write" in rows["p0001"]["error"]
    assert outcome.failed == 1 and outcome.ran == 3
    # Retried once, no half-written point folder left beside the finished one.
    assert len(_attempts(out, "p0000")) == 2 and rows["p0000"]["min_clearance_m"] == "0.3"
    assert not list((out / "points").glob(".tmp_*"))
    assert (out / "results.parquet").is_file() and (out / "summary.png").is_file()


def test_an_interrupted_sweep_started_again_runs_only_the_missing_points(tmp_path):
    out = tmp_path / "out"
    points = _points(tmp_path, out)
    out.mkdir()
    for p in points[1:]:
        (out / f"slow_{p.id}").write_text("")

    def interrupt_after_first():
        deadline = time.time() + 120
        while time.time() < deadline and "p0000" not in read_manifest(out):
            time.sleep(0.1)
        _thread.interrupt_main()

    threading.Thread(target=interrupt_after_first).start()
    with pytest.raises(KeyboardInterrupt):
        run_sweep(points, SweepOptions(out_dir=out, workers=2, progress_every_s=5), point_runner=stand_in_runner)
    assert list(read_manifest(out)) == ["p0000"]
    assert not (out / "results.csv").exists()  # no table passed off as the sweep's result
    for p in points[1:]:
        (out / f"slow_{p.id}").unlink()
    outcome = run_sweep(points, SweepOptions(out_dir=out, workers=2, progress_every_s=5),
                        point_runner=stand_in_runner)
    assert (outcome.skipped, outcome.ran) == (1, 2)
    assert len(_attempts(out, "p0000")) == 1  # not run again
    assert [r["point"] for r in _rows(out)] == ["p0000", "p0001", "p0002"]
    # Rows read back from the manifest keep the table's column order.
    header = (out / "results.csv").read_text().splitlines()[0].split(",")
    assert header[:5] == ["point", "prompt", "disturbance_draw", "status", "error"]
    import pyarrow.parquet as pq

    assert pq.read_table(out / "results.parquet").column_names == header
    assert [r["min_clearance_m"] for r in _rows(out)] == ["0.3", "0.31", "0.32"]
