"""Shots as planner geometry.

A shot (the director's shot list, or a hand-written one) turns one refined
waypoint into a short run of pieces of the flight, each with its own
heading and camera pitch, all at rest where the shot starts and ends:

- establishing / close: the refined pose, held for the hold time;
- hold: any shot's still part, hovering at rest;
- pan: a yaw sweep in place, centred on the refined heading;
- rise: a vertical move from the refined pose (up, or down if the room
  has no space above);
- reveal: start close to the subject and pull back along the view axis to
  the refined pose; dolly_in: the reverse (end on the refined pose);
- orbit: an arc of at least 120 deg around the subject at a radius from
  the refined pose's distance, heading locked on the subject (computed
  from the position, not interpolated), camera pitched onto it;
- top_down: above the subject, camera pitched to -90 deg.

The subject is placed from the reconstruction alone: the refined camera
looks at it, at the depth the traversability map (built from the scan)
shows in the centre of the view.  Each piece's geometry keeps the
planner's clearance; a shot the room has no space for is shortened, or
flown as the nearest shot that fits, and says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.planning.config import PaceConfig, PaceLimits, ShotEntry, ShotGeometryConfig

SHOT_TYPES = ("establishing", "close", "orbit", "reveal", "dolly_in", "pan", "rise", "top_down")
PACES = ("slow", "normal", "quick")
# Seconds a shot holds still at each pace (the director's defaults too).
PACE_HOLD_S = {"slow": 3.0, "normal": 1.5, "quick": 0.5}
# Peak rate of a quintic smoothstep ramp over its duration: 15/8 of the mean.
SMOOTHSTEP_PEAK = 15.0 / 8.0


@dataclass
class ShotPlan:
    """What the planner needs of one shot."""

    shot_type: str = "establishing"
    pace: str = "normal"
    hold_s: float = PACE_HOLD_S["normal"]
    subject: np.ndarray | None = None  # world point the shot is about; None: placed from the map
    pitch_rad: float = 0.0  # camera (gimbal) pitch for the still parts; top_down looks straight down
    label: str = ""  # the subject in words, for reports

    def __post_init__(self):
        if self.shot_type not in SHOT_TYPES:
            raise AcdcInputError(f"shot type {self.shot_type!r} is not one of {', '.join(SHOT_TYPES)}")
        if self.pace not in PACES:
            raise AcdcInputError(f"shot pace {self.pace!r} is not one of {', '.join(PACES)}")
        if not (math.isfinite(self.hold_s) and 0 <= self.hold_s <= 30):
            raise AcdcInputError(f"shot hold_s {self.hold_s!r} must be seconds in [0, 30]")
        if not (-math.pi / 2 - 1e-9 <= self.pitch_rad <= 1e-9):
            raise AcdcInputError(f"shot camera pitch {math.degrees(self.pitch_rad):.1f} deg must be in [-90, 0] deg")


def shot_from_entry(entry: ShotEntry, where: str = "planning.shots") -> ShotPlan:
    try:
        hold = entry.hold_s if entry.hold_s >= 0 else PACE_HOLD_S.get(entry.pace, 1.5)
        return ShotPlan(entry.shot_type, entry.pace, float(hold))
    except AcdcInputError as e:
        raise AcdcInputError(f"{where}: {e}") from None


def shot_from_director(shot, label: str = "") -> ShotPlan:
    """A director `Shot` (acdc_drake.director.shots) as a ShotPlan."""
    return ShotPlan(shot.shot_type, shot.pace, float(shot.hold_s), label=label or getattr(shot, "description", ""))


def pace_limits(pace: str, paces: PaceConfig) -> PaceLimits:
    return getattr(paces, pace)


# ---- the subject, from the reconstruction -----------------------------------
def view_rays(yaw: float, pitch: float, fov_x_deg: float, aspect: float, window_x: float, window_y: float,
              n: int = 9, center=(0.0, 0.0)) -> np.ndarray:
    """(n*n, 3) unit world directions over a window of the frame of a
    camera with this heading and pitch: half-widths `window_x`, `window_y`
    and `center` in units of the frame's half-width and half-height (0 at
    the centre, +1 at the right and bottom edges)."""
    from acdc_drake.core.camera import camera_rotation

    tx = math.tan(math.radians(fov_x_deg) / 2)
    ty = tx * aspect
    cx, cy = float(center[0]), float(center[1])
    u, v = np.meshgrid(np.linspace(cx - window_x, cx + window_x, n) * tx,
                       np.linspace(cy - window_y, cy + window_y, n) * ty)
    d_C = np.stack([u.ravel(), v.ravel(), np.ones(n * n)], axis=1)
    d_C /= np.linalg.norm(d_C, axis=1, keepdims=True)
    return d_C @ camera_rotation(yaw, pitch).T


def ray_depths(tmap, origin, directions, max_range_m: float = 8.0) -> np.ndarray:
    """Distance along each ray to the first occupied voxel (inf: none)."""
    step = 0.5 * tmap.resolution
    s = np.arange(step, max_range_m, step)
    pts = origin[None, None, :] + directions[:, None, :] * s[None, :, None]
    idx = tmap.index_of(pts.reshape(-1, 3))
    inside = tmap.in_bounds(idx)
    occ = np.ones(len(idx), bool)  # outside the map counts as a wall
    i = idx[inside]
    occ[inside] = tmap.occupied[i[:, 0], i[:, 1], i[:, 2]]
    occ = occ.reshape(len(directions), len(s))
    first = np.argmax(occ, axis=1)
    return np.where(occ.any(axis=1), s[first], np.inf)


def place_subject(tmap, position, yaw: float, pitch: float = 0.0, fov_x_deg: float = 90.0,
                  aspect: float = 0.75, bearing=None) -> np.ndarray:
    """The point a refined view is about, from the map.

    Rays over the middle of the view (40 % of the width, the full height),
    or, with `bearing` ([u, v], fractions of the width and height where
    the refinement's encoder found the subject, refinement.grounding),
    over the half-size window around it, are cast into the traversability
    map (built from the scan); "near the view's centre" below then means
    near that bearing.  A hit is
    on furniture when its voxel column has free space above it and it is
    not the floor (walls reach the ceiling; the floor is the lowest free
    level under the camera).  The subject is the piece of furniture the
    nearest such hit near the view's centre belongs to: the centre of its
    connected occupied voxels (a ray meets a table at its near edge; an
    orbit must circle its middle).  Without furniture hits (a wide view of
    a room), it is the median of the nearer half of the hits in the
    central 30 % x 60 % of the view, and 1.5 m along the view axis when
    nothing at all is hit."""
    position = np.asarray(position, float)
    res = tmap.resolution
    if bearing is None:
        centre, window, inner = (0.0, 0.0), (0.4, 1.0), (0.3, 0.6)
    else:
        centre = (float(np.clip(2.0 * bearing[0] - 1.0, -1, 1)), float(np.clip(2.0 * bearing[1] - 1.0, -1, 1)))
        window, inner = (0.5, 0.5), (0.3, 0.3)
    dirs = view_rays(yaw, pitch, fov_x_deg, aspect, *window, 15, center=centre)
    depth = ray_depths(tmap, position, dirs)
    hit = np.isfinite(depth)
    if hit.any():
        pts = position + dirs[hit] * (depth[hit, None] + 0.25 * res)
        idx = np.clip(tmap.index_of(pts), 0, np.array(tmap.shape) - 1)
        occ = tmap.occupied
        free_above = np.array([(~occ[i, j, k + 1:]).any() for i, j, k in idx])
        cam = np.clip(tmap.index_of(position)[0], 0, np.array(tmap.shape) - 1)
        column = ~occ[cam[0], cam[1], :]
        floor_z = tmap.origin[2] + res * (int(np.argmax(column)) if column.any() else 0)
        furniture = free_above & (pts[:, 2] > floor_z + 0.1)
        if furniture.sum() >= 3:
            # The seed: the nearest furniture hit among the rays nearest the
            # view's centre (the inner third of the window).
            central = np.abs(dirs[hit] @ view_rays(yaw, pitch, fov_x_deg, aspect, 0.0, 0.0, 1, center=centre)[0])
            near_centre = furniture & (central >= np.quantile(central[furniture], 0.67))
            k = int(np.flatnonzero(near_centre)[np.argmin(depth[hit][near_centre])])
            centre = furniture_centre(tmap, idx[k], floor_z)
            if centre is not None:
                return centre
            d = depth[hit][furniture]
            near = d <= np.median(d)
            return np.median(pts[furniture][near], axis=0)
    dirs = view_rays(yaw, pitch, fov_x_deg, aspect, *inner, center=centre)
    depth = ray_depths(tmap, position, dirs)
    hit = np.isfinite(depth)
    if not hit.any():
        return position + 1.5 * view_rays(yaw, pitch, fov_x_deg, aspect, 0.0, 0.0, 1, center=centre)[0]
    near = hit & (depth <= np.median(depth[hit]))
    return np.median(position + dirs[near] * depth[near, None], axis=0)


def furniture_centre(tmap, seed_index, floor_z: float, reach_m: float = 1.5, min_voxels: int = 4):
    """Centre of the furniture voxels connected to `seed_index`: occupied,
    above the floor, below 2 m over it, with free space above them in their
    column (so not a wall), within `reach_m` of the seed.  None when the
    seed is not on such a piece."""
    from scipy import ndimage

    res = tmap.resolution
    r = int(math.ceil(reach_m / res))
    seed = np.asarray(seed_index, int)
    lo = np.maximum(seed - r, 0)
    hi = np.minimum(seed + r + 1, np.array(tmap.shape))
    occ = tmap.occupied
    # Free somewhere above, in the whole column (not only the crop).
    free_above = np.flip(np.cumsum(np.flip(~occ[lo[0]:hi[0], lo[1]:hi[1], :], axis=2), axis=2), axis=2)
    free_above = np.concatenate([free_above[:, :, 1:], np.zeros(free_above.shape[:2] + (1,), int)], axis=2) > 0
    block = occ[lo[0]:hi[0], lo[1]:hi[1], :] & free_above
    z = tmap.origin[2] + res * (np.arange(occ.shape[2]) + 0.5)
    block &= ((z > floor_z + 0.05) & (z < floor_z + 2.0))[None, None, :]
    block = block[:, :, lo[2]:hi[2]]
    local = seed - lo
    if not block[tuple(local)]:
        # The hit point may sit just off the surface: the nearest voxel within one step.
        around = np.argwhere(block[max(local[0] - 1, 0):local[0] + 2, max(local[1] - 1, 0):local[1] + 2,
                                   max(local[2] - 1, 0):local[2] + 2])
        if not len(around):
            return None
        local = around[0] + np.maximum(local - 1, 0)
    labels, _ = ndimage.label(block, structure=np.ones((3, 3, 3), bool))
    cells = np.argwhere(labels == labels[tuple(local)])
    if len(cells) < min_voxels:
        return None
    return tmap.origin + res * (cells.mean(axis=0) + lo + 0.5)


# ---- geometry of each shot type --------------------------------------------
@dataclass
class ShotPiece:
    """One piece of a shot: from the previous piece's end to `end`."""

    kind: str  # "hold" (at rest in place), "turn" (yaw ramp in place) or "move"
    end: np.ndarray
    yaw: tuple  # ("const", yaw) | ("poi", subject point) | ("ramp", from, to)
    pitch: float
    min_duration: float = 0.0
    rest_end: bool = True


@dataclass
class ShotGeometry:
    shot: ShotPlan
    start: np.ndarray
    start_yaw: float
    pieces: list
    subject: np.ndarray
    flown_type: str = ""  # the shot type flown (differs when the room had no space)
    notes: list = field(default_factory=list)
    arc_deg: float = 0.0
    radius_m: float = 0.0
    move_m: float = 0.0

    @property
    def end(self) -> np.ndarray:
        return self.pieces[-1].end if self.pieces else self.start

    @property
    def pass_through(self) -> bool:
        """No pieces: the flight passes the refined pose without stopping."""
        return not self.pieces

    @property
    def start_pitch(self) -> float:
        return self.pieces[0].pitch if self.pieces else self.shot.pitch_rad


def poi_yaw(point, subject) -> float:
    d = np.asarray(subject, float) - np.asarray(point, float)
    return math.atan2(d[1], d[0])


class ShotBuilder:
    """Turns (refined pose, shot) into ShotGeometry that keeps `radius`
    from the map's obstacles (the planner's corridor clearance)."""

    def __init__(self, tmap, surface, radius: float, geometry: ShotGeometryConfig, paces: PaceConfig,
                 yaw_rate_cap_deg_s: float = 0.0):
        self.tmap, self.surface, self.radius, self.g, self.paces = tmap, surface, radius, geometry, paces
        self.yaw_rate_cap = yaw_rate_cap_deg_s

    def clear(self, a, b, extra: float = 0.0) -> bool:
        from acdc_drake.planning.astar import segment_is_clear

        a, b = np.asarray(a, float), np.asarray(b, float)
        if not self.tmap.is_free(np.vstack([a, b])).all():
            return False
        return segment_is_clear(self.surface, a, b, self.radius + extra)

    def yaw_rate(self, pace: str) -> float:
        w = pace_limits(pace, self.paces).yaw_rate_max_deg_s
        if self.yaw_rate_cap > 0:
            w = min(w, self.yaw_rate_cap)
        return math.radians(w)

    def build(self, position, yaw: float, shot: ShotPlan, subject=None) -> ShotGeometry:
        P = np.asarray(position, float)
        s = np.asarray(subject if subject is not None else shot.subject, float)
        kind = shot.shot_type
        geo = None
        notes = []
        if kind == "orbit":
            geo = self._orbit(P, yaw, shot, s)
            if geo is None:
                notes.append("no clear orbit of >= 120 deg around the subject fits here; panning instead")
                kind = "pan"
        if kind in ("reveal", "dolly_in"):
            geo = self._along_axis(P, yaw, shot, s, kind)
        elif kind == "rise":
            geo = self._rise(P, yaw, shot, s)
        elif kind == "top_down":
            geo = self._top_down(P, yaw, shot, s)
        if geo is None and kind not in ("pan", "establishing", "close"):
            notes.append(f"no clear {kind} move fits here; holding the refined pose instead")
            kind = "close"
        if kind == "pan":
            geo = self._pan(P, yaw, shot, s)
        elif geo is None:
            geo = self._still(P, yaw, shot, s)
        geo.flown_type = geo.flown_type or kind
        geo.notes = notes + geo.notes
        return geo

    def _hold(self, p, yaw_mode, pitch, seconds) -> ShotPiece:
        return ShotPiece("hold", np.asarray(p, float), yaw_mode, pitch, seconds, True)

    def _still(self, P, yaw, shot, s) -> ShotGeometry:
        pieces = [self._hold(P, ("const", yaw), shot.pitch_rad, shot.hold_s)] if shot.hold_s > 0 else []
        return ShotGeometry(shot, P, yaw, pieces, s)

    def _pan(self, P, yaw, shot, s) -> ShotGeometry:
        a = math.radians(self.g.pan_sweep_deg)
        y0, y1 = yaw - a / 2, yaw + a / 2
        T = max(shot.hold_s, SMOOTHSTEP_PEAK * a / self.yaw_rate(shot.pace))
        return ShotGeometry(shot, P, y0, [ShotPiece("turn", P, ("ramp", y0, y1), shot.pitch_rad, T)], s,
                            flown_type="pan")

    def _lengths(self):
        g = self.g
        n = max(1, int(round((g.move_length_m - g.move_min_length_m) / 0.1)))
        return np.linspace(g.move_length_m, g.move_min_length_m, n + 1)

    def _move_shot(self, A, B, yaw, shot, s, kind, length) -> ShotGeometry:
        h = 0.5 * shot.hold_s
        pieces = [self._hold(A, ("const", yaw), shot.pitch_rad, h)] if h > 0 else []
        pieces.append(ShotPiece("move", B, ("const", yaw), shot.pitch_rad, 0.0, True))
        if h > 0:
            pieces.append(self._hold(B, ("const", yaw), shot.pitch_rad, h))
        return ShotGeometry(shot, A, yaw, pieces, s, flown_type=kind, move_m=float(length))

    def _along_axis(self, P, yaw, shot, s, kind):
        f = np.array([math.cos(yaw), math.sin(yaw), 0.0])
        room_ahead = float((s - P) @ f) - self.g.subject_min_distance_m
        closer = [d for d in self._lengths() if d <= room_ahead]
        # reveal: close -> refined pose; dolly_in: refined pose from behind.
        # Either falls back to the other side of the refined pose.
        if kind == "reveal":
            options = [(P + f * d, P, d) for d in closer] + [(P, P - f * d, d) for d in self._lengths()]
        else:
            options = [(P - f * d, P, d) for d in self._lengths()] + [(P, P + f * d, d) for d in closer]
        for A, B, d in options:
            if self.clear(A, B):
                return self._move_shot(A, B, yaw, shot, s, kind, d)
        return None

    def _rise(self, P, yaw, shot, s):
        up = np.array([0.0, 0.0, 1.0])
        for sign in (1.0, -1.0):
            for d in self._lengths():
                B = P + sign * d * up
                if self.clear(P, B):
                    return self._move_shot(P, B, yaw, shot, s, "rise", d)
        return None

    def _top_down(self, P, yaw, shot, s):
        res = self.tmap.resolution
        for xy in (s[:2], P[:2]):
            z_top = s[2] + self.g.top_down_height_m
            for z in np.arange(z_top, max(s[2] + 0.4, P[2] - 0.5) - 1e-9, -res):
                T = np.array([xy[0], xy[1], z])
                if self.clear(T, T):
                    hold = max(shot.hold_s, 1.0)
                    return ShotGeometry(shot, T, yaw, [self._hold(T, ("const", yaw), -math.pi / 2, hold)], s,
                                        flown_type="top_down")
        return None

    def _orbit(self, P, yaw, shot, s):
        g = self.g
        c = s[:2]
        r0 = float(np.linalg.norm(P[:2] - c))
        radii = [min(max(r0, g.orbit_radius_min_m), g.orbit_radius_max_m)]
        for dr in (0.3, -0.3, 0.6, -0.6):
            r = radii[0] + dr
            if g.orbit_radius_min_m <= r <= g.orbit_radius_max_m:
                radii.append(r)
        theta0 = math.atan2(P[1] - c[1], P[0] - c[0]) if r0 > 1e-6 else yaw + math.pi
        arcs = [g.orbit_arc_deg] + ([120.0] if g.orbit_arc_deg > 120.0 else [])
        for arc in arcs:
            n = max(2, int(math.ceil(arc / g.orbit_step_deg)))
            for r in radii:
                sag = r * (1 - math.cos(math.radians(arc / n) / 2))
                for direction in (1.0, -1.0):
                    th = theta0 + direction * np.radians(np.linspace(0.0, arc, n + 1))
                    pts = np.column_stack([c[0] + r * np.cos(th), c[1] + r * np.sin(th), np.full(n + 1, P[2])])
                    if not self.clear(pts[0], pts[0]):
                        continue
                    if all(self.clear(pts[i], pts[i + 1], sag) for i in range(n)):
                        return self._orbit_geometry(P, pts, shot, s, arc, r)
        return None

    def _orbit_geometry(self, P, pts, shot, s, arc, r):
        # Camera pitched onto the subject's height, within the gimbal's range.
        pitch = float(np.clip(math.atan2(s[2] - P[2], r), -math.pi / 2, 0.0))
        poi = ("poi", s.copy())
        h = 0.5 * shot.hold_s
        pieces = [self._hold(pts[0], poi, pitch, h)] if h > 0 else []
        for i in range(1, len(pts)):
            pieces.append(ShotPiece("move", pts[i], poi, pitch, 0.0, rest_end=(i == len(pts) - 1)))
        if h > 0:
            pieces.append(self._hold(pts[-1], poi, pitch, h))
        return ShotGeometry(shot, pts[0], poi_yaw(pts[0], s), pieces, s, flown_type="orbit", arc_deg=arc,
                            radius_m=r)

    def orbit_speed_cap(self, geo: ShotGeometry) -> float:
        """Speed at which the locked heading turns at the pace's yaw rate at
        the orbit's smallest radius (the tube's inner edge)."""
        r_in = max(geo.radius_m - self.g.shot_half_width_m, 0.1)
        return 0.95 * self.yaw_rate(geo.shot.pace) * r_in


def shot_from_refined(waypoint) -> ShotPlan | None:
    """The shot a refined waypoint carries (its shot list's type, pace and
    hold where the director set them), or None for a plain waypoint."""
    shot_type = getattr(waypoint, "shot_type", "") or ""
    if shot_type not in SHOT_TYPES:
        return None
    pace = getattr(waypoint, "pace", "") or "normal"
    pace = pace if pace in PACES else "normal"
    hold = getattr(waypoint, "hold_s", None)
    hold = PACE_HOLD_S[pace] if hold is None else float(hold)
    return ShotPlan(shot_type, pace, hold, label=getattr(waypoint, "description", ""))
