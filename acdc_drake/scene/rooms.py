"""Furnishing programmes, one per room type.

Each `furnish_<room_type>(L, lights, look)` places the room's furniture with
the seeded placement helpers of `RoomLayout`: required pieces first (a
kitchen's fridge, stove and sink), then optional ones where they fit.  A
required piece that cannot be placed is a generator bug and raises.
`look` carries the variation's choices (intensity of lights, fixture style,
number of windows, curtains or not).
"""

from __future__ import annotations

import math

import numpy as np

from acdc_drake.scene import furniture as fu
from acdc_drake.scene.building import OPPOSITE, SIDE_YAW, SIDES, LayoutError, RoomLayout, add_ceiling_lights, add_windows


class PlacementError(LayoutError):
    """A required piece does not fit the room as drawn."""


def _need(spot, what, L):
    if spot is None:
        raise PlacementError(f"could not place required {what} in {L.name} ({L.size[0]:.2f} x {L.size[1]:.2f} m)")
    return spot


def _wall_piece(L, cls, w, d, h, build, sides=None, required=False, **kw):
    """Place a w x d footprint against a wall and build it there."""
    spot = L.on_any_wall(w, d, h, sides=sides, **kw)
    if required:
        _need(spot, cls, L)
    if spot is None:
        return None
    x, y, yaw, s, side = spot
    p = L.b.piece(L.name, cls, x, y, yaw)
    build(p)
    return x, y, yaw, s, side


def _corner_piece(L, cls, w, d, h, build, yaw=0.0):
    spot = L.corner_spot(w, d, h)
    if spot is None:
        return None
    p = L.b.piece(L.name, cls, spot[0], spot[1], yaw)
    build(p)
    return spot


def _plant(L, height=None, where="corner"):
    pal, rng = L.pal, L.rng
    height = height or float(rng.uniform(0.8, 1.4))
    r = max(0.12, 0.14 * height)
    foot = 2 * max(r * 1.1, (height - r * 1.6) * 0.3 * 1.6)
    build = lambda p: fu.plant(p, rng, height, pal["pot"], pal["soil"], pal["foliage"], pal["wood_dark"], pot_r=r)
    if where == "corner":
        return _corner_piece(L, "plant", foot, foot, height, build)
    return _wall_piece(L, "plant", foot, foot, height, build)


def _small_plant(L, x, y, z):
    p = L.b.piece(L.name, "plant", x, y, 0.0, z=z)
    fu.plant(p, L.rng, 0.35, L.pal["pot"], L.pal["soil"], L.pal["foliage"], L.pal["wood_dark"], pot_r=0.07)


def _paintings(L, n, z_bottom=1.35, sides=None, max_w=1.1):
    """Framed pictures on free wall stretches.  Canvas heights equal the
    art texture tile and sit on the tile grid, so each canvas shows one
    whole picture vertically."""
    placed = 0
    pal, rng = L.pal, L.rng
    for _ in range(n * 4):
        if placed >= n:
            break
        art = pal["art"][int(rng.integers(0, len(pal["art"])))]
        tile = L.b.materials[art].texture_scale_m
        h = tile
        w = float(rng.uniform(0.9, 1.6)) * h
        w = min(w, max_w)
        side = (sides or SIDES)[int(rng.integers(0, len(sides or SIDES)))]
        s = L.wall_mount(side, w + 0.1, z0=z_bottom)
        if s is None:
            continue
        z = math.ceil(z_bottom / tile) * tile
        if z + h > L.H - 0.25:
            z = math.floor((L.H - 0.25 - h) / tile) * tile
        p = L.wall_point(side, s, 0.0)
        pp = L.b.piece(L.name, "painting", float(p[0]), float(p[1]), SIDE_YAW[side], z=z)
        fu.painting(pp, w, h, pal["frame"], art)
        placed += 1
    return placed


def _on_some_wall(L, cls, w, z, build, avoid=("door", "window", "tall", "art", "upper", "hood"), depth=0.06, z0=None):
    """A wall-mounted piece (no floor footprint) on a random free wall."""
    for i in L.rng.permutation(4):
        side = SIDES[i]
        s = L.wall_mount(side, w, avoid=avoid, depth=depth, z0=z if z0 is None else z0)
        if s is not None:
            q = L.wall_point(side, s, 0.0)
            p = L.b.piece(L.name, cls, float(q[0]), float(q[1]), SIDE_YAW[side], z=z)
            build(p)
            return side, s
    return None


def _rug(L, cx, cy, w, d, mat, border=None, cls="rug"):
    w = min(w, L.x1 - L.x0 - 0.1)
    d = min(d, L.y1 - L.y0 - 0.1)
    cx = float(np.clip(cx, L.x0 + w / 2 + 0.02, L.x1 - w / 2 - 0.02))
    cy = float(np.clip(cy, L.y0 + d / 2 + 0.02, L.y1 - d / 2 - 0.02))
    p = L.b.piece(L.name, cls, cx, cy)
    fu.rug(p, w, d, mat, border)


def _lights(L, lights, look, style=None, **kw):
    add_ceiling_lights(L, lights, look["light_intensity"], style=style or look["fixture"], **kw)


def _dining_group(L, cx, cy, w, d, chairs_long, ends, yaw=0.0, table_style="four", round_top=False, top=None, chair_seat=None):
    """Table centred at (cx, cy) with chairs around; the long axis along
    world x when yaw == 0, along y when yaw == pi/2."""
    pal = L.pal
    t = L.b.piece(L.name, "dining_table", cx, cy, yaw)
    fu.table(t, w, d, 0.76, top or pal["wood"], pal["wood_dark"] if table_style != "four" else (top or pal["wood"]), style=table_style, round_top=round_top)
    R = fu.rot_z(yaw)
    seats = []
    if round_top:
        n = chairs_long
        for i in range(n):
            a = 2 * math.pi * i / n + math.pi / 2
            r = w / 2 + 0.2
            seats.append((r * math.cos(a), r * math.sin(a), a + math.pi / 2))
    else:
        for i in range(chairs_long):
            x = -w / 2 + w * (i + 0.5) / chairs_long
            # Front legs at the table edge, seat out from under the top.
            seats.append((x, d / 2 + 0.2, math.pi))  # faces -y (the table)
            seats.append((x, -d / 2 - 0.2, 0.0))
        if ends:
            seats.append((w / 2 + 0.2, 0.0, math.pi / 2))
            seats.append((-w / 2 - 0.2, 0.0, -math.pi / 2))
    for lx, ly, a in seats:
        q = np.array([cx, cy, 0.0]) + R @ np.array([lx, ly, 0.0])
        c = L.b.piece(L.name, "chair", float(q[0]), float(q[1]), yaw + a)
        fu.chair(c, pal["wood_dark"], chair_seat or pal["fabric_accent"])


def _table_group_footprint(w, d, yaw, round_top=False):
    # Chairs reach about 0.42 m beyond the table edge.
    ext = (w + 0.9, d + 0.9) if not round_top else (w + 1.1, w + 1.1)
    if abs(math.sin(yaw)) > 0.5:
        ext = ext[::-1]
    return ext


def _longest_free_span(L: RoomLayout, depth: float):
    """(side, start, end) of the longest stretch of wall without doors or
    tall pieces for units `depth` deep; None when no wall has one."""
    best = None
    for side in SIDES:
        for a, c in L.free_spans(side, depth, ("door", "tall")):
            if best is None or c - a > best[2] - best[1]:
                best = (side, a, c)
    return best


def _free_spot(L: RoomLayout, cx, cy, fw, fd, clearance, tries: int):
    """(cx, cy) if an fw x fd footprint is free there, else the first free
    one of random centres inside the room, `tries` checks in all; None
    when none is free."""
    for _ in range(tries):
        if L.free_rect(cx, cy, fw, fd, clearance):
            return cx, cy
        cx = float(L.rng.uniform(L.x0 + fw / 2, max(L.x0 + fw / 2, L.x1 - fw / 2)))
        cy = float(L.rng.uniform(L.y0 + fd / 2, max(L.y0 + fd / 2, L.y1 - fd / 2)))
    return None


def _wall_spot(preferred, sizes, fits):
    """The first spot `fits(side, size)` finds on a wall, trying each size in
    order and for each the preferred sides before the others: (spot with
    its side appended, the size), or (None, the last size)."""
    for size in sizes:
        for side in preferred + [s for s in SIDES if s not in preferred]:
            spot = fits(side, size)
            if spot:
                return spot + (side,), size
    return None, size


def _doormat(L: RoomLayout, along: float, across: float):
    """A rug inside the front door: `along` the wall, `across` into the room."""
    for side in SIDES:
        for o in L.plan.openings_of(L.name, side):
            if o.kind == "front_door":
                p = L.wall_point(side, o.center, 0.45)
                w, d = (along, across) if side in ("S", "N") else (across, along)
                _rug(L, p[0], p[1], w, d, L.pal["rug_b"])


# ================================================================= rooms ==
def furnish_entrance(L: RoomLayout, lights, look, luxury=False):
    pal, rng = L.pal, L.rng
    add_windows(L, 1, width=(0.6, 0.9))
    _doormat(L, 0.9, 0.6)
    ct = _wall_piece(L, "console_table", 1.0, 0.38, 0.8, lambda p: fu.table(p, 1.0, 0.38, 0.8, pal["wood"], pal["wood_dark"]))
    if ct:
        x, y, yaw, s, side = ct
        if rng.random() < 0.5:
            lp = L.b.piece(L.name, "lamp", x, y, yaw, z=0.8)
            fu.table_lamp(lp, pal["ceramic"], pal["lamp_shade"])
        else:
            vp = L.b.piece(L.name, "vase", x, y, yaw, z=0.8)
            fu.vase_with_flowers(vp, pal["ceramic"], pal["foliage"], pal["flowers"])
        s_m = L.wall_mount(side, 0.8, s=s)
        if s_m is not None:
            q = L.wall_point(side, s, 0.0)
            mp = L.b.piece(L.name, "mirror", float(q[0]), float(q[1]), SIDE_YAW[side], z=1.25)
            fu.mirror(mp, 0.7, 0.8, pal["frame"], pal["mirror"])
    bench = _wall_piece(L, "bench", 1.1, 0.4, 0.5, lambda p: fu.bench(p, 1.1, pal["wood"], pal["wood_dark"], cushion=pal["cushion"]))
    rack = _corner_piece(L, "coat_rack", 0.44, 0.44, 1.75, lambda p: fu.coat_rack(p, pal["wood_dark"], pal["metal"]))
    # A hall needs something that makes it one: a console, a bench or a coat rack.
    _need(ct or bench or rack, "console, bench or coat rack", L)
    if rng.random() < 0.6:
        _wall_piece(L, "shoe_cabinet", 0.8, 0.32, 0.5, lambda p: fu.cabinet(p, 0.8, 0.32, 0.5, pal["cabinet"], pal["cabinet"], pal["metal"], doors=2))
    _plant(L)
    if luxury:
        _plant(L)
    _paintings(L, 1 + int(rng.random() < 0.5))
    _lights(L, lights, look, style="chandelier" if luxury else None, drop=0.5 if luxury else 0.45)


def furnish_living_room(L: RoomLayout, lights, look, fireplace=False):
    pal, rng = L.pal, L.rng
    w_room, d_room = L.size
    # Sofa against the wall along the longer direction, TV opposite.
    sides = ["S", "N"] if w_room >= d_room else ["W", "E"]
    if rng.random() < 0.5:
        sides = sides[::-1]
    sofa, (sofa_w, _) = _wall_spot(sides, ((float(rng.uniform(1.8, 2.3)), 0.35), (1.8, 0.1), (1.5, 0.05)),
                                   lambda side, size: L.on_wall(side, size[0], 0.92, 0.86, margin=size[1]))
    x, y, yaw, s, side = _need(sofa, "sofa", L)
    p = L.b.piece(L.name, "sofa", x, y, yaw)
    fu.sofa(p, sofa_w, pal["fabric_sofa"], pal["cushion"], pal["wood_dark"], pillows=pal["fabric_accent"])
    opp = OPPOSITE[side]
    depth = (L.y1 - L.y0) if side in ("S", "N") else (L.x1 - L.x0)
    # Coffee table and rug in front of the sofa.
    ct_d = 0.6
    q = L.wall_point(side, s, 0.92 + 0.45 + ct_d / 2)
    if L.free_rect(q[0], q[1], 1.1 if side in "SN" else ct_d, ct_d if side in "SN" else 1.1, 0.45):
        cp = L.b.piece(L.name, "coffee_table", float(q[0]), float(q[1]), yaw)
        fu.table(cp, 1.1, ct_d, 0.44, pal["wood"], pal["wood_dark"])
        if rng.random() < 0.6:
            _small_plant(L, float(q[0]), float(q[1]), 0.44)
    rq = L.wall_point(side, s, 0.5 + min(2.2, depth - 0.8) / 2)
    rw, rd = (sofa_w + 0.6, min(2.2, depth - 0.8)) if side in "SN" else (min(2.2, depth - 0.8), sofa_w + 0.6)
    _rug(L, rq[0], rq[1], rw, rd, pal["rug_a"], border=pal["rug_b"] if rng.random() < 0.5 else None)
    if fireplace:
        fp = L.on_wall(opp, 1.9, 0.95, L.H, s=s, margin=0.2) or L.on_wall(opp, 1.9, 0.95, L.H)
        if fp:
            fx, fy, fyaw, fs = fp
            q = L.wall_point(opp, fs, 0.01 + 0.25)
            p = L.b.piece(L.name, "fireplace", float(q[0]), float(q[1]), fyaw)
            fu.fireplace(p, 1.6, pal["brick"], pal["black"], pal["stone"], pal["wood_dark"], pal["fire"], pal["wood_dark"], L.H)
            L.wall_blocks[opp].append((fs - 0.9, fs + 0.9, "tall"))
    tvs = None
    for tw in (1.3, 1.0):
        tvs = L.on_wall(opp, tw, 0.45, 0.55, s=s, margin=0.2) or L.on_wall(opp, tw, 0.45, 0.55)
        if tvs:
            break
    if tvs is None:
        tvs = _need(L.on_any_wall(1.0, 0.45, 0.55), "tv", L)[:4]
    tx, ty, tyaw, ts = tvs
    p = L.b.piece(L.name, "tv_stand", tx, ty, tyaw)
    fu.cabinet(p, tw, 0.45, 0.5, pal["wood_dark"], pal["wood"], pal["metal"], doors=2, legs=pal["metal_dark"])
    p = L.b.piece(L.name, "tv", tx, ty, tyaw, z=0.5)
    fu.tv(p, tw - 0.2, pal["screen"], pal["black"], stand=True, z=0.12)
    add_windows(L, look["windows"], curtains=pal["curtain"] if look["curtains"] else None)
    # Armchair beside the seating group, side table with a lamp next to the sofa.
    _wall_piece(L, "armchair", 0.85, 0.85, 0.86, lambda p: fu.sofa(p, 0.85, pal["fabric_accent"], pal["cushion"], pal["wood_dark"], d=0.85, n_seats=1))
    # Side table with its lamp: 1 m tall together, so never under a window.
    st = L.on_wall(side, 0.45, 0.45, 1.0, s=s + (sofa_w / 2 + 0.3) * (1 if rng.random() < 0.5 else -1), avoid=("door", "window"))
    if st:
        p = L.b.piece(L.name, "side_table", st[0], st[1], st[2])
        fu.table(p, 0.45, 0.45, 0.55, pal["wood"], pal["wood_dark"])
        lp = L.b.piece(L.name, "lamp", st[0], st[1], st[2], z=0.55)
        fu.table_lamp(lp, pal["ceramic"], pal["lamp_shade"])
    _wall_piece(L, "bookshelf", 0.9, 0.34, 1.9, lambda p: fu.bookshelf(p, rng, 0.9, 0.34, 1.9, pal["wood"], pal["books"]))
    _corner_piece(L, "floor_lamp", 0.32, 0.32, 1.65, lambda p: fu.floor_lamp(p, pal["metal_dark"], pal["lamp_shade"]))
    _plant(L)
    if rng.random() < 0.6:
        _plant(L)
    _paintings(L, 2)
    _lights(L, lights, look)


def furnish_dining_room(L: RoomLayout, lights, look):
    pal, rng = L.pal, L.rng
    w_room, d_room = L.size
    along_x = w_room >= d_room
    long_room = max(w_room, d_room)
    td = 0.9
    yaw = 0.0 if along_x else math.pi / 2
    placed = False
    for tw in (float(np.clip(long_room - 2.4, 1.2, 2.0)), 1.6, 1.3):
        n_long = 3 if tw >= 1.7 else 2
        ends = long_room - tw > 3.0
        fw, fd = _table_group_footprint(tw + (0.7 if ends else 0.0), td, yaw)
        cx, cy = (L.x0 + L.x1) / 2 + float(rng.uniform(-0.2, 0.2)), (L.y0 + L.y1) / 2 + float(rng.uniform(-0.2, 0.2))
        spot = _free_spot(L, cx, cy, fw, fd, 1.0, tries=25)
        if spot:
            (cx, cy), placed = spot, True
            break
    _need(placed or None, "dining table", L)
    style = ["four", "trestle", "four"][int(rng.integers(0, 3))]
    _rug(L, cx, cy, fw + 0.2, fd + 0.2, pal["rug_a"])
    _dining_group(L, cx, cy, tw, td, n_long, ends, yaw, table_style=style)
    add_windows(L, look["windows"], curtains=pal["curtain"] if look["curtains"] else None)
    p = L.b.piece(L.name, "vase", cx, cy, 0.0, z=0.76)
    fu.vase_with_flowers(p, pal["ceramic"], pal["foliage"], pal["flowers"])
    _wall_piece(L, "sideboard", 1.4, 0.45, 0.85, lambda p: fu.cabinet(p, 1.4, 0.45, 0.85, pal["wood_dark"], pal["wood"], pal["metal"], doors=3, legs=pal["wood_dark"]))
    if rng.random() < 0.5:
        _wall_piece(L, "cabinet", 1.0, 0.42, 1.9, lambda p: fu.cabinet(p, 1.0, 0.42, 1.9, pal["wood"], pal["wood"], pal["metal"], doors=2))
    _plant(L)
    _paintings(L, 2)
    # Pendants over the table.
    R = fu.rot_z(yaw)
    spots = [tuple((np.array([cx, cy, 0]) + R @ np.array([dx, 0, 0]))[:2]) for dx in ((-tw / 4, tw / 4) if tw > 1.5 else (0.0,))]
    _lights(L, lights, look, style="pendant", spots=spots, drop=min(0.55, L.H - 2.2))


def _kitchen_run(L, lights, modern=False, extra_tall=False):
    """Fridge, counters with sink and stove along the longest free wall,
    upper cabinets and a range hood; small appliances on the worktop."""
    pal, rng = L.pal, L.rng
    body, front, top, handle = pal["cabinet"], pal["cabinet_front"], pal["counter_top"], pal["metal"]
    # The longest stretch of wall without doors (windows are fine: low units).
    side, a, c = _need(_longest_free_span(L, 0.65), "counter wall", L)
    length = c - a - 0.1
    mods = [("counter", 0.6), ("sink", 0.8), ("counter", 0.5), ("stove", 0.6), ("counter", 0.6)]
    if length < sum(w for _, w in mods):
        mods = [("sink", 0.8), ("counter", 0.4), ("stove", 0.6)]
    if length < sum(w for _, w in mods):
        mods = [("sink", 0.6), ("counter", 0.3), ("stove", 0.6)]
    if length < sum(w for _, w in mods):
        raise _need(None, f"counter run ({length:.2f} m available)", L)
    spare = length - sum(w for _, w in mods)
    if spare > 0.6:
        mods.append(("dishwasher", 0.6))
        spare -= 0.6
    if spare > 0.4:
        mods.insert(0, ("counter", min(1.0, spare)))
    if rng.random() < 0.5:
        mods = mods[::-1]
    s = a + 0.05
    tops = []
    for kind, w in mods:
        spot = L.on_wall(side, w, 0.62, 0.9, s=s + w / 2, gap=-0.002, avoid=("door", "tall"), margin=0.0)
        s += w
        if spot is None:
            if kind in ("sink", "stove"):
                _need(None, kind, L)
            continue
        x, y, yaw, sc = spot
        if kind == "counter":
            p = L.b.piece(L.name, "counter", x, y, yaw)
            fu.counter(p, w, body, front, top, handle, drawers=rng.random() < 0.4)
            p.box("upstand", (w, 0.012, 0.16), (0, -0.31 + 0.006, 0.98), pal["backsplash"])
            tops.append((x, y, yaw, sc, w))
        elif kind == "sink":
            p = L.b.piece(L.name, "sink", x, y, yaw)
            fu.sink_unit(p, w, body, front, top, pal["black"], pal["metal"], handle=handle)
            p.box("upstand", (w, 0.012, 0.16), (0, -0.31 + 0.006, 0.98), pal["backsplash"])
        elif kind == "dishwasher":
            p = L.b.piece(L.name, "dishwasher", x, y, yaw)
            fu.dishwasher(p, w, pal["steel"], pal["black"], top)
        else:
            p = L.b.piece(L.name, "stove", x, y, yaw)
            fu.stove(p, w, pal["steel"] if modern else pal["ceramic"], pal["black"], pal["metal_dark"], pal["glass"], pal["metal"])
            hood = L.b.piece(L.name, "range_hood", x, y, yaw)
            fu.range_hood(hood, w, pal["steel"], 1.65, L.H, d=0.5)
            L.wall_blocks[side].append((sc - w / 2, sc + w / 2, "hood"))
        if kind != "stove" and L.wall_interval_free(side, sc - w / 2, sc + w / 2, ("window", "hood", "door", "upper")):
            q = L.wall_point(side, sc, 0.175)
            up = L.b.piece(L.name, "cabinet", float(q[0]), float(q[1]), yaw)
            fu.upper_cabinet(up, w, body, front, handle, bottom_z=1.45, h=min(0.7, L.H - 1.55))
            L.wall_blocks[side].append((sc - w / 2, sc + w / 2, "upper"))
    # Things on the worktop.
    for i, (x, y, yaw, sc, w) in enumerate(tops):
        if i < 3:
            # Keep a window from coming down behind what stands on the worktop.
            L.wall_blocks[side].append((sc - w / 2, sc + w / 2, "appliance"))
        if i == 0 and w >= 0.55:
            p = L.b.piece(L.name, "microwave", x, y, yaw, z=0.9)
            fu.microwave(p, pal["steel"] if modern else pal["ceramic"], pal["black"])
        elif i == 1:
            p = L.b.piece(L.name, "kettle", x - 0.1 * math.cos(yaw), y - 0.1 * math.sin(yaw), yaw, z=0.9)
            fu.kettle(p, pal["steel"], pal["black"])
        elif i == 2:
            p = L.b.piece(L.name, "fruit_bowl", x, y, yaw, z=0.9)
            fu.bowl(p, pal["ceramic"], pal["fruit"])
    # Tall units where there is wall left, off the windows.
    fridge_mat = pal["steel"] if modern or rng.random() < 0.5 else pal["ceramic"]
    _wall_piece(L, "fridge", 0.75, 0.7, 1.85, lambda p: fu.fridge(p, 0.75, 1.85, fridge_mat, pal["metal"], gap_mat=pal["black"]), required=True, margin=0.05)
    if extra_tall:
        _wall_piece(L, "oven", 0.62, 0.62, 2.1, lambda p: (fu.cabinet(p, 0.62, 0.62, 2.1, body, front, handle, doors=1), p.box("oven_window", (0.5, 0.02, 0.35), (0, 0.33, 1.1), pal["glass"])))
    return side


def furnish_kitchen(L: RoomLayout, lights, look, modern=False, island=False):
    pal, rng = L.pal, L.rng
    side = _kitchen_run(L, lights, modern=modern, extra_tall=modern)
    add_windows(L, 1, width=(0.8, 1.2), sill=1.22)
    if island:
        w_room, d_room = L.size
        along_x = w_room >= d_room
        iw = float(np.clip(max(w_room, d_room) - 3.2, 1.6, 2.6))
        idd = 1.0
        cx, cy = (L.x0 + L.x1) / 2, (L.y0 + L.y1) / 2
        yaw = 0.0 if along_x else math.pi / 2
        # Island front (cabinet doors) faces the counter run.
        if side in ("S", "W"):
            yaw += math.pi
        fw, fd = (iw + 0.2, idd + 1.2) if along_x else (idd + 1.2, iw + 0.2)
        cx, cy = _need(_free_spot(L, cx, cy, fw, fd, 0.95, tries=20), "kitchen island", L)
        p = L.b.piece(L.name, "kitchen_island", cx, cy, yaw)
        fu.kitchen_island(p, iw, idd, pal["cabinet"], pal["cabinet_front"], pal["counter_top"], pal["metal"])
        R = fu.rot_z(yaw)
        n = max(2, int(iw / 0.6))
        for i in range(n):
            lx = -iw / 2 + iw * (i + 0.5) / n
            q = np.array([cx, cy, 0]) + R @ np.array([lx, -idd / 2 - 0.12, 0])
            sp = L.b.piece(L.name, "stool", float(q[0]), float(q[1]), yaw)
            fu.stool(sp, pal["fabric_accent"], pal["metal_dark"], h=0.68, r=0.18)
        bp = L.b.piece(L.name, "fruit_bowl", cx, cy, yaw, z=0.92)
        fu.bowl(bp, pal["ceramic"], pal["fruit"])
        spots = [tuple((np.array([cx, cy, 0]) + R @ np.array([dx, 0, 0]))[:2]) for dx in (-iw / 3, 0.0, iw / 3)]
        _lights(L, lights, look, style="pendant", spots=spots, drop=min(0.6, L.H - 2.2))
    else:
        _lights(L, lights, look, style="flush")
    if rng.random() < 0.7:
        _plant(L, height=float(rng.uniform(0.6, 1.0)))
    if rng.random() < 0.6:
        _on_some_wall(L, "clock", 0.4, 1.9, lambda p: fu.wall_clock(p, pal["ceramic"], pal["black"]))
    _paintings(L, 1)


def furnish_breakfast_nook(L: RoomLayout, lights, look):
    pal, rng = L.pal, L.rng
    add_windows(L, 2, width=(0.8, 1.3), curtains=pal["curtain"] if look["curtains"] else None)
    # A round table for three, else a small square one.
    options = [("round", 0.9, 0.9, 3), ("rect", 1.1, 0.75, 2), ("rect", 0.8, 0.75, 1)]
    if rng.random() < 0.4:
        options = options[1:] + options[:1]
    placed = None
    for kind, tw, td, n in options:
        fw, fd = _table_group_footprint(tw, td, 0.0, kind == "round")
        cx, cy = (L.x0 + L.x1) / 2 + float(rng.uniform(-0.3, 0.3)), (L.y0 + L.y1) / 2
        spot = _free_spot(L, cx, cy, fw, fd, 1.0, tries=30)
        if spot:
            (cx, cy), placed = spot, (kind, tw, td, n)
            break
    kind, tw, td, n = _need(placed, "breakfast table", L)
    if kind == "round":
        _dining_group(L, cx, cy, tw, tw, n, False, 0.0, table_style="pedestal", round_top=True)
    else:
        _dining_group(L, cx, cy, tw, td, n, False, 0.0)
    p = L.b.piece(L.name, "fruit_bowl", cx, cy, 0.0, z=0.76)
    fu.bowl(p, pal["ceramic"], pal["fruit"])
    if rng.random() < 0.6:
        _wall_piece(L, "bench", 1.0, 0.4, 0.5, lambda p: fu.bench(p, 1.0, pal["wood"], pal["wood_dark"], cushion=pal["cushion"]))
    _plant(L, height=float(rng.uniform(0.7, 1.2)))
    if rng.random() < 0.5:
        _on_some_wall(L, "clock", 0.4, 1.9, lambda p: fu.wall_clock(p, pal["ceramic"], pal["black"]))
    _paintings(L, 1)
    _lights(L, lights, look, style="pendant", spots=[(cx, cy)], drop=min(0.55, L.H - 2.2))


def furnish_bedroom(L: RoomLayout, lights, look, master=False):
    pal, rng = L.pal, L.rng
    bw = 1.8 if master else float(rng.choice([1.4, 1.6]))
    bl = 2.05
    bed = None
    order = [SIDES[i] for i in rng.permutation(4)]
    for side in order:
        # The bed and its two nightstands as one wall stretch.
        bed = L.on_wall(side, bw + 0.14 + 2 * 0.55, bl + 0.1, 1.05, margin=0.1)
        if bed:
            bed = bed + (side,)
            break
    if bed is None:
        for side in order:
            bed = L.on_wall(side, bw + 0.14, bl + 0.1, 1.05, margin=0.1)
            if bed:
                bed = bed + (side,)
                break
    x, y, yaw, s, side = _need(bed, "bed", L)
    # Re-centre the bed itself at the wall (its footprint starts at the wall).
    q = L.wall_point(side, s, 0.07 + bl / 2 + 0.01)
    p = L.b.piece(L.name, "bed", float(q[0]), float(q[1]), yaw)
    fu.bed(p, bw, bl, pal["wood_dark"] if rng.random() < 0.5 else pal["wood"], pal["bedding"], pal["blanket"], pal["pillow"],
           head_h=1.05 if not master else 1.2 if L.H > 2.7 else 1.05, foot=rng.random() < 0.3, throw=pal["fabric_accent"] if rng.random() < 0.5 else None)
    for sx in (-1, 1):
        ns_s = s + sx * (bw / 2 + 0.07 + 0.3)
        q = L.wall_point(side, ns_s, 0.01 + 0.2)
        # The nightstands lie inside the bed's reserved stretch.
        if abs(ns_s - s) + 0.25 <= (bw + 0.14 + 2 * 0.55) / 2 + 1e-6 and L.along(side)[0] < ns_s - 0.25 and ns_s + 0.25 < L.along(side)[1]:
            if not L.wall_interval_free(side, ns_s - 0.25, ns_s + 0.25, ("door",)):
                continue
            np_ = L.b.piece(L.name, "nightstand", float(q[0]), float(q[1]), yaw)
            fu.cabinet(np_, 0.48, 0.4, 0.55, pal["wood"], pal["wood"], pal["metal"], drawers=2)
            lp = L.b.piece(L.name, "lamp", float(q[0]), float(q[1]), yaw, z=0.55)
            fu.table_lamp(lp, pal["ceramic"], pal["lamp_shade"])
    add_windows(L, look["windows"], curtains=pal["curtain"] if look["curtains"] else None)
    # Painting above the headboard.
    if L.wall_interval_free(side, s - 0.5, s + 0.5, ("window",)):
        art = pal["art"][int(rng.integers(0, len(pal["art"])))]
        tile = L.b.materials[art].texture_scale_m
        z = math.ceil(1.4 / tile) * tile
        if z + tile < L.H - 0.15:
            qq = L.wall_point(side, s, 0.0)
            pp = L.b.piece(L.name, "painting", float(qq[0]), float(qq[1]), yaw, z=z)
            fu.painting(pp, min(1.1, bw * 0.6), tile, pal["frame"], art)
    # Rug across the foot half of the bed.
    rq = L.wall_point(side, s, 0.07 + bl * 0.7)
    rw, rd = (bw + 1.0, 1.6) if side in "SN" else (1.6, bw + 1.0)
    _rug(L, rq[0], rq[1], rw, rd, pal["rug_a"])
    wr = None
    for ww in ((1.4, 1.0, 0.8) if master else (1.0, 0.8)):
        wr = _wall_piece(L, "wardrobe", ww, 0.6, 2.0, lambda p: fu.wardrobe(p, ww, 0.6, 2.0, pal["wood"], pal["cabinet_front"], pal["metal"]))
        if wr:
            break
    _need(wr, "wardrobe", L)
    dr = _wall_piece(L, "dresser", 1.1, 0.48, 0.8, lambda p: fu.cabinet(p, 1.1, 0.48, 0.8, pal["wood"], pal["wood"], pal["metal"], drawers=3, legs=pal["wood_dark"]))
    if dr and L.wall_mount(dr[4], 0.7, s=dr[3]) is not None:
        qq = L.wall_point(dr[4], dr[3], 0.0)
        mp = L.b.piece(L.name, "mirror", float(qq[0]), float(qq[1]), dr[2], z=1.2)
        fu.mirror(mp, 0.6, 0.75, pal["frame"], pal["mirror"])
    if master:
        fb = L.wall_point(side, s, 0.07 + bl + 0.08 + 0.22)
        if L.free_rect(fb[0], fb[1], 1.3 if side in "SN" else 0.44, 0.44 if side in "SN" else 1.3, 0.5):
            bp = L.b.piece(L.name, "bench", float(fb[0]), float(fb[1]), yaw)
            fu.bench(bp, 1.3, pal["wood_dark"], pal["wood_dark"], cushion=pal["fabric_accent"])
        _wall_piece(L, "armchair", 0.85, 0.85, 0.86, lambda p: fu.sofa(p, 0.85, pal["fabric_accent"], pal["cushion"], pal["wood_dark"], d=0.85, n_seats=1))
        # A TV facing the bed on the opposite wall.
        opp = OPPOSITE[side]
        for s_tv in (s, None):
            s_tv = L.wall_mount(opp, 1.2, s=s_tv, depth=0.08, z0=1.05)
            if s_tv is not None:
                q = L.wall_point(opp, s_tv, 0.0)
                tvp = L.b.piece(L.name, "tv", float(q[0]), float(q[1]), SIDE_YAW[opp])
                fu.tv(tvp, 1.1, pal["screen"], pal["black"], stand=False, z=1.1)
                break
    if rng.random() < 0.7:
        _plant(L)
    if rng.random() < 0.4 or master:
        _paintings(L, 1)
    _lights(L, lights, look, style="flush")


def furnish_washroom(L: RoomLayout, lights, look, tub=False, shower=True, luxury=False, pedestal=False):
    pal, rng = L.pal, L.rng
    if shower:
        size = 0.9
        spot = L.corner_spot(size, size, 2.1)
        if spot is not None:
            # Turn the shower so that its riser (-y) and closed side (-x)
            # face the two walls of its corner.
            sx = 1 if (L.x0 + L.x1) / 2 > spot[0] else -1
            sy = 1 if (L.y0 + L.y1) / 2 > spot[1] else -1
            yaw_s = {(1, 1): 0.0, (-1, 1): math.pi / 2, (-1, -1): math.pi, (1, -1): -math.pi / 2}[(sx, sy)]
            p = L.b.piece(L.name, "shower", spot[0], spot[1], yaw_s)
            fu.shower(p, size, pal["ceramic"], pal["metal"], pal["curtain"], L.H)
        elif not tub:
            _need(None, "shower", L)
    if tub:
        tl = 1.7
        spot = L.on_any_wall(tl, 0.78, 0.6, margin=0.0)
        spot = _need(spot, "bathtub", L)
        tx, ty, tyaw, ts, tside = spot
        p = L.b.piece(L.name, "bathtub", tx, ty, tyaw)
        fu.bathtub(p, tl, 0.76, pal["ceramic"], pal["water"], pal["metal"], feet=luxury and rng.random() < 0.6)
    # Toilet: tank against a wall.
    _wall_piece(L, "toilet", 0.5, 0.72, 0.82, lambda p: fu.toilet(p, pal["ceramic"], pal["ceramic"]), required=True, margin=0.15)
    vw = 1.4 if luxury else float(rng.choice([0.6, 0.8]))
    if pedestal:
        sk = _wall_piece(L, "sink", 0.6, 0.5, 0.9, lambda p: fu.pedestal_sink(p, pal["ceramic"], pal["metal"]), required=True)
    else:
        sk = None
        for vw in (vw, 1.0, 0.6):
            sk = _wall_piece(L, "sink", vw, 0.5, 0.9, lambda p: fu.vanity(p, vw, pal["cabinet"], pal["cabinet_front"], pal["counter_top"], pal["ceramic"], pal["metal"], pal["metal"], basins=2 if vw > 1.1 else 1))
            if sk:
                break
        _need(sk, "sink", L)
    x, y, yaw, s, side = sk
    mw = min(vw, 1.2) if not pedestal else 0.5
    if L.wall_mount(side, mw, s=s, avoid=("door", "window", "tall")) is not None:
        q = L.wall_point(side, s, 0.0)
        mp = L.b.piece(L.name, "mirror", float(q[0]), float(q[1]), yaw, z=1.15)
        fu.mirror(mp, mw, 0.75, pal["frame"], pal["mirror"])
    add_windows(L, 1, width=(0.5, 0.8), sill=1.2)
    _on_some_wall(L, "towel", 0.65, 0.0, lambda p: fu.towel_rail(p, pal["metal"], pal["towel"]), depth=0.1, z0=0.55)
    # Bath mat in the free middle of the room.
    cx, cy = (L.x0 + L.x1) / 2, (L.y0 + L.y1) / 2
    _rug(L, cx, cy, 0.8, 0.5, pal["towel"], cls="bath_mat")
    if luxury:
        _plant(L, height=0.9)
    tb = L.corner_spot(0.3, 0.3, 0.45)
    if tb:
        p = L.b.piece(L.name, "trash_bin", tb[0], tb[1])
        fu.trash_bin(p, pal["steel"], pal["metal_dark"], r=0.12, h=0.35)
    _lights(L, lights, look, style="flush")


def furnish_hallway(L: RoomLayout, lights, look, stairs=False):
    pal, rng = L.pal, L.rng
    w_room, d_room = L.size
    along_x = w_room >= d_room
    if stairs:
        # A straight stair along a long wall, climbing to the upper floor.
        width = 1.0
        spot = None
        for run in (3.3, 2.9, 2.5):
            for side in (("N", "S") if along_x else ("E", "W")):
                spot = L.on_wall(side, run, width, L.H, margin=0.0, avoid=("door",))
                if spot:
                    break
            if spot:
                break
        x, y, yaw, s = _need(spot, "stairs", L)
        # Stair frame: +x climbs along the wall, +y (the rail side) faces the room.
        foot = np.array([x, y, 0.0]) - fu.rot_z(yaw) @ np.array([run / 2, 0.0, 0.0])
        p = L.b.piece(L.name, "stairs", float(foot[0]), float(foot[1]), yaw)
        fu.stairs(p, width, run, L.H - 0.05, int(round(run / 0.24)), pal["wood"], pal["wood_dark"], pal["wood_dark"], pal["metal_dark"])
        stair_span = (s - run / 2 - 0.4, s + run / 2 + 0.4)
        # Across the hallway, the middle of the strip the stair leaves free.
        depth = (L.y1 - L.y0) if along_x else (L.x1 - L.x0)
        free_mid = L.wall_point(side, s, width + (depth - width) / 2)
        stair_lateral = float(free_mid[1] if along_x else free_mid[0])
    cx, cy = (L.x0 + L.x1) / 2, (L.y0 + L.y1) / 2
    rl = (max(w_room, d_room) - 1.4) * 0.6
    _rug(L, cx, cy, rl if along_x else 0.8, 0.8 if along_x else rl, pal["rug_b"], cls="rug")
    if min(w_room, d_room) >= 1.9:
        ct = _wall_piece(L, "console_table", 1.0, 0.35, 0.8, lambda p: fu.table(p, 1.0, 0.35, 0.8, pal["wood"], pal["wood_dark"]))
        if ct:
            vp = L.b.piece(L.name, "vase", ct[0], ct[1], ct[2], z=0.8)
            fu.vase_with_flowers(vp, pal["ceramic"], pal["foliage"], pal["flowers"])
        _plant(L)
    _paintings(L, 3)
    # Lights along the hallway; over the stair they move to its free side
    # (the stair's rail climbs to the ceiling).
    a, c = (L.x0, L.x1) if along_x else (L.y0, L.y1)
    # Down to both ends: a long hall otherwise has dark ends.
    n = max(1, int(round((c - a) / 2.5)) + 1)
    ts = np.linspace(a + 0.9, c - 0.9, n) if n > 1 else [(a + c) / 2]
    mid = (L.y0 + L.y1) / 2 if along_x else (L.x0 + L.x1) / 2
    spots = []
    for t in ts:
        lateral = stair_lateral if stairs and stair_span[0] < t < stair_span[1] else mid
        spots.append((float(t), lateral) if along_x else (lateral, float(t)))
    _lights(L, lights, look, style="flush", spots=spots)


def furnish_study(L: RoomLayout, lights, look):
    pal, rng = L.pal, L.rng
    add_windows(L, 1, curtains=pal["curtain"] if look["curtains"] else None)
    d = _wall_piece(L, "desk", 1.4, 0.7, 0.76, lambda p: fu.table(p, 1.4, 0.7, 0.76, pal["wood_dark"], pal["wood_dark"]), required=True)
    x, y, yaw, s, side = d
    q = L.wall_point(side, s, 0.01 + 0.7 + 0.1)
    L.occupy(q - 0.32, q + 0.32, 1.1)
    cp = L.b.piece(L.name, "office_chair", float(q[0]), float(q[1]), yaw + math.pi)
    fu.office_chair(cp, pal["black"], pal["metal_dark"])
    lp = L.b.piece(L.name, "lamp", x + 0.45 * math.cos(yaw), y + 0.45 * math.sin(yaw), yaw, z=0.76)
    fu.table_lamp(lp, pal["metal_dark"], pal["lamp_shade"], h=0.4)
    for _ in range(2):
        _wall_piece(L, "bookshelf", 0.9, 0.34, 2.0, lambda p: fu.bookshelf(p, rng, 0.9, 0.34, 2.0, pal["wood_dark"], pal["books"], shelves=5))
    _wall_piece(L, "armchair", 0.85, 0.85, 0.86, lambda p: fu.sofa(p, 0.85, pal["fabric_sofa"], pal["cushion"], pal["wood_dark"], d=0.85, n_seats=1))
    _corner_piece(L, "floor_lamp", 0.32, 0.32, 1.65, lambda p: fu.floor_lamp(p, pal["metal_dark"], pal["lamp_shade"]))
    cx, cy = (L.x0 + L.x1) / 2, (L.y0 + L.y1) / 2
    _rug(L, cx, cy, 1.8, 1.3, pal["rug_a"])
    _plant(L)
    _paintings(L, 1)
    _lights(L, lights, look, style="flush")


# ========================================================== restaurant ==
def furnish_entrance_restaurant(L: RoomLayout, lights, look):
    pal, rng = L.pal, L.rng
    add_windows(L, 1, width=(0.8, 1.2))
    _doormat(L, 1.2, 0.7)
    placed = False
    for side in [SIDES[i] for i in rng.permutation(4)]:
        spot = L.on_wall(side, 0.65, 0.5, 1.15, margin=0.3)
        if spot:
            x, y, yaw, s = spot
            p = L.b.piece(L.name, "host_stand", x, y, yaw)
            fu.host_stand(p, pal["wood_dark"], pal["counter_top"])
            placed = True
            break
    _need(placed or None, "host stand", L)
    _corner_piece(L, "coat_rack", 0.44, 0.44, 1.75, lambda p: fu.coat_rack(p, pal["wood_dark"], pal["metal"]))
    _wall_piece(L, "bench", 1.2, 0.42, 0.5, lambda p: fu.bench(p, 1.2, pal["wood_dark"], pal["wood_dark"], cushion=pal["fabric_accent"]))
    _plant(L, height=1.3)
    _plant(L, height=1.1)
    _on_some_wall(L, "menu_board", 0.7, 1.2, lambda p: (p.box("board", (0.6, 0.03, 0.8), (0, 0.015, 0.4), pal["black"]), p.box("frame", (0.66, 0.02, 0.86), (0, 0.005, 0.4), pal["wood_dark"])))
    _paintings(L, 1)
    _lights(L, lights, look, style="pendant", n=1, drop=min(0.5, L.H - 2.3))


def furnish_dining_hall(L: RoomLayout, lights, look):
    """A grid of tables with chairs, pendants over them, plants, pictures."""
    pal, rng = L.pal, L.rng
    add_windows(L, look["windows"] + 1, width=(1.2, 1.8), curtains=pal["curtain"] if look["curtains"] else None)
    # Service station and plants along the walls first, tables in the middle.
    _wall_piece(L, "sideboard", 1.4, 0.5, 0.9, lambda p: fu.cabinet(p, 1.4, 0.5, 0.9, pal["wood_dark"], pal["wood"], pal["metal"], doors=3))
    for _ in range(2):
        _plant(L, height=float(rng.uniform(1.0, 1.5)))
    booth_spots = []
    for _ in range(int(rng.integers(0, 3))):
        spot = _booth(L)
        if spot:
            booth_spots.append(spot)
    w_room, d_room = L.size
    pitch_x, pitch_y = float(rng.uniform(2.0, 2.3)), float(rng.uniform(2.0, 2.3))
    nx, ny = int((w_room - 0.6) // pitch_x), int((d_room - 0.6) // pitch_y)
    x_start = L.x0 + (w_room - (nx - 1) * pitch_x) / 2
    y_start = L.y0 + (d_room - (ny - 1) * pitch_y) / 2
    spots = []
    tables = 0
    for i in range(nx):
        for j in range(ny):
            cx = x_start + i * pitch_x + float(rng.uniform(-0.1, 0.1))
            cy = y_start + j * pitch_y + float(rng.uniform(-0.1, 0.1))
            kind = int(rng.integers(0, 3))
            if kind == 0:  # square four-top
                fw, fd = _table_group_footprint(0.8, 0.8, 0.0)
                if L.free_rect(cx, cy, fw, fd, 1.0, gap=0.0):
                    _dining_group(L, cx, cy, 0.8, 0.8, 1, True, 0.0, table_style="four", top=pal["wood"], chair_seat=pal["fabric_accent"])
                    tables += 1
                    spots.append((cx, cy))
            elif kind == 1:  # round
                fw, fd = _table_group_footprint(0.95, 0.95, 0.0, True)
                if L.free_rect(cx, cy, fw, fd, 1.0, gap=0.0):
                    _dining_group(L, cx, cy, 0.95, 0.95, 4, False, 0.0, table_style="pedestal", round_top=True, top=pal["wood"], chair_seat=pal["fabric_accent"])
                    tables += 1
                    spots.append((cx, cy))
            else:  # rectangular, long axis random
                yaw = 0.0 if rng.random() < 0.5 else math.pi / 2
                fw, fd = _table_group_footprint(1.2, 0.8, yaw)
                if L.free_rect(cx, cy, fw, fd, 1.0, gap=0.0):
                    _dining_group(L, cx, cy, 1.2, 0.8, 2, False, yaw, table_style="four", top=pal["wood"], chair_seat=pal["fabric_accent"])
                    tables += 1
                    spots.append((cx, cy))
    if tables < 4:
        raise PlacementError(f"only {tables} tables fit in {L.name}")
    spots += booth_spots
    for cx, cy in spots:
        p = L.b.piece(L.name, "vase", cx, cy, 0.0, z=0.76)
        fu.vase_with_flowers(p, pal["ceramic"], pal["foliage"], pal["flowers"], h=0.25)
    _paintings(L, 3)
    _lights(L, lights, look, style="pendant", spots=spots, drop=min(0.55, L.H - 2.2))


def _booth(L: RoomLayout):
    """Banquette against a wall (upholstered bench with a high back), a
    table in front of it and two chairs across.  Returns the table centre."""
    pal = L.pal
    w, depth = 1.5, 0.55 + 0.75 + 0.62
    spot = L.on_any_wall(w, depth, 1.1, avoid=("door", "window", "tall"))
    if spot is None:
        return None
    _, _, yaw, s, side = spot
    q = L.wall_point(side, s, 0.01 + 0.275)
    p = L.b.piece(L.name, "booth", float(q[0]), float(q[1]), yaw)
    p.box("base", (w, 0.55, 0.4), (0, 0, 0.2), pal["wood_dark"])
    p.box("seat", (w - 0.04, 0.5, 0.08), (0, 0.02, 0.44), pal["fabric_sofa"])
    p.box("back", (w, 0.14, 0.7), (0, -0.205, 0.4 + 0.35), pal["fabric_sofa"])
    p.box("back_cap", (w, 0.16, 0.04), (0, -0.205, 1.12), pal["wood_dark"])
    t = L.wall_point(side, s, 0.01 + 0.55 + 0.05 + 0.35)
    tp = L.b.piece(L.name, "dining_table", float(t[0]), float(t[1]), yaw)
    fu.table(tp, 1.2, 0.7, 0.76, pal["wood"], pal["wood_dark"], style="pedestal")
    for dx in (-0.3, 0.3):
        c = L.wall_point(side, s + dx, 0.01 + 0.55 + 0.05 + 0.7 + 0.2)
        cp = L.b.piece(L.name, "chair", float(c[0]), float(c[1]), yaw + math.pi)
        fu.chair(cp, pal["wood_dark"], pal["fabric_accent"])
    return float(t[0]), float(t[1])


def furnish_bar(L: RoomLayout, lights, look):
    pal, rng = L.pal, L.rng
    # Back bar on one wall; the counter parallel to it, stools in front.
    w_room, d_room = L.size
    sides = ["E", "W"] if d_room >= w_room else ["N", "S"]
    bb, blen = _wall_spot(sides, (min(max(w_room, d_room) - 1.6, 4.5), 3.5, 2.6),
                          lambda side, size: L.on_wall(side, size, 0.45, 2.0, margin=0.3, avoid=("door", "window")))
    x, y, yaw, s, side = _need(bb, "back bar", L)
    p = L.b.piece(L.name, "shelf", x, y, yaw)
    fu.back_bar(p, rng, blen, pal["wood_dark"], pal["counter_top"], pal["wood_dark"], pal["bottles"], pal["mirror"])
    q = L.wall_point(side, s, 0.45 + 0.9 + 0.65 / 2)
    cw, cd = (blen, 0.75) if side in "SN" else (0.75, blen)
    _need(L.free_rect(q[0], q[1], cw, cd, 1.1, gap=0.0) or None, "bar counter", L)
    p = L.b.piece(L.name, "bar_counter", float(q[0]), float(q[1]), yaw)
    fu.bar_counter(p, blen, pal["wood"], pal["counter_top"], pal["metal"])
    tq = L.wall_point(side, s - blen / 4, 0.45 + 0.9 + 0.65 / 2 + 0.05)
    tp = L.b.piece(L.name, "beer_taps", float(tq[0]), float(tq[1]), yaw, z=1.08)
    fu.beer_taps(tp, pal["metal"], [pal["wood_dark"], pal["black"], pal["fabric_accent"]])
    n = int(blen / 0.6)
    for i in range(n):
        ss = s - blen / 2 + blen * (i + 0.5) / n
        sq = L.wall_point(side, ss, 0.45 + 0.9 + 0.65 + 0.35)
        if L.free_rect(sq[0], sq[1], 0.4, 0.4, 0.75, gap=0.0):
            sp = L.b.piece(L.name, "bar_stool", float(sq[0]), float(sq[1]), yaw)
            fu.stool(sp, pal["black"], pal["metal"], h=0.76, r=0.18)
    # High tables with stools in the rest of the room.
    for _ in range(6):
        cx = float(rng.uniform(L.x0 + 0.8, L.x1 - 0.8))
        cy = float(rng.uniform(L.y0 + 0.8, L.y1 - 0.8))
        if L.free_rect(cx, cy, 1.4, 1.4, 1.05, gap=0.1):
            tp = L.b.piece(L.name, "high_table", cx, cy)
            fu.table(tp, 0.65, 0.65, 1.05, pal["counter_top"], pal["metal_dark"], style="pedestal", round_top=True)
            for k in range(2):
                a = k * math.pi + float(rng.uniform(-0.3, 0.3))
                sp = L.b.piece(L.name, "bar_stool", cx + 0.5 * math.cos(a), cy + 0.5 * math.sin(a), a)
                fu.stool(sp, pal["black"], pal["metal"], h=0.76, r=0.17)
    add_windows(L, 1, width=(1.0, 1.5))
    # A TV on a free wall, high enough to watch over the guests.
    tv_z = 1.75 if L.H > 2.8 else 1.6
    _on_some_wall(L, "tv", 1.3, 0.0, lambda p: fu.tv(p, 1.2, pal["screen"], pal["black"], stand=False, z=tv_z), z0=tv_z)
    _plant(L)
    _paintings(L, 1)
    spots = [tuple(L.wall_point(side, s + dx, 0.45 + 0.9 + 0.3)) for dx in (-blen / 3, 0.0, blen / 3)]
    _lights(L, lights, look, style="pendant", spots=spots, drop=min(0.5, L.H - 2.25))
    _lights(L, lights, look, style="flush", n=1)


def furnish_commercial_kitchen(L: RoomLayout, lights, look):
    pal, rng = L.pal, L.rng
    steel = pal["steel"]
    # Walk-in style double fridge and tall wire shelves first.
    _wall_piece(L, "fridge", 1.3, 0.8, 2.0, lambda p: fu.fridge(p, 1.3, 2.0, steel, pal["metal_dark"], d=0.8, double_door=True, gap_mat=pal["black"]), required=True)
    for _ in range(2):
        _wall_piece(L, "shelf", 1.2, 0.5, 1.8, lambda p: fu.shelf_rack(p, rng, 1.2, 0.5, 1.8, steel, steel, [pal["steel"], pal["ceramic"], pal["cardboard"], pal["black"]], levels=4, item_kind="mixed"))
    # The longest free wall: sinks, stoves, counters.
    side, a, c = _need(_longest_free_span(L, 0.75), "line wall", L)
    mods = [("steel_counter", 1.0), ("stove", 0.9), ("stove", 0.9), ("steel_counter", 0.8), ("sink", 1.2), ("steel_counter", 1.0)]
    while sum(w for _, w in mods) > c - a - 0.1 and len(mods) > 3:
        mods.pop(next(i for i in range(len(mods) - 1, -1, -1) if mods[i][0] == "steel_counter"))
    if rng.random() < 0.5:
        mods = mods[::-1]
    s = a + 0.05
    for kind, w in mods:
        spot = L.on_wall(side, w, 0.72, 0.9, s=s + w / 2, gap=-0.002, avoid=("door", "tall"), margin=0.0)
        s += w
        if spot is None:
            if kind != "steel_counter":
                _need(None, kind, L)
            continue
        x, y, yaw, sc = spot
        p = L.b.piece(L.name, kind, x, y, yaw)
        if kind == "steel_counter":
            fu.steel_counter(p, w, steel, d=0.7)
        elif kind == "sink":
            fu.steel_sink(p, w, steel, pal["metal_dark"], d=0.7)
        else:
            fu.stove(p, w, steel, pal["black"], pal["metal_dark"], pal["glass"], pal["black"], d=0.7, burners=6)
            for k in range(2):
                pot = L.b.piece(L.name, "pot", x + (k - 0.5) * 0.3 * math.cos(yaw), y + (k - 0.5) * 0.3 * math.sin(yaw), yaw, z=0.92)
                pot.cyl("body", 0.12, 0.18, (0, 0, 0.09), steel)
                pot.cyl("lid", 0.125, 0.015, (0, 0, 0.19), pal["metal_dark"])
    # One long hood over the stoves.
    stove_objs = [o for o in L.b.objects if o.room == L.name and o.object_class == "stove" and o.name.endswith("/body")]
    if stove_objs:
        ps = np.array([o.p_WO for o in stove_objs])
        hood_c = ps.mean(axis=0)
        yaw = SIDE_YAW[side]
        hp = L.b.piece(L.name, "range_hood", float(hood_c[0]), float(hood_c[1]), yaw)
        fu.range_hood(hp, 0.9 * len(stove_objs) + 0.2, steel, 1.75, L.H, d=0.6)
    # Prep island in the middle.
    w_room, d_room = L.size
    cx, cy = (L.x0 + L.x1) / 2, (L.y0 + L.y1) / 2
    iw = float(np.clip(max(w_room, d_room) - 3.5, 1.5, 3.0))
    along_x = w_room >= d_room
    fw, fd = (iw, 0.8) if along_x else (0.8, iw)
    if L.free_rect(cx, cy, fw + 0.2, fd + 0.2, 0.95, gap=0.6):
        p = L.b.piece(L.name, "steel_counter", cx, cy, 0.0 if along_x else math.pi / 2)
        fu.steel_counter(p, iw, steel, d=0.8)
        for k in range(3):
            bp = L.b.piece(L.name, "container", cx + (k - 1) * 0.35 * (1 if along_x else 0), cy + (k - 1) * 0.35 * (0 if along_x else 1), 0.0, z=0.9)
            bp.box("box", (0.3, 0.22, 0.12), (0, 0, 0.06), pal["ceramic"] if k % 2 else steel)
    tb = L.corner_spot(0.4, 0.4, 0.6)
    if tb:
        p = L.b.piece(L.name, "trash_bin", tb[0], tb[1])
        fu.trash_bin(p, pal["black"], pal["black"], r=0.2, h=0.6)
    _lights(L, lights, look, style="flush", n=max(2, int(w_room * d_room / 8)))


def furnish_storage(L: RoomLayout, lights, look):
    pal, rng = L.pal, L.rng
    items = [pal["cardboard"], pal["cardboard_dark"], pal["ceramic"], pal["steel"]]
    placed = 0
    for _ in range(5):
        if _wall_piece(L, "shelf", 1.2, 0.5, 2.0, lambda p: fu.shelf_rack(p, rng, 1.2, 0.5, 2.0, pal["metal_dark"], pal["wood"], items, levels=5)):
            placed += 1
    _need(placed or None, "shelf", L)
    for _ in range(4):
        _wall_piece(L, "crate", 0.65, 0.55, 1.2, lambda p: fu.crates(p, rng, [pal["cardboard"], pal["cardboard_dark"], pal["wood"]]), avoid=("door",))
    for _ in range(2):
        _corner_piece(L, "barrel", 0.6, 0.6, 0.85, lambda p: fu.barrel(p, pal["wood_dark"], pal["metal_dark"]))
    for _ in range(2):
        _wall_piece(L, "sack", 0.55, 0.4, 0.5, lambda p: p.box("sack", (0.5, 0.35, 0.45), (0, 0, 0.225), pal["cardboard_dark"]), avoid=("door",))
    _lights(L, lights, look, style="flush")


def furnish_restroom(L: RoomLayout, lights, look, urinals=False):
    pal, rng = L.pal, L.rng
    add_windows(L, 1, width=(0.5, 0.8), sill=1.3)
    sk = None
    for vw in (1.2, 0.8, 0.6):
        sk = _wall_piece(L, "sink", vw, 0.5, 0.9, lambda p: fu.vanity(p, vw, pal["cabinet"], pal["cabinet_front"], pal["counter_top"], pal["ceramic"], pal["metal"], pal["metal"], basins=2 if vw > 1.1 else 1))
        if sk:
            break
    x, y, yaw, s, side = _need(sk, "sink", L)
    if L.wall_mount(side, vw - 0.1, s=s, avoid=("door", "window", "tall")) is not None:
        q = L.wall_point(side, s, 0.0)
        mp = L.b.piece(L.name, "mirror", float(q[0]), float(q[1]), yaw, z=1.15)
        fu.mirror(mp, vw - 0.1, 0.7, pal["metal"], pal["mirror"])
    _wall_piece(L, "toilet", 0.5, 0.72, 0.82, lambda p: fu.toilet(p, pal["ceramic"], pal["black"]), required=True, margin=0.15)
    if urinals:
        for _ in range(2):
            _on_some_wall(L, "urinal", 0.45, 0.0, lambda p: fu.urinal(p, pal["ceramic"], pal["metal"]), avoid=("door", "window", "tall", "art", "low"), depth=0.33, z0=0.5)
    else:
        _wall_piece(L, "toilet", 0.5, 0.72, 0.82, lambda p: fu.toilet(p, pal["ceramic"], pal["black"]), margin=0.15)
    _on_some_wall(L, "hand_dryer", 0.35, 0.0, lambda p: fu.hand_dryer(p, pal["ceramic"], pal["metal"], z=1.4), depth=0.22, z0=1.2)
    tb = L.corner_spot(0.3, 0.3, 0.45)
    if tb:
        p = L.b.piece(L.name, "trash_bin", tb[0], tb[1])
        fu.trash_bin(p, pal["steel"], pal["metal_dark"], r=0.13, h=0.45)
    _lights(L, lights, look, style="flush")


# ============================================================== luxury ==
def furnish_open_living_area(L: RoomLayout, lights, look):
    """Lounge around a fireplace (sofas, armchairs, coffee table, rug, TV
    above the mantel) and a dining zone."""
    pal, rng = L.pal, L.rng
    add_windows(L, look["windows"] + 1, width=(1.4, 2.0), sill=0.6, curtains=pal["curtain"] if look["curtains"] else None)
    w_room, d_room = L.size
    # Fireplace on the longest exterior-or-any wall segment free of doors.
    fw = 1.8

    def lounge_spot(sofa_w, margin):
        """A fireplace wall spot with room for the sofa facing it."""
        for side in [SIDES[i] for i in rng.permutation(4)]:
            for _ in range(15):
                fp = L.on_wall(side, fw + 0.3, 0.95, L.H, margin=margin, avoid=("door", "window"), tries=1, commit=False)
                if not fp:
                    continue
                dist = float(rng.uniform(2.6, 3.3))
                q = L.wall_point(side, fp[3], 0.5 + 0.45 + dist)
                sw, sd = (sofa_w, 0.95) if side in "SN" else (0.95, sofa_w)
                lo, hi = np.array([q[0] - sw / 2, q[1] - sd / 2]), np.array([q[0] + sw / 2, q[1] + sd / 2])
                if L.rect_free(lo, hi, gap=0.0, h=0.86):
                    return side, fp[3], dist, q, sw, sd, sofa_w, margin
        return None

    found = lounge_spot(float(rng.uniform(2.2, 2.6)), 0.8) or lounge_spot(2.0, 0.3)
    fside, fs, dist, q, sw, sd, sofa_w, margin = _need(found, "fireplace and sofa", L)
    fx, fy, fyaw, _ = L.on_wall(fside, fw + 0.3, 0.95, L.H, s=fs, margin=margin, avoid=("door", "window"))
    fq = L.wall_point(fside, fs, 0.01 + 0.25)
    p = L.b.piece(L.name, "fireplace", float(fq[0]), float(fq[1]), fyaw)
    fu.fireplace(p, fw, pal["stone"], pal["black"], pal["stone"], pal["wood_dark"], pal["fire"], pal["wood_dark"], L.H, h=1.2)
    L.wall_blocks[fside].append((fs - fw / 2 - 0.2, fs + fw / 2 + 0.2, "tall"))
    # TV on the chimney breast.
    tq = L.wall_point(fside, fs, 0.5 - 0.5 * 0.15 + 0.02)
    tp = L.b.piece(L.name, "tv", float(tq[0]), float(tq[1]), fyaw, z=0.0)
    fu.tv(tp, 1.2, pal["screen"], pal["black"], stand=False, z=1.55)
    # Seating: the sofa faces the fire, armchairs at the sides.
    L.occupy(np.array([q[0] - sw / 2, q[1] - sd / 2]), np.array([q[0] + sw / 2, q[1] + sd / 2]), 0.86)
    sp = L.b.piece(L.name, "sofa", float(q[0]), float(q[1]), fyaw + math.pi)
    fu.sofa(sp, sofa_w, pal["fabric_sofa"], pal["cushion"], pal["metal_dark"], d=0.95, pillows=pal["fabric_accent"])
    mid = L.wall_point(fside, fs, 0.5 + 0.45 + dist / 2 + 0.2)
    ctw, ctd = (1.3, 0.7) if fside in "SN" else (0.7, 1.3)
    if L.free_rect(mid[0], mid[1], ctw, ctd, 0.42):
        cp = L.b.piece(L.name, "coffee_table", float(mid[0]), float(mid[1]), fyaw)
        fu.table(cp, 1.3, 0.7, 0.42, pal["counter_top"], pal["metal_dark"])
        bp = L.b.piece(L.name, "vase", float(mid[0]), float(mid[1]), fyaw, z=0.42)
        fu.vase_with_flowers(bp, pal["ceramic"], pal["foliage"], pal["flowers"], h=0.3)
    rw, rd = (sofa_w + 1.4, dist + 0.2) if fside in "SN" else (dist + 0.2, sofa_w + 1.4)
    _rug(L, mid[0], mid[1], rw, rd, pal["rug_a"], border=pal["rug_b"])
    for sx in (-1, 1):
        a = L.wall_point(fside, fs + sx * (sofa_w / 2 + 0.75), 0.5 + 0.45 + dist / 2 + 0.2)
        aw = 0.85
        if L.free_rect(a[0], a[1], aw, aw, 0.86, gap=0.0):
            # Face the coffee table.
            yaw_a = fyaw + (math.pi / 2 if sx > 0 else -math.pi / 2)
            ap = L.b.piece(L.name, "armchair", float(a[0]), float(a[1]), yaw_a)
            fu.sofa(ap, aw, pal["fabric_accent"], pal["cushion"], pal["metal_dark"], d=aw, n_seats=1)
    # Dining zone: the half of the room away from the lounge.
    tw = 2.0
    for _ in range(30):
        cx = float(rng.uniform(L.x0 + 1.5, L.x1 - 1.5))
        cy = float(rng.uniform(L.y0 + 1.3, L.y1 - 1.3))
        yaw = 0.0 if w_room >= d_room else math.pi / 2
        gw, gd = _table_group_footprint(tw, 1.0, yaw)
        if L.free_rect(cx, cy, gw, gd, 1.0, gap=0.2):
            _dining_group(L, cx, cy, tw, 1.0, 3, False, yaw, table_style="four", top=pal["counter_top"], chair_seat=pal["fabric_sofa"])
            vp = L.b.piece(L.name, "vase", cx, cy, 0.0, z=0.76)
            fu.vase_with_flowers(vp, pal["ceramic"], pal["foliage"], pal["flowers"])
            Rt = fu.rot_z(yaw)
            for dx in (-0.5, 0.5):
                q = np.array([cx, cy, 0]) + Rt @ np.array([dx, 0, 0])
                lp = L.b.piece(L.name, "ceiling_light", float(q[0]), float(q[1]))
                fu.ceiling_light(lp, L.H, pal["lamp_shade"], pal["bulb"], style="pendant", drop=min(0.6, L.H - 2.2), cord=pal["metal_dark"])
            break
    _wall_piece(L, "sideboard", 1.8, 0.45, 0.8, lambda p: fu.cabinet(p, 1.8, 0.45, 0.8, pal["wood_dark"], pal["wood_dark"], pal["metal"], doors=4, legs=pal["metal_dark"]))
    _wall_piece(L, "bookshelf", 1.0, 0.36, 2.0, lambda p: fu.bookshelf(p, rng, 1.0, 0.36, 2.0, pal["wood_dark"], pal["books"], shelves=5, fill=0.6))
    _corner_piece(L, "floor_lamp", 0.32, 0.32, 1.7, lambda p: fu.floor_lamp(p, pal["metal"], pal["lamp_shade"], h=1.7))
    for _ in range(3):
        _plant(L, height=float(rng.uniform(1.1, 1.6)))
    _paintings(L, 3, max_w=1.4)
    _lights(L, lights, look, style=look["fixture"], n=max(2, int(w_room * d_room / 12)))
