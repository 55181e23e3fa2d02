"""Figures of a mission: the map with numbered waypoints and the flown path,
and the refinement's before/after views."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np


def save_waypoint_map(scene, tmap, initial, refined, flight, path: Path, title: str = "") -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    k = int(np.clip(np.floor((1.4 - tmap.origin[2]) / tmap.resolution), 0, tmap.shape[2] - 1))
    occ = tmap.occupied[:, :, k]
    extent = [tmap.origin[0], tmap.origin[0] + tmap.shape[0] * tmap.resolution,
              tmap.origin[1], tmap.origin[1] + tmap.shape[1] * tmap.resolution]
    fig, ax = plt.subplots(figsize=(10, 8))
    ax.imshow(np.where(occ, 0.25, 1.0).T, origin="lower", extent=extent, cmap="gray", vmin=0, vmax=1)
    for room in scene.rooms:
        c = room.center
        ax.text(c[0], c[1], room.name.replace("_", " "), ha="center", va="center", fontsize=7, color="0.35")
    ref = flight.reference
    planned = ref.position(np.linspace(ref.t_start, ref.t_end, 800))
    ax.plot(planned[:, 0], planned[:, 1], "k--", lw=1.2, label="planned")
    speed = np.linalg.norm(flight.states[:, 7:10], axis=1)
    sc = ax.scatter(flight.positions[:, 0], flight.positions[:, 1], c=speed, s=2, cmap="plasma", label="flown")
    fig.colorbar(sc, ax=ax, label="flown speed (m/s)", shrink=0.8)
    for i, (a, b) in enumerate(zip(initial, refined)):
        ax.annotate("", xy=(b.x, b.y), xytext=(a.x, a.y), arrowprops=dict(arrowstyle="->", color="tab:blue", lw=1))
        ax.plot(a.x, a.y, "o", color="tab:blue", ms=4, alpha=0.6)
        ax.plot(b.x, b.y, "o", color="tab:red", ms=6)
        ax.plot([b.x, b.x + 0.5 * math.cos(b.yaw)], [b.y, b.y + 0.5 * math.sin(b.yaw)], color="tab:red", lw=2)
        ax.text(b.x + 0.15, b.y + 0.15, str(i + 1), fontsize=10, weight="bold", color="tab:red")
    ax.plot([], [], "o", color="tab:blue", ms=4, label="initial waypoint (retrieved frame)")
    ax.plot([], [], "o", color="tab:red", ms=6, label="refined waypoint and heading")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def save_before_after(renderer, initial, refined, path: Path) -> Path:
    """Row per waypoint: the initial view and the refined view."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(refined)
    fig, axes = plt.subplots(n, 2, figsize=(7, 2.7 * n), squeeze=False)
    for i, (a, b) in enumerate(zip(initial, refined)):
        for j, (w, tag) in enumerate(((a, "initial"), (b, "refined"))):
            axes[i, j].imshow(renderer.render_color(w.X_WC()))
            axes[i, j].axis("off")
            axes[i, j].set_title(f"{i + 1} {tag}" + ("" if j == 0 else f": {b.description[:48]}"), fontsize=8)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
