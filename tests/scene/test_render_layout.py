"""The room-atlas colour layout: atlas packing, triangle order, and the same
pictures as the per-material layout it replaces."""

import numpy as np
import pytest

from acdc_drake.core.camera import CameraIntrinsics, camera_pose
from acdc_drake.scene.model import Light, Material, Room, SceneModel, SceneObject
from acdc_drake.scene.render_layout import (
    ATLAS_PADDING_PX,
    build_atlas,
    object_meshes,
    room_ordered_mesh,
)


def _sample_nearest(image: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """The texel an OBJ texture coordinate falls in (v = 0 at the bottom)."""
    H, W = image.shape[:2]
    col = np.clip((uv[:, 0] * W).astype(int), 0, W - 1)
    row = np.clip(((1.0 - uv[:, 1]) * H).astype(int), 0, H - 1)
    return image[row, col]


def test_atlas_maps_tile_coordinates_onto_the_same_texels():
    rng = np.random.default_rng(0)
    tiles = {
        "a": rng.integers(0, 256, (64, 64, 3), dtype=np.uint8),
        "b": rng.integers(0, 256, (32, 48, 3), dtype=np.uint8),
        "flat": np.full((4, 4, 3), (10, 200, 30), np.uint8),
    }
    atlas = build_atlas(tiles)
    for name, tile in tiles.items():
        h, w = tile.shape[:2]
        # Texel centres of the tile in its own [0, 1] coordinates.
        rows, cols = np.meshgrid(np.arange(h), np.arange(w), indexing="ij")
        uv = np.column_stack([(cols.ravel() + 0.5) / w, 1.0 - (rows.ravel() + 0.5) / h])
        got = _sample_nearest(atlas.image, atlas.map_uvs(name, uv))
        assert np.array_equal(got, tile[rows.ravel(), cols.ravel()]), name
        # The padding repeats the edge texels (what clamp-to-edge sampling of
        # the tile on its own reads just outside it).
        x0, y0, _, _ = atlas.slots[name]
        assert np.array_equal(atlas.image[y0 - ATLAS_PADDING_PX, x0 : x0 + w], tile[0])
        assert np.array_equal(atlas.image[y0 : y0 + h, x0 - 1], tile[:, 0])
    # Tiles do not overlap.
    covered = np.zeros(atlas.image.shape[:2], int)
    for x0, y0, w, h in atlas.slots.values():
        covered[y0 - ATLAS_PADDING_PX : y0 + h + ATLAS_PADDING_PX, x0 - ATLAS_PADDING_PX : x0 + w + ATLAS_PADDING_PX] += 1
    assert covered.max() == 1


def _two_rooms() -> SceneModel:
    """Room "a" (x in [0, 4]) and room "b" (x in [4, 8]), each with a floor,
    a far wall and one box of furniture, the shared wall with a doorway."""
    def obj(name, cls, room, size, p, mat):
        return SceneObject(name, cls, room, "box", size, p, material=mat)

    objs = [
        obj("b/floor_0/slab", "floor", "b", [4, 4, 0.1], [6, 2, -0.05], "floor"),
        obj("b/table_0/top", "dining_table", "b", [1, 1, 0.8], [6, 2, 0.4], "red"),
        obj("a/wall_0/a", "wall", "a", [0.1, 4, 2.6], [-0.05, 2, 1.3], "white"),
        obj("a/table_0/top", "dining_table", "a", [1, 1, 0.8], [2, 2, 0.4], "red"),
        obj("a/floor_0/slab", "floor", "a", [4, 4, 0.1], [2, 2, -0.05], "floor"),
        obj("a/wall_1/left", "wall", "a", [0.1, 1.5, 2.6], [4.0, 0.75, 1.3], "white"),
        obj("a/wall_1/right", "wall", "a", [0.1, 1.5, 2.6], [4.0, 3.25, 1.3], "white"),
        obj("b/wall_0/a", "wall", "b", [0.1, 4, 2.6], [8.05, 2, 1.3], "white"),
        obj("a/chair_0/seat", "chair", "a", [0.4, 0.4, 0.45], [3.4, 3.4, 0.22], "wood"),
    ]
    mats = {
        "floor": Material("floor", (1, 1, 1, 1), "wood_planks_oak", 2.0),
        "white": Material("white", (0.9, 0.9, 0.88, 1)),
        "red": Material("red", (0.85, 0.1, 0.1, 1)),
        "wood": Material("wood", (0.45, 0.3, 0.15, 1)),
    }
    rooms = [Room("a", "dining_room", (0, 0), (4, 4), 2.6), Room("b", "kitchen", (4, 0), (8, 4), 2.6)]
    return SceneModel("tworooms", "test", 0, rooms, objs, mats, [Light((2, 2, 2.4), 1.0), Light((6, 2, 2.4), 1.0)])


def test_triangles_are_ordered_for_a_camera_in_the_room():
    scene = _two_rooms()
    tiles = {n: np.full((4, 4, 3), 128, np.uint8) for n in ["__default__", *scene.materials]}
    atlas = build_atlas(tiles)
    pieces = object_meshes(scene, atlas, textured=set())
    mesh = room_ordered_mesh(scene, pieces, "a")
    assert len(mesh.faces) == sum(len(p.mesh.faces) for p in pieces)
    # Which piece each ordered triangle came from, by its centroid.
    centroids = mesh.vertices[mesh.faces].mean(axis=1)

    def piece_of(c):
        for i, o in enumerate(scene.objects):
            lo, hi = o.aabb()
            if np.all(c >= lo - 1e-6) and np.all(c <= hi + 1e-6):
                return i
        raise AssertionError(c)

    order = [piece_of(c) for c in centroids]
    first = {}
    for rank, i in enumerate(order):
        first.setdefault(scene.objects[i].name, rank)
    # Room a's furniture (table at the centre before the chair near the
    # corner), then room a's shell, then room b.
    assert first["a/table_0/top"] < first["a/chair_0/seat"] < first["a/wall_0/a"]
    assert max(first[n] for n in first if n.startswith("a/")) < min(first[n] for n in first if n.startswith("b/"))
    # Within the wall facing room a's centre, the face towards the centre
    # comes before the face away from it.
    wall = scene.objects.index(next(o for o in scene.objects if o.name == "a/wall_0/a"))
    wall_tris = [k for k, i in enumerate(order) if i == wall]
    inner = [k for k in wall_tris if abs(centroids[k][0]) < 1e-6]
    outer = [k for k in wall_tris if abs(centroids[k][0] + 0.1) < 1e-6]
    assert inner and outer and max(inner) < min(outer)


@pytest.fixture(scope="module")
def two_renderers():
    from acdc_drake.scene.renderer import SceneRenderer

    scene = _two_rooms()
    intr = CameraIntrinsics(200, 150, 90.0)
    return SceneRenderer(scene, intr), SceneRenderer(scene, intr, color_layout="per_material")


def test_room_atlas_renders_the_per_material_pictures(two_renderers):
    new, old = two_renderers
    poses = [
        camera_pose(0.5, 0.5, 1.5, np.radians(30), np.radians(-15)),  # room a, through the doorway into b
        camera_pose(3.5, 2.0, 1.2, np.radians(170), np.radians(-20)),  # room a, towards its far wall
        camera_pose(7.5, 3.5, 1.6, np.radians(-150), np.radians(-10)),  # room b, towards the doorway
    ]
    for X in poses:
        a = new.render_color(X).astype(float)
        b = old.render_color(X).astype(float)
        assert a.std() > 10, "image is blank"
        mse = np.mean((a - b) ** 2)
        psnr = 10 * np.log10(255.0**2 / max(mse, 1e-12))
        assert psnr > 40.0, f"PSNR {psnr:.1f} dB against the per-material layout"
        d_new, d_old = new.render_depth(X), old.render_depth(X)
        seen = np.isfinite(d_new)
        assert np.array_equal(seen, np.isfinite(d_old))
        assert np.abs(d_new[seen] - d_old[seen]).max() < 0.02


def test_unknown_color_layout_is_refused():
    from acdc_drake.scene.renderer import SceneRenderer

    with pytest.raises(ValueError, match="color_layout"):
        SceneRenderer(_two_rooms(), CameraIntrinsics(64, 48, 90.0), color_layout="fast")


def test_empty_scene_renders_the_clear_colour():
    from acdc_drake.scene.renderer import SceneRenderer

    scene = SceneModel("empty", "test", 0, [Room("r", "living_room", (0, 0), (2, 2))], [], {}, [])
    renderer = SceneRenderer(scene, CameraIntrinsics(64, 48, 90.0))
    X = camera_pose(1.0, 1.0, 1.0, 0.0)
    color = renderer.render_color(X)
    assert np.all(color == color[0, 0]) and 20 <= color[0, 0, 0] <= 30  # clear colour 0.1
    assert np.isinf(renderer.render_depth(X)).all()
    assert (renderer.render_label(X) == -1).all()
