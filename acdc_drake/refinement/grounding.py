"""Where in the refined view its subject is.

A shot that moves around its subject (orbit, reveal, dolly, top-down) is
planned about a point of the map: the furniture the view's rays meet.  The
retrieved and refined views show the subject, but rarely at their centre:
a table or a sofa seen from eye level sits in the lower part of the frame,
often to one side.  The image-text encoder scores windows of the view
against the shot's description, and the best window's centre is the
bearing the planner casts its rays along.
"""

from __future__ import annotations

import numpy as np


def subject_bearing(color: np.ndarray, description: str, encoder, grid: int = 3,
                    window: float = 0.5) -> list[float]:
    """[u, v]: the centre (fractions of the width and height, from the top
    left) of the `window`-sized crop, of a `grid` x `grid` lattice covering
    the view, that the encoder scores highest against `description`."""
    if grid < 1 or not 0.0 < window <= 1.0:
        raise ValueError(f"subject grid {grid} and window {window}: need grid >= 1 and 0 < window <= 1")
    h, w = color.shape[:2]
    ch, cw = max(8, int(round(h * window))), max(8, int(round(w * window)))
    offsets = np.linspace(0.0, 1.0, grid) if grid > 1 else np.array([0.5])
    crops, centres = [], []
    for fy in offsets:
        for fx in offsets:
            y0, x0 = int(round(fy * (h - ch))), int(round(fx * (w - cw)))
            crops.append(np.ascontiguousarray(color[y0:y0 + ch, x0:x0 + cw]))
            centres.append([(x0 + 0.5 * cw) / w, (y0 + 0.5 * ch) / h])
    text = np.asarray(encoder.embed_texts([description]), dtype=float)[0]
    scores = np.asarray(encoder.embed_images(crops), dtype=float) @ text
    return [float(c) for c in centres[int(np.argmax(scores))]]
