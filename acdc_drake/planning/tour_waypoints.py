"""Deterministic waypoints for indoor test tours, taken from the scene alone
(no other stage): high-clearance free voxels at filming height, spread over
the rooms, visited room by room."""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from acdc_drake.core.waypoints import Waypoint


def tour_waypoints(scene, tmap, count: int, min_clearance_m: float, height_range=(1.2, 1.6),
                   min_spacing_m: float = 1.0) -> list[Waypoint]:
    """`count` waypoints: rooms in a nearest-neighbour order from the first
    room, each room giving its most open voxel first, then further voxels by
    farthest-point sampling; every waypoint lies in the one connected free
    region (clearance >= min_clearance_m) that holds most of them."""
    ok = tmap.distance_m >= min_clearance_m
    labels, _ = ndimage.label(ok, structure=np.ones((3, 3, 3)))
    idx = np.argwhere(ok)
    centers = tmap.center_of(idx)
    at_height = (centers[:, 2] >= height_range[0]) & (centers[:, 2] <= height_range[1])
    idx, centers = idx[at_height], centers[at_height]
    clearance = tmap.distance_m[idx[:, 0], idx[:, 1], idx[:, 2]]
    lab = labels[idx[:, 0], idx[:, 1], idx[:, 2]]
    main = np.bincount(lab).argmax()
    keep = lab == main
    centers, clearance = centers[keep], clearance[keep]

    per_room = []
    for room in scene.rooms:
        inside = np.array([room.contains(p, margin=-0.2) for p in centers]) if len(centers) else np.zeros(0, bool)
        if inside.any():
            per_room.append((room, centers[inside], clearance[inside]))
    if not per_room:
        raise ValueError("no room holds a free voxel at filming height")
    # Visit rooms in nearest-neighbour order from the first one.
    best = [pts[np.argmax(c)] for _, pts, c in per_room]
    order, left = [0], set(range(1, len(per_room)))
    while left:
        last = best[order[-1]]
        nxt = min(left, key=lambda i: np.linalg.norm(best[i][:2] - last[:2]))
        order.append(nxt)
        left.remove(nxt)
    # Pick per room: first the most open voxel, then farthest-point samples.
    chosen = {i: [] for i in order}
    rounds = 0
    while sum(len(v) for v in chosen.values()) < count and rounds < 50:
        for i in order:
            if sum(len(v) for v in chosen.values()) >= count:
                break
            room, pts, c = per_room[i]
            if not chosen[i]:
                chosen[i].append(pts[np.argmax(c)])
                continue
            d = np.min(np.linalg.norm(pts[:, None, :] - np.array(chosen[i])[None], axis=2), axis=1)
            score = np.where(d >= min_spacing_m, d + c, -np.inf)
            if np.isfinite(score).any():
                chosen[i].append(pts[np.argmax(score)])
        rounds += 1
    positions, rooms = [], []
    for i in order:
        for p in chosen[i]:
            positions.append(p)
            rooms.append(per_room[i][0])
    # Long tours: revisit the sequence (it stays deterministic).
    base = list(zip(positions, rooms))
    while len(positions) < count:
        for p, r in base[: count - len(positions)]:
            positions.append(p)
            rooms.append(r)
    waypoints = []
    for k, (p, room) in enumerate(zip(positions[:count], rooms[:count])):
        to_center = room.center[:2] - p[:2]
        if np.linalg.norm(to_center) < 0.5:
            nxt = positions[min(k + 1, count - 1)] if k + 1 < count else positions[k - 1]
            to_center = nxt[:2] - p[:2] if k + 1 < count else p[:2] - nxt[:2]
        yaw = float(np.arctan2(to_center[1], to_center[0])) if np.linalg.norm(to_center) > 1e-6 else 0.0
        waypoints.append(Waypoint(p.copy(), yaw, description=f"{room.name} view {k}"))
    return waypoints
