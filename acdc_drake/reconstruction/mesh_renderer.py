"""Render views from the mesh reconstructed from the scan.

The paper renders refinement views from a photorealistic reconstruction
(or "a LiDAR-based reconstruction that fulfils the same role").  Here the
coloured TSDF mesh of the scan stands in: its vertex colours are baked into
a texture atlas (one small flat-coloured cell per triangle, since Drake's
VTK engine textures meshes but ignores vertex colours), written as an OBJ
and rendered headless by Drake's VTK engine with the same `render_color` /
`render_depth` interface as `SceneRenderer`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from pydrake.geometry import (
    ColorRenderCamera,
    GeometryInstance,
    LightParameter,
    MakeRenderEngineVtk,
    Mesh,
    PerceptionProperties,
    RenderEngineVtkParams,
    RenderLabel,
    SceneGraph,
)
from pydrake.math import RigidTransform
from pydrake.systems.framework import DiagramBuilder

from acdc_drake.core.camera import CameraIntrinsics
from acdc_drake.scene.meshing import TriMesh, write_obj
from acdc_drake.scene.renderer import camera_core, depth_camera, depth_metres

_ENGINE = "reconstruction"
_NEAR, _FAR = 0.02, 40.0
_CELL = 3  # texels per atlas cell edge


def bake_vertex_colors(vertices: np.ndarray, triangles: np.ndarray, colors: np.ndarray) -> tuple[TriMesh, np.ndarray]:
    """A TriMesh with per-triangle UVs into an RGB atlas (uint8 image)
    holding each triangle's mean vertex colour."""
    vertices = np.asarray(vertices, dtype=float)
    triangles = np.asarray(triangles, dtype=int)
    colors = np.asarray(colors, dtype=float)
    n_tri = len(triangles)
    cols = max(int(math.ceil(math.sqrt(n_tri))), 1)
    rows = max(int(math.ceil(n_tri / cols)), 1)
    atlas = np.zeros((rows * _CELL, cols * _CELL, 3), dtype=np.uint8)
    tri_rgb = np.clip(colors[triangles].mean(axis=1) * 255.0, 0, 255).astype(np.uint8)
    k = np.arange(n_tri)
    gx, gy = k % cols, k // cols
    cell = np.broadcast_to(tri_rgb[:, None, None, :], (n_tri, _CELL, _CELL, 3))
    atlas_cells = atlas.reshape(rows, _CELL, cols, _CELL, 3).transpose(0, 2, 1, 3, 4)
    atlas_cells[gy, gx] = cell
    atlas = atlas_cells.transpose(0, 2, 1, 3, 4).reshape(rows * _CELL, cols * _CELL, 3)
    # UVs at texel centres inside the cell, so bilinear lookups stay in it.
    W, H = cols * _CELL, rows * _CELL
    corners = np.array([[0.5, 0.5], [_CELL - 0.5, 0.5], [0.5, _CELL - 0.5]])
    px = gx[:, None] * _CELL + corners[None, :, 0]
    py = gy[:, None] * _CELL + corners[None, :, 1]
    uv = np.stack([px / W, 1.0 - py / H], axis=-1).reshape(-1, 2)  # OBJ v points up
    v = vertices[triangles].reshape(-1, 3)
    e1 = vertices[triangles[:, 1]] - vertices[triangles[:, 0]]
    e2 = vertices[triangles[:, 2]] - vertices[triangles[:, 0]]
    nrm = np.cross(e1, e2)
    nrm /= np.maximum(np.linalg.norm(nrm, axis=1, keepdims=True), 1e-12)
    mesh = TriMesh(
        vertices=v,
        normals=np.repeat(nrm, 3, axis=0),
        uvs=uv,
        faces=np.arange(3 * n_tri).reshape(-1, 3),
    )
    return mesh, atlas


def write_textured_mesh(ply_path: Path, out_dir: Path, max_triangles: int = 300_000) -> Path:
    """Decimate the coloured PLY mesh and write it as a textured OBJ;
    returns the OBJ path."""
    import cv2
    import open3d as o3d

    mesh = o3d.io.read_triangle_mesh(str(ply_path))
    if len(mesh.triangles) == 0:
        raise ValueError(f"reconstructed mesh {ply_path} has no triangles")
    if len(mesh.triangles) > max_triangles:
        mesh = mesh.simplify_quadric_decimation(max_triangles)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    tri, atlas = bake_vertex_colors(
        np.asarray(mesh.vertices), np.asarray(mesh.triangles), np.asarray(mesh.vertex_colors)
    )
    png = out_dir / "atlas.png"
    cv2.imwrite(str(png), atlas[:, :, ::-1])
    obj = write_obj(tri, out_dir / "mesh.obj", texture_png=png)
    # Name the atlas relative to the MTL, so that the folder can be moved
    # (it is written to a temporary folder and renamed into the cache).
    mtl = obj.with_suffix(".mtl")
    mtl.write_text("".join(
        f"map_Kd {png.name}\n" if line.startswith("map_Kd") else line + "\n" for line in mtl.read_text().splitlines()
    ))
    return obj


class MeshRenderer:
    """Colour and depth images of the reconstructed mesh (Drake VTK)."""

    def __init__(self, obj_path: Path, intrinsics: CameraIntrinsics | None = None):
        self.intrinsics = intrinsics or CameraIntrinsics()
        builder = DiagramBuilder()
        self._sg = builder.AddSystem(SceneGraph())
        # The scan's colours already hold the scene's lighting: one
        # camera-mounted light gives them back at about full brightness.
        params = RenderEngineVtkParams(
            default_clear_color=[0.1, 0.1, 0.1],
            lights=[
                LightParameter(type="directional", frame="camera", intensity=0.8, direction=[0, 0, 1]),
                LightParameter(type="directional", frame="world", intensity=0.5, direction=[0, 0, -1]),
            ],
        )
        self._sg.AddRenderer(_ENGINE, MakeRenderEngineVtk(params))
        source = self._sg.RegisterSource("reconstructed_mesh")
        gid = self._sg.RegisterAnchoredGeometry(
            source, GeometryInstance(RigidTransform(), Mesh(str(obj_path)), "reconstruction")
        )
        # The OBJ's own material (the atlas) is used for colour.
        props = PerceptionProperties()
        props.AddProperty("label", "id", RenderLabel.kDontCare)
        self._sg.AssignRole(source, gid, props)
        self._diagram = builder.Build()
        self._context = self._diagram.CreateDefaultContext()
        self._sg_ctx = self._sg.GetMyContextFromRoot(self._context)
        self._world = self._sg.world_frame_id()
        self._color_camera = ColorRenderCamera(camera_core(_ENGINE, self.intrinsics, _NEAR, _FAR))
        self._depth_camera = depth_camera(_ENGINE, self.intrinsics, _NEAR, _FAR)
        self._other_depth_cameras: dict = {}

    def render_color(self, X_WC: RigidTransform) -> np.ndarray:
        """(H, W, 3) uint8 RGB."""
        query = self._sg.get_query_output_port().Eval(self._sg_ctx)
        image = query.RenderColorImage(self._color_camera, self._world, X_WC)
        return np.array(image.data[:, :, :3], copy=True)

    def render_depth(self, X_WC: RigidTransform, intrinsics: CameraIntrinsics | None = None) -> np.ndarray:
        """(H, W) float32 metres along the optical axis; inf where nothing.
        `intrinsics`: another image size than the colour's."""
        camera = self._depth_camera
        if intrinsics is not None and intrinsics != self.intrinsics:
            key = (intrinsics.width, intrinsics.height, intrinsics.fov_x_deg)
            if key not in self._other_depth_cameras:
                self._other_depth_cameras[key] = depth_camera(_ENGINE, intrinsics, _NEAR, _FAR)
            camera = self._other_depth_cameras[key]
        query = self._sg.get_query_output_port().Eval(self._sg_ctx)
        return depth_metres(query.RenderDepthImage(camera, self._world, X_WC))
