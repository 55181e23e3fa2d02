"""Where the repository, its cache and its shared data live.

The cache of derived data sits in the repository's `.cache` unless
`ACDC_CACHE_DIR` names another; the shared folder (benchmark tracks,
datasets) sits beside the repository unless `ACDC_SHARED_DIR` does."""

from __future__ import annotations

import os
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]


def shared_dir() -> Path:
    return Path(os.environ.get("ACDC_SHARED_DIR") or REPO_ROOT.parent / "shared")


def cache_dir() -> Path:
    """Where derived data is cached (override with ACDC_CACHE_DIR)."""
    return Path(os.environ.get("ACDC_CACHE_DIR") or REPO_ROOT / ".cache")
