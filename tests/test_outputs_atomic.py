"""Outputs as a unit: an interrupted or failed run leaves the earlier run
intact and nothing of its own; two runs into one folder; SIGTERM cleans up;
stale temporary cache entries of dead processes are swept."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.outputs import RUN_MARKER, run_folder, staged_files, sweep_stale_cache_entries

REPO = Path(__file__).resolve().parents[1]


def _earlier_run(folder: Path) -> dict:
    folder.mkdir(parents=True)
    (folder / RUN_MARKER).write_text("earlier\n")
    (folder / "summary.json").write_text(json.dumps({"run": "earlier"}))
    (folder / "footage.mp4").write_bytes(b"\0" * 100)
    return {p.name: p.read_bytes() for p in folder.iterdir()}


def _snapshot(folder: Path) -> dict:
    return {p.name: p.read_bytes() for p in folder.iterdir()}


def _temporaries(parent: Path) -> list[Path]:
    return [p for p in parent.iterdir() if p.name.startswith(".tmp_")]


def test_run_folder_replaces_the_earlier_run_only_when_complete(tmp_path):
    final = tmp_path / "out"
    before = _earlier_run(final)
    with run_folder(final) as staged:
        (staged / "summary.json").write_text("{}")
        assert _snapshot(final) == before  # untouched while the run writes
    assert (final / "summary.json").read_text() == "{}" and not (final / "footage.mp4").exists()
    assert not _temporaries(tmp_path)


@pytest.mark.parametrize("error", [RuntimeError("bug"), KeyboardInterrupt(), AcdcInputError("bad")])
def test_a_failed_or_interrupted_run_leaves_the_earlier_run_intact(tmp_path, error):
    final = tmp_path / "out"
    before = _earlier_run(final)
    with pytest.raises(type(error)):
        with run_folder(final) as staged:
            (staged / "map_topdown.png").write_bytes(b"partial")
            raise error
    assert _snapshot(final) == before
    assert not _temporaries(tmp_path)


def test_a_first_run_that_fails_leaves_no_folder(tmp_path):
    with pytest.raises(RuntimeError):
        with run_folder(tmp_path / "out") as staged:
            (staged / "plan.png").write_bytes(b"partial")
            raise RuntimeError("late failure")
    assert not (tmp_path / "out").exists() and not _temporaries(tmp_path)


def test_a_run_keeps_what_other_commands_wrote_into_its_folder(tmp_path):
    final = tmp_path / "out"
    (final / "refinement").mkdir(parents=True)
    (final / "refinement" / "refine_sofa.json").write_text("{}")
    (final / "cottage_scene.html").write_text("<html/>")
    with run_folder(final) as staged:
        (staged / "summary.json").write_text("{}")
    assert sorted(p.name for p in final.iterdir()) == [RUN_MARKER, "cottage_scene.html", "refinement", "summary.json"]
    assert (final / "refinement" / "refine_sofa.json").exists()


def test_staged_files_add_to_a_shared_folder_only_on_success(tmp_path):
    shared = tmp_path / "figures"
    shared.mkdir()
    (shared / "other.png").write_bytes(b"someone else's")
    with pytest.raises(RuntimeError):
        with staged_files(shared) as staged:
            (staged / "tour.csv").write_text("partial")
            raise RuntimeError("failed")
    assert sorted(p.name for p in shared.iterdir()) == ["other.png"] and not _temporaries(tmp_path)
    with staged_files(shared) as staged:
        (staged / "tour.csv").write_text("done")
    assert (shared / "tour.csv").read_text() == "done" and (shared / "other.png").exists()


_HOLD_LOCK = """
import sys, time
from acdc_drake.core.outputs import run_folder
with run_folder(sys.argv[1]) as staged:
    print(staged, flush=True)
    time.sleep(60)
"""


def test_a_second_run_into_the_same_folder_is_refused(tmp_path):
    final = tmp_path / "out"
    holder = subprocess.Popen([sys.executable, "-c", _HOLD_LOCK, str(final)], stdout=subprocess.PIPE, text=True,
                              cwd=REPO)
    try:
        staged = Path(holder.stdout.readline().strip())
        assert staged.is_dir()
        with pytest.raises(AcdcInputError, match="another acdc run"):
            with run_folder(final):
                pass
    finally:
        holder.kill()
        holder.wait()
    with run_folder(final) as staged:  # free again once the holder is gone
        (staged / "summary.json").write_text("{}")
    assert (final / "summary.json").exists()


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_stale_cache_entries_of_dead_processes_are_swept(tmp_path):
    scans = tmp_path / "reconstruction" / "scans"
    scans.mkdir(parents=True)
    dead = scans / f".tmp_cottage_abc_{_dead_pid()}_0123abcd"
    dead.mkdir()
    (dead / "frame.png").write_bytes(b"x" * 1000)
    live = scans / f".tmp_cottage_def_{os.getpid()}_4567abcd"
    live.mkdir()
    other_scheme = scans / ".tmp_cottage_08cfb06670906545_bff1e5bf121e209a_42c7be78"
    other_scheme.mkdir()
    complete = scans / "cottage_abc"
    complete.mkdir()
    removed = sweep_stale_cache_entries(tmp_path)
    assert removed == [dead] and not dead.exists()
    assert live.exists() and other_scheme.exists() and complete.exists()


def test_an_entry_whose_pid_was_reused_by_a_later_process_is_stale(tmp_path):
    # Our own parent started long before this entry was made: a pid that now
    # belongs to a process started after the entry counts as gone only if
    # the process is younger than the entry.  An entry named for a process
    # older than it (the parent) is kept.
    entry = tmp_path / f".tmp_x_{os.getppid()}_89abcdef"
    entry.mkdir()
    assert sweep_stale_cache_entries(tmp_path) == []
    old = time.time() - 10 * 365 * 86400
    os.utime(entry, (old, old))  # made before the parent started: pid reused
    assert sweep_stale_cache_entries(tmp_path) == [entry]


def _start_run(tmp_path: Path, out: Path, cache: Path) -> subprocess.Popen:
    env = dict(os.environ, ACDC_CACHE_DIR=str(cache), OMP_NUM_THREADS="1")
    return subprocess.Popen(
        [sys.executable, "-m", "acdc_drake", "run", "--no_meshcat", "--scenario_text",
         "{output_dir: '%s', visualization: {meshcat: false}}" % out],
        cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
    )


def _wait_for(predicate, timeout_s: float, proc: subprocess.Popen) -> None:
    t0 = time.monotonic()
    while not predicate():
        if proc.poll() is not None:
            raise AssertionError(f"run ended early ({proc.returncode}): {proc.stderr.read()[-2000:]}")
        if time.monotonic() - t0 > timeout_s:
            raise AssertionError("timed out waiting for the run to start writing")
        time.sleep(0.2)


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_signal_during_a_run_keeps_the_earlier_run_and_leaves_nothing(tmp_path, sig):
    out, cache = tmp_path / "out", tmp_path / "cache"
    before = _earlier_run(out)
    proc = _start_run(tmp_path, out, cache)
    try:
        _wait_for(lambda: any(p.name.startswith(".tmp_out_") for p in tmp_path.iterdir()), 90, proc)
        time.sleep(1.0)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 130, err[-2000:]
    assert "interrupted" in err and "Traceback" not in err
    assert _snapshot(out) == before
    assert not _temporaries(tmp_path)
    assert not list(cache.rglob(".tmp_*")) if cache.exists() else True


def test_two_concurrent_runs_into_one_folder(tmp_path):
    out, cache = tmp_path / "out", tmp_path / "cache"
    first = _start_run(tmp_path, out, cache)
    try:
        _wait_for(lambda: any(p.name.startswith(".tmp_out_") for p in tmp_path.iterdir()), 90, first)
        t0 = time.monotonic()
        second = subprocess.run(
            [sys.executable, "-m", "acdc_drake", "run", "--no_meshcat", "--scenario_text",
             "{output_dir: '%s', visualization: {meshcat: false}}" % out],
            cwd=tmp_path, env=dict(os.environ, ACDC_CACHE_DIR=str(cache)), capture_output=True, text=True,
            timeout=60,
        )
        assert second.returncode == 2 and "another acdc run is writing" in second.stderr, second.stderr
        assert time.monotonic() - t0 < 30
        assert first.poll() is None  # the first run goes on
    finally:
        first.send_signal(signal.SIGTERM)
        first.communicate(timeout=60)
    assert first.returncode == 130
    assert not out.exists() and not _temporaries(tmp_path)


@pytest.mark.slow
def test_sigterm_during_the_scan_removes_its_cache_entry(tmp_path):
    """The scan writes a temporary cache entry; SIGTERM must remove it."""
    out, cache = tmp_path / "out", tmp_path / "cache"
    proc = _start_run(tmp_path, out, cache)
    try:
        _wait_for(lambda: cache.exists() and any(cache.rglob(".tmp_*")), 600, proc)
        time.sleep(3.0)
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert proc.returncode == 130, err[-2000:]
    assert not list(cache.rglob(".tmp_*")) and not out.exists() and not _temporaries(tmp_path)


@pytest.mark.slow
def test_keys_are_in_no_file_a_run_writes(tmp_path):
    """A whole run (fewer refinement iterations, smaller footage) with keys
    set in the scenario and the environment: no file it writes, and nothing
    it prints, holds them.  Uses the reduced scan and render size of the
    end-to-end test in test_pipeline_slow.py, so the two share one cached
    scan."""
    key_a, key_b, key_env = "sk-scenario-key-111aaa", "sk-oracle-key-222bbb", "sk-env-key-333ccc"
    out = tmp_path / "run"
    overrides = (
        "{output_dir: '%s', refinement: {iterations: 3, oracle: {vlm_api_key: %s}},"
        " director: {chat_api_key: %s}, render: {width: 320, height: 240}, reconstruction: {scan: {rate_hz: 3.0}},"
        " execution: {footage_fps: 10.0}, visualization: {show_traversability: false}}"
        % (out, key_b, key_a)
    )
    env = dict(os.environ, ACDC_LLM_API_KEY=key_env, ACDC_VLM_API_KEY=key_env)
    proc = subprocess.run([sys.executable, "-m", "acdc_drake", "run", "--no_meshcat", "--scenario_text", overrides],
                          capture_output=True, text=True, cwd=REPO, timeout=3600, env=env)
    assert proc.returncode == 0, proc.stderr[-3000:]
    files = [p for p in out.rglob("*") if p.is_file()]
    assert len(files) >= 8
    for key in (key_a, key_b, key_env):
        assert key not in proc.stdout and key not in proc.stderr
        for p in files:
            assert key.encode() not in p.read_bytes(), p
    assert "<redacted>" in (out / "summary.json").read_text()
