"""On-disk cache of scans and reconstructions, keyed by content hash.

Every entry is written into a temporary sibling folder and renamed into
place only when complete, so a failure or an interrupt never leaves a
half-written entry that a later run would trust; `computed_entry` computes
a key in one process at a time (a file lock per entry), the others waiting
and then reading it.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import shutil
from contextlib import contextmanager
from pathlib import Path

from acdc_drake.core.outputs import entry_lock, temporary_name
from acdc_drake.core.paths import cache_dir


def reconstruction_cache_root() -> Path:
    return cache_dir() / "reconstruction"


def config_hash(*configs) -> str:
    """Stable hash of dataclass configs (and plain values)."""
    h = hashlib.sha256()
    for c in configs:
        data = dataclasses.asdict(c) if dataclasses.is_dataclass(c) else c
        h.update(json.dumps(data, sort_keys=True, default=str).encode())
    return h.hexdigest()[:16]


@contextmanager
def atomic_entry(final: Path):
    """Yields a temporary folder; on success it is renamed to `final`, on
    any exception it is deleted and `final` is left untouched."""
    final = Path(final)
    final.parent.mkdir(parents=True, exist_ok=True)
    # The owner pid in the name lets a later run remove the entry of a
    # process that was killed before it could (outputs.sweep_stale_cache_entries).
    tmp = temporary_name(final)
    tmp.mkdir()
    try:
        yield tmp
        (tmp / "COMPLETE").write_text("ok\n")
        old = None
        if final.exists():
            # Moved aside, not deleted in place: a reader holding it open
            # keeps whole files.
            old = temporary_name(final)
            os.replace(final, old)
        os.replace(tmp, final)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def computed_entry(final: Path, fill, use_cache: bool = True) -> Path:
    """The entry `final`, filled by `fill(tmp)` in a temporary folder unless
    it is complete (always with `use_cache` False).  One process fills a
    key at a time; another that wants it waits for the lock and then finds
    it complete."""
    final = Path(final)
    if use_cache and is_complete(final):
        return final
    with entry_lock(final):
        if not (use_cache and is_complete(final)):
            with atomic_entry(final) as tmp:
                fill(tmp)
    return final


def is_complete(entry: Path) -> bool:
    return (Path(entry) / "COMPLETE").is_file()
