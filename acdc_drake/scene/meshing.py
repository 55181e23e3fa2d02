"""Triangle meshes of scene primitives, merged and written as OBJ.

Drake's VTK renderer costs per geometry, not per triangle (DESIGN.md, section
5), so the renderer registers one merged mesh per material for colour and
depth, and one merged mesh per object instance for labels.  Texture
coordinates are in world metres divided by the material's tile size, so a
wood floor keeps its plank size on every object.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from acdc_drake.scene.model import SceneObject

CYLINDER_SEGMENTS = 20
SPHERE_STACKS = 8
SPHERE_SLICES = 14


@dataclass
class TriMesh:
    vertices: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    normals: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    uvs: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    faces: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), dtype=int))

    def append(self, other: "TriMesh") -> None:
        offset = len(self.vertices)
        self.vertices = np.vstack([self.vertices, other.vertices])
        self.normals = np.vstack([self.normals, other.normals])
        self.uvs = np.vstack([self.uvs, other.uvs])
        self.faces = np.vstack([self.faces, other.faces + offset])

    @staticmethod
    def merge(meshes: list["TriMesh"]) -> "TriMesh":
        if not meshes:
            return TriMesh()
        offsets = np.cumsum([0] + [len(m.vertices) for m in meshes[:-1]])
        return TriMesh(
            vertices=np.vstack([m.vertices for m in meshes]),
            normals=np.vstack([m.normals for m in meshes]),
            uvs=np.vstack([m.uvs for m in meshes]),
            faces=np.vstack([m.faces + o for m, o in zip(meshes, offsets)]),
        )


def _box_local(size: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Four vertices per face so each face has its own normal and UVs."""
    hx, hy, hz = size / 2.0
    verts, normals, tangents = [], [], []
    # (normal axis, sign): faces ordered +x, -x, +y, -y, +z, -z.
    for axis in range(3):
        for sign in (1.0, -1.0):
            n = np.zeros(3)
            n[axis] = sign
            u_axis, v_axis = [(1, 2), (0, 2), (0, 1)][axis]
            half = np.array([hx, hy, hz])
            corners = []
            for du, dv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                c = np.zeros(3)
                c[axis] = sign * half[axis]
                c[u_axis] = du * half[u_axis]
                c[v_axis] = dv * half[v_axis]
                corners.append(c)
            corners = np.array(corners)
            # Counter-clockwise seen from outside.
            if np.dot(np.cross(corners[1] - corners[0], corners[2] - corners[0]), n) < 0:
                corners = corners[::-1]
            verts.append(corners)
            normals.append(np.tile(n, (4, 1)))
            tangents.append((u_axis, v_axis))
    return np.array(verts), np.array(normals), tangents, None


def primitive_mesh(obj: SceneObject, texture_scale_m: float = 1.0) -> TriMesh:
    """World-frame triangle mesh of one primitive with UVs in tile units."""
    size = obj.size
    if obj.shape == "box":
        face_verts, face_normals, tangents, _ = _box_local(size)
        V, N, UV, F = [], [], [], []
        for k in range(6):
            local = face_verts[k]
            world = local @ obj.R_WO.T + obj.p_WO
            u_axis, v_axis = tangents[k]
            # World-aligned texture coordinates keep tiles continuous across
            # neighbouring boxes (e.g. wall segments around a door).
            n_world = obj.R_WO @ face_normals[k][0]
            dominant = int(np.argmax(np.abs(n_world)))
            plane_axes = [a for a in range(3) if a != dominant]
            uv = world[:, plane_axes] / texture_scale_m
            if dominant != 2:
                uv = uv[:, ::-1] if plane_axes[0] == 2 else uv
            base = len(V) * 4
            V.append(world)
            N.append(np.tile(n_world, (4, 1)))
            UV.append(uv)
            F.append([[base, base + 1, base + 2], [base, base + 2, base + 3]])
        return TriMesh(
            vertices=np.vstack(V), normals=np.vstack(N), uvs=np.vstack(UV), faces=np.vstack(F)
        )
    if obj.shape == "cylinder":
        r, h = size[0] / 2.0, size[2]
        n = CYLINDER_SEGMENTS
        ang = np.linspace(0, 2 * math.pi, n + 1)
        ring = np.stack([np.cos(ang), np.sin(ang)], axis=1)
        V, N, UV, F = [], [], [], []
        # Side: n+1 columns so the seam has its own UVs.
        bottom = np.column_stack([r * ring, np.full(n + 1, -h / 2)])
        top = np.column_stack([r * ring, np.full(n + 1, h / 2)])
        side_n = np.column_stack([ring, np.zeros(n + 1)])
        V += [bottom, top]
        N += [side_n, side_n]
        u = ang * r / texture_scale_m
        UV += [np.column_stack([u, np.zeros(n + 1)]), np.column_stack([u, np.full(n + 1, h / texture_scale_m)])]
        for i in range(n):
            F.append([i, i + 1, n + 1 + i + 1])
            F.append([i, n + 1 + i + 1, n + 1 + i])
        # Caps.
        for sign in (-1.0, 1.0):
            base = sum(len(v) for v in V)
            center = np.array([[0.0, 0.0, sign * h / 2]])
            rim = np.column_stack([r * ring[:-1], np.full(n, sign * h / 2)])
            V.append(np.vstack([center, rim]))
            N.append(np.tile([0.0, 0.0, sign], (n + 1, 1)))
            UV.append(np.vstack([center[:, :2], rim[:, :2]]) / texture_scale_m)
            for i in range(n):
                a, b = base + 1 + i, base + 1 + (i + 1) % n
                F.append([base, a, b] if sign > 0 else [base, b, a])
        local = np.vstack(V)
        return TriMesh(
            vertices=local @ obj.R_WO.T + obj.p_WO,
            normals=np.vstack(N) @ obj.R_WO.T,
            uvs=np.vstack(UV),
            faces=np.array(F),
        )
    # Sphere (possibly an ellipsoid if size differs per axis).
    stacks, slices = SPHERE_STACKS, SPHERE_SLICES
    theta = np.linspace(0, math.pi, stacks + 1)
    phi = np.linspace(0, 2 * math.pi, slices + 1)
    T, P = np.meshgrid(theta, phi, indexing="ij")
    unit = np.stack([np.sin(T) * np.cos(P), np.sin(T) * np.sin(P), np.cos(T)], axis=-1).reshape(-1, 3)
    local = unit * (size / 2.0)
    normals = unit / np.maximum(size / 2.0, 1e-9)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True) + 1e-12
    uv = np.stack([P / (2 * math.pi), 1 - T / math.pi], axis=-1).reshape(-1, 2) * (
        math.pi * size[0] / texture_scale_m
    )
    F = []
    for i in range(stacks):
        for j in range(slices):
            a = i * (slices + 1) + j
            b = a + slices + 1
            F.append([a, b, a + 1])
            F.append([a + 1, b, b + 1])
    return TriMesh(
        vertices=local @ obj.R_WO.T + obj.p_WO,
        normals=normals @ obj.R_WO.T,
        uvs=uv,
        faces=np.array(F),
    )


def write_obj(mesh: TriMesh, path: Path, texture_png: Path | None = None, rgb=(1.0, 1.0, 1.0)) -> Path:
    """Write an OBJ (and its MTL when textured).  Returns the OBJ path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = []
    if texture_png is not None:
        mtl = path.with_suffix(".mtl")
        text = ("newmtl surface\n"
                f"Kd {rgb[0]:.4f} {rgb[1]:.4f} {rgb[2]:.4f}\n"
                "Ka 0 0 0\nKs 0.05 0.05 0.05\nNs 10\n"
                f"map_Kd {texture_png.resolve()}\n")
        from acdc_drake.core.outputs import write_atomically

        write_atomically(mtl, lambda tmp: tmp.write_text(text))
        lines += [f"mtllib {mtl.name}", "usemtl surface"]
    fmt = "{:.5f}"
    lines += ["v " + " ".join(fmt.format(c) for c in v) for v in mesh.vertices]
    lines += ["vn " + " ".join(fmt.format(c) for c in n) for n in mesh.normals]
    lines += ["vt " + " ".join(fmt.format(c) for c in t) for t in mesh.uvs]
    lines += [
        "f " + " ".join(f"{i + 1}/{i + 1}/{i + 1}" for i in face) for face in mesh.faces
    ]
    from acdc_drake.core.outputs import write_atomically

    # Processes share the cache: each writes its own temporary file.
    return write_atomically(path, lambda tmp: tmp.write_text("\n".join(lines) + "\n"))
