"""Top-down figure: fused trajectory over the reconstructed map, next to
the ground truth (or reference) trajectory over its map."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from acdc_drake.core.figures import save_figure
from acdc_drake.scene.traversability import TraversabilityMap


def blocked_columns(tmap: TraversabilityMap, up_axis: int, band: tuple[float, float]) -> tuple[np.ndarray, list[int]]:
    """2-D image of the map seen from above: the fraction of occupied
    voxels in each column within `band` (m along the up axis).
    Returns the image (rows along the first remaining axis) and those two axes."""
    axes = [a for a in range(3) if a != up_axis]
    lo = int(np.floor((band[0] - tmap.origin[up_axis]) / tmap.resolution))
    hi = int(np.ceil((band[1] - tmap.origin[up_axis]) / tmap.resolution))
    lo, hi = sorted((max(lo, 0), min(hi, tmap.shape[up_axis])))
    sl = [slice(None)] * 3
    sl[up_axis] = slice(lo, max(hi, lo + 1))
    return np.mean(tmap.occupied[tuple(sl)], axis=up_axis), axes


def save_topdown_comparison(
    path: Path,
    title: str,
    fused_xyz: np.ndarray,
    estimated_map: TraversabilityMap,
    reference_xyz: np.ndarray | None,
    reference_map: TraversabilityMap | None,
    up_axis: int = 2,
    band: tuple[float, float] = (0.3, 1.8),
    metrics: dict | None = None,
    reference_label: str = "ground truth over ground-truth map",
) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    panels = [("fused trajectory over reconstructed map", fused_xyz, estimated_map)]
    if reference_xyz is not None:
        panels.append((reference_label, reference_xyz, reference_map if reference_map is not None else estimated_map))
    fig, axs = plt.subplots(1, len(panels), figsize=(6.5 * len(panels), 6), squeeze=False)
    for ax, (name, xyz, tmap) in zip(axs[0], panels):
        img, (a0, a1) = blocked_columns(tmap, up_axis, band)
        extent = [
            tmap.origin[a0], tmap.origin[a0] + tmap.shape[a0] * tmap.resolution,
            tmap.origin[a1], tmap.origin[a1] + tmap.shape[a1] * tmap.resolution,
        ]
        ax.imshow(img.T, origin="lower", extent=extent, cmap="Greys", vmin=0, vmax=1.3, interpolation="nearest")
        ax.plot(xyz[:, a0], xyz[:, a1], "-", color="tab:red" if xyz is fused_xyz else "tab:green", lw=1.2, label=name)
        if xyz is not fused_xyz:
            ax.plot(fused_xyz[:, a0], fused_xyz[:, a1], "--", color="tab:red", lw=0.8, label="fused (for comparison)")
        ax.plot(*xyz[0, [a0, a1]], "ko", ms=5, label="start")
        ax.set_title(name, fontsize=10)
        ax.set_xlabel("xyz"[a0] + " (m)")
        ax.set_ylabel("xyz"[a1] + " (m)")
        ax.set_aspect("equal")
        ax.legend(loc="upper right", fontsize=7)
    if metrics:
        title = title + "\n" + ", ".join(f"{k} = {v:.3g}" if isinstance(v, float) else f"{k} = {v}" for k, v in metrics.items())
    fig.suptitle(title, fontsize=11)
    return save_figure(fig, path, dpi=110)
