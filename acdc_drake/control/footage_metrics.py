"""Footage judged against the shot list, from ground truth (evaluation only).

The renderer's label image says, for every footage frame, which object
instance each pixel shows (and so its class and room); its depth image says
how near the geometry is.  From them, per shot and per flight:

- subject_screen_time: the fraction of a shot's frames in which its subject
  covers at least 5 % of the frame, or, for a room subject (an
  establishing shot), in which the camera is in that room;
- order_ok: the subjects first appear in the planned order;
- excluded_time_s: seconds during which an excluded subject covers >= 5 %
  of the frame (or, for a room, the camera is in it), and when
  (excluded_shown_s, [start, end] intervals);
- blocked_view_time_s: seconds during which geometry nearer than 0.5 m
  covers >= 30 % of the frame;
- in_frame_fraction (orbits): the fraction of frames in which the subject's
  centre projects inside the middle 60 % of the frame (both axes).

Labels never reach the pipeline: a real building has none.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

SCREEN_FRACTION = 0.05
BLOCK_DEPTH_M = 0.5
BLOCK_FRACTION = 0.30
MIDDLE = 0.6
# A pass-through shot (no hold) is judged on this window around its pass time.
PASS_WINDOW_S = 0.5


@dataclass
class TruthSubject:
    """A subject as the scene's labels name it."""

    room: str  # scene room name ("" with an object class: any room)
    object_class: str = ""  # "" : the room itself
    center: np.ndarray | None = None  # world point (orbit framing)

    @property
    def is_room(self) -> bool:
        return not self.object_class

    def text(self) -> str:
        return f"{self.object_class} in {self.room or 'any room'}" if self.object_class else f"room {self.room}"


@dataclass
class ShotTruth:
    t_start: float
    t_end: float
    subject: TruthSubject
    shot_type: str = "establishing"


@dataclass
class FootageFrames:
    """What every judged frame shows."""

    times: np.ndarray  # (N,)
    fractions: np.ndarray  # (N, I) fraction of the frame each instance covers
    near_fraction: np.ndarray  # (N,) fraction nearer than BLOCK_DEPTH_M
    camera_rooms: list  # (N,) scene room name the camera is in ("" outside)
    positions: np.ndarray  # (N, 3) camera positions
    rotations: np.ndarray  # (N, 3, 3) R_WC
    instance_class: list
    instance_room: list
    width: int
    height: int
    focal_px: float
    dt: float = field(default=0.1)


def frame_fractions(label: np.ndarray, num_instances: int) -> np.ndarray:
    ids = label[label >= 0].ravel()
    return np.bincount(ids, minlength=num_instances)[:num_instances] / label.size


def render_frames(renderer, scene, times, poses, dt: float) -> FootageFrames:
    """Label and depth images of the flown camera poses."""
    n = len(renderer.instances)
    fr, near, rooms, pos, rot = [], [], [], [], []
    for X_WC in poses:
        label = renderer.render_label(X_WC)
        depth = renderer.render_depth(X_WC)
        fr.append(frame_fractions(label, n))
        near.append(float(np.mean(depth < BLOCK_DEPTH_M)))
        p = X_WC.translation()
        room = scene.room_at(p)
        rooms.append(room.name if room is not None else "")
        pos.append(p)
        rot.append(X_WC.rotation().matrix())
    intr = renderer.intrinsics
    return FootageFrames(np.asarray(times, float), np.array(fr).reshape(len(poses), n), np.array(near), rooms,
                         np.array(pos).reshape(-1, 3), np.array(rot).reshape(-1, 3, 3),
                         [renderer.instance_class(i) for i in range(n)], [renderer.instance_room(i) for i in range(n)],
                         intr.width, intr.height, intr.focal_px, dt)


def coverage(frames: FootageFrames, subject: TruthSubject) -> np.ndarray:
    cls = np.array(frames.instance_class)
    room = np.array(frames.instance_room)
    if subject.is_room:
        mask = room == subject.room
    else:
        mask = cls == subject.object_class
        if subject.room:
            mask &= room == subject.room
    return frames.fractions[:, mask].sum(axis=1) if mask.any() else np.zeros(len(frames.times))


def seen(frames: FootageFrames, subject: TruthSubject) -> np.ndarray:
    if subject.is_room:
        in_room = np.array([r == subject.room for r in frames.camera_rooms], bool)
        return in_room
    return coverage(frames, subject) >= SCREEN_FRACTION


def visible_or_inside(frames: FootageFrames, subject: TruthSubject) -> np.ndarray:
    """An excluded subject shows: it covers >= 5 % of the frame, or (a room)
    the camera is in it."""
    out = coverage(frames, subject) >= SCREEN_FRACTION
    if subject.is_room:
        out |= np.array([r == subject.room for r in frames.camera_rooms], bool)
    return out


def in_middle(frames: FootageFrames, point) -> np.ndarray:
    """The world point projects inside the middle 60 % of the frame."""
    p_C = np.einsum("nji,nj->ni", frames.rotations, np.asarray(point, float)[None, :] - frames.positions)
    z = p_C[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        u = frames.focal_px * p_C[:, 0] / z + (frames.width - 1) / 2
        v = frames.focal_px * p_C[:, 1] / z + (frames.height - 1) / 2
    lo = (1 - MIDDLE) / 2
    return (z > 0) & (u >= lo * frames.width) & (u <= (1 - lo) * frames.width) & \
        (v >= lo * frames.height) & (v <= (1 - lo) * frames.height)


def shot_mask(frames: FootageFrames, shot: ShotTruth) -> np.ndarray:
    t0, t1 = shot.t_start, shot.t_end
    if t1 - t0 < 1e-9:
        t0, t1 = t0 - PASS_WINDOW_S, t1 + PASS_WINDOW_S
    return (frames.times >= t0 - 1e-9) & (frames.times <= t1 + 1e-9)


def time_intervals(times, mask, dt: float) -> list[list[float]]:
    """The runs of True in `mask` as [start, end] seconds (a frame lasts dt),
    so that a reader can find in the footage when an excluded subject shows."""
    out, start = [], None
    for t, m in zip(np.asarray(times, float), np.asarray(mask, bool)):
        if m and start is None:
            start = t
        elif not m and start is not None:
            out.append([round(float(start), 3), round(float(prev + dt), 3)])
            start = None
        prev = t
    if start is not None:
        out.append([round(float(start), 3), round(float(prev + dt), 3)])
    return out


def footage_metrics(frames: FootageFrames, shots: list, excluded: list | None = None) -> dict:
    """Per-shot and per-flight metrics (see the module doc)."""
    excluded = excluded or []
    per_shot, first_seen = [], []
    for k, shot in enumerate(shots):
        m = shot_mask(frames, shot)
        s = seen(frames, shot.subject)
        entry = {
            "index": k,
            "shot_type": shot.shot_type,
            "subject": shot.subject.text(),
            "frames": int(m.sum()),
            "subject_screen_time": float(s[m].mean()) if m.any() else 0.0,
        }
        if shot.shot_type == "orbit" and shot.subject.center is not None:
            entry["in_frame_fraction"] = float(in_middle(frames, shot.subject.center)[m].mean()) if m.any() else 0.0
        per_shot.append(entry)
        # When the subject is first seen during a shot's own span or later.
        in_spans = np.zeros(len(frames.times), bool)
        for other in shots:
            in_spans |= shot_mask(frames, other)
        hits = np.flatnonzero(s & in_spans)
        first_seen.append(float(frames.times[hits[0]]) if len(hits) else np.inf)
    order_ok = bool(np.all(np.isfinite(first_seen)) and np.all(np.diff(first_seen) >= -1e-9))
    shown = np.zeros(len(frames.times), bool)
    for sub in excluded:
        shown |= visible_or_inside(frames, sub)
    blocked = frames.near_fraction >= BLOCK_FRACTION
    out = {
        "frames": int(len(frames.times)),
        "frame_period_s": float(frames.dt),
        "shots": per_shot,
        "subject_screen_time": float(np.mean([e["subject_screen_time"] for e in per_shot])) if per_shot else 0.0,
        "order_ok": order_ok,
        "subject_first_seen_s": [None if not np.isfinite(t) else t for t in first_seen],
        "excluded": [e.text() for e in excluded],
        "excluded_time_s": float(shown.sum() * frames.dt),
        "excluded_shown_s": time_intervals(frames.times, shown, frames.dt),
        "blocked_view_time_s": float(blocked.sum() * frames.dt),
    }
    orbits = [e["in_frame_fraction"] for e in per_shot if "in_frame_fraction" in e]
    if orbits:
        out["orbit_in_frame_fraction"] = float(min(orbits))
    return out


# ---- a run's shots, judged (evaluation only) ---------------------------------
STRUCTURE = {"wall", "floor", "ceiling", "door", "doorway", "window", "ceiling_light", "rug"}
ROOM_SHOTS = ("establishing", "pan", "rise")


def object_instances(scene) -> list[tuple[str, str, np.ndarray]]:
    """(class, room, centre) of each furniture instance of the scene."""
    groups: dict[str, list] = {}
    for obj in scene.objects:
        if obj.object_class not in STRUCTURE:
            groups.setdefault(obj.instance, []).append(obj)
    out = []
    for objs in groups.values():
        lo = np.min([o.aabb()[0] for o in objs], axis=0)
        hi = np.max([o.aabb()[1] for o in objs], axis=0)
        out.append((objs[0].object_class, objs[0].room, 0.5 * (lo + hi)))
    return out


def truth_subject_of_shot(record: dict, scene, anchor, reach_m: float = 1.5) -> TruthSubject:
    """The labelled subject a planned shot (a `plan.shots` record) is
    about: for room shots (establishing, pan, rise) the room its refined
    pose `anchor` is in; otherwise the furniture instance nearest to the
    planner's subject point, within reach_m, else that room."""
    room = scene.room_at(np.asarray(anchor, float))
    room_name = room.name if room is not None else ""
    if record.get("flown_type", record.get("shot_type")) not in ROOM_SHOTS:
        subject = np.asarray(record["subject"], float)
        best = min(object_instances(scene), key=lambda c: float(np.linalg.norm(c[2] - subject)), default=None)
        if best is not None and np.linalg.norm(best[2] - subject) <= reach_m:
            return TruthSubject(best[1], best[0], best[2])
    return TruthSubject(room_name)


def planned_camera_poses(plan, fps: float, camera_offset_B=(0.08, 0.0, -0.01)):
    """Camera poses along the plan itself (position, heading, gimbal pitch)
    at `fps`: the footage a perfect tracker films."""
    from acdc_drake.core.camera import camera_pose

    times = np.arange(0.0, plan.duration + 1e-9, 1.0 / fps)
    p = plan.position.evaluate(times)
    yaw = plan.yaw.evaluate(times) if plan.yaw is not None else np.zeros(len(times))
    pitch = plan.pitch.evaluate(times) if getattr(plan, "pitch", None) is not None else np.zeros(len(times))
    off = np.asarray(camera_offset_B, float)
    poses = []
    for k in range(len(times)):
        c, s = np.cos(yaw[k]), np.sin(yaw[k])
        p_WC = p[k] + np.array([c * off[0] - s * off[1], s * off[0] + c * off[1], off[2]])
        poses.append(camera_pose(*p_WC, float(yaw[k]), float(pitch[k])))
    return times, poses


def judge_flight(plan, flight, scene, renderer, fps: float = 5.0, pitch_of_time=None, excluded=None,
                 subjects=None, cut=None) -> dict:
    """Render label and depth images along the flown camera path (the
    gimbal's pitch as flown, or the plan's) and judge the plan's shots.
    `subjects` (one TruthSubject per shot) overrides the geometric guess;
    `cut` ([start, end] seconds the footage left out) drops those frames:
    the footage is judged as delivered."""
    from acdc_drake.control.footage import onboard_camera_poses

    if pitch_of_time is None and getattr(plan, "pitch", None) is not None:
        pitch_of_time = plan.pitch.evaluate
    times, poses = onboard_camera_poses(flight, fps, True, pitch_of_time if pitch_of_time is not None else 0.0)
    cut = [list(map(float, c)) for c in (cut or [])]
    if cut:
        kept = [k for k, t in enumerate(times) if not any(a <= t < b for a, b in cut)]
        times, poses = np.asarray(times)[kept], [poses[k] for k in kept]
    frames = render_frames(renderer, scene, times, poses, 1.0 / fps)
    records = list(getattr(plan, "shots", []) or [])
    if not records:  # a plain tour: each waypoint is an establishing shot passed through
        records = [{"shot_type": "establishing", "flown_type": "establishing", "subject": list(w.position),
                    "t_start": float(t), "t_end": float(t)} for w, t in zip(plan.waypoints, plan.pass_times)]
    shots = []
    for k, r in enumerate(records):
        anchor = plan.waypoints[k].position if k < len(plan.waypoints) else r["subject"]
        sub = subjects[k] if subjects is not None else truth_subject_of_shot(r, scene, anchor)
        shots.append(ShotTruth(r["t_start"], r["t_end"], sub, r.get("flown_type", r["shot_type"])))
    out = footage_metrics(frames, shots, excluded)
    out["fps"] = fps
    out["cut_s"] = cut
    out["cut_time_s"] = round(float(sum(b - a for a, b in cut)), 3)
    for e, r in zip(out["shots"], records):
        e["requested_type"] = r["shot_type"]
        e["pace"] = r.get("pace", "")
        e["t_start"], e["t_end"] = r["t_start"], r["t_end"]
    return out
