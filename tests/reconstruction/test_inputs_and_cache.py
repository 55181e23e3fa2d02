"""Bad input is an AcdcInputError naming the input, and leaves nothing
half-written in the reconstruction cache."""

import os

import cv2
import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.reconstruction.cache import atomic_entry, is_complete, reconstruction_cache_root
from acdc_drake.reconstruction.config import OdometryConfig, ReconstructionConfig, ScanMatchingConfig, SfmConfig
from acdc_drake.reconstruction.pipeline import reconstruct
from acdc_drake.reconstruction.sequence import ScanSequence, load_image_sequence, read_open3d_log


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("ACDC_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path / "cache"


def _poses(n):
    T = np.tile(np.eye(4), (n, 1, 1))
    T[:, 0, 3] = np.linspace(0, 1, n)
    return T


def _write_frames(folder, n, image=None):
    folder.mkdir(parents=True, exist_ok=True)
    for i in range(n):
        img = np.full((48, 64, 3), 128, np.uint8) if image is None else image
        cv2.imwrite(str(folder / f"{i:05d}.png"), img)


def test_missing_and_empty_folders(tmp_path):
    with pytest.raises(AcdcInputError, match="does not exist"):
        load_image_sequence(tmp_path / "nope", _poses(12), 500.0, 10.0, OdometryConfig())
    (tmp_path / "empty").mkdir()
    with pytest.raises(AcdcInputError, match="no .jpg/.png frames"):
        load_image_sequence(tmp_path / "empty", _poses(12), 500.0, 10.0, OdometryConfig())


def test_unreadable_frame_is_named(tmp_path):
    _write_frames(tmp_path / "img", 12)
    (tmp_path / "img" / "00005.png").write_bytes(b"not an image at all")
    with pytest.raises(AcdcInputError, match="00005.png cannot be read"):
        load_image_sequence(tmp_path / "img", _poses(12), 500.0, 10.0, OdometryConfig())


def test_pose_count_and_frame_count(tmp_path):
    _write_frames(tmp_path / "img", 12)
    with pytest.raises(AcdcInputError, match="12 frames .* but 11 poses"):
        load_image_sequence(tmp_path / "img", _poses(11), 500.0, 10.0, OdometryConfig())
    _write_frames(tmp_path / "few", 4)
    with pytest.raises(AcdcInputError, match="at least 10"):
        load_image_sequence(tmp_path / "few", _poses(4), 500.0, 10.0, OdometryConfig())
    _write_frames(tmp_path / "depth", 11)
    with pytest.raises(AcdcInputError, match="11 depth images"):
        load_image_sequence(tmp_path / "img", _poses(12), 500.0, 10.0, OdometryConfig(), depth_dir=tmp_path / "depth")


def test_bad_trajectory_file(tmp_path):
    with pytest.raises(AcdcInputError, match="does not exist"):
        read_open3d_log(tmp_path / "missing.log")
    bad = tmp_path / "bad.log"
    bad.write_text("0 0 1\n1 0 0 0\n0 1 0 0\n")
    with pytest.raises(AcdcInputError, match="Open3D .log format"):
        read_open3d_log(bad)
    empty = tmp_path / "empty.log"
    empty.write_text("\n")
    with pytest.raises(AcdcInputError, match="is empty"):
        read_open3d_log(empty)


def test_frames_that_cannot_register_fail_and_leave_no_cache_entry(tmp_path, cache):
    """Textureless frames: SfM registers nothing; the error says so and no
    cache entry (complete or temporary) remains."""
    _write_frames(tmp_path / "img", 12)
    depth = np.full((48, 64), 2000, np.uint16)
    (tmp_path / "depth").mkdir()
    for i in range(12):
        cv2.imwrite(str(tmp_path / "depth" / f"{i:05d}.png"), depth)
    seq = load_image_sequence(tmp_path / "img", _poses(12), 50.0, 10.0, OdometryConfig(), depth_dir=tmp_path / "depth")
    every_frame = SfmConfig(frame_stride=1, keyframe_translation_m=0.0, keyframe_rotation_deg=0.0)
    with pytest.raises(AcdcInputError, match="registered only 0 of 12"):
        reconstruct(seq, ReconstructionConfig(sfm=every_frame, scan_matching=ScanMatchingConfig(enabled=False)))
    root = reconstruction_cache_root()
    # No entry at either cache level (the poses level's empty folder and
    # the entries' lock files aside: a lock holds no data).
    left = [q for q in root.rglob("*") if not q.name.endswith(".lock")] if root.exists() else []
    assert [q for q in left if not (q.is_dir() and q.name == "poses"
                                    and all(p.name.endswith(".lock") for p in q.iterdir()))] == []


def test_reconstruct_validates_sequence_shape(tmp_path, cache):
    _write_frames(tmp_path / "img", 12)
    seq = ScanSequence(
        name="s", image_dir=tmp_path / "img", image_names=[f"{i:05d}.png" for i in range(12)],
        K=np.eye(3), width=64, height=48, rate_hz=10.0, odometry=np.tile(np.eye(4), (5, 1, 1)),
    )
    with pytest.raises(AcdcInputError, match="12 frames need 11 odometry steps"):
        reconstruct(seq, ReconstructionConfig())
    with pytest.raises(AcdcInputError, match="min_frames"):
        reconstruct(seq, ReconstructionConfig(min_frames=20))


def test_atomic_entry_leaves_nothing_on_failure(tmp_path):
    final = tmp_path / "entry"
    with pytest.raises(RuntimeError):
        with atomic_entry(final) as tmp:
            (tmp / "half.npz").write_bytes(b"partial")
            raise RuntimeError("interrupted")
    assert not final.exists() and os.listdir(tmp_path) == []
    with atomic_entry(final) as tmp:
        (tmp / "data.txt").write_text("ok")
    assert is_complete(final) and (final / "data.txt").read_text() == "ok"


def test_render_source_is_checked_where_it_enters(tmp_path):
    from acdc_drake.reconstruction.system import ReconstructionFrontEnd, check_render_source

    with pytest.raises(AcdcInputError, match="render_source 'photo' is unknown"):
        check_render_source(ReconstructionConfig(render_source="photo"))
    seq = ScanSequence(
        name="s", image_dir=tmp_path, image_names=[], K=np.eye(3), width=64, height=48, rate_hz=10.0,
        odometry=np.zeros((0, 4, 4)),
    )
    with pytest.raises(AcdcInputError, match="no ground-truth scene"):
        ReconstructionFrontEnd.from_sequence(seq, ReconstructionConfig(render_source="ground_truth"))


def test_unknown_robust_kernel_is_an_input_error():
    from acdc_drake.reconstruction.config import PoseGraphConfig
    from acdc_drake.reconstruction.pose_graph import fuse_poses
    from acdc_drake.reconstruction.sfm import SfmModel

    T = _poses(12)
    odo = np.stack([np.linalg.solve(T[i], T[i + 1]) for i in range(11)])
    model = SfmModel({i: T[i] for i in range(12)}, 0, 500.0)
    with pytest.raises(AcdcInputError, match="robust_kernel 'tukey'"):
        fuse_poses(odo, T[0], [model], 10.0, OdometryConfig(), PoseGraphConfig(robust_kernel="tukey"))
