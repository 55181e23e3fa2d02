"""The in-memory description of an indoor scene.

A scene is a list of labelled primitives (boxes, cylinders, spheres) with
materials, plus the rooms they belong to and the lights.  Everything else is
derived from it: the render geometry (merged meshes per material), the
per-object label geometry, the collision queries and the traversability map.

Semantic labels (room, object class) are for evaluation and caption
generation only; the pipeline's decisions never read them.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass, field

import numpy as np

SHAPES = ("box", "cylinder", "sphere")


@dataclass(frozen=True)
class Material:
    """A surface appearance.

    `texture` names a procedural texture (see `scene/textures.py`) or is
    empty for a flat colour; `texture_scale_m` is the world size of one
    texture tile.  `rgba` multiplies the texture (Drake's diffuse convention).
    """

    name: str
    rgba: tuple[float, float, float, float] = (0.8, 0.8, 0.8, 1.0)
    texture: str = ""
    texture_scale_m: float = 1.0


@dataclass
class SceneObject:
    """One primitive.  `size` is the full extent along the object's axes:
    box (sx, sy, sz); cylinder (2r, 2r, h) with its axis along local z;
    sphere (2r, 2r, 2r)."""

    name: str  # unique in the scene, e.g. "kitchen/fridge_0/body"
    object_class: str  # e.g. "fridge", "wall", "floor", "dining_table"
    room: str  # room name, e.g. "kitchen"; "" for shared structure
    shape: str
    size: np.ndarray
    p_WO: np.ndarray  # centre, world frame
    R_WO: np.ndarray = field(default_factory=lambda: np.eye(3))
    material: str = "default"
    # False for geometry the drone may pass (e.g. a light cone); true
    # obstacles block the traversability map and collision checks.
    is_obstacle: bool = True

    def __post_init__(self):
        if self.shape not in SHAPES:
            raise ValueError(f"shape {self.shape!r} not in {SHAPES}")
        self.size = np.asarray(self.size, dtype=float).reshape(3)
        self.p_WO = np.asarray(self.p_WO, dtype=float).reshape(3)
        self.R_WO = np.asarray(self.R_WO, dtype=float).reshape(3, 3)

    @property
    def instance(self) -> str:
        """The object instance this part belongs to ("kitchen/fridge_0")."""
        parts = self.name.split("/")
        return "/".join(parts[:2]) if len(parts) >= 2 else self.name

    def X_WO(self):
        from pydrake.math import RigidTransform, RotationMatrix

        return RigidTransform(RotationMatrix(self.R_WO), self.p_WO)

    def signed_distance(self, points_W: np.ndarray) -> np.ndarray:
        """Signed distance (m) from each point to this primitive's surface;
        negative inside."""
        p = (np.asarray(points_W, dtype=float).reshape(-1, 3) - self.p_WO) @ self.R_WO
        half = self.size / 2.0
        if self.shape == "box":
            q = np.abs(p) - half
            outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
            inside = np.minimum(q.max(axis=1), 0.0)
            return outside + inside
        if self.shape == "sphere":
            return np.linalg.norm(p, axis=1) - half[0]
        # cylinder along local z
        radial = np.linalg.norm(p[:, :2], axis=1) - half[0]
        axial = np.abs(p[:, 2]) - half[2]
        q = np.stack([radial, axial], axis=1)
        return np.linalg.norm(np.maximum(q, 0.0), axis=1) + np.minimum(q.max(axis=1), 0.0)

    def aabb(self) -> tuple[np.ndarray, np.ndarray]:
        """World-frame axis-aligned bounding box (lo, hi)."""
        half = self.size / 2.0
        if self.shape == "sphere":
            ext = half
        else:
            ext = np.abs(self.R_WO) @ half
        return self.p_WO - ext, self.p_WO + ext


@dataclass
class Room:
    """An axis-aligned room footprint; `room_type` is the generic kind
    ("kitchen"), `name` is unique in the scene ("kitchen", "washroom_2")."""

    name: str
    room_type: str
    xy_min: tuple[float, float]
    xy_max: tuple[float, float]
    height: float = 2.7
    floor_z: float = 0.0

    def contains(self, p, margin: float = 0.0) -> bool:
        return (
            self.xy_min[0] - margin <= p[0] <= self.xy_max[0] + margin
            and self.xy_min[1] - margin <= p[1] <= self.xy_max[1] + margin
        )

    @property
    def center(self) -> np.ndarray:
        return np.array(
            [
                0.5 * (self.xy_min[0] + self.xy_max[0]),
                0.5 * (self.xy_min[1] + self.xy_max[1]),
                self.floor_z + 0.5 * self.height,
            ]
        )


@dataclass
class Light:
    position: tuple[float, float, float]
    intensity: float = 1.0


@dataclass
class SceneModel:
    """A complete scene.  `kind` is one of the generator's scene types, `seed`
    the generator seed that produced it."""

    name: str
    kind: str
    seed: int
    rooms: list[Room]
    objects: list[SceneObject]
    materials: dict[str, Material]
    lights: list[Light] = field(default_factory=list)
    # Free-text style words of this variation, e.g. ["modern", "bright"];
    # used for captions only.
    style: list[str] = field(default_factory=list)

    def obstacles(self) -> list[SceneObject]:
        return [o for o in self.objects if o.is_obstacle]

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        los, his = zip(*(o.aabb() for o in self.objects))
        return np.min(los, axis=0), np.max(his, axis=0)

    def room_at(self, p) -> Room | None:
        for room in self.rooms:
            if room.contains(p):
                return room
        return None

    def room(self, name: str) -> Room:
        for room in self.rooms:
            if room.name == name:
                return room
        raise KeyError(f"scene {self.name!r} has no room {name!r}; rooms: {[r.name for r in self.rooms]}")

    def object_classes(self) -> list[str]:
        return sorted({o.object_class for o in self.objects})

    def signed_distance(self, points_W: np.ndarray) -> np.ndarray:
        """Distance (m) from each point to the nearest obstacle surface;
        negative inside an obstacle.  Exact for the primitives."""
        pts = np.asarray(points_W, dtype=float).reshape(-1, 3)
        best = np.full(len(pts), np.inf)
        for obj in self.obstacles():
            lo, hi = obj.aabb()
            # Cheap reject: the AABB distance is a lower bound on the true one.
            d_box = np.linalg.norm(np.maximum(np.maximum(lo - pts, pts - hi), 0.0), axis=1)
            near = d_box < best
            if np.any(near):
                best[near] = np.minimum(best[near], obj.signed_distance(pts[near]))
        return best

    def content_hash(self) -> str:
        """A stable hash of the geometry and materials, for caches."""
        h = hashlib.sha256()
        for o in self.objects:
            h.update(
                json.dumps(
                    [o.name, o.object_class, o.room, o.shape, o.material, o.is_obstacle]
                ).encode()
            )
            h.update(np.round(np.concatenate([o.size, o.p_WO, o.R_WO.ravel()]), 6).tobytes())
        for m in sorted(self.materials.values(), key=lambda m: m.name):
            h.update(json.dumps(dataclasses.asdict(m), sort_keys=True).encode())
        for light in self.lights:
            h.update(np.round(np.array(light.position + (light.intensity,)), 6).tobytes())
        return h.hexdigest()[:16]


def nearest_obstacle(scene: SceneModel, point) -> tuple[SceneObject, float]:
    """The obstacle closest to `point` and its signed distance (m)."""
    p = np.asarray(point, dtype=float).reshape(1, 3)
    best, best_d = None, np.inf
    for obj in scene.obstacles():
        d = float(obj.signed_distance(p)[0])
        if d < best_d:
            best, best_d = obj, d
    return best, best_d
