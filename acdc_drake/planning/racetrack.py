"""Reader for the TOGT race-track YAML format.

A track has an `initState`, an `endState`, an ordered list `orders` of gate
names and one entry per gate.  Gate types:

- `SingleBall`: a ball of `radius - margin` around `position`.
- `TrianglePrisma`, `RectanglePrisma`, `PentagonPrisma`, `HexagonPrisma`:
  a planar polygon at `position`, rotated by `rpy` (degrees, R = Rz Ry Rx).
  The polygon lies in the gate's local x-y plane (local x is "up" for the
  usual rpy = [0, -90, yaw]); the local z axis is the gate normal.  With
  `length` > 0 the gate is a tunnel (prism) of that length along local z:
  the trajectory enters through the polygon at +length/2, passes
  `midpoints` interior points, and leaves through the polygon at
  -length/2, staying inside the prism in between.

Each gate becomes a list of crossing sets (one per knot the trajectory must
place in it) plus, for tunnels, the prism the pieces between them must stay
in.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.planning.sets import Ball, HPolytope, convex_hull_polytope, polygon_in_plane


@dataclass
class Gate:
    name: str
    kind: str
    crossings: list  # HPolytope | Ball, in the order they are crossed
    tunnel: HPolytope | None = None  # pieces between consecutive crossings stay inside
    outline: list = field(default_factory=list)  # polygons (vertex arrays) for plotting


@dataclass
class RaceTrack:
    name: str
    start: np.ndarray
    end: np.ndarray
    gates: list[Gate]


def rotation_rpy_deg(rpy) -> np.ndarray:
    r, p, y = np.deg2rad(np.asarray(rpy, dtype=float))
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return Rz @ Ry @ Rx


def polygon_vertices_local(kind: str, g: dict) -> np.ndarray:
    """2-D vertices (local x, local y) of a gate polygon."""
    if kind == "TrianglePrisma":
        m = float(g.get("margin", 0.0))
        hw, hh = 0.5 * (float(g["width"]) - m), 0.5 * (float(g["height"]) - m)
        return np.array([[-hh, hw], [hh, 0.0], [-hh, -hw]])
    if kind == "RectanglePrisma":
        hw = 0.5 * (float(g["width"]) - float(g.get("marginW", 0.0)))
        hh = 0.5 * (float(g["height"]) - float(g.get("marginH", 0.0)))
        return np.array([[-hh, hw], [-hh, -hw], [hh, -hw], [hh, hw]])
    if kind == "PentagonPrisma":
        r = float(g["radius"]) - float(g.get("margin", 0.0))
        ang = np.deg2rad([0.0, 72.0, 144.0, 216.0, 288.0])  # regular, one vertex on local +x
        return r * np.stack([np.cos(ang), np.sin(ang)], axis=1)
    if kind == "HexagonPrisma":
        r = float(g["side"]) - float(g.get("margin", 0.0))
        ang = np.deg2rad([30.0, 90.0, 150.0, 210.0, 270.0, 330.0])
        return r * np.stack([np.cos(ang), np.sin(ang)], axis=1)
    raise AcdcInputError(f"unknown gate type {kind!r}")


GATE_TYPES = ("SingleBall", "TrianglePrisma", "RectanglePrisma", "PentagonPrisma", "HexagonPrisma")


def load_race_track(path) -> RaceTrack:
    import yaml

    path = Path(path)
    if not path.exists():
        raise AcdcInputError(f"race track {path} does not exist")
    data = yaml.safe_load(path.read_text())
    try:
        start = np.array(data["initState"]["pos"], dtype=float)
        end = np.array(data["endState"]["pos"], dtype=float)
        orders = data["orders"]
    except (KeyError, TypeError) as exc:
        raise AcdcInputError(f"race track {path} needs initState.pos, endState.pos and orders ({exc})") from exc
    if isinstance(orders, str):
        orders = [orders]
    gates = []
    for name in orders:
        if name not in data:
            raise AcdcInputError(f"race track {path}: gate {name!r} is listed in orders but not defined")
        g = data[name]
        kind = g.get("type")
        if kind not in GATE_TYPES:
            raise AcdcInputError(f"race track {path}: gate {name!r} has type {kind!r}; known: {GATE_TYPES}")
        pos = np.array(g["position"], dtype=float)
        if kind == "SingleBall":
            radius = float(g["radius"]) - float(g.get("margin", 0.0))
            if radius <= 0:
                raise AcdcInputError(f"race track {path}: gate {name!r} has radius <= margin")
            gates.append(Gate(name, kind, [Ball(pos, radius)]))
            continue
        R = rotation_rpy_deg(g.get("rpy", [0.0, 0.0, 0.0]))
        local = polygon_vertices_local(kind, g)
        length = float(g.get("length", 0.0))

        def face(drift):
            pts = np.column_stack([local, np.full(len(local), drift)])
            return pts @ R.T + pos

        if length <= 1e-3:
            v = face(0.0)
            gates.append(Gate(name, kind, [polygon_in_plane(v)], outline=[v]))
            continue
        v_in, v_out = face(0.5 * length), face(-0.5 * length)
        prism = convex_hull_polytope(np.vstack([v_in, v_out]))
        n_mid = int(g.get("midpoints", 0))
        crossings = [polygon_in_plane(v_in)]
        for k in range(n_mid):
            # A midpoint is a knot inside the prism (TOGT places it at the
            # centre line; we let it move anywhere inside).
            crossings.append(prism)
        crossings.append(polygon_in_plane(v_out))
        gates.append(Gate(name, kind, crossings, tunnel=prism, outline=[v_in, v_out]))
    return RaceTrack(path.stem, start, end, gates)
