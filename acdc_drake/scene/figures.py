"""Figures of a scene: one view per room, the top-down map."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from acdc_drake.core.figures import save_figure
from acdc_drake.scene.model import SceneModel
from acdc_drake.scene.traversability import TraversabilityMap


def room_views(scene: SceneModel, tmap: TraversabilityMap, renderer) -> list[tuple[str, np.ndarray]]:
    """(room name, colour image) for every room, from its overview pose."""
    from acdc_drake.scene.views import room_overview_pose

    views = []
    for room in scene.rooms:
        views.append((room.name, renderer.render_color(room_overview_pose(room, tmap))))
    return views


def save_montage(views: list[tuple[str, np.ndarray]], path: Path, title: str, columns: int = 4) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = int(np.ceil(len(views) / columns))
    fig, axes = plt.subplots(rows, columns, figsize=(3.2 * columns, 2.6 * rows + 0.4), squeeze=False)
    for ax in axes.ravel():
        ax.axis("off")
    for ax, (name, image) in zip(axes.ravel(), views):
        ax.imshow(image)
        ax.set_title(name.replace("_", " "), fontsize=10)
    fig.suptitle(title, fontsize=12)
    return save_figure(fig, path, dpi=90)


def save_topdown_map(scene: SceneModel, tmap: TraversabilityMap, path: Path, height_m: float = 1.4) -> Path:
    """Free space and clearance at `height_m`, obstacles' footprints and room names."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    k = int(np.clip(np.floor((height_m - tmap.origin[2]) / tmap.resolution), 0, tmap.shape[2] - 1))
    clearance = np.where(tmap.occupied[:, :, k], np.nan, tmap.distance_m[:, :, k])
    extent = [
        tmap.origin[0],
        tmap.origin[0] + tmap.shape[0] * tmap.resolution,
        tmap.origin[1],
        tmap.origin[1] + tmap.shape[1] * tmap.resolution,
    ]
    fig, ax = plt.subplots(figsize=(9, 7))
    im = ax.imshow(clearance.T, origin="lower", extent=extent, cmap="viridis", vmin=0, vmax=1.5)
    fig.colorbar(im, ax=ax, label=f"clearance at z = {height_m} m (m)")
    for obj in scene.obstacles():
        if obj.object_class in ("floor", "ceiling", "ceiling_light"):
            continue
        lo, hi = obj.aabb()
        if lo[2] > height_m + 0.6:
            continue
        color = "0.25" if obj.object_class == "wall" else "tab:red"
        ax.add_patch(plt.Rectangle(lo[:2], *(hi - lo)[:2], fill=False, lw=0.5, ec=color))
    for room in scene.rooms:
        c = room.center
        ax.text(c[0], c[1], room.name.replace("_", " "), ha="center", va="center", fontsize=8, color="white",
                bbox=dict(facecolor="black", alpha=0.4, lw=0))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{scene.name} (seed {scene.seed}): traversability at {height_m} m")
    return save_figure(fig, path, dpi=100)


# Obstacles whose footprint is drawn on the plan (floors and ceilings would cover everything).
_PLAN_SKIP = {"floor", "ceiling"}


def draw_floor_plan(ax, scene: SceneModel) -> None:
    """Rooms (named), walls and furniture footprints of `scene` on `ax`, in metres."""
    from matplotlib.patches import Rectangle

    for room in scene.rooms:
        (x0, y0), (x1, y1) = room.xy_min, room.xy_max
        ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fc="#f4f1ea", ec="none", zorder=0))
        ax.text(0.5 * (x0 + x1), y1 - 0.25, room.name.replace("_", " "), ha="center", va="top", fontsize=7,
                color="#555555", zorder=4)
    for obj in scene.obstacles():
        if obj.object_class in _PLAN_SKIP:
            continue
        lo, hi = obj.aabb()
        if hi[2] < 0.05 or lo[2] > 2.2:  # rugs and ceiling fixtures
            continue
        wall = obj.object_class == "wall"
        ax.add_patch(
            Rectangle((lo[0], lo[1]), hi[0] - lo[0], hi[1] - lo[1], fc="#444444" if wall else "#c9c4b8",
                      ec="none", zorder=1 if not wall else 2)
        )
