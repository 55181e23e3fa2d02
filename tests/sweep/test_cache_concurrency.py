"""The content-hash cache under concurrent processes: one writer per key,
the other waits and reads the whole entry; a writer killed halfway leaves
only a temporary name, which the sweep of stale entries removes, while a
live writer's temporary entry is left alone."""

import multiprocessing
import os
import signal
import time
from pathlib import Path

from acdc_drake.core.outputs import computed_once, sweep_stale_cache_entries
from acdc_drake.reconstruction.cache import computed_entry, is_complete

CHUNKS = 20


def _slow_file_writer(final: str, log: str, ready) -> None:
    """Computes the entry slowly (a writer that is seen mid-write would
    leave a short file) and notes each computation in `log`."""
    def write(tmp: Path):
        with open(log, "a") as f:
            f.write(f"{os.getpid()}\n")
        ready.set()
        with open(tmp, "w") as f:
            for i in range(CHUNKS):
                f.write(f"chunk {i}\n")
                f.flush()
                time.sleep(0.05)

    ready.set()
    computed_once(Path(final), write)
    # What this process reads is the whole entry.
    assert Path(final).read_text().count("chunk") == CHUNKS


def _slow_folder_writer(final: str, log: str, ready) -> None:
    def fill(tmp: Path):
        with open(log, "a") as f:
            f.write(f"{os.getpid()}\n")
        ready.set()
        for i in range(CHUNKS):
            (tmp / f"part_{i}.txt").write_text("x")
            time.sleep(0.05)

    ready.set()
    computed_entry(Path(final), fill)
    assert len(list(Path(final).glob("part_*.txt"))) == CHUNKS


def _two_writers(target, final: Path, log: Path) -> None:
    ctx = multiprocessing.get_context("spawn")
    first_started, second_started = ctx.Event(), ctx.Event()
    a = ctx.Process(target=target, args=(str(final), str(log), first_started))
    a.start()
    assert first_started.wait(60)
    b = ctx.Process(target=target, args=(str(final), str(log), second_started))
    b.start()
    # While the first writes, the entry is absent, never partial.
    seen_partial = False
    deadline = time.time() + 60
    while a.is_alive() and time.time() < deadline:
        if final.is_file():
            seen_partial |= final.read_text().count("chunk") != CHUNKS
        elif final.is_dir():
            seen_partial |= not is_complete(final)
        time.sleep(0.01)
    a.join(60)
    b.join(60)
    assert a.exitcode == 0 and b.exitcode == 0
    assert not seen_partial
    assert len(log.read_text().split()) == 1  # computed once, read by the other


def test_two_processes_writing_one_file_key_compute_it_once(tmp_path):
    _two_writers(_slow_file_writer, tmp_path / "cache" / "entry.npy", tmp_path / "log")
    assert not list((tmp_path / "cache").glob(".tmp_*"))


def test_two_processes_filling_one_folder_entry_compute_it_once(tmp_path):
    _two_writers(_slow_folder_writer, tmp_path / "cache" / "scans" / "key", tmp_path / "log")
    assert not list((tmp_path / "cache" / "scans").glob(".tmp_*"))


def _writer_that_hangs(final: str, ready) -> None:
    def write(tmp: Path):
        tmp.write_text("half")
        ready.set()
        time.sleep(600)

    computed_once(Path(final), write)


def test_a_killed_writer_leaves_no_entry_and_its_temporary_is_swept_but_a_live_ones_is_not(tmp_path):
    ctx = multiprocessing.get_context("spawn")
    root = tmp_path / "cache"
    final = root / "embeddings" / "key.npy"
    ready = ctx.Event()
    writer = ctx.Process(target=_writer_that_hangs, args=(str(final), ready))
    writer.start()
    try:
        assert ready.wait(60)
        # Alive and holding its key's lock: its temporary file stays.
        assert sweep_stale_cache_entries(root) == []
        assert len(list(final.parent.glob(".tmp_*"))) == 1
    finally:
        os.kill(writer.pid, signal.SIGKILL)
        writer.join(60)
    assert not final.exists()
    removed = sweep_stale_cache_entries(root)
    assert [p.parent for p in removed] == [final.parent] and not list(final.parent.glob(".tmp_*"))
    # The next writer computes the entry normally.
    computed_once(final, lambda tmp: tmp.write_text("whole"))
    assert final.read_text() == "whole"
