"""Floor plans and the building shell: rooms, openings, walls, floors,
ceilings, windows, ceiling lights, and the per-room placement bookkeeping
that keeps furniture off doorways and windows.

Rooms are axis-aligned rectangles that share edges.  Each room owns a wall
layer half a wall thick on the inside of each of its edges, so a wall seen
from the kitchen is labelled "kitchen" and painted the kitchen's colour.
An opening cuts a gap into both layers of the shared edge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from acdc_drake.scene import furniture as fu
from acdc_drake.scene.furniture import SceneBuilder
from acdc_drake.scene.model import Light, Room

WALL_T = 0.12  # full thickness of a wall between two rooms (m)
JAMB = 0.06  # door casing width (furniture.door uses the same)
SIDES = ("S", "N", "W", "E")
LIGHT_DROP_M = 0.8  # point light below the ceiling (see add_ceiling_lights)
OPPOSITE = {"S": "N", "N": "S", "W": "E", "E": "W"}
# Heading that turns a piece's front (+y) into the room, per wall side.
SIDE_YAW = {"S": 0.0, "N": math.pi, "W": -math.pi / 2, "E": math.pi / 2}


class LayoutError(RuntimeError):
    """A drawn floor plan or placement cannot hold what it must (the
    generator then draws again)."""


@dataclass
class Opening:
    """A gap in the wall between `room_a` and `room_b` (None: outside).

    `side_a` is the side of room_a it lies on, `center` its position along
    that wall, `width` the clear width, `height` the clear height.  `kind`:
    "door" (cased, open leaf swinging into room_a), "front_door" (cased,
    closed leaf), "doorway" (cased, no leaf), "open" (plain wide gap)."""

    room_a: str
    room_b: str | None
    side_a: str
    line: float
    center: float
    width: float
    height: float
    kind: str
    hinge_left: bool = True
    open_angle_deg: float = 175.0


@dataclass
class FloorPlan:
    rooms: list[Room]
    height: float
    openings: list[Opening] = field(default_factory=list)

    def room(self, name: str) -> Room:
        for r in self.rooms:
            if r.name == name:
                return r
        raise KeyError(name)

    def connect(self, a: str, b: str, kind: str, width: float, rng, frac: float | None = None, height: float = 2.1):
        """Add an opening on the wall that rooms `a` and `b` share, at
        fraction `frac` (random if None) of the usable length."""
        ra, rb = self.room(a), self.room(b)
        side, line, lo, hi = _shared_edge(ra, rb)
        margin = WALL_T / 2 + 0.12 + (JAMB if kind != "open" else 0.0) + width / 2
        if hi - lo < 2 * margin - 1e-9:
            raise LayoutError(f"rooms {a} and {b} share {hi - lo:.2f} m of wall, too short for a {width:.2f} m opening")
        f = float(rng.uniform(0.15, 0.85)) if frac is None else frac
        center = lo + margin + (hi - lo - 2 * margin) * f
        o = Opening(
            room_a=a,
            room_b=b,
            side_a=side,
            line=line,
            center=round(center, 3),
            width=width,
            height=min(height, self.height) if kind != "open" else min(height, self.height),
            kind=kind,
            hinge_left=bool(rng.random() < 0.5),
            open_angle_deg=float(rng.uniform(172.0, 178.0)),
        )
        self.openings.append(o)
        return o

    def exterior_door(self, a: str, side: str, width: float, frac: float, height: float = 2.15):
        r = self.room(a)
        line, lo, hi = side_line(r, side)
        margin = WALL_T / 2 + 0.15 + JAMB + width / 2
        o = Opening(a, None, side, line, round(lo + margin + (hi - lo - 2 * margin) * frac, 3), width, height, "front_door")
        self.openings.append(o)
        return o

    def openings_of(self, room: str, side: str) -> list[Opening]:
        out = []
        for o in self.openings:
            if o.room_a == room and o.side_a == side:
                out.append(o)
            elif o.room_b == room and OPPOSITE[o.side_a] == side:
                out.append(o)
        return out

    def is_exterior(self, room: Room, side: str, s: float) -> bool:
        """True when the point just outside `room`'s wall `side` at
        along-wall position `s` lies in no room."""
        p = side_point(room, side, s, -0.3)
        return not any(r.contains(p) for r in self.rooms if r is not room)


def _shared_edge(ra: Room, rb: Room):
    eps = 1e-6
    (ax0, ay0), (ax1, ay1) = ra.xy_min, ra.xy_max
    (bx0, by0), (bx1, by1) = rb.xy_min, rb.xy_max
    if abs(ax1 - bx0) < eps:
        return "E", ax1, max(ay0, by0), min(ay1, by1)
    if abs(ax0 - bx1) < eps:
        return "W", ax0, max(ay0, by0), min(ay1, by1)
    if abs(ay1 - by0) < eps:
        return "N", ay1, max(ax0, bx0), min(ax1, bx1)
    if abs(ay0 - by1) < eps:
        return "S", ay0, max(ax0, bx0), min(ax1, bx1)
    raise LayoutError(f"rooms {ra.name} and {rb.name} share no wall")


def side_line(room: Room, side: str):
    """(line coordinate, along-wall lo, hi) of a room edge."""
    (x0, y0), (x1, y1) = room.xy_min, room.xy_max
    return {"S": (y0, x0, x1), "N": (y1, x0, x1), "W": (x0, y0, y1), "E": (x1, y0, y1)}[side]


def side_point(room: Room, side: str, s: float, dist: float) -> np.ndarray:
    """World (x, y) at along-wall position `s`, `dist` metres inside the
    room from the edge line (negative: outside)."""
    (x0, y0), (x1, y1) = room.xy_min, room.xy_max
    if side == "S":
        return np.array([s, y0 + dist])
    if side == "N":
        return np.array([s, y1 - dist])
    if side == "W":
        return np.array([x0 + dist, s])
    return np.array([x1 - dist, s])


# ----------------------------------------------------------------- shell --
def leaf_interval(o: Opening) -> tuple[float, float, float]:
    """(along-wall lo, hi, depth into room_a) covered by an open leaf.  A
    leaf swung back (> 135 deg) rests flat against the wall beside the
    opening on its hinge side; a leaf at 90 deg stands out from the hinge."""
    sign = 1.0 if o.side_a in ("S", "E") else -1.0
    at_low = o.hinge_left == (sign > 0)
    if o.open_angle_deg > 135.0:
        edge = o.center - o.width / 2 - JAMB if at_low else o.center + o.width / 2 + JAMB
        return ((edge - o.width - 0.05, edge) if at_low else (edge, edge + o.width + 0.05)) + (0.3,)
    hinge = o.center - o.width / 2 if at_low else o.center + o.width / 2
    return hinge - 0.12, hinge + 0.12, o.width + 0.2


def _leaf_fits(plan: FloorPlan, o: Opening, taken) -> bool:
    _, lo, hi = side_line(plan.room(o.room_a), o.side_a)
    a, c, depth = leaf_interval(o)
    if depth > 0.5 and not (o.open_angle_deg > 135.0):
        (x0, y0), (x1, y1) = plan.room(o.room_a).xy_min, plan.room(o.room_a).xy_max
        room_depth = (y1 - y0) if o.side_a in ("S", "N") else (x1 - x0)
        if depth > room_depth - 0.6:
            return False
    if a < lo + WALL_T / 2 + 0.02 or c > hi - WALL_T / 2 - 0.02:
        return False
    for other in plan.openings_of(o.room_a, o.side_a):
        if other is not o:
            j = 0.0 if other.kind == "open" else JAMB
            if a < other.center + other.width / 2 + j and c > other.center - other.width / 2 - j:
                return False
    return all(not (room == o.room_a and side == o.side_a and a < c2 and c > a2) for room, side, a2, c2 in taken)


def resolve_door_swings(plan: FloorPlan) -> None:
    """Choose, for every door, the room its leaf opens into and its hinge
    side so that the open leaf lies along free wall: not past a corner, not
    over another opening or another leaf."""
    taken = []
    for o in plan.openings:
        if o.kind != "door":
            continue
        swung_back = o.open_angle_deg
        options = []
        # Swung back against the wall if any wall stretch allows, else at 90 deg.
        for angle in (swung_back, 90.0):
            options += [(o.room_a, o.room_b, o.side_a, h, angle) for h in (o.hinge_left, not o.hinge_left)]
            if o.room_b is not None:
                options += [(o.room_b, o.room_a, OPPOSITE[o.side_a], h, angle) for h in (o.hinge_left, not o.hinge_left)]
        for ra, rb, side, hinge, angle in options:
            o.room_a, o.room_b, o.side_a, o.hinge_left, o.open_angle_deg = ra, rb, side, hinge, angle
            if _leaf_fits(plan, o, taken):
                break
        else:
            raise LayoutError(f"no room for the leaf of the door between {o.room_a} and {o.room_b}")
        taken.append((o.room_a, o.side_a) + leaf_interval(o)[:2])


def build_shell(b: SceneBuilder, plan: FloorPlan, room_mats: dict[str, dict[str, str]], pal: dict[str, str]):
    """Floors, ceilings, wall layers with gaps, door frames and leaves."""
    resolve_door_swings(plan)
    H = plan.height
    half = WALL_T / 2
    for room in plan.rooms:
        m = room_mats[room.name]
        (x0, y0), (x1, y1) = room.xy_min, room.xy_max
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        fp = b.piece(room.name, "floor", cx, cy)
        fp.box("slab", (x1 - x0, y1 - y0, 0.1), (0, 0, -0.05), m["floor"])
        cp = b.piece(room.name, "ceiling", cx, cy)
        cp.box("slab", (x1 - x0, y1 - y0, 0.1), (0, 0, H + 0.05), m.get("ceiling", pal["ceiling"]))
        for side in SIDES:
            _, lo, hi = side_line(room, side)
            if side in ("W", "E"):
                lo, hi = lo + half, hi - half
            gaps = []
            for o in plan.openings_of(room.name, side):
                j = 0.0 if o.kind == "open" else JAMB
                gaps.append((o.center - o.width / 2 - j, o.center + o.width / 2 + j, o))
            gaps.sort(key=lambda g: g[0])
            wp = b.piece(room.name, "wall", 0.0, 0.0)
            s = lo
            for g0, g1, o in gaps + [(hi, hi, None)]:
                if g0 - s > 1e-3:
                    _wall_box(wp, room, side, s, g0, 0.0, H, m["wall"])
                if o is not None:
                    top = o.height + (0.0 if o.kind == "open" else JAMB)
                    if H - top > 1e-3:
                        _wall_box(wp, room, side, g0, g1, top, H, m["wall"], part="lintel")
                s = max(s, g1)
            if m.get("skirting"):
                s = lo
                for g0, g1, o in gaps + [(hi, hi, None)]:
                    if g0 - s > 1e-3:
                        _wall_box(wp, room, side, s, g0, 0.0, 0.1, m["skirting"], part="skirting", inset=0.012)
                    s = max(s, g1)
    for o in plan.openings:
        if o.kind == "open":
            continue
        ra = plan.room(o.room_a)
        # Door frames belong to room_a; +y of the door piece points into it.
        p2 = side_point(ra, o.side_a, o.center, 0.0)
        cls = "doorway" if o.kind == "doorway" else "door"
        dp = b.piece(o.room_a, cls, float(p2[0]), float(p2[1]), SIDE_YAW[o.side_a])
        leaf = None if o.kind == "doorway" else pal["door_leaf"]
        angle = None if o.kind == "front_door" else o.open_angle_deg
        fu.door(dp, o.width, o.height, WALL_T, pal["door_frame"], leaf, pal["metal"], angle, o.hinge_left)


def _wall_box(wp, room, side, s0, s1, z0, z1, mat, part="segment", inset=0.0):
    t = WALL_T / 2 + inset
    mid = (s0 + s1) / 2
    c = side_point(room, side, mid, t / 2)
    if side in ("S", "N"):
        size = (s1 - s0, t, z1 - z0)
    else:
        size = (t, s1 - s0, z1 - z0)
    # The wall piece has its origin at 0 and yaw 0: give world coordinates.
    wp.box(part, size, (c[0], c[1], (z0 + z1) / 2), mat)


# ------------------------------------------------------------- placement --
@dataclass
class Footprint:
    lo: np.ndarray
    hi: np.ndarray
    height: float
    tag: str


class RoomLayout:
    """Where things already stand in one room: floor footprints, door
    keep-out zones, and wall intervals taken by doors, windows and tall
    furniture.  Placement is random but seeded, and always checked."""

    def __init__(self, b: SceneBuilder, plan: FloorPlan, room: Room, rng, pal: dict[str, str], mats: dict[str, str]):
        self.b, self.plan, self.room, self.rng, self.pal, self.mats = b, plan, room, rng, pal, mats
        half = WALL_T / 2
        self.x0, self.y0 = room.xy_min[0] + half, room.xy_min[1] + half
        self.x1, self.y1 = room.xy_max[0] - half, room.xy_max[1] - half
        self.H = plan.height
        self.footprints: list[Footprint] = []
        self.wall_blocks: dict[str, list[tuple[float, float, str]]] = {s: [] for s in SIDES}
        # Windows per side: (along-wall lo, hi, lowest z of the sill).
        self.windows: dict[str, list[tuple[float, float, float]]] = {s: [] for s in SIDES}
        for side in SIDES:
            for o in plan.openings_of(room.name, side):
                j = 0.0 if o.kind == "open" else JAMB
                a, c = o.center - o.width / 2 - j, o.center + o.width / 2 + j
                self.wall_blocks[side].append((a - 0.1, c + 0.1, "door"))
                # Keep the approach free, and the swing of an open leaf.
                depth = {"door": 0.7, "doorway": 0.7, "front_door": 0.7, "open": 0.3}[o.kind]
                self._keepout(side, a - 0.3, c + 0.3, depth)
                if o.kind == "door" and o.room_a == room.name:
                    la, lc, ld = leaf_interval(o)
                    self._keepout(side, la - 0.1, lc + 0.1, ld)
                    self.wall_blocks[side].append((la - 0.1, lc, "door"))

    def _keepout(self, side, s0, s1, depth):
        half = WALL_T / 2
        lo2 = side_point(self.room, side, s0, 0.0)
        hi2 = side_point(self.room, side, s1, depth + half)
        self.footprints.append(Footprint(np.minimum(lo2, hi2), np.maximum(lo2, hi2), 3.0, "keepout"))

    def free_spans(self, side, depth, tags, min_len=0.3):
        """Intervals along wall `side` free of wall blocks with `tags` and of
        floor footprints within `depth` of the wall."""
        a, c = self.along(side)
        blocks = [(s, e) for s, e, t in self.wall_blocks[side] if t in tags]
        p0, p1 = self.wall_point(side, a, 0.0), self.wall_point(side, c, depth)
        slo, shi = np.minimum(p0, p1), np.maximum(p0, p1)
        axis = 0 if side in ("S", "N") else 1
        for f in self.footprints:
            if np.all(f.lo < shi) and np.all(f.hi > slo):
                blocks.append((f.lo[axis], f.hi[axis]))
        spans, s = [], a
        for b0, b1 in sorted(blocks):
            if b0 > s:
                spans.append((s, min(b0, c)))
            s = max(s, b1)
        if c > s:
            spans.append((s, c))
        return [(x, y) for x, y in spans if y - x >= min_len]

    @property
    def name(self) -> str:
        return self.room.name

    @property
    def size(self) -> tuple[float, float]:
        return self.x1 - self.x0, self.y1 - self.y0

    def along(self, side: str) -> tuple[float, float]:
        return (self.x0, self.x1) if side in ("S", "N") else (self.y0, self.y1)

    def side_length(self, side: str) -> float:
        a, c = self.along(side)
        return c - a

    def wall_point(self, side: str, s: float, dist: float) -> np.ndarray:
        """(x, y) `dist` metres in front of the inner wall surface."""
        return side_point(self.room, side, s, WALL_T / 2 + dist)

    # --- checks
    def rect_free(self, lo, hi, gap=0.05, ignore_keepout=False, above=None, h=None) -> bool:
        """True when the floor rectangle is inside the room and clear of
        footprints (only those taller than `above`, when given).  The zone
        under a window sill only blocks things `h` tall enough to reach it
        (unknown height: blocked)."""
        lo, hi = np.asarray(lo), np.asarray(hi)
        if lo[0] < self.x0 - 1e-6 or lo[1] < self.y0 - 1e-6 or hi[0] > self.x1 + 1e-6 or hi[1] > self.y1 + 1e-6:
            return False
        for f in self.footprints:
            if ignore_keepout and f.tag == "keepout":
                continue
            if above is not None and (f.height <= above or f.tag in ("keepout", "window_zone")):
                continue
            if f.tag == "window_zone" and h is not None and h < f.height - 0.02:
                continue
            if np.all(lo < f.hi + gap) and np.all(hi > f.lo - gap):
                return False
        return True

    def wall_interval_free(self, side, a, c, tags) -> bool:
        return all(not (a < e and c > s) for s, e, t in self.wall_blocks[side] if t in tags)

    def under_windows_ok(self, side, a, c, h) -> bool:
        """False when something `h` tall at [a, c] would reach a window sill."""
        return all(not (a < e and c > s) or h < z - 0.02 for s, e, z in self.windows[side])

    def occupy(self, lo, hi, height, tag="furniture"):
        self.footprints.append(Footprint(np.asarray(lo, float), np.asarray(hi, float), height, tag))

    # --- placement
    def on_wall(self, side, w, d, h, s=None, gap=0.05, margin=0.05, tries=40, avoid=None, tag=None, dist=0.01, commit=True):
        """Find a spot with the back of a w x d footprint against wall `side`.
        Returns (x, y, yaw, s) of the footprint centre or None."""
        a, c = self.along(side)
        lo_s, hi_s = a + margin + w / 2, c - margin - w / 2
        if hi_s < lo_s:
            return None
        if avoid is None:
            avoid = ("door", "window", "tall") if h > 0.95 else ("door",)
        cands = [s] if s is not None else [float(self.rng.uniform(lo_s, hi_s)) for _ in range(tries)]
        for s_ in cands:
            if s_ < lo_s - 1e-6 or s_ > hi_s + 1e-6:
                continue
            if not self.wall_interval_free(side, s_ - w / 2, s_ + w / 2, avoid):
                continue
            if not self.under_windows_ok(side, s_ - w / 2, s_ + w / 2, h):
                continue
            p0 = self.wall_point(side, s_ - w / 2, dist)
            p1 = self.wall_point(side, s_ + w / 2, dist + d)
            lo, hi = np.minimum(p0, p1), np.maximum(p0, p1)
            if not self.rect_free(lo, hi, gap, h=h):
                continue
            if commit:
                self.occupy(lo, hi, h)
                self.wall_blocks[side].append((s_ - w / 2, s_ + w / 2, tag or ("tall" if h > 0.95 else "low")))
            ctr = (lo + hi) / 2
            return float(ctr[0]), float(ctr[1]), SIDE_YAW[side], s_
        return None

    def on_any_wall(self, w, d, h, sides=None, **kw):
        sides = list(sides or SIDES)
        order = [sides[i] for i in self.rng.permutation(len(sides))]
        for side in order:
            spot = self.on_wall(side, w, d, h, **kw)
            if spot:
                return spot + (side,)
        return None

    def free_rect(self, cx, cy, w, d, h, gap=0.05, tag="furniture"):
        lo, hi = np.array([cx - w / 2, cy - d / 2]), np.array([cx + w / 2, cy + d / 2])
        if not self.rect_free(lo, hi, gap, h=h):
            return False
        self.occupy(lo, hi, h, tag)
        return True

    def corner_spot(self, w, d, h, gap=0.05):
        """A footprint in one of the four corners (tried in random order)."""
        corners = [(self.x0, self.y0, 1, 1), (self.x1, self.y0, -1, 1), (self.x0, self.y1, 1, -1), (self.x1, self.y1, -1, -1)]
        for i in self.rng.permutation(4):
            x, y, sx, sy = corners[i]
            cx, cy = x + sx * (w / 2 + 0.04), y + sy * (d / 2 + 0.04)
            lo, hi = np.array([cx - w / 2, cy - d / 2]), np.array([cx + w / 2, cy + d / 2])
            # Things in corners must not reach into a window on either wall.
            sx_side = "W" if sx > 0 else "E"
            sy_side = "S" if sy > 0 else "N"
            if not (self.under_windows_ok(sx_side, lo[1], hi[1], h) and self.under_windows_ok(sy_side, lo[0], hi[0], h)):
                continue
            if self.rect_free(lo, hi, gap, h=h):
                self.occupy(lo, hi, h)
                return cx, cy
        return None

    # --- wall-mounted things (no floor footprint)
    def wall_mount(self, side, w, s=None, avoid=("door", "window", "tall", "art", "upper", "hood"), tag="art", margin=0.2, tries=30, depth=0.06, z0=1.2):
        """An interval on wall `side` for something hung at height `z0` and
        above, sticking `depth` out of the wall: free of the `avoid` wall
        blocks and of floor pieces (also on the side walls) that reach z0."""
        a, c = self.along(side)
        lo_s, hi_s = a + margin + w / 2, c - margin - w / 2
        if hi_s < lo_s:
            return None
        cands = [s] if s is not None else [float(self.rng.uniform(lo_s, hi_s)) for _ in range(tries)]
        for s_ in cands:
            if self.wall_interval_free(side, s_ - w / 2, s_ + w / 2, avoid):
                q0, q1 = self.wall_point(side, s_ - w / 2, 0.0), self.wall_point(side, s_ + w / 2, depth)
                if not self.rect_free(np.minimum(q0, q1), np.maximum(q0, q1), gap=0.02, above=z0 - 0.02):
                    continue
                self.wall_blocks[side].append((s_ - w / 2, s_ + w / 2, tag))
                return s_
        return None


# ------------------------------------------------------- windows & lights --
def add_windows(L: RoomLayout, count: int, width=(0.9, 1.5), sill=0.9, top=2.15, curtains: str | None = None):
    """Up to `count` windows on exterior walls, not over doors."""
    placed = 0
    sides = [s for s in SIDES]
    order = [sides[i] for i in L.rng.permutation(4)]
    for side in order * 2:
        if placed >= count:
            break
        a, c = L.along(side)
        w = float(L.rng.uniform(*width))
        w = min(w, L.side_length(side) - 0.8)
        if w < 0.6:
            continue
        for _ in range(12):
            s = float(L.rng.uniform(a + 0.4 + w / 2, c - 0.4 - w / 2)) if c - a > w + 0.8 else None
            if s is None:
                break
            if not all(L.plan.is_exterior(L.room, side, q) for q in (s - w / 2 - 0.1, s, s + w / 2 + 0.1)):
                continue
            extra = 0.45 if curtains else 0.1
            if not L.wall_interval_free(side, s - w / 2 - extra, s + w / 2 + extra, ("door", "window", "tall", "upper", "hood", "art", "appliance")):
                continue
            # Nothing standing at the wall may reach the sill.
            q0, q1 = L.wall_point(side, s - w / 2 - 0.15, 0.0), L.wall_point(side, s + w / 2 + 0.15, 0.16)
            if not L.rect_free(np.minimum(q0, q1), np.maximum(q0, q1), gap=0.0, above=sill - 0.12):
                continue
            top_z = min(top, L.H - 0.25)
            p = L.wall_point(side, s, 0.0)
            wp = L.b.piece(L.name, "window", float(p[0]), float(p[1]), SIDE_YAW[side], z=sill)
            fu.window(wp, w, top_z - sill, L.pal["window_frame"], L.pal["sky"], L.pal["window_frame"])
            L.wall_blocks[side].append((s - w / 2 - extra, s + w / 2 + extra, "window"))
            L.windows[side].append((s - w / 2 - 0.15, s + w / 2 + 0.15, sill - 0.12))
            curtain_rects = []
            for sx in (-1, 1):
                q0 = L.wall_point(side, s + sx * (w / 2 + 0.25) - 0.2, 0.0)
                q1 = L.wall_point(side, s + sx * (w / 2 + 0.25) + 0.2, 0.12)
                curtain_rects.append((np.minimum(q0, q1), np.maximum(q0, q1)))
            if curtains and all(L.rect_free(lo, hi, gap=0.02) for lo, hi in curtain_rects):
                for sx in (-1, 1):
                    q = L.wall_point(side, s + sx * (w / 2 + 0.25), 0.06)
                    cp = L.b.piece(L.name, "curtain", float(q[0]), float(q[1]), SIDE_YAW[side])
                    fu.curtain(cp, 0.36, top_z + 0.15 - 0.05, curtains)
                    # Curtains stand on the floor: keep furniture clear of them.
                    q0 = L.wall_point(side, s + sx * (w / 2 + 0.25) - 0.2, 0.0)
                    q1 = L.wall_point(side, s + sx * (w / 2 + 0.25) + 0.2, 0.12)
                    L.occupy(np.minimum(q0, q1), np.maximum(q0, q1), top_z, "curtain")
            # Below the sill only low things may stand.
            z0, z1 = L.wall_point(side, s - w / 2 - 0.15, 0.0), L.wall_point(side, s + w / 2 + 0.15, 0.2)
            L.occupy(np.minimum(z0, z1), np.maximum(z0, z1), sill - 0.12, "window_zone")
            placed += 1
            break
    return placed


def add_ceiling_lights(L: RoomLayout, lights: list[Light], intensity: float, style="flush", n=None, spots=None, drop=0.45):
    """Fixtures on the ceiling and the matching point lights."""
    w, d = L.size
    if spots is None:
        n = n or max(1, int(round(w * d / 9.0)))
        if n == 1:
            spots = [((L.x0 + L.x1) / 2, (L.y0 + L.y1) / 2)]
        else:
            # Spread along the longer axis.
            if w >= d:
                xs = np.linspace(L.x0, L.x1, n + 2)[1:-1]
                spots = [(float(x), (L.y0 + L.y1) / 2) for x in xs]
            else:
                ys = np.linspace(L.y0, L.y1, n + 2)[1:-1]
                spots = [((L.x0 + L.x1) / 2, float(y)) for y in ys]
    for x, y in spots:
        p = L.b.piece(L.name, "ceiling_light", x, y)
        fu.ceiling_light(p, L.H, L.pal["lamp_shade"], L.pal["bulb"], style=style, drop=drop, cord=L.pal["metal_dark"])
        # The point light hangs below its fixture: with direct lighting only,
        # a light right under the ceiling would leave the ceiling dark at
        # grazing angles, where a real room is lit by bounced light.
        lights.append(Light(position=(round(float(x), 3), round(float(y), 3), round(L.H - LIGHT_DROP_M, 3)), intensity=round(float(intensity), 3)))
