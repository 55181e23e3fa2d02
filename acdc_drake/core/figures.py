"""Writing matplotlib figures to files (never to a window)."""

from __future__ import annotations

from pathlib import Path


def save_figure(fig, path, dpi: int, tight: bool = True) -> Path:
    """Write `fig` to `path` (making its folder), laid out tightly unless its
    axes are placed by hand, and close it."""
    import matplotlib.pyplot as plt

    if tight:
        fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
