"""Feature extraction shared by several processes gives the feature
database that one thread gives (same images, ids, keypoints, descriptors
and frames), so that the mapper, which follows the image ids, reconstructs
a scan the same way whatever the core count."""

import sqlite3
from dataclasses import replace

import cv2
import numpy as np
import pytest

from acdc_drake.reconstruction.config import SfmConfig
from acdc_drake.reconstruction.sfm import extract_features

pytest.importorskip("pycolmap")

TABLES = ("images", "keypoints", "descriptors", "frames", "frame_data", "cameras", "rigs", "sqlite_sequence")
K = np.array([[100.0, 0, 80], [0, 100.0, 60], [0, 0, 1]])


def _textured_frames(folder, n):
    """Random blob images of different scales: different feature counts,
    so that parallel workers finish them out of order."""
    folder.mkdir()
    rng = np.random.default_rng(0)
    names = []
    for i in range(n):
        img = cv2.GaussianBlur(rng.integers(0, 255, (120, 160), np.uint8), (0, 0), 1.0 + (i % 4))
        name = f"{i:05d}.png"
        cv2.imwrite(str(folder / name), img)
        names.append(name)
    return names


def _rows(database):
    con = sqlite3.connect(str(database))
    try:
        return {t: sorted(con.execute(f"SELECT * FROM {t}").fetchall()) for t in TABLES}
    finally:
        con.close()


def test_two_processes_give_the_database_of_one(tmp_path):
    names = _textured_frames(tmp_path / "img", 20)
    config = SfmConfig()
    assert config.reproducible
    one, two = tmp_path / "one.db", tmp_path / "two.db"
    extract_features(one, tmp_path / "img", names, K, replace(config, num_threads=1))
    extract_features(two, tmp_path / "img", names, K, replace(config, num_threads=2))
    reference = _rows(one)
    assert [name for _, name, _ in reference["images"]] == names  # numbered in frame order
    assert all(rows > 0 for _, rows, _, _ in reference["keypoints"])
    assert _rows(two) == reference
    assert sorted(p.name for p in tmp_path.iterdir()) == ["img", "one.db", "two.db"]  # no part left behind
