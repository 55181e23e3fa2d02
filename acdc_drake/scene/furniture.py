"""Furniture assembled from labelled primitives.

A `Piece` is one object instance ("kitchen/fridge_0") in its own frame:
origin on the floor (or on the surface it stands on) at the centre of its
footprint, +y its front (the side a person uses), +z up.  `yaw` turns the
piece about world z.  Every builder below adds the parts of one piece; all
parts share the piece's object class, as the labels require.

Dimensions follow ordinary furniture (seat 0.45 m, table 0.75 m, counter
0.9 m) so that renders read as what they are.
"""

from __future__ import annotations

import math

import numpy as np

from acdc_drake.scene.model import Material, SceneObject

# Rotations that turn a primitive's local z axis onto world x or y.
JAMB_W = 0.06  # door casing width
AXIS_X = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
AXIS_Y = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def rot_z(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class SceneBuilder:
    """Collects objects and materials, and numbers instances per room."""

    def __init__(self):
        self.objects: list[SceneObject] = []
        self.materials: dict[str, Material] = {}
        self._names: set[str] = set()
        self._counters: dict[tuple[str, str], int] = {}

    def material(self, name: str, rgba, texture: str = "", scale: float = 1.0) -> str:
        rgba = tuple(float(round(c, 4)) for c in rgba)
        if len(rgba) == 3:
            rgba = rgba + (1.0,)
        if name in self.materials:
            return name
        self.materials[name] = Material(name=name, rgba=rgba, texture=texture, texture_scale_m=float(scale))
        return name

    def piece(self, room: str, object_class: str, x: float, y: float, yaw: float = 0.0, z: float = 0.0) -> "Piece":
        k = self._counters.get((room, object_class), 0)
        self._counters[(room, object_class)] = k + 1
        return Piece(self, f"{room}/{object_class}_{k}", object_class, room, np.array([x, y, z], float), yaw)

    def add(self, obj: SceneObject) -> None:
        if obj.name in self._names:
            raise ValueError(f"duplicate scene object name {obj.name!r}")
        if obj.material not in self.materials:
            raise ValueError(f"object {obj.name!r} uses unregistered material {obj.material!r}")
        self._names.add(obj.name)
        self.objects.append(obj)


class Piece:
    """One furniture instance; parts are given in the piece frame."""

    def __init__(self, builder: SceneBuilder, instance: str, object_class: str, room: str, origin, yaw: float):
        self.b = builder
        self.instance = instance
        self.object_class = object_class
        self.room = room
        self.origin = np.asarray(origin, float)
        self.R = rot_z(yaw)
        self._parts: dict[str, int] = {}

    def _name(self, part: str) -> str:
        k = self._parts.get(part, 0)
        self._parts[part] = k + 1
        return f"{self.instance}/{part}" if k == 0 else f"{self.instance}/{part}_{k}"

    def _add(self, part, shape, size, center, material, R_local=None, obstacle=True):
        R_local = np.eye(3) if R_local is None else R_local
        self.b.add(
            SceneObject(
                name=self._name(part),
                object_class=self.object_class,
                room=self.room,
                shape=shape,
                size=np.asarray(size, float),
                p_WO=self.origin + self.R @ np.asarray(center, float),
                R_WO=self.R @ R_local,
                material=material,
                is_obstacle=obstacle,
            )
        )

    def box(self, part, size, center, material, R_local=None, obstacle=True):
        self._add(part, "box", size, center, material, R_local, obstacle)

    def cyl(self, part, radius, height, center, material, axis="z", obstacle=True):
        R_local = {"z": None, "x": AXIS_X, "y": AXIS_Y}[axis]
        self._add(part, "cylinder", (2 * radius, 2 * radius, height), center, material, R_local, obstacle)

    def sphere(self, part, radius, center, material, obstacle=True, squash=(1.0, 1.0, 1.0)):
        size = 2 * radius * np.asarray(squash, float)
        self._add(part, "sphere", size, center, material, None, obstacle)


# ------------------------------------------------------------ furniture --
# Every function takes a Piece (already placed) and the materials it needs.


def table(p: Piece, w, d, h, top, legs, style="four", round_top=False, top_t=0.04):
    """Dining/coffee/side table.  `style`: "four" legs, "pedestal", "trestle"."""
    if round_top:
        p.cyl("top", w / 2, top_t, (0, 0, h - top_t / 2), top)
    else:
        p.box("top", (w, d, top_t), (0, 0, h - top_t / 2), top)
    leg_h = h - top_t
    if style == "pedestal":
        p.cyl("column", 0.05, leg_h - 0.03, (0, 0, 0.03 + (leg_h - 0.03) / 2), legs)
        p.cyl("base", min(w, d) * 0.3, 0.03, (0, 0, 0.015), legs)
    elif style == "trestle":
        for sx in (-1, 1):
            x = sx * (w / 2 - 0.18)
            p.box("trestle_leg", (0.07, 0.07, leg_h - 0.06), (x, 0, 0.06 + (leg_h - 0.06) / 2), legs)
            p.box("trestle_foot", (0.08, d * 0.8, 0.06), (x, 0, 0.03), legs)
        p.box("stretcher", (w - 0.36, 0.05, 0.06), (0, 0, 0.3), legs)
    else:
        inset = 0.05 if not round_top else w / 2 * 0.35
        lx, ly = w / 2 - inset - 0.025, d / 2 - inset - 0.025
        for sx in (-1, 1):
            for sy in (-1, 1):
                p.box("leg", (0.05, 0.05, leg_h), (sx * lx, sy * ly, leg_h / 2), legs)
        if not round_top:
            p.box("apron", (w - 2 * inset, 0.02, 0.08), (0, ly, leg_h - 0.04), legs)
            p.box("apron", (w - 2 * inset, 0.02, 0.08), (0, -ly, leg_h - 0.04), legs)


def chair(p: Piece, frame, seat, w=0.44, d=0.44, seat_h=0.46, back_h=0.44, upholstered=True):
    """A chair facing +y: four legs, seat, back at -y."""
    leg = 0.035
    lx, ly = w / 2 - leg / 2, d / 2 - leg / 2
    for sx in (-1, 1):
        for sy in (-1, 1):
            p.box("leg", (leg, leg, seat_h - 0.05), (sx * lx, sy * ly, (seat_h - 0.05) / 2), frame)
    p.box("seat", (w, d, 0.05), (0, 0, seat_h - 0.025), seat if upholstered else frame)
    for sx in (-1, 1):
        p.box("back_post", (leg, leg, back_h), (sx * lx, -ly, seat_h + back_h / 2), frame)
    p.box("back", (w - 2 * leg, 0.03, back_h * 0.55), (0, -ly, seat_h + back_h * 0.68), seat if upholstered else frame)


def stool(p: Piece, seat, metal, h=0.75, r=0.19):
    p.cyl("seat", r, 0.06, (0, 0, h - 0.03), seat)
    p.cyl("pole", 0.025, h - 0.06, (0, 0, (h - 0.06) / 2), metal)
    p.cyl("base", r * 0.9, 0.02, (0, 0, 0.01), metal)
    p.cyl("footrest", r * 0.8, 0.015, (0, 0, h * 0.38), metal)


def office_chair(p: Piece, seat, metal):
    p.cyl("base", 0.3, 0.03, (0, 0, 0.06), metal)
    p.cyl("pole", 0.03, 0.36, (0, 0, 0.25), metal)
    p.box("seat", (0.5, 0.48, 0.08), (0, 0, 0.47), seat)
    p.box("back", (0.46, 0.06, 0.55), (0, -0.24, 0.82), seat)


def sofa(p: Piece, w, fabric, cushion, legs, d=0.9, seat_h=0.44, back_h=0.86, arms=True, pillows=None, n_seats=None):
    """Sofa facing +y: base, back, arms, seat and back cushions, legs."""
    arm_w = 0.16 if arms else 0.0
    p.box("base", (w, d, seat_h - 0.18), (0, 0, 0.08 + (seat_h - 0.18) / 2), fabric)
    p.box("back", (w, 0.18, back_h - 0.08), (0, -d / 2 + 0.09, 0.08 + (back_h - 0.08) / 2), fabric)
    if arms:
        for sx in (-1, 1):
            p.box("arm", (arm_w, d, 0.62 - 0.08), (sx * (w / 2 - arm_w / 2), 0, 0.08 + 0.27), fabric)
    n = n_seats or max(1, int(round((w - 2 * arm_w) / 0.65)))
    cw = (w - 2 * arm_w) / n
    for i in range(n):
        x = -w / 2 + arm_w + cw * (i + 0.5)
        p.box("seat_cushion", (cw - 0.02, d - 0.22, 0.16), (x, 0.09, seat_h - 0.08 + 0.02), cushion)
        p.box("back_cushion", (cw - 0.04, 0.16, 0.42), (x, -d / 2 + 0.26, seat_h + 0.24), cushion)
    for sx in (-1, 1):
        for sy in (-1, 1):
            p.cyl("leg", 0.025, 0.08, (sx * (w / 2 - 0.06), sy * (d / 2 - 0.06), 0.04), legs)
    if pillows:
        for sx in (-1, 1):
            x = sx * (w / 2 - arm_w - 0.22)
            p.box("throw_pillow", (0.4, 0.12, 0.36), (x, -d / 2 + 0.4, seat_h + 0.26), pillows)


def bed(p: Piece, w, l, frame, sheet, blanket, pillow, head_h=1.05, foot=False, throw=None):
    """Bed with its head against the wall at -y: frame, legs, headboard,
    mattress, blanket over the lower part, pillows."""
    frame_top = 0.34
    p.box("frame", (w + 0.08, l + 0.06, 0.2), (0, 0.03, frame_top - 0.1), frame)
    for sx in (-1, 1):
        for sy in (-1, 1):
            p.box("leg", (0.07, 0.07, frame_top - 0.2), (sx * (w / 2 - 0.0), sy * (l / 2 - 0.02) + 0.03, (frame_top - 0.2) / 2), frame)
    p.box("headboard", (w + 0.14, 0.07, head_h), (0, -l / 2 - 0.035, head_h / 2), frame)
    if foot:
        p.box("footboard", (w + 0.1, 0.06, 0.55), (0, l / 2 + 0.06 + 0.03, 0.275), frame)
    mattress_top = frame_top + 0.22
    p.box("mattress", (w, l, 0.22), (0, 0, frame_top + 0.11), sheet)
    cover = 0.68 * l
    p.box("blanket", (w + 0.04, cover, 0.06), (0, l / 2 - cover / 2 + 0.02, mattress_top + 0.02), blanket)
    p.box("blanket_side", (w + 0.06, cover, 0.2), (0, l / 2 - cover / 2 + 0.02, mattress_top - 0.1), blanket)
    if throw:
        p.box("throw", (w + 0.08, 0.45, 0.07), (0, l / 2 - 0.3, mattress_top + 0.03), throw)
    n = 2 if w > 1.1 else 1
    pw = (w - 0.16) / n
    for i in range(n):
        x = -w / 2 + 0.08 + pw * (i + 0.5)
        p.box("pillow", (pw - 0.06, 0.36, 0.14), (x, -l / 2 + 0.25, mattress_top + 0.06), pillow)


def cabinet(p: Piece, w, d, h, body, front, handle, drawers=0, doors=0, legs=None, top=None):
    """Box furniture (nightstand, dresser, sideboard, wardrobe) with drawer
    or door fronts and handles on the +y face."""
    base = 0.08 if legs else 0.0
    p.box("body", (w, d, h - base), (0, 0, base + (h - base) / 2), body)
    if legs:
        for sx in (-1, 1):
            for sy in (-1, 1):
                p.box("leg", (0.04, 0.04, base), (sx * (w / 2 - 0.04), sy * (d / 2 - 0.04), base / 2), legs)
    if top:
        p.box("top", (w + 0.02, d + 0.02, 0.03), (0, 0, h + 0.015), top)
    fy = d / 2 + 0.01
    if drawers:
        gap = 0.02
        dh = (h - base - gap * (drawers + 1)) / drawers
        for i in range(drawers):
            z = base + gap + dh * (i + 0.5) + gap * i
            p.box("drawer", (w - 0.05, 0.02, dh), (0, fy, z), front)
            p.box("handle", (min(0.18, w * 0.3), 0.025, 0.02), (0, fy + 0.02, z + dh * 0.2), handle)
    elif doors:
        dw = (w - 0.02 * (doors + 1)) / doors
        for i in range(doors):
            x = -w / 2 + 0.02 + dw * (i + 0.5) + 0.02 * i
            p.box("door", (dw, 0.02, h - base - 0.04), (x, fy, base + (h - base) / 2), front)
            hx = x + (dw / 2 - 0.06) * (1 if i % 2 == 0 else -1) * (1 if doors > 1 else 1)
            p.box("handle", (0.02, 0.025, min(0.3, h * 0.2)), (hx, fy + 0.02, base + (h - base) * 0.55), handle)


def bookshelf(p: Piece, rng, w, d, h, wood, books_mat, shelves=4, fill=0.8):
    """Open shelf with a back panel, boards and blocks of books."""
    t = 0.025
    p.box("side", (t, d, h), (-w / 2 + t / 2, 0, h / 2), wood)
    p.box("side", (t, d, h), (w / 2 - t / 2, 0, h / 2), wood)
    p.box("back", (w - 2 * t, 0.015, h), (0, -d / 2 + 0.0075, h / 2), wood)
    gap = (h - t) / shelves
    for i in range(shelves + 1):
        p.box("board", (w - 2 * t, d - 0.015, t), (0, 0.0075, i * gap + t / 2), wood)
    for i in range(shelves):
        z0 = i * gap + t
        x = -w / 2 + t + 0.01
        x_end = w / 2 - t - 0.01
        while x < x_end - 0.08:
            bw = float(rng.uniform(0.12, 0.3))
            bw = min(bw, x_end - x)
            if rng.random() < fill:
                bh = float(rng.uniform(0.55, 0.85)) * (gap - t)
                p.box("books", (bw, d * 0.75, bh), (x + bw / 2, 0.0, z0 + bh / 2), books_mat)
            x += bw + 0.005


def shelf_rack(p: Piece, rng, w, d, h, frame, boards, items: list[str], levels=4, fill=0.8, item_kind="box"):
    """Metal/wire shelving: four posts, boards, items (boxes or cylinders)."""
    for sx in (-1, 1):
        for sy in (-1, 1):
            p.cyl("post", 0.015, h, (sx * (w / 2 - 0.02), sy * (d / 2 - 0.02), h / 2), frame)
    gap = (h - 0.1) / (levels - 1)
    for i in range(levels):
        z = 0.1 + i * gap
        p.box("board", (w, d, 0.02), (0, 0, z), boards)
        if i == levels - 1:
            continue
        x = -w / 2 + 0.05
        while x < w / 2 - 0.15:
            iw = float(rng.uniform(0.18, 0.4))
            iw = min(iw, w / 2 - 0.04 - x)
            if rng.random() < fill and iw > 0.1:
                ih = float(rng.uniform(0.4, 0.85)) * (gap - 0.04)
                mat = items[int(rng.integers(0, len(items)))]
                if item_kind == "cylinder" or (item_kind == "mixed" and rng.random() < 0.5):
                    r = min(iw, d * 0.8) / 2
                    p.cyl("item", r, ih, (x + iw / 2, 0, z + 0.01 + ih / 2), mat)
                else:
                    p.box("item", (iw, d * 0.8, ih), (x + iw / 2, 0, z + 0.01 + ih / 2), mat)
            x += iw + 0.03


def wardrobe(p: Piece, w, d, h, body, front, handle):
    cabinet(p, w, d, h, body, front, handle, doors=2 if w > 0.7 else 1)
    p.box("crown", (w + 0.04, d + 0.03, 0.04), (0, 0.0, h + 0.02), body)


def tv(p: Piece, w, screen, frame, stand=True, z=0.0):
    """Flat screen facing +y; `z` is the height of the screen bottom."""
    h = w * 0.5625
    p.box("panel", (w + 0.03, 0.05, h + 0.03), (0, 0, z + h / 2), frame)
    p.box("screen", (w, 0.01, h), (0, 0.03, z + h / 2), screen)
    if stand:
        p.box("neck", (0.06, 0.04, z), (0, -0.02, z / 2), frame)
        p.box("foot", (0.35, 0.2, 0.015), (0, 0, 0.0075), frame)


def plant(p: Piece, rng, height, pot, soil, leaves, stem, pot_r=None):
    """A potted plant: pot, soil, stem(s) and clusters of foliage spheres."""
    pot_r = pot_r or max(0.08, 0.14 * height)
    pot_h = pot_r * 1.6
    p.cyl("pot", pot_r, pot_h, (0, 0, pot_h / 2), pot)
    p.cyl("rim", pot_r * 1.08, 0.03, (0, 0, pot_h - 0.015), pot)
    p.cyl("soil", pot_r * 0.95, 0.01, (0, 0, pot_h + 0.005), soil)
    crown_z = pot_h + (height - pot_h) * 0.65
    if height > 0.8:
        p.cyl("stem", 0.02, crown_z - pot_h, (0, 0, pot_h + (crown_z - pot_h) / 2), stem)
    r0 = max(0.1, (height - pot_h) * 0.3)
    n = int(rng.integers(4, 7))
    p.sphere("foliage", r0, (0, 0, crown_z), leaves)
    for i in range(n):
        ang = 2 * math.pi * i / n + float(rng.uniform(-0.3, 0.3))
        rad = r0 * float(rng.uniform(0.6, 0.9))
        dz = float(rng.uniform(-0.35, 0.45)) * r0
        # Keep the crown inside the plant's nominal height and footprint.
        z = min(crown_z + dz, height - rad * 0.7)
        p.sphere("foliage", rad * 0.75, (math.cos(ang) * r0 * 0.8, math.sin(ang) * r0 * 0.8, z), leaves)


def floor_lamp(p: Piece, metal, shade, h=1.65):
    p.cyl("base", 0.14, 0.03, (0, 0, 0.015), metal)
    p.cyl("pole", 0.015, h - 0.28, (0, 0, (h - 0.28) / 2 + 0.03), metal)
    p.cyl("shade", 0.2, 0.28, (0, 0, h - 0.14), shade)


def table_lamp(p: Piece, base_mat, shade, h=0.45):
    """Lamp standing on a surface (the piece origin is on that surface)."""
    p.cyl("base", 0.07, 0.04, (0, 0, 0.02), base_mat)
    p.cyl("stem", 0.02, h * 0.5, (0, 0, 0.04 + h * 0.25), base_mat)
    p.cyl("shade", 0.14, h * 0.42, (0, 0, h - h * 0.21), shade)


def vase_with_flowers(p: Piece, vase, stem, flowers, h=0.35):
    p.cyl("vase", 0.06, h * 0.55, (0, 0, h * 0.275), vase)
    p.cyl("stems", 0.015, h * 0.35, (0, 0, h * 0.55 + h * 0.175), stem)
    for i in range(3):
        a = i * 2.1
        p.sphere("bloom", 0.05, (0.05 * math.cos(a), 0.05 * math.sin(a), h - 0.03), flowers)


def bowl(p: Piece, bowl_mat, fruit: list[str]):
    p.cyl("bowl", 0.13, 0.07, (0, 0, 0.035), bowl_mat)
    for i, m in enumerate(fruit[:3]):
        a = i * 2.1
        p.sphere("fruit", 0.045, (0.05 * math.cos(a), 0.05 * math.sin(a), 0.1), m)


def painting(p: Piece, w, h, frame, canvas):
    """Framed canvas on a wall; the piece origin is at the wall surface at the
    canvas bottom, +y out of the wall."""
    b = 0.04
    p.box("frame", (w + 2 * b, 0.03, h + 2 * b), (0, 0.015, h / 2), frame)
    p.box("canvas", (w, 0.01, h), (0, 0.035, h / 2), canvas)


def mirror(p: Piece, w, h, frame, glass):
    p.box("frame", (w + 0.06, 0.025, h + 0.06), (0, 0.0125, h / 2), frame)
    p.box("glass", (w, 0.01, h), (0, 0.03, h / 2), glass)


def wall_clock(p: Piece, face, rim):
    p.cyl("rim", 0.17, 0.04, (0, 0.02, 0), rim, axis="y")
    p.cyl("face", 0.15, 0.01, (0, 0.045, 0), face, axis="y")
    p.box("hand", (0.012, 0.005, 0.11), (0, 0.052, 0.045), rim)


def window(p: Piece, w, h, frame, glass, sill):
    """Window on a wall: frame, cross mullions, bright pane, sill.  Origin at
    the wall surface at the bottom of the opening, +y into the room."""
    f = 0.06
    p.box("pane", (w, 0.01, h), (0, 0.005, h / 2), glass)
    p.box("frame", (w + 2 * f, 0.06, f), (0, 0.03, -f / 2), frame)
    p.box("frame", (w + 2 * f, 0.06, f), (0, 0.03, h + f / 2), frame)
    p.box("frame", (f, 0.06, h), (-w / 2 - f / 2, 0.03, h / 2), frame)
    p.box("frame", (f, 0.06, h), (w / 2 + f / 2, 0.03, h / 2), frame)
    p.box("mullion", (0.035, 0.04, h), (0, 0.02, h / 2), frame)
    p.box("transom", (w, 0.04, 0.035), (0, 0.02, h * 0.62), frame)
    p.box("sill", (w + 2 * f + 0.06, 0.14, 0.04), (0, 0.07, -f - 0.02), sill)


def curtain(p: Piece, w, h, fabric):
    """A hanging curtain panel; origin at the floor under its centre."""
    folds = 3
    fw = w / folds
    for i in range(folds):
        x = -w / 2 + fw * (i + 0.5)
        dy = 0.02 if i % 2 else 0.0
        p.box("panel", (fw, 0.04, h), (x, dy, 0.05 + h / 2), fabric)


def door(p: Piece, width, height, wall_t, frame, leaf, knob, open_angle_deg=None, hinge_left=True, swing=1):
    """Door in a wall opening.  Origin at the floor in the centre of the
    opening on the wall's centre line, +y towards the room the leaf swings
    into (`swing`=1).  `open_angle_deg` None: closed; 90: perpendicular to
    the wall; about 175: swung back against the wall beside the opening.  Without a leaf (`leaf` None) this is a
    cased doorway."""
    jamb = JAMB_W
    depth = wall_t + 0.04
    for sx in (-1, 1):
        p.box("jamb", (jamb, depth, height + jamb), (sx * (width / 2 + jamb / 2), 0, (height + jamb) / 2), frame)
    p.box("head", (width + 2 * jamb, depth, jamb), (0, 0, height + jamb / 2), frame)
    if leaf is None:
        return
    t = 0.04
    leaf_h = height - 0.01
    # An open leaf stands just outside the clear opening.
    swung_back = (open_angle_deg or 0.0) > 135.0  # resting against the wall
    hinge_x = (width / 2 + (JAMB_W if swung_back else t / 2 if open_angle_deg else 0.0)) * (-1 if hinge_left else 1)
    hinge = np.array([hinge_x, swing * (depth / 2 + t / 2 if open_angle_deg else 0.0), 0.0])
    a = math.radians(open_angle_deg or 0.0) * (1 if hinge_left else -1) * swing
    along = np.array([math.cos(a), math.sin(a), 0.0]) * (1 if hinge_left else -1)
    R_leaf = rot_z(a)
    c = hinge + along * (width / 2)
    p.box("leaf", (width, t, leaf_h), (c[0], c[1], leaf_h / 2), leaf, R_local=R_leaf)
    # Handle on the free edge, both faces.
    tip = hinge + along * (width - 0.08)
    normal = np.array([-along[1], along[0], 0.0])
    for s in (-1, 1):
        q = tip + normal * s * (t / 2 + 0.03)
        p.sphere("knob", 0.03, (q[0], q[1], 1.0), knob)


def ceiling_light(p: Piece, ceiling_z, shade, bulb, style="flush", drop=0.5, cord=None):
    """Ceiling fixture.  "flush": a glowing disc; "pendant": cord and
    shade hanging `drop` metres; "chandelier": ring of glowing bulbs."""
    if style == "pendant":
        p.cyl("cord", 0.008, drop, (0, 0, ceiling_z - drop / 2), cord or shade)
        p.cyl("shade", 0.18, 0.2, (0, 0, ceiling_z - drop - 0.1), shade)
        p.cyl("bulb", 0.13, 0.02, (0, 0, ceiling_z - drop - 0.21), bulb)
    elif style == "chandelier":
        p.cyl("rod", 0.015, drop, (0, 0, ceiling_z - drop / 2), cord or shade)
        p.cyl("ring", 0.35, 0.04, (0, 0, ceiling_z - drop), shade)
        for i in range(8):
            a = i * math.pi / 4
            p.sphere("bulb", 0.05, (0.35 * math.cos(a), 0.35 * math.sin(a), ceiling_z - drop + 0.07), bulb)
    else:
        p.cyl("base", 0.24, 0.03, (0, 0, ceiling_z - 0.015), shade)
        p.cyl("diffuser", 0.2, 0.05, (0, 0, ceiling_z - 0.055), bulb)


def rug(p: Piece, w, d, mat, border=None):
    p.box("rug", (w, d, 0.012), (0, 0, 0.006), mat)
    if border:
        for sy in (-1, 1):
            p.box("border", (w, 0.08, 0.014), (0, sy * (d / 2 - 0.04), 0.007), border)


def counter(p: Piece, w, body, front, top, handle, d=0.62, h=0.9, drawers=False):
    """Base kitchen cabinet with worktop, facing +y."""
    p.box("plinth", (w, d - 0.06, 0.1), (0, -0.03, 0.05), body)
    p.box("body", (w, d - 0.04, h - 0.14), (0, -0.02, 0.1 + (h - 0.14) / 2), body)
    p.box("top", (w, d, 0.04), (0, 0, h - 0.02), top)
    fy = d / 2 - 0.04 + 0.01
    if drawers:
        for i, z in enumerate((0.28, 0.53, 0.75)):
            p.box("drawer", (w - 0.04, 0.02, 0.2), (0, fy, z), front)
            p.box("handle", (0.16, 0.025, 0.015), (0, fy + 0.02, z + 0.06), handle)
    else:
        n = 2 if w > 0.7 else 1
        dw = (w - 0.03 * (n + 1)) / n
        for i in range(n):
            x = -w / 2 + 0.03 + dw * (i + 0.5) + 0.03 * i
            p.box("door", (dw, 0.02, h - 0.22), (x, fy, 0.12 + (h - 0.22) / 2), front)
            p.box("handle", (0.02, 0.025, 0.14), (x + (dw / 2 - 0.05) * (1 if i else -1), fy + 0.02, h - 0.22), handle)


def steel_counter(p: Piece, w, steel, d=0.7, h=0.9, undershelf=True):
    """Commercial stainless work table on legs."""
    p.box("top", (w, d, 0.04), (0, 0, h - 0.02), steel)
    p.box("backsplash", (w, 0.02, 0.12), (0, -d / 2 + 0.01, h + 0.06), steel)
    for sx in (-1, 1):
        for sy in (-1, 1):
            p.cyl("leg", 0.02, h - 0.04, (sx * (w / 2 - 0.05), sy * (d / 2 - 0.05), (h - 0.04) / 2), steel)
    if undershelf:
        p.box("undershelf", (w - 0.06, d - 0.06, 0.02), (0, 0, 0.2), steel)


def sink_unit(p: Piece, w, body, front, top, basin, faucet, d=0.62, h=0.9, handle=None):
    """Kitchen sink: base cabinet, worktop, basin rim and dark basin, faucet."""
    counter(p, w, body, front, top, handle or faucet, d=d, h=h)
    bw = min(0.75, w - 0.15)
    p.box("basin_rim", (bw + 0.04, 0.46, 0.01), (0, 0.02, h + 0.005), faucet)
    p.box("basin", (bw, 0.4, 0.006), (0, 0.02, h + 0.011), basin)
    faucet_tap(p, faucet, (0, -d / 2 + 0.1, h))


def faucet_tap(p: Piece, metal, at, reach=0.16, height=0.28):
    x, y, z = at
    p.cyl("faucet", 0.018, height, (x, y, z + height / 2), metal)
    p.box("spout", (0.03, reach, 0.03), (x, y + reach / 2, z + height - 0.015), metal)


def steel_sink(p: Piece, w, steel, basin, d=0.7, h=0.9, bowls=2):
    steel_counter(p, w, steel, d=d, h=h)
    bw = (w - 0.1) / bowls - 0.05
    for i in range(bowls):
        x = -w / 2 + 0.05 + (bw + 0.05) * (i + 0.5)
        p.box("basin", (bw, d - 0.2, 0.006), (x, 0.02, h + 0.003), basin)
        faucet_tap(p, steel, (x, -d / 2 + 0.08, h), reach=0.2, height=0.4)


def stove(p: Piece, w, body, top, burner, oven_glass, knob, d=0.62, h=0.9, burners=4):
    """Range: body, cooktop, burners, oven door with window, knobs."""
    p.box("body", (w, d, h - 0.02), (0, 0, (h - 0.02) / 2), body)
    p.box("cooktop", (w, d, 0.02), (0, 0, h - 0.01), top)
    cols = 2 if burners <= 4 else 3
    rows = int(math.ceil(burners / cols))
    for i in range(burners):
        cx = (i % cols - (cols - 1) / 2) * (w / cols)
        cy = ((i // cols) - (rows - 1) / 2) * (d * 0.45)
        p.cyl("burner", 0.085, 0.015, (cx, cy, h + 0.0075), burner)
        p.cyl("burner_cap", 0.04, 0.02, (cx, cy, h + 0.02), knob)
    p.box("oven_door", (w - 0.08, 0.02, h * 0.5), (0, d / 2 + 0.01, h * 0.38), body)
    p.box("oven_window", (w - 0.22, 0.01, h * 0.25), (0, d / 2 + 0.025, h * 0.4), oven_glass)
    p.box("oven_handle", (w - 0.16, 0.03, 0.025), (0, d / 2 + 0.045, h * 0.66), knob)
    for i in range(burners):
        x = (i - (burners - 1) / 2) * (w - 0.12) / max(1, burners)
        p.cyl("knob", 0.02, 0.025, (x, d / 2 + 0.012, h * 0.81), knob, axis="y")


def range_hood(p: Piece, w, steel, bottom_z, ceiling_z, d=0.5):
    p.box("hood", (w, d, 0.12), (0, 0, bottom_z + 0.06), steel)
    p.box("flue", (w * 0.35, d * 0.5, ceiling_z - bottom_z - 0.12), (0, -d * 0.25, (ceiling_z + bottom_z + 0.12) / 2), steel)


def fridge(p: Piece, w, h, body, handle, d=0.7, double_door=False, gap_mat=None):
    p.box("body", (w, d, h), (0, 0, h / 2), body)
    line = gap_mat or handle
    if double_door:
        p.box("door_gap", (0.01, 0.01, h - 0.04), (0, d / 2 + 0.003, h / 2), line)
        for sx in (-1, 1):
            p.cyl("handle", 0.014, h * 0.45, (sx * 0.06, d / 2 + 0.04, h * 0.55), handle)
    else:
        split = h * 0.68
        p.box("door_gap", (w - 0.02, 0.01, 0.012), (0, d / 2 + 0.003, split), line)
        p.cyl("handle", 0.014, h * 0.35, (w / 2 - 0.07, d / 2 + 0.04, split - 0.05 - h * 0.175), handle)
        p.cyl("handle", 0.014, h * 0.2, (w / 2 - 0.07, d / 2 + 0.04, split + 0.05 + h * 0.1), handle)


def microwave(p: Piece, body, glass, w=0.5, d=0.38, h=0.3):
    p.box("body", (w, d, h), (0, 0, h / 2), body)
    p.box("window", (w * 0.62, 0.01, h * 0.7), (-w * 0.12, d / 2 + 0.005, h / 2), glass)


def kettle(p: Piece, body, handle):
    p.cyl("base", 0.09, 0.02, (0, 0, 0.01), handle)
    p.cyl("body", 0.08, 0.2, (0, 0, 0.12), body)
    p.box("handle", (0.03, 0.1, 0.14), (0, -0.1, 0.14), handle)


def upper_cabinet(p: Piece, w, body, front, handle, bottom_z=1.45, h=0.7, d=0.35):
    """Wall cabinet hung at `bottom_z`; origin on the floor below its centre."""
    p.box("body", (w, d, h), (0, 0, bottom_z + h / 2), body)
    n = 2 if w > 0.6 else 1
    dw = (w - 0.03 * (n + 1)) / n
    for i in range(n):
        x = -w / 2 + 0.03 + dw * (i + 0.5) + 0.03 * i
        p.box("door", (dw, 0.02, h - 0.04), (x, d / 2 + 0.01, bottom_z + h / 2), front)
        p.box("handle", (0.02, 0.025, 0.12), (x + (dw / 2 - 0.05) * (1 if i else -1), d / 2 + 0.03, bottom_z + 0.12), handle)


def kitchen_island(p: Piece, w, d, body, front, top, handle, h=0.92, overhang=0.28):
    """Island: cabinet body, fronts on +y, worktop overhanging at -y for stools."""
    body_d = d - overhang
    p.box("body", (w, body_d, h - 0.04), (0, overhang / 2, (h - 0.04) / 2), body)
    p.box("top", (w + 0.04, d, 0.05), (0, 0, h - 0.025), top)
    n = max(2, int(w / 0.6))
    dw = (w - 0.03 * (n + 1)) / n
    for i in range(n):
        x = -w / 2 + 0.03 + dw * (i + 0.5) + 0.03 * i
        p.box("door", (dw, 0.02, h - 0.2), (x, d / 2 + 0.01, 0.1 + (h - 0.2) / 2), front)
        p.box("handle", (0.14, 0.025, 0.015), (x, d / 2 + 0.03, h - 0.16), handle)


def toilet(p: Piece, ceramic, seat):
    """Toilet facing +y, tank against the wall at -y."""
    p.box("tank", (0.4, 0.18, 0.38), (0, -0.26, 0.6), ceramic)
    p.box("tank_lid", (0.42, 0.2, 0.03), (0, -0.26, 0.805), ceramic)
    p.cyl("pedestal", 0.13, 0.3, (0, 0.0, 0.15), ceramic)
    p.cyl("bowl", 0.19, 0.12, (0, 0.04, 0.34), ceramic)
    p.cyl("seat", 0.2, 0.025, (0, 0.05, 0.4125), seat)
    p.box("back", (0.3, 0.16, 0.12), (0, -0.12, 0.34), ceramic)
    p.box("flush", (0.04, 0.02, 0.02), (0.14, -0.16, 0.74), seat)


def urinal(p: Piece, ceramic, metal):
    """Wall-hung urinal; origin at the wall surface, +y out."""
    p.box("bowl", (0.38, 0.3, 0.6), (0, 0.16, 0.85), ceramic)
    p.cyl("pipe", 0.015, 0.5, (0, 0.04, 1.4), metal)


def vanity(p: Piece, w, body, front, top, ceramic, metal, handle, d=0.5, h=0.85, basins=1):
    """Bathroom vanity: cabinet, top, raised basin(s), taps."""
    cabinet(p, w, d, h - 0.03, body, front, handle, doors=2 if w > 0.7 else 1)
    p.box("top", (w + 0.02, d + 0.02, 0.03), (0, 0, h - 0.015), top)
    for i in range(basins):
        x = (i - (basins - 1) / 2) * (w / basins)
        p.cyl("basin", 0.2, 0.12, (x, 0.03, h + 0.06), ceramic)
        p.cyl("drain", 0.16, 0.005, (x, 0.03, h + 0.1225), metal)
        faucet_tap(p, metal, (x, -d / 2 + 0.07, h), reach=0.12, height=0.26)


def pedestal_sink(p: Piece, ceramic, metal):
    p.cyl("pedestal", 0.09, 0.72, (0, -0.05, 0.36), ceramic)
    p.box("basin", (0.56, 0.44, 0.16), (0, 0.0, 0.8), ceramic)
    p.box("bowl", (0.42, 0.3, 0.01), (0, 0.02, 0.885), metal)
    faucet_tap(p, metal, (0, -0.17, 0.88), reach=0.1, height=0.2)


def bathtub(p: Piece, l, w, ceramic, water, metal, feet=False, h=0.58):
    """Tub along local x: bottom, four rim walls (hollow), water, taps."""
    z0 = 0.12 if feet else 0.0
    t = 0.07
    hh = h - z0
    p.box("bottom", (l, w, 0.08), (0, 0, z0 + 0.04), ceramic)
    p.box("wall", (l, t, hh), (0, w / 2 - t / 2, z0 + hh / 2), ceramic)
    p.box("wall", (l, t, hh), (0, -w / 2 + t / 2, z0 + hh / 2), ceramic)
    p.box("wall", (t, w - 2 * t, hh), (l / 2 - t / 2, 0, z0 + hh / 2), ceramic)
    p.box("wall", (t, w - 2 * t, hh), (-l / 2 + t / 2, 0, z0 + hh / 2), ceramic)
    p.box("water", (l - 2 * t, w - 2 * t, 0.01), (0, 0, z0 + hh * 0.6), water)
    if feet:
        for sx in (-1, 1):
            for sy in (-1, 1):
                p.sphere("foot", 0.05, (sx * (l / 2 - 0.15), sy * (w / 2 - 0.12), 0.06), metal)
    p.cyl("tap", 0.02, 0.22, (-l / 2 + 0.04, 0, h + 0.11), metal)
    p.box("spout", (0.14, 0.03, 0.03), (-l / 2 + 0.1, 0, h + 0.2), metal)


def shower(p: Piece, size, tray, metal, curtain_mat, ceiling_z):
    """Corner shower: tray, riser pipe, head, curtain rod and a curtain
    drawn back along one side.  Origin at the tray centre."""
    p.box("tray", (size, size, 0.06), (0, 0, 0.03), tray)
    p.cyl("drain", 0.04, 0.005, (0, 0, 0.0625), metal)
    p.cyl("riser", 0.015, 1.5, (0, -size / 2 + 0.04, 0.06 + 0.75 + 0.3), metal)
    p.cyl("head", 0.08, 0.03, (0, -size / 2 + 0.16, 2.0), metal)
    p.box("arm", (0.03, 0.14, 0.03), (0, -size / 2 + 0.1, 2.03), metal)
    rod_z = min(2.05, ceiling_z - 0.15)
    p.cyl("rod", 0.012, size, (size / 2, 0, rod_z), metal, axis="y")
    p.box("curtain", (0.06, size * 0.35, rod_z - 0.35), (size / 2, size / 2 - size * 0.175, 0.3 + (rod_z - 0.35) / 2), curtain_mat)


def towel_rail(p: Piece, metal, towel, w=0.6, z=1.1):
    """Wall towel rail; origin at the wall surface, +y out."""
    p.cyl("rail", 0.012, w, (0, 0.06, z), metal, axis="x")
    for sx in (-1, 1):
        p.box("bracket", (0.02, 0.06, 0.02), (sx * (w / 2 - 0.02), 0.03, z), metal)
    p.box("towel", (w * 0.7, 0.04, 0.5), (0, 0.06, z - 0.24), towel)


def fireplace(p: Piece, w, surround, firebox, hearth, mantel, fire, logs, ceiling_z, d=0.5, h=1.15, chimney=True):
    """Fireplace against the wall at -y: surround pillars, lintel, mantel
    shelf, dark firebox with logs and a glow, hearth slab, chimney breast."""
    opening_w, opening_h = w * 0.55, h * 0.6
    pillar = (w - opening_w) / 2
    for sx in (-1, 1):
        p.box("pillar", (pillar, d, h), (sx * (opening_w / 2 + pillar / 2), 0, h / 2), surround)
    p.box("lintel", (opening_w, d, h - opening_h), (0, 0, opening_h + (h - opening_h) / 2), surround)
    p.box("firebox", (opening_w, d * 0.5, opening_h), (0, -d * 0.25, opening_h / 2), firebox)
    p.box("mantel", (w + 0.16, d + 0.08, 0.07), (0, 0.04, h + 0.035), mantel)
    p.box("hearth", (w + 0.3, 0.45, 0.05), (0, d / 2 + 0.225, 0.025), hearth)
    for i, dx in enumerate((-0.08, 0.08)):
        p.cyl("log", 0.05, opening_w * 0.6, (0, -d * 0.05 + dx * 0.3, 0.07 + 0.09 * i), logs, axis="x")
    p.sphere("flame", 0.12, (0, -d * 0.05, 0.2), fire, squash=(1.6, 0.6, 1.2))
    if chimney:
        top = h + 0.07
        p.box("chimney_breast", (w * 0.8, d * 0.7, ceiling_z - top), (0, -d * 0.15, top + (ceiling_z - top) / 2), surround)


def bar_counter(p: Piece, length, body, top, rail, d=0.65, h=1.08):
    """Bar facing +y (the guests' side): front panel, thick top, foot rail,
    and a lower working shelf on the bartender's side (-y)."""
    p.box("front", (length, d - 0.15, h - 0.06), (0, 0.05, (h - 0.06) / 2), body)
    p.box("top", (length + 0.1, d + 0.1, 0.06), (0, 0.05, h - 0.03), top)
    p.box("work_shelf", (length, 0.35, 0.04), (0, -d / 2 + 0.05, 0.85), top)
    p.cyl("foot_rail", 0.025, length, (0, d / 2 + 0.12, 0.22), rail, axis="x")
    for x in np.linspace(-length / 2 + 0.2, length / 2 - 0.2, 4):
        p.box("rail_bracket", (0.03, 0.14, 0.03), (float(x), d / 2 + 0.05, 0.22), rail)


def beer_taps(p: Piece, metal, handles: list[str], n=4):
    p.box("tower", (0.08 * n + 0.1, 0.08, 0.35), (0, 0, 0.175), metal)
    for i in range(n):
        x = (i - (n - 1) / 2) * 0.08
        p.cyl("tap", 0.012, 0.12, (x, 0.06, 0.35), handles[i % len(handles)])


def back_bar(p: Piece, rng, w, body, top, shelf_mat, bottles: list[str], glass_mat, h=2.0, d=0.45):
    """Cabinet with worktop, and shelves of bottles above it on the wall."""
    p.box("cabinet", (w, d, 0.9), (0, 0, 0.45), body)
    p.box("worktop", (w, d + 0.02, 0.04), (0, 0.01, 0.92), top)
    p.box("mirror_back", (w, 0.02, h - 1.0), (0, -d / 2 + 0.01, 1.0 + (h - 1.0) / 2), glass_mat)
    for z in (1.15, 1.55):
        p.box("shelf", (w, 0.22, 0.03), (0, -d / 2 + 0.13, z), shelf_mat)
        x = -w / 2 + 0.08
        while x < w / 2 - 0.08:
            r = float(rng.uniform(0.035, 0.045))
            bh = float(rng.uniform(0.22, 0.32))
            m = bottles[int(rng.integers(0, len(bottles)))]
            p.cyl("bottle", r, bh, (x, -d / 2 + 0.13, z + 0.015 + bh / 2), m)
            p.cyl("bottle_neck", r * 0.35, 0.08, (x, -d / 2 + 0.13, z + 0.015 + bh + 0.04), m)
            x += 2 * r + float(rng.uniform(0.02, 0.06))


def host_stand(p: Piece, body, top):
    p.box("body", (0.6, 0.4, 1.1), (0, 0, 0.55), body)
    p.box("top", (0.65, 0.5, 0.04), (0, 0.03, 1.12), top)


def coat_rack(p: Piece, wood, metal, h=1.75):
    p.cyl("base", 0.2, 0.03, (0, 0, 0.015), wood)
    p.cyl("pole", 0.025, h, (0, 0, h / 2), wood)
    for i in range(4):
        a = i * math.pi / 2
        p.box("hook", (0.14, 0.02, 0.02), (0.07 * math.cos(a), 0.07 * math.sin(a), h - 0.1), metal, R_local=rot_z(a))


def bench(p: Piece, w, seat, legs, d=0.4, h=0.46, cushion=None):
    p.box("seat", (w, d, 0.05), (0, 0, h - 0.025), seat)
    for sx in (-1, 1):
        p.box("leg", (0.05, d - 0.04, h - 0.05), (sx * (w / 2 - 0.06), 0, (h - 0.05) / 2), legs)
    if cushion:
        p.box("cushion", (w - 0.04, d - 0.04, 0.05), (0, 0, h + 0.025), cushion)


def stairs(p: Piece, width, run, rise_total, steps, tread, stringer, rail, post):
    """Straight stair climbing along local +x from origin (its foot), width
    along y: a solid stack of steps, a stringer on the open side (+y) and a
    hand rail on posts."""
    tread_d = run / steps
    rise = rise_total / steps
    for k in range(steps):
        x = (k + 0.5) * tread_d
        z_top = (k + 1) * rise
        p.box("step", (tread_d, width, z_top), (x, 0, z_top / 2), tread)
    # Rail: posts at the foot and every few steps, a sloped rail.
    slope = math.atan2(rise_total, run)
    length = math.hypot(run, rise_total)
    y = width / 2 - 0.03
    for k in range(0, steps, 4):
        x = (k + 0.5) * tread_d
        z0 = (k + 1) * rise
        p.cyl("post", 0.025, 0.9, (x, y, z0 + 0.45), post)
    R = np.array(
        [[math.cos(slope), 0, -math.sin(slope)], [0, 1, 0], [math.sin(slope), 0, math.cos(slope)]]
    )
    p.box("handrail", (length, 0.06, 0.05), (run / 2, y, rise_total / 2 + 0.9), rail, R_local=R)
    p.box("stringer", (length, 0.04, 0.25), (run / 2, width / 2 + 0.02, rise_total / 2 - 0.05), stringer, R_local=R)


def crates(p: Piece, rng, mats: list[str], w=0.6, d=0.5):
    """A small stack of boxes on the floor."""
    z = 0.0
    for i in range(int(rng.integers(1, 4))):
        bw, bd, bh = w * float(rng.uniform(0.75, 1.0)), d * float(rng.uniform(0.75, 1.0)), float(rng.uniform(0.25, 0.4))
        p.box("crate", (bw, bd, bh), (float(rng.uniform(-0.03, 0.03)), 0, z + bh / 2), mats[i % len(mats)])
        z += bh
        w, d = bw, bd


def barrel(p: Piece, wood, hoop, r=0.28, h=0.85):
    p.cyl("staves", r, h, (0, 0, h / 2), wood)
    for z in (0.12, h - 0.12):
        p.cyl("hoop", r + 0.01, 0.04, (0, 0, z), hoop)


def trash_bin(p: Piece, body, lid, r=0.15, h=0.45):
    p.cyl("bin", r, h, (0, 0, h / 2), body)
    p.cyl("lid", r + 0.01, 0.03, (0, 0, h + 0.015), lid)


def hand_dryer(p: Piece, body, nozzle, z=1.2):
    p.box("body", (0.28, 0.2, 0.3), (0, 0.1, z), body)
    p.box("nozzle", (0.1, 0.08, 0.04), (0, 0.14, z - 0.17), nozzle)


def dishwasher(p: Piece, w, body, panel, top, d=0.62, h=0.9):
    p.box("body", (w, d - 0.04, h - 0.04), (0, -0.02, (h - 0.04) / 2), body)
    p.box("top", (w, d, 0.04), (0, 0, h - 0.02), top)
    p.box("panel", (w - 0.02, 0.02, 0.1), (0, d / 2 - 0.03, h - 0.1), panel)
