"""On-disk cache of scans and reconstructions, keyed by content hash.

Every entry is written into a temporary sibling folder and renamed into
place only when complete, so a failure or an interrupt never leaves a
half-written entry that a later run would trust.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import shutil
import uuid
from contextlib import contextmanager
from pathlib import Path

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
    tmp = final.parent / f".tmp_{final.name}_{os.getpid()}_{uuid.uuid4().hex[:8]}"
    tmp.mkdir()
    try:
        yield tmp
        (tmp / "COMPLETE").write_text("ok\n")
        if final.exists():
            shutil.rmtree(final)
        os.replace(tmp, final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def is_complete(entry: Path) -> bool:
    return (Path(entry) / "COMPLETE").is_file()
