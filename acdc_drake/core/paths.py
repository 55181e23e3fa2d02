"""Where the repository and its shared data live.

The shared folder (benchmark tracks, datasets) sits beside the repository
unless `ACDC_SHARED_DIR` names another."""

from __future__ import annotations

import os
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]


def shared_dir() -> Path:
    return Path(os.environ.get("ACDC_SHARED_DIR") or REPO_ROOT.parent / "shared")
