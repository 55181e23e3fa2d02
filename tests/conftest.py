"""Shared fixtures.  Derived data (meshes, maps) goes to a per-session cache
so tests never depend on what a previous run left behind."""

import os
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
SHARED = REPO_ROOT.parent / "shared"

os.environ.setdefault("HF_HUB_OFFLINE", "1")


@pytest.fixture(scope="session", autouse=True)
def _session_cache(tmp_path_factory):
    if "ACDC_CACHE_DIR" not in os.environ:
        os.environ["ACDC_CACHE_DIR"] = str(tmp_path_factory.mktemp("acdc_cache"))
    yield


@pytest.fixture(scope="session")
def shared_dir() -> Path:
    if not SHARED.is_dir():
        pytest.skip(f"shared data folder {SHARED} is absent")
    return SHARED
