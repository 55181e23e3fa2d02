"""Meshcat views of a scene: geometry, traversability map, camera frustums.

Paths are chosen so that each layer can be toggled in Meshcat's control
panel: /scene (furniture and walls), /scene_ceiling (hidden by default, it
hides everything from above), /traversability, /cameras.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from pydrake.geometry import Meshcat, MeshcatParams, Mesh, Rgba
from pydrake.math import RigidTransform
from pydrake.perception import BaseField, Fields, PointCloud

from acdc_drake.core.camera import CameraIntrinsics
from acdc_drake.scene.meshing import TriMesh, primitive_mesh, write_obj
from acdc_drake.scene.model import SceneModel
from acdc_drake.core.paths import cache_dir
from acdc_drake.scene.traversability import TraversabilityMap

CEILING_CLASSES = {"ceiling", "ceiling_light"}


def start_meshcat(port: int | None = None) -> Meshcat:
    """A Meshcat server on localhost only (never on an external interface)."""
    params = MeshcatParams(host="localhost")
    if port is not None:
        params.port = port
    return Meshcat(params)


def publish_scene(meshcat: Meshcat, scene: SceneModel) -> None:
    """Textured merged meshes per material, ceilings on their own path."""
    from acdc_drake.scene.renderer import _tinted_texture

    mesh_dir = cache_dir() / "meshcat_meshes" / f"{scene.name}_{scene.content_hash()}"
    mesh_dir.mkdir(parents=True, exist_ok=True)
    groups: dict[tuple[bool, str], list[TriMesh]] = {}
    for obj in scene.objects:
        material = scene.materials.get(obj.material)
        scale = material.texture_scale_m if material else 1.0
        key = (obj.object_class in CEILING_CLASSES, obj.material)
        groups.setdefault(key, []).append(primitive_mesh(obj, scale))
    for (is_ceiling, name), meshes in sorted(groups.items()):
        material = scene.materials.get(name)
        rgba = material.rgba if material else (0.8, 0.8, 0.8, 1.0)
        texture = _tinted_texture(material.texture, rgba, mesh_dir) if material and material.texture else None
        root = "/scene_ceiling" if is_ceiling else "/scene"
        path = write_obj(TriMesh.merge(meshes), mesh_dir / f"{'ceil_' if is_ceiling else ''}{name}.obj", texture)
        meshcat.SetObject(f"{root}/{name}", Mesh(str(path)), Rgba(*rgba))
    meshcat.SetProperty("/scene_ceiling", "visible", False)


def publish_traversability(meshcat: Meshcat, tmap: TraversabilityMap, max_points: int = 60000) -> None:
    """Occupied voxels that border free space (the walls of the flyable
    volume), coloured by height, plus a clearance slice at 1.4 m."""
    occ = tmap.occupied
    free = ~occ
    border = np.zeros_like(occ)
    for axis in range(3):
        for shift in (1, -1):
            border |= occ & np.roll(free, shift, axis=axis)
    idx = np.argwhere(border)
    if len(idx) > max_points:
        idx = idx[np.linspace(0, len(idx) - 1, max_points).astype(int)]
    pts = tmap.center_of(idx)
    cloud = _colored_cloud(pts, _height_colors(pts[:, 2]))
    meshcat.SetObject("/traversability/occupied_border", cloud, point_size=tmap.resolution * 0.8)

    k = int(np.clip(np.floor((1.4 - tmap.origin[2]) / tmap.resolution), 0, tmap.shape[2] - 1))
    slice_idx = np.argwhere(free[:, :, k])
    slice_idx = np.column_stack([slice_idx, np.full(len(slice_idx), k)])
    spts = tmap.center_of(slice_idx)
    d = tmap.distance_m[slice_idx[:, 0], slice_idx[:, 1], slice_idx[:, 2]]
    t = np.clip(d / 1.0, 0, 1)
    colors = np.column_stack([1 - t, t, 0.3 * np.ones_like(t)])
    meshcat.SetObject(
        "/traversability/clearance_at_1.4m", _colored_cloud(spts, colors), point_size=tmap.resolution * 0.9
    )


def draw_camera_frustum(
    meshcat: Meshcat,
    path: str,
    X_WC: RigidTransform,
    intrinsics: CameraIntrinsics | None = None,
    depth_m: float = 0.4,
    rgba: Rgba = Rgba(1.0, 0.3, 0.1, 1.0),
) -> None:
    """A wire pyramid from the camera centre to its image plane at depth_m."""
    k = intrinsics or CameraIntrinsics()
    hx = 0.5 * k.width / k.focal_px * depth_m
    hy = 0.5 * k.height / k.focal_px * depth_m
    corners_C = np.array([[-hx, -hy, depth_m], [hx, -hy, depth_m], [hx, hy, depth_m], [-hx, hy, depth_m]])
    corners_W = (X_WC.rotation().matrix() @ corners_C.T).T + X_WC.translation()
    apex = X_WC.translation()
    starts = [apex] * 4 + [corners_W[i] for i in range(4)]
    ends = [corners_W[i] for i in range(4)] + [corners_W[(i + 1) % 4] for i in range(4)]
    # A tick on the image's top edge shows which way is up.
    top_mid = 0.5 * (corners_W[0] + corners_W[1])
    up_W = -X_WC.rotation().matrix()[:, 1]
    starts.append(top_mid)
    ends.append(top_mid + 0.3 * hy * up_W)
    meshcat.SetLineSegments(path, np.array(starts).T, np.array(ends).T, 2.0, rgba)


def write_static_html(meshcat: Meshcat, path: Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    tmp.write_text(meshcat.StaticHtml())
    tmp.replace(path)
    return path


def _height_colors(z: np.ndarray) -> np.ndarray:
    t = (z - z.min()) / max(1e-6, np.ptp(z))
    return np.column_stack([0.3 + 0.7 * t, 0.4 * np.ones_like(t), 1.0 - 0.7 * t])


def _colored_cloud(points: np.ndarray, colors01: np.ndarray) -> PointCloud:
    cloud = PointCloud(len(points), Fields(BaseField.kXYZs | BaseField.kRGBs))
    cloud.mutable_xyzs()[:] = points.T
    cloud.mutable_rgbs()[:] = (np.clip(colors01, 0, 1) * 255).astype(np.uint8).T
    return cloud
