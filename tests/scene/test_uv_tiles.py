"""Texture coordinates folded into [0, 1] tiles keep the same picture."""

import numpy as np

from acdc_drake.scene.meshing import TriMesh, primitive_mesh
from acdc_drake.scene.model import SceneObject
from acdc_drake.scene.uv_tiles import wrap_uvs_into_tiles


def _area(mesh: TriMesh) -> float:
    v = mesh.vertices[mesh.faces]
    return float(np.sum(np.linalg.norm(np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0]), axis=1)) / 2)


def test_large_floor_is_cut_into_tiles_with_the_same_texture_phase():
    floor = SceneObject("r/floor_0/slab", "floor", "r", "box", [6.3, 4.1, 0.1], [3.15, 2.05, -0.05])
    mesh = primitive_mesh(floor, texture_scale_m=1.0)
    out = wrap_uvs_into_tiles(mesh)
    assert out.uvs.min() >= 0.0 and out.uvs.max() <= 1.0
    assert np.isclose(_area(out), _area(mesh))
    # On the top face the texture coordinate is world (x, y) in tiles: the
    # fractional part must be kept everywhere.
    top = np.isclose(out.vertices[:, 2], 0.0) & np.isclose(out.normals[:, 2], 1.0)
    frac = np.mod(out.vertices[top, :2], 1.0)
    diff = np.abs(frac - out.uvs[top])
    assert np.all((diff < 1e-6) | (np.abs(diff - 1.0) < 1e-6))
    assert len(out.faces) > len(mesh.faces)


def test_small_parts_and_curved_surfaces_stay_whole_and_in_range():
    leg = SceneObject("r/table_0/leg", "table", "r", "box", [0.05, 0.05, 0.7], [2.98, 1.0, 0.35])
    bush = SceneObject("r/plant_0/foliage", "plant", "r", "sphere", [0.6, 0.6, 0.6], [1.0, 1.0, 1.0])
    pot = SceneObject("r/plant_0/pot", "plant", "r", "cylinder", [0.4, 0.4, 0.5], [1.0, 1.0, 0.25])
    for obj in (leg, bush, pot):
        mesh = primitive_mesh(obj, texture_scale_m=0.4)
        out = wrap_uvs_into_tiles(mesh)
        assert out.uvs.min() >= -1e-9 and out.uvs.max() <= 1.0 + 1e-9
        assert np.isclose(_area(out), _area(mesh))
    # The leg straddles x = 3 m but is narrower than a tile: not cut.
    assert len(wrap_uvs_into_tiles(primitive_mesh(leg, 1.0)).faces) == 12
