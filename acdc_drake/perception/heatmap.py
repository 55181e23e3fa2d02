"""The retrieval heat map (paper Fig. 3 style): per-frame cosine similarity
of one description, drawn at each frame's camera position on the top-down
floor plan, with the best frames as insets."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np

from acdc_drake.core.figures import save_figure
from acdc_drake.scene.figures import draw_floor_plan
from acdc_drake.scene.model import SceneModel

def plot_retrieval_heatmap(
    path: Path,
    description: str,
    similarities: np.ndarray,
    positions_xy: np.ndarray,
    yaws: np.ndarray,
    frames: Sequence[np.ndarray],
    k: int = 3,
    scene: SceneModel | None = None,
    title: str = "",
) -> Path:
    """Write the heat map PNG.  `similarities` (N,), `positions_xy` (N, 2),
    `yaws` (N,) of the frames; the k best frames are circled, numbered and
    shown as insets.  Without a scene (real data) the plan is omitted."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sims = np.asarray(similarities, dtype=float)
    xy = np.asarray(positions_xy, dtype=float)
    order = np.argsort(-sims, kind="stable")[:k]
    fig = plt.figure(figsize=(12, 6.2))
    ax = fig.add_axes([0.04, 0.08, 0.58, 0.82])
    if scene is not None:
        draw_floor_plan(ax, scene)
    ax.quiver(xy[:, 0], xy[:, 1], np.cos(yaws), np.sin(yaws), sims, cmap="viridis", scale=28, width=0.004,
              zorder=3, alpha=0.8)
    sc = ax.scatter(xy[:, 0], xy[:, 1], c=sims, cmap="viridis", s=22, zorder=5, edgecolors="none")
    for rank, i in enumerate(order):
        ax.scatter([xy[i, 0]], [xy[i, 1]], s=160, facecolors="none", edgecolors="red", linewidths=1.8, zorder=6)
        ax.annotate(str(rank + 1), xy[i], xytext=(6, 6), textcoords="offset points", color="red", fontsize=11,
                    fontweight="bold", zorder=7)
    fig.colorbar(sc, ax=ax, fraction=0.035, pad=0.01, label="cosine similarity")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.autoscale_view()
    ax.set_title(title or f'"{description}"', fontsize=11)
    for rank, i in enumerate(order):
        h = 0.82 / max(k, 1)
        iax = fig.add_axes([0.66, 0.90 - (rank + 1) * h + 0.01, 0.32, h - 0.05])
        iax.imshow(frames[i])
        iax.set_xticks([])
        iax.set_yticks([])
        for s in iax.spines.values():
            s.set_edgecolor("red")
        iax.set_title(f"{rank + 1}: frame {i}, cos {sims[i]:.3f}", fontsize=9)
    return save_figure(fig, path, dpi=100, tight=False)


def plot_top_frames(path: Path, rows: list[tuple[str, list[tuple[str, np.ndarray, float]]]], title: str = "") -> Path:
    """A grid: one row per description, its top frames with captions."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    k = max(len(r[1]) for r in rows)
    fig, axes = plt.subplots(len(rows), k, figsize=(3.4 * k, 2.8 * len(rows) + 0.5), squeeze=False)
    for r, (description, frames) in enumerate(rows):
        for c in range(k):
            ax = axes[r, c]
            ax.set_xticks([])
            ax.set_yticks([])
            if c < len(frames):
                name, image, sim = frames[c]
                ax.imshow(image)
                ax.set_title(f"{c + 1}: {name} (cos {sim:.3f})", fontsize=9)
            if c == 0:
                ax.set_ylabel(f'"{description}"', fontsize=9)
    if title:
        fig.suptitle(title, fontsize=11)
    return save_figure(fig, path, dpi=90)
