"""The whole front end on a short clip of the real ICL-NUIM living room
(16 frames, 4 apart): SfM + pose graph + map + mesh, the mesh renderer and
the ReconstructionFrontEnd system.  The full 211-frame run is slow-marked."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.systems.framework import DiagramBuilder

from acdc_drake.core.camera import CameraIntrinsics
from acdc_drake.reconstruction.config import ReconstructionConfig, SfmConfig
from acdc_drake.reconstruction.geometry import ate_rmse
from acdc_drake.reconstruction.mapping import fuse_traversability, map_iou
from acdc_drake.reconstruction.odometry import simulate_odometry
from acdc_drake.reconstruction.pipeline import reconstruct
from acdc_drake.reconstruction.sequence import ScanSequence, load_icl_livingroom, pinhole_K, read_open3d_log
from acdc_drake.reconstruction.system import ReconstructionFrontEnd


@pytest.fixture(scope="module")
def icl_root(shared_dir):
    root = shared_dir / "data" / "icl_livingroom"
    if not root.is_dir():
        pytest.skip(f"{root} is absent")
    return root


@pytest.fixture(scope="module")
def clip(icl_root) -> ScanSequence:
    frames = list(range(0, 64, 4))
    ref = read_open3d_log(icl_root / "test_scene" / "trajectory.log")[frames]
    cfg = ReconstructionConfig()
    return ScanSequence(
        name="icl_clip",
        image_dir=icl_root / "image",
        image_names=[f"{i:05d}.jpg" for i in frames],
        K=pinhole_K(525.0, 640, 480),
        width=640,
        height=480,
        rate_hz=7.5,
        odometry=simulate_odometry(ref, 7.5, cfg.odometry),
        T_W0=ref[0],
        reference_T_WC=ref,
        depth_paths=[icl_root / "depth" / f"{i:05d}.png" for i in frames],
    )


@pytest.fixture(scope="module")
def clip_result(clip):
    # Every clip frame goes to SfM (they are already 4 apart).
    cfg = ReconstructionConfig(
        min_frames=10,
        render_source="reconstructed_mesh",
        sfm=SfmConfig(frame_stride=1, keyframe_translation_m=0.0, keyframe_rotation_deg=0.0),
    )
    return cfg, reconstruct(clip, cfg, build_mesh=True)


def test_clip_registers_and_fuses_to_centimetres(clip, clip_result):
    _, result = clip_result
    assert result.registered_fraction >= 0.9
    ate = ate_rmse(result.T_WC[:, :3, 3], clip.reference_T_WC[:, :3, 3])
    assert ate < 0.02, ate
    # Metric without any alignment: scale and gauge come from the odometry.
    raw = np.linalg.norm(result.T_WC[:, :3, 3] - clip.reference_T_WC[:, :3, 3], axis=1)
    assert raw.max() < 0.05
    np.testing.assert_allclose(result.T_WC[0], clip.T_W0, atol=1e-5)


def test_map_agrees_with_the_map_from_reference_poses(clip, clip_result):
    cfg, result = clip_result
    tmap = result.traversability
    ref_map = fuse_traversability(clip, clip.reference_T_WC, cfg.map, origin=tmap.origin, shape=tmap.shape)
    assert tmap.free.sum() > 1000  # the room in front of the camera is free
    assert map_iou(tmap, ref_map) > 0.85
    # The camera positions themselves are in free space (or right next to it).
    assert np.mean(tmap.clearance(result.T_WC[:, :3, 3]) > 0) > 0.8


def test_second_call_comes_from_the_cache(clip, clip_result):
    cfg, result = clip_result
    again = reconstruct(clip, cfg, build_mesh=True)
    np.testing.assert_array_equal(again.T_WC, result.T_WC)
    assert again.stats == result.stats


def test_mesh_renders_like_the_real_frame(clip, clip_result, icl_root):
    cfg, result = clip_result
    front_end = ReconstructionFrontEnd(result, _handle(result, cfg))
    fov = np.degrees(2 * np.arctan(320 / 525.0))
    renderer = front_end.scene_handle.make_renderer(CameraIntrinsics(640, 480, fov))
    i = 8
    X = RigidTransform(result.T_WC[i])
    depth = renderer.render_depth(X)
    real_depth = clip.read_depth(i)
    both = np.isfinite(depth) & (real_depth > 0)
    assert both.mean() > 0.6
    assert np.median(np.abs(depth[both] - real_depth[both])) < 0.05
    color = renderer.render_color(X).astype(float)
    real = clip.read_color(i).astype(float)
    corr = np.corrcoef(color[both].mean(axis=1), real[both].mean(axis=1))[0, 1]
    assert corr > 0.5, corr


def test_front_end_system_ports(clip_result):
    cfg, result = clip_result
    builder = DiagramBuilder()
    fe = builder.AddSystem(ReconstructionFrontEnd(result, _handle(result, cfg)))
    diagram = builder.Build()
    ctx = fe.GetMyContextFromRoot(diagram.CreateDefaultContext())
    scan = fe.GetOutputPort("scan").Eval(ctx)
    assert scan.num_frames == 16 and len(scan.X_WC) == 16
    np.testing.assert_allclose(scan.X_WC[3].GetAsMatrix4(), result.T_WC[3])
    assert scan.frame(0).shape == (480, 640, 3)
    tmap = fe.GetOutputPort("traversability_map").Eval(ctx)
    assert tmap is result.traversability
    handle = fe.GetOutputPort("scene").Eval(ctx)
    assert handle.render_source == "reconstructed_mesh" and handle.mesh_obj.exists()


def _handle(result, cfg):
    from acdc_drake.reconstruction.system import _scene_handle

    return _scene_handle(result, cfg, None)


@pytest.mark.slow
def test_full_living_room_meets_the_targets(icl_root):
    # The benchmark's ICL keyframes (analysis/bench_reconstruction.py).
    cfg = ReconstructionConfig(sfm=SfmConfig(frame_stride=4, keyframe_translation_m=0.04, keyframe_rotation_deg=4.0))
    seq = load_icl_livingroom(icl_root, cfg.odometry)
    result = reconstruct(seq, cfg, use_cache=False)
    assert result.registered_fraction >= 0.95
    assert ate_rmse(result.T_WC[:, :3, 3], seq.reference_T_WC[:, :3, 3]) <= 0.015
