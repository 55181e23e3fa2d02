"""PNG figure of a planned trajectory: top-down path coloured by speed with
the corridor boxes (or gates) and numbered waypoints; rotor thrusts and
body rates against their limits."""

from __future__ import annotations

from pathlib import Path

import numpy as np


def plot_plan(plan, samples: dict, path, title: str = "", scene=None) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Polygon as PolygonPatch
    from scipy.spatial import ConvexHull, QhullError

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig = plt.figure(figsize=(15, 7.5))
    ax = fig.add_axes([0.04, 0.08, 0.5, 0.84])
    if scene is not None:
        for room in scene.rooms:
            (x0, y0), (x1, y1) = room.xy_min, room.xy_max
            ax.add_patch(plt.Rectangle((x0, y0), x1 - x0, y1 - y0, fill=False, ec="0.6", lw=0.8))
            ax.text(x0 + 0.1, y1 - 0.3, room.name, fontsize=7, color="0.45")
        for obj in scene.obstacles():
            if obj.object_class in ("floor", "ceiling") or obj.aabb()[0][2] > 1.9:
                continue
            lo, hi = obj.aabb()
            ax.add_patch(plt.Rectangle(lo[:2], *(hi - lo)[:2], color="0.85", lw=0))
    for box in plan.boxes:
        c = box.corners()[:, :2]
        try:
            outline = c[ConvexHull(c).vertices]
        except QhullError:  # seen from above the box is a line or a point (a vertical move, no width)
            outline = c[[int(np.argmin(c @ [1.0, 1e-3])), int(np.argmax(c @ [1.0, 1e-3]))]]
        ax.add_patch(PolygonPatch(outline, closed=True, fill=True, fc=(0.2, 0.5, 0.9, 0.08),
                                  ec=(0.2, 0.5, 0.9, 0.5), lw=0.6))
    for gate in plan.gates:
        for outline in gate.outline:
            ax.plot(*np.vstack([outline, outline[:1]])[:, :2].T, color="tab:green", lw=1.5)
        for crossing in gate.crossings:
            if hasattr(crossing, "radius"):
                ax.add_patch(plt.Circle(crossing.center[:2], crossing.radius, fill=False, ec="tab:green"))
    p = samples["position"]
    seg = np.stack([p[:-1, :2], p[1:, :2]], axis=1)
    lc = LineCollection(seg, cmap="viridis", linewidths=2.0)
    lc.set_array(samples["speed"][:-1])
    ax.add_collection(lc)
    fig.colorbar(lc, ax=ax, fraction=0.04, pad=0.01, label="speed (m/s)")
    marks = [w.position for w in plan.waypoints] if plan.waypoints else [g.crossings[0].center for g in plan.gates]
    for k, m in enumerate(marks):
        ax.plot(m[0], m[1], "o", color="tab:red", ms=5)
        ax.annotate(str(k), m[:2], textcoords="offset points", xytext=(4, 4), fontsize=9, color="tab:red",
                    weight="bold")
        if plan.waypoints:
            yaw = plan.waypoints[k].yaw
            ax.arrow(m[0], m[1], 0.4 * np.cos(yaw), 0.4 * np.sin(yaw), head_width=0.1, color="tab:red", lw=0.8)
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title or "planned trajectory (top view)")

    t = samples["t"]
    lim = plan.limits
    ax2 = fig.add_axes([0.62, 0.56, 0.36, 0.36])
    for i in range(4):
        ax2.plot(t, samples["rotor_thrusts"][:, i], lw=1, label=f"rotor {i + 1}")
    for v in (lim.thrust_min_N, lim.thrust_max_N):
        ax2.axhline(v, color="k", ls="--", lw=1)
    ax2.set_ylabel("rotor thrust (N)")
    ax2.legend(fontsize=7, ncol=4, loc="upper right")
    ax2.set_title(f"lap {plan.duration:.3f} s, violation ratio {samples['violation_ratio']:.3g}")
    ax3 = fig.add_axes([0.62, 0.08, 0.36, 0.38])
    w = samples["body_rates"]
    ax3.plot(t, w[:, 0], lw=1, label="w_x")
    ax3.plot(t, w[:, 1], lw=1, label="w_y")
    ax3.plot(t, w[:, 2], lw=1, label="w_z")
    for v in (lim.body_rate_xy, -lim.body_rate_xy):
        ax3.axhline(v, color="k", ls="--", lw=1)
    for v in (lim.body_rate_z, -lim.body_rate_z):
        ax3.axhline(v, color="tab:green", ls=":", lw=1)
    ax3.set_xlabel("t (s)")
    ax3.set_ylabel("body rate (rad/s)")
    ax3.legend(fontsize=7, loc="upper right")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
