"""Captions of rendered frames, composed from ground truth.

A frame's *facts* (the room the camera is in, the visible objects with
their pixel share, horizontal position, colour, texture and whether they
hang on a wall, the scene's style words) come from the label image and the
scene model.  `caption_set` turns facts into every caption that is true of
the frame, tagged by kind, so that training can both sample captions and
know which other captions in a batch are also true of an image.
"""

from __future__ import annotations

import colorsys
from dataclasses import dataclass, field

import numpy as np

from acdc_drake.scene.model import SceneModel

# Classes that make up every room; naming them says nothing about a view.
STRUCTURAL_CLASSES = frozenset({"wall", "floor", "ceiling", "baseboard", "skirting", "doorframe", "door_frame", "beam"})

# Pixel share above which an object counts as visible in a frame, and the
# shares that make it "small" or "large".
MIN_VISIBLE_FRACTION = 0.005
SMALL_FRACTION = 0.02
LARGE_FRACTION = 0.15

CAPTION_KINDS = ("room", "object", "attribute", "pair")

# Texture names -> the adjective a person would use.
_TEXTURE_WORDS = {
    "wood": "wooden",
    "parquet": "wooden",
    "oak": "wooden",
    "walnut": "wooden",
    "marble": "marble",
    "tile": "tiled",
    "tiles": "tiled",
    "brick": "brick",
    "fabric": "fabric",
    "linen": "fabric",
    "leather": "leather",
    "metal": "metal",
    "steel": "metal",
    "stone": "stone",
    "concrete": "concrete",
    "carpet": "carpeted",
    "glass": "glass",
    "velvet": "velvet",
}


# Class identifiers whose plain words are not what people say.
_CLASS_WORDS = {"tv": "television"}


def words(identifier: str) -> str:
    """"dining_table" -> "dining table"; trailing instance numbers dropped."""
    if identifier in _CLASS_WORDS:
        return _CLASS_WORDS[identifier]
    parts = [p for p in identifier.replace("-", "_").split("_") if p and not p.isdigit()]
    return " ".join(parts)


def article(phrase: str) -> str:
    return ("an " if phrase[:1].lower() in "aeiou" else "a ") + phrase


def colour_word(rgba) -> str:
    """A basic colour name for an RGB(A) in [0, 1]."""
    r, g, b = (float(c) for c in rgba[:3])
    h, s, v = colorsys.rgb_to_hsv(r, g, b)
    if v < 0.18:
        return "black"
    if s < 0.14:
        return "white" if v > 0.82 else "grey"
    hue = h * 360.0
    if (hue < 50 or hue >= 345) and v < 0.62:
        return "brown"
    if 20 <= hue < 50 and s < 0.45:
        return "beige"
    if hue < 15 or hue >= 345:
        return "red"
    if hue < 40:
        return "orange"
    if hue < 70:
        return "yellow"
    if hue < 170:
        return "green"
    if hue < 255:
        return "blue"
    if hue < 295:
        return "purple"
    return "pink"


_TEXTURE_MEAN: dict[str, np.ndarray] = {}


def albedo(material) -> np.ndarray:
    """Mean surface colour (RGB in [0, 1]): the texture's mean colour times
    the material colour, as the renderer multiplies them."""
    rgb = np.asarray(material.rgba[:3], dtype=float)
    if material.texture:
        if material.texture not in _TEXTURE_MEAN:
            try:
                from acdc_drake.scene.textures import texture_image

                _TEXTURE_MEAN[material.texture] = texture_image(material.texture).reshape(-1, 3).mean(0) / 255.0
            except Exception:  # unknown texture: fall back to the tint alone
                _TEXTURE_MEAN[material.texture] = np.ones(3)
        rgb = rgb * _TEXTURE_MEAN[material.texture]
    return rgb


def texture_word(texture: str) -> str:
    for token in texture.lower().replace("-", "_").split("_"):
        if token in _TEXTURE_WORDS:
            return _TEXTURE_WORDS[token]
    return ""


@dataclass
class InstanceInfo:
    """What the scene model says about one labelled instance."""

    object_class: str
    room: str
    colour: str
    texture: str
    on_wall: bool


@dataclass
class VisibleObject:
    object_class: str
    fraction: float
    centre_x: float  # pixel centroid of the largest instance, 0 (left) .. 1 (right)
    colour: str
    texture: str
    on_wall: bool

    @property
    def position(self) -> str:
        if self.centre_x < 0.36:
            return "left"
        if self.centre_x > 0.64:
            return "right"
        return "centre"

    @property
    def size(self) -> str:
        if self.fraction >= LARGE_FRACTION:
            return "large"
        if self.fraction < SMALL_FRACTION:
            return "small"
        return ""


@dataclass
class FrameFacts:
    room_type: str  # "" when the camera is in no room
    objects: list[VisibleObject] = field(default_factory=list)
    style: list[str] = field(default_factory=list)

    def mirrored(self) -> "FrameFacts":
        """The facts of the left-right mirrored image."""
        objs = [
            VisibleObject(o.object_class, o.fraction, 1.0 - o.centre_x, o.colour, o.texture, o.on_wall)
            for o in self.objects
        ]
        return FrameFacts(self.room_type, objs, list(self.style))


def instance_infos(scene: SceneModel, instances: list[str]) -> list[InstanceInfo]:
    """Colour, texture and wall mounting of each renderer instance."""
    by_instance: dict[str, list] = {}
    for obj in scene.objects:
        by_instance.setdefault(obj.instance, []).append(obj)
    walls = [o.aabb() for o in scene.objects if o.object_class == "wall"]
    infos = []
    for name in instances:
        parts = by_instance.get(name, [])
        if not parts:
            infos.append(InstanceInfo(name, "", "", "", False))
            continue
        main = max(parts, key=lambda o: float(np.prod(o.size)))
        material = scene.materials.get(main.material)
        colour = colour_word(albedo(material)) if material else ""
        texture = texture_word(material.texture or material.name) if material else ""
        lo = np.min([o.aabb()[0] for o in parts], axis=0)
        hi = np.max([o.aabb()[1] for o in parts], axis=0)
        room = scene.room_at(0.5 * (lo + hi))
        floor_z = room.floor_z if room else 0.0
        # Hanging on a wall: well above the floor, touching a wall, and not
        # standing on another piece of furniture.
        on_wall = False
        if main.object_class not in STRUCTURAL_CLASSES and lo[2] - floor_z > 0.8:
            for wlo, whi in walls:
                gap = np.maximum(np.maximum(wlo - hi, lo - whi), 0.0)
                if np.linalg.norm(gap[:2]) < 0.08 and gap[2] == 0.0:
                    on_wall = True
                    break
            if on_wall:
                on_wall = not any(
                    o.instance != name
                    and o.object_class not in STRUCTURAL_CLASSES
                    and abs(o.aabb()[1][2] - lo[2]) < 0.05
                    and np.all(o.aabb()[0][:2] < hi[:2])
                    and np.all(o.aabb()[1][:2] > lo[:2])
                    for o in scene.obstacles()
                )
        infos.append(InstanceInfo(main.object_class, main.room, colour, texture, on_wall))
    return infos


def frame_facts(
    label: np.ndarray,
    infos: list[InstanceInfo],
    room_type: str,
    style: list[str] | None = None,
    min_fraction: float = MIN_VISIBLE_FRACTION,
) -> FrameFacts:
    """Facts of one frame from its label image (instance ids, -1 = none)."""
    h, w = label.shape
    valid = label >= 0
    ids, counts = np.unique(label[valid], return_counts=True)
    per_class: dict[str, dict] = {}
    cols = np.broadcast_to(np.arange(w)[None, :], label.shape)
    for i, c in zip(ids, counts):
        info = infos[int(i)]
        if info.object_class in STRUCTURAL_CLASSES:
            continue
        entry = per_class.setdefault(info.object_class, {"fraction": 0.0, "largest": -1, "count": 0, "info": info})
        entry["fraction"] += c / label.size
        if c > entry["count"]:
            entry["largest"], entry["count"], entry["info"] = int(i), int(c), info
    objects = []
    for cls, e in per_class.items():
        if e["fraction"] < min_fraction:
            continue
        centre_x = float(cols[label == e["largest"]].mean() + 0.5) / w
        info = e["info"]
        objects.append(VisibleObject(cls, float(e["fraction"]), centre_x, info.colour, info.texture, info.on_wall))
    objects.sort(key=lambda o: -o.fraction)
    return FrameFacts(room_type, objects, list(style or []))


def caption_set(facts: FrameFacts, max_objects: int = 6) -> list[tuple[str, str]]:
    """Every caption true of the frame, as (text, kind) with kind in
    CAPTION_KINDS; no duplicates, deterministic order."""
    out: dict[str, str] = {}

    def add(text: str, kind: str) -> None:
        out.setdefault(text, kind)

    room = words(facts.room_type) if facts.room_type else ""
    if room:
        add(f"the {room}", "room")
        add(article(room), "room")
        add(f"a view of the {room}", "room")
        add(f"inside the {room}", "room")
        for s in facts.style:
            add(f"{article(words(s))} {room}", "room")
    objs = [o for o in facts.objects][:max_objects]
    for o in objs:
        name = words(o.object_class)
        add(article(name), "object")
        add(f"the {name}", "object")
        if room:
            add(f"{article(name)} in the {room}", "object")
            add(f"{article(room)} with {article(name)}", "object")
        if o.colour:
            add(f"{article(o.colour + ' ' + name)}", "attribute")
        if o.texture:
            add(f"{article(o.texture + ' ' + name)}", "attribute")
        if o.position == "centre":
            add(f"{article(name)} in the centre", "attribute")
        else:
            add(f"{article(name)} on the {o.position}", "attribute")
        if o.size:
            add(f"{article(o.size + ' ' + name)}", "attribute")
        if o.on_wall:
            add(f"{article(name)} on the wall", "attribute")
    for a in range(min(3, len(objs))):
        for b in range(a + 1, min(3, len(objs))):
            na, nb = words(objs[a].object_class), words(objs[b].object_class)
            if na == nb:
                continue
            add(f"{article(na)} and {article(nb)}", "pair")
            add(f"{article(na)} with {article(nb)}", "pair")
            if room:
                add(f"{article(room)} with {article(na)} and {article(nb)}", "pair")
    return list(out.items())
