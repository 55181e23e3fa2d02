"""One textured mesh per room for the colour renderer, drawn front to back.

Mesa's llvmpipe (the software GL behind Drake's VTK engine here) spends most
of a colour frame shading fragments, and it shades every fragment that
passes the depth test at the time it is drawn.  With one merged mesh per
material the draw order of the 39 material meshes is whatever order VTK gets
them in, so walls of other rooms, the back faces of boxes and furniture
behind furniture are lit and textured before what is in front covers them.
Fragments drawn behind something already drawn cost little (llvmpipe tests
depth before shading).

So the colour geometry of a scene becomes one mesh per room (one draw call,
one texture: an atlas of all material tiles), whose triangles are ordered for
a camera inside that room: the room's furniture from the room centre
outwards, then the room's shell (walls, floor, ceiling, doors, windows), then
the other rooms by distance; within each object, faces that face the room
centre first.  The picture is the same as with one mesh per material: the
same triangles, texture tiles and lights; only the order (and so the cost)
changes.

Pure numpy; `acdc_drake/scene/renderer.py` writes the meshes and registers
them with Drake.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from acdc_drake.scene.meshing import TriMesh, primitive_mesh
from acdc_drake.scene.model import SceneModel
from acdc_drake.scene.uv_tiles import wrap_uvs_into_tiles

# Classes that bound a room: drawn after the room's furniture, since from
# inside the room they are behind it.
SHELL_CLASSES = frozenset({"wall", "floor", "ceiling", "door", "doorway", "window"})
# Texels of edge copies around each atlas tile, so bilinear filtering at a
# tile's border reads what Drake's clamp-to-edge sampling of the single
# texture read.
ATLAS_PADDING_PX = 2
# Side of the flat patch that stands in for an untextured material.
FLAT_PATCH_PX = 4


@dataclass
class TextureAtlas:
    """All material tiles in one RGB image.  `slots[material]` is the pixel
    rectangle (x0, y0, width, height) of its tile, y from the image top."""

    image: np.ndarray
    slots: dict[str, tuple[int, int, int, int]]

    def map_uvs(self, material: str, uv: np.ndarray) -> np.ndarray:
        """Texture coordinates in [0, 1] of one tile -> atlas coordinates
        (OBJ convention: v = 0 is the image's bottom row)."""
        x0, y0, w, h = self.slots[material]
        H, W = self.image.shape[:2]
        u = (x0 + uv[:, 0] * w) / W
        v = (H - (y0 + h) + uv[:, 1] * h) / H
        return np.column_stack([u, v])


def build_atlas(tiles: dict[str, np.ndarray], padding: int = ATLAS_PADDING_PX) -> TextureAtlas:
    """Shelf-pack RGB tiles (name -> (h, w, 3) uint8) into one image, each
    surrounded by `padding` copies of its edge texels."""
    if not tiles:
        return TextureAtlas(np.full((FLAT_PATCH_PX, FLAT_PATCH_PX, 3), 255, np.uint8), {})
    order = sorted(tiles, key=lambda n: (-tiles[n].shape[0], n))
    total = sum((t.shape[0] + 2 * padding) * (t.shape[1] + 2 * padding) for t in tiles.values())
    widest = max(t.shape[1] + 2 * padding for t in tiles.values())
    width = max(widest, int(np.ceil(np.sqrt(total))))
    placed: dict[str, tuple[int, int]] = {}
    x = y = shelf = 0
    for name in order:
        h, w = tiles[name].shape[0] + 2 * padding, tiles[name].shape[1] + 2 * padding
        if x + w > width:
            x, y, shelf = 0, y + shelf, 0
        placed[name] = (x, y)
        x += w
        shelf = max(shelf, h)
    height = y + shelf
    image = np.zeros((height, width, 3), np.uint8)
    slots = {}
    for name, (px, py) in placed.items():
        tile = tiles[name]
        image[py : py + tile.shape[0] + 2 * padding, px : px + tile.shape[1] + 2 * padding] = np.pad(
            tile, ((padding, padding), (padding, padding), (0, 0)), mode="edge"
        )
        slots[name] = (px + padding, py + padding, tile.shape[1], tile.shape[0])
    return TextureAtlas(image, slots)


@dataclass
class ObjectMesh:
    """The colour triangles of one scene object, texture coordinates already
    in the atlas."""

    room: str
    is_shell: bool
    center: np.ndarray
    mesh: TriMesh


def object_meshes(scene: SceneModel, atlas: TextureAtlas, textured: set[str]) -> list[ObjectMesh]:
    """Every object's triangles with atlas texture coordinates.  Textured
    materials' faces are cut at tile lines (`wrap_uvs_into_tiles`) as the
    per-material meshes were; flat materials point at their patch centre."""
    out = []
    for obj in scene.objects:
        material = scene.materials.get(obj.material)
        name = obj.material if obj.material in atlas.slots else None
        if name in textured:
            mesh = wrap_uvs_into_tiles(primitive_mesh(obj, material.texture_scale_m))
            mesh.uvs = atlas.map_uvs(name, mesh.uvs)
        else:
            mesh = primitive_mesh(obj)
            key = name if name is not None else "__default__"
            mesh.uvs = atlas.map_uvs(key, np.full((len(mesh.vertices), 2), 0.5))
        lo, hi = obj.aabb()
        out.append(ObjectMesh(obj.room, obj.object_class in SHELL_CLASSES, 0.5 * (lo + hi), mesh))
    return out


def merge_pieces(pieces: list[ObjectMesh]) -> TriMesh:
    return TriMesh.merge([p.mesh for p in pieces])


def room_face_order(scene: SceneModel, pieces: list[ObjectMesh], room_name: str | None) -> np.ndarray:
    """The order of `merge_pieces(pieces).faces` for a camera in `room_name`
    (see the module docstring); for None (a scene without rooms), from the
    scene's centre outwards."""
    if room_name is None:
        lo, hi = scene.bounds()
        centre = 0.5 * (np.asarray(lo, float) + np.asarray(hi, float))
    else:
        centre = scene.room(room_name).center
    room_rank = {r.name: i for i, r in enumerate(sorted(
        scene.rooms, key=lambda r: (r.name != room_name, float(np.linalg.norm(r.center[:2] - centre[:2])))
    ))}
    keys = []
    for piece in pieces:
        m = piece.mesh
        T = len(m.faces)
        if T == 0:
            continue
        rank = room_rank.get(piece.room, len(room_rank))
        corners = m.vertices[m.faces]  # (T, 3, 3)
        normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
        faces_centre = np.einsum("ij,ij->i", normal, centre - corners.mean(axis=1)) > 0
        distance = float(np.linalg.norm(piece.center - centre))
        keys.append(np.column_stack([
            np.full(T, rank), np.full(T, int(piece.is_shell)), ~faces_centre, np.full(T, distance),
        ]))
    if not keys:
        return np.zeros(0, dtype=int)
    key = np.vstack(keys)
    return np.lexsort((key[:, 3], key[:, 2], key[:, 1], key[:, 0]))


def room_ordered_mesh(scene: SceneModel, pieces: list[ObjectMesh], room_name: str | None) -> TriMesh:
    """All pieces merged into one mesh, triangles in `room_face_order`."""
    merged = merge_pieces(pieces)
    merged.faces = merged.faces[room_face_order(scene, pieces, room_name)]
    return merged


class OrderedObjWriter:
    """Writes one mesh as OBJ files that differ only in face order; the
    vertex block and face lines are formatted once (the rooms' meshes are
    one mesh in as many orders)."""

    def __init__(self, mesh: TriMesh):
        def block(prefix: str, rows: np.ndarray) -> str:
            if len(rows) == 0:
                return ""
            return "\n".join(prefix + " ".join(f"{c:.5f}" for c in row) for row in rows.tolist()) + "\n"

        self._vertex_text = block("v ", mesh.vertices) + block("vn ", mesh.normals) + block("vt ", mesh.uvs)
        one = np.asarray(mesh.faces, dtype=np.int64) + 1
        self._face_lines = np.array(
            [f"f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}" for a, b, c in one.tolist()], dtype=object
        )

    def write(self, path, order: np.ndarray):
        from acdc_drake.core.outputs import write_atomically

        def fill(tmp):
            with open(tmp, "w") as f:
                f.write(self._vertex_text)
                f.write("\n".join(self._face_lines[order].tolist()))
                f.write("\n")

        # Processes share the cache: each writes its own temporary file.
        return write_atomically(path, fill)
