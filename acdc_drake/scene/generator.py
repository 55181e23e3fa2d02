"""Procedural indoor scenes: a cottage, a restaurant, a luxury home.

`generate_scene(kind, seed)` is deterministic: one `numpy.random.default_rng`
seeded with `seed` drives every choice (room sizes, door positions,
furniture choice and placement, colours, textures, lights, style words), so
the same seed gives the same scene and the same `content_hash()`.

Each kind has a fixed programme of rooms (what the ACDC paper's HM3D scenes
contain) and a floor plan whose dimensions and openings vary with the seed;
`rooms.py` furnishes each room by its type, `building.py` builds the shell.
"""

from __future__ import annotations

import colorsys

import numpy as np

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.scene import rooms as R
from acdc_drake.scene.building import FloorPlan, LayoutError, RoomLayout, build_shell
from acdc_drake.scene.furniture import SceneBuilder
from acdc_drake.scene.kinds import DEFAULT_SEEDS
from acdc_drake.scene.model import Light, Room, SceneModel

KINDS = ("cottage", "restaurant", "luxury")


# -------------------------------------------------------------- palettes --
class Palette:
    """Role -> material name; a material is registered with the builder the
    first time a role is used, so a scene lists only what it shows.  A spec
    is (rgba, texture, tile size m), another role's name (an alias), or a
    list of specs (e.g. several picture canvases)."""

    def __init__(self, builder: SceneBuilder, specs: dict):
        self.b, self.specs = builder, specs

    def __getitem__(self, role: str):
        spec = self.specs[role]
        if isinstance(spec, str):
            return self[spec]
        if isinstance(spec, list):
            return [self[s] if isinstance(s, str) else self._register(f"{role}_{i}", s) for i, s in enumerate(spec)]
        return self._register(role, spec)

    def _register(self, name, spec):
        rgba, texture, scale = spec
        return self.b.material(name, rgba, texture, scale)


def _jitter(rng, rgb, amount=0.04):
    """Perturb a colour a little in HSV, so every seed has its own shades."""
    h, s, v = colorsys.rgb_to_hsv(*rgb)
    h = (h + rng.uniform(-amount, amount) * 0.5) % 1.0
    s = float(np.clip(s + rng.uniform(-amount, amount) * 2, 0, 1))
    v = float(np.clip(v + rng.uniform(-amount, amount) * 2, 0, 1))
    return tuple(round(c, 3) for c in colorsys.hsv_to_rgb(h, s, v)) + (1.0,)


def _pick(rng, options):
    return options[int(rng.integers(0, len(options)))]


WALL_PAINTS = {
    "cream": (0.95, 0.91, 0.80), "sage": (0.74, 0.80, 0.68), "terracotta": (0.86, 0.62, 0.50),
    "white": (0.96, 0.96, 0.94), "pale_blue": (0.75, 0.84, 0.90), "dusty_rose": (0.88, 0.74, 0.74),
    "warm_beige": (0.89, 0.82, 0.70), "light_grey": (0.84, 0.85, 0.85), "charcoal": (0.38, 0.39, 0.41),
    "mint": (0.77, 0.89, 0.82), "butter": (0.97, 0.92, 0.68), "navy": (0.27, 0.33, 0.47),
    "olive": (0.56, 0.58, 0.40), "taupe": (0.70, 0.64, 0.58), "greige": (0.80, 0.78, 0.73),
}
FABRICS = {
    "red": (0.65, 0.18, 0.15), "green": (0.30, 0.45, 0.30), "mustard": (0.82, 0.62, 0.20),
    "teal": (0.15, 0.45, 0.48), "beige": (0.80, 0.72, 0.60), "blue": (0.25, 0.35, 0.60),
    "grey": (0.55, 0.56, 0.58), "charcoal": (0.28, 0.29, 0.31), "cream": (0.92, 0.89, 0.80),
    "rust": (0.70, 0.35, 0.18), "plum": (0.45, 0.22, 0.38), "velvet_green": (0.12, 0.32, 0.22),
    "cognac": (0.55, 0.30, 0.15), "navy": (0.16, 0.20, 0.35),
}

# Per style: floor textures, wall paints, furniture woods, fabrics, trims.
STYLES = {
    "cottage": {
        "rustic": dict(floor="wood_planks_honey", wood="wood_grain_red", wood_dark="wood_grain_dark", walls=["cream", "sage", "terracotta", "warm_beige"], sofa=["red", "green", "rust"], accent=["mustard", "cream", "green"], kitchen_floor="tiles_terracotta", bath_floor="tiles_checker", bath_wall="tiles_white_subway", trim=(0.93, 0.90, 0.84), cabinet=(0.42, 0.52, 0.40), top="wood_grain_light", backsplash="tiles_green_subway"),
        "farmhouse": dict(floor="wood_planks_grey", wood="wood_grain_light", wood_dark="wood_grain_dark", walls=["white", "pale_blue", "cream", "light_grey"], sofa=["beige", "blue", "grey"], accent=["blue", "red", "cream"], kitchen_floor="tiles_checker", bath_floor="tiles_white", bath_wall="tiles_white_subway", trim=(0.97, 0.97, 0.96), cabinet=(0.93, 0.93, 0.90), top="wood_grain_light", backsplash="tiles_green_subway"),
        "cosy": dict(floor="wood_planks_walnut", wood="wood_grain_light", wood_dark="wood_grain_dark", walls=["warm_beige", "dusty_rose", "butter", "cream"], sofa=["mustard", "teal", "plum"], accent=["teal", "mustard", "rust"], kitchen_floor="tiles_terracotta", bath_floor="tiles_blue", bath_wall="tiles_white", trim=(0.95, 0.93, 0.88), cabinet=(0.80, 0.70, 0.55), top="marble"),
        "scandinavian": dict(floor="wood_planks_oak", wood="wood_grain_light", wood_dark="wood_grain_light", walls=["white", "light_grey", "mint", "greige"], sofa=["grey", "beige", "cream"], accent=["mustard", "teal", "grey"], kitchen_floor="tiles_grey", bath_floor="tiles_grey", bath_wall="tiles_white", trim=(0.98, 0.98, 0.98), cabinet=(0.96, 0.96, 0.95), top="wood_grain_light", backsplash="tiles_green_subway"),
    },
    "restaurant": {
        "bistro": dict(floor="wood_planks_honey", wood="wood_grain_red", wood_dark="wood_grain_dark", walls=["butter", "cream", "terracotta"], sofa=["red", "green"], accent=["red", "green"], kitchen_floor="tiles_quarry_red", bath_floor="tiles_checker", bath_wall="tiles_white_subway", trim=(0.30, 0.20, 0.14), cabinet=(0.35, 0.22, 0.15), top="marble"),
        "modern": dict(floor="tiles_grey", wood="wood_grain_light", wood_dark="wood_grain_dark", walls=["white", "charcoal", "light_grey"], sofa=["charcoal", "teal"], accent=["teal", "mustard", "grey"], kitchen_floor="tiles_grey", bath_floor="tiles_grey", bath_wall="tiles_white", trim=(0.2, 0.2, 0.21), cabinet=(0.25, 0.26, 0.28), top="marble_dark"),
        "rustic": dict(floor="wood_planks_walnut", wood="wood_grain_light", wood_dark="wood_grain_dark", walls=["cream", "olive", "warm_beige"], sofa=["cognac", "green"], accent=["rust", "cream", "green"], kitchen_floor="tiles_quarry_red", bath_floor="tiles_terracotta", bath_wall="tiles_green_subway", trim=(0.35, 0.24, 0.16), cabinet=(0.40, 0.28, 0.18), top="wood_grain_dark"),
        "industrial": dict(floor="stone", wood="wood_grain_dark", wood_dark="wood_grain_dark", walls=["light_grey", "charcoal", "taupe"], sofa=["cognac", "charcoal"], accent=["cognac", "grey"], kitchen_floor="tiles_grey", bath_floor="tiles_grey", bath_wall="tiles_white_subway", trim=(0.15, 0.15, 0.16), cabinet=(0.2, 0.2, 0.2), top="wood_grain_dark", brick_walls=True),
    },
    "luxury": {
        "modern": dict(floor="wood_planks_oak", wood="wood_grain_light", wood_dark="wood_grain_dark", walls=["white", "greige", "light_grey"], sofa=["grey", "cream", "charcoal"], accent=["teal", "mustard", "navy"], kitchen_floor="marble", bath_floor="marble", bath_wall="marble", trim=(0.97, 0.97, 0.97), cabinet=(0.95, 0.95, 0.94), top="marble"),
        "minimalist": dict(floor="tiles_white", wood="wood_grain_light", wood_dark="wood_grain_light", walls=["white", "white", "light_grey"], sofa=["cream", "beige"], accent=["grey", "charcoal"], kitchen_floor="tiles_white", bath_floor="tiles_grey", bath_wall="tiles_white", trim=(0.98, 0.98, 0.98), cabinet=(0.98, 0.98, 0.98), top="marble"),
        "classic": dict(floor="wood_planks_walnut", wood="wood_grain_red", wood_dark="wood_grain_dark", walls=["cream", "navy", "warm_beige", "sage"], sofa=["velvet_green", "navy", "cognac"], accent=["mustard", "plum", "cream"], kitchen_floor="tiles_checker", bath_floor="marble", bath_wall="marble", trim=(0.96, 0.95, 0.92), cabinet=(0.20, 0.27, 0.36), top="marble"),
        "contemporary": dict(floor="wood_planks_grey", wood="wood_grain_dark", wood_dark="wood_grain_dark", walls=["greige", "taupe", "charcoal", "white"], sofa=["charcoal", "cognac", "grey"], accent=["rust", "teal"], kitchen_floor="tiles_grey", bath_floor="marble_dark", bath_wall="tiles_grey", trim=(0.25, 0.25, 0.26), cabinet=(0.18, 0.18, 0.19), top="marble_dark"),
    },
}


def _palette(b: SceneBuilder, rng, kind: str, style: dict) -> Palette:
    j = lambda rgb, a=0.04: _jitter(rng, rgb, a)
    white = (1.0, 1.0, 1.0, 1.0)
    wood_tint = j((1.0, 1.0, 1.0), 0.03)
    sofa = FABRICS[_pick(rng, style["sofa"])]
    accent = FABRICS[_pick(rng, style["accent"])]
    rug_a = FABRICS[_pick(rng, ["cream", "beige", "grey", "red", "blue", "teal", "rust", "navy"])]
    art = []
    for name in rng.permutation(["art_landscape_0", "art_landscape_1", "art_landscape_2", "art_abstract_0", "art_abstract_1", "art_abstract_2"])[:3]:
        art.append((white, str(name), float(_pick(rng, [0.5, 0.6, 0.7]))))
    specs = {
        "ceiling": ((0.97, 0.97, 0.96, 1.0), "painted_wall", 2.0),
        "trim": (j(style["trim"], 0.01), "", 1.0),
        "door_frame": "trim",
        "window_frame": "trim",
        "frame": "wood_dark",
        "door_leaf": "wood" if kind != "luxury" else "trim",
        "wood": (wood_tint, style["wood"], 0.8),
        "wood_dark": (wood_tint, style["wood_dark"], 0.8),
        "metal": ((0.78, 0.78, 0.80, 1.0), "brushed_steel", 0.5),
        "metal_dark": ((0.22, 0.22, 0.24, 1.0), "", 1.0),
        "steel": ((0.95, 0.95, 0.97, 1.0), "brushed_steel", 0.8),
        "black": ((0.08, 0.08, 0.09, 1.0), "", 1.0),
        "glass": ((0.10, 0.13, 0.17, 1.0), "", 1.0),
        "screen": "glass",
        "mirror": ((0.72, 0.80, 0.86, 1.0), "", 1.0),
        "water": "mirror",
        "sky": ((1.0, 1.0, 1.0, 1.0), "sky", 1.6),
        "lamp_shade": (j((0.98, 0.93, 0.80), 0.02), "fabric_weave", 0.3),
        "bulb": ((1.0, 0.98, 0.9, 1.0), "", 1.0),
        "fabric_sofa": (j(sofa), "fabric_weave", 0.35),
        "cushion": "fabric_sofa",
        "fabric_accent": (j(accent), "fabric_weave", 0.35),
        "curtain": "fabric_accent",
        "linen": ((0.96, 0.96, 0.95, 1.0), "fabric_weave", 0.4),
        "bedding": "linen",
        "pillow": "linen",
        "towel": "linen",
        "blanket": (j(FABRICS[_pick(rng, style["accent"])]), "fabric_weave", 0.5),
        "ceramic": ((0.97, 0.97, 0.96, 1.0), "", 1.0),
        "foliage": (j((1.0, 1.0, 1.0), 0.03), "foliage", 0.4),
        "pot": (j(_pick(rng, [(0.74, 0.42, 0.28), (0.92, 0.91, 0.88), (0.25, 0.25, 0.27)])), "", 1.0),
        "soil": "black",
        "flowers": (j(_pick(rng, [(0.9, 0.3, 0.4), (0.95, 0.85, 0.3), (0.95, 0.95, 0.95), (0.6, 0.4, 0.8)])), "", 1.0),
        "fire": ((1.0, 0.55, 0.15, 1.0), "", 1.0),
        "fruit": ["fire", "foliage", "flowers"],
        "rug_a": (j(rug_a), "carpet", 0.6),
        "rug_b": (j(FABRICS[_pick(rng, ["charcoal", "beige", "red", "navy", "green"])]), "carpet", 0.6),
        "books": (white, "books", 0.5),
        "art": art,
        "cabinet": (j(style["cabinet"], 0.02), "", 1.0),
        "cabinet_front": "cabinet",
        "counter_top": (white, style["top"], 0.8),
        "backsplash": (white, style.get("backsplash", "tiles_white_subway"), 0.6),
        "stone": ((1.0, 1.0, 1.0, 1.0), "stone", 1.2) if kind != "luxury" else ((1.0, 1.0, 1.0, 1.0), "marble", 1.0),
        "brick": ((1.0, 1.0, 1.0, 1.0), "brick", 1.0),
        "cardboard": ((0.72, 0.56, 0.38, 1.0), "", 1.0),
        "cardboard_dark": ((0.56, 0.42, 0.28, 1.0), "", 1.0),
        "bottles": [((0.15, 0.35, 0.18, 1.0), "", 1.0), ((0.55, 0.30, 0.08, 1.0), "", 1.0), ((0.80, 0.85, 0.85, 1.0), "", 1.0)],
    }
    return Palette(b, specs)


def _room_materials(b: SceneBuilder, rng, plan: FloorPlan, style: dict, pal: Palette) -> dict:
    """Floor and wall material per room, by room type."""
    paints = list(rng.permutation(style["walls"]))
    wet = {"washroom", "bathroom", "restroom"}
    kitchens = {"kitchen", "commercial_kitchen", "breakfast_nook"}
    out = {}
    paint_of_type: dict[str, str] = {}
    for room in plan.rooms:
        t = room.room_type
        if t in wet:
            floor = b.material("floor_bath", (1, 1, 1, 1), style["bath_floor"], 1.0 if "checker" not in style["bath_floor"] else 1.2)
            wall = b.material("wall_bath_tiles", (1, 1, 1, 1), style["bath_wall"], 0.9)
        else:
            if t in kitchens:
                floor = b.material("floor_kitchen", (1, 1, 1, 1), style["kitchen_floor"], 1.2)
            elif t in ("storage",):
                floor = b.material("floor_concrete", (0.62, 0.62, 0.6, 1.0), "stone", 2.5)
            elif t == "bedroom" and rng.random() < 0.3 or t == "master_bedroom" and rng.random() < 0.4:
                floor = b.material("floor_carpet", _jitter(rng, FABRICS[_pick(rng, ["beige", "grey", "cream"])]), "carpet", 0.8)
            else:
                floor = b.material("floor_main", (1, 1, 1, 1), style["floor"], 2.0 if "planks" in style["floor"] else 1.2)
            if t == "commercial_kitchen":
                wall = b.material("wall_kitchen_tiles", (1, 1, 1, 1), "tiles_white_subway", 0.9)
            elif t == "storage":
                wall = b.material("wall_plain", (0.85, 0.85, 0.83, 1.0), "painted_wall", 2.0)
            elif style.get("brick_walls") and t in ("dining_hall", "bar"):
                wall = b.material("wall_brick", (1, 1, 1, 1), "brick", 1.4)
            else:
                if t not in paint_of_type:
                    k = len(paint_of_type) % len(paints)
                    name = paints[k]
                    paint_of_type[t] = b.material(f"wall_paint_{name}", _jitter(rng, WALL_PAINTS[name], 0.02), "painted_wall", 2.0)
                wall = paint_of_type[t]
        out[room.name] = {"floor": floor, "wall": wall, "skirting": pal["trim"]}
    return out


# ------------------------------------------------------------ floor plans --
def _u(rng, a, b, nd=2):
    return round(float(rng.uniform(a, b)), nd)


def _plan_cottage(rng) -> tuple[FloorPlan, list]:
    H = _u(rng, 2.6, 2.75)
    while True:
        B, C, T = _u(rng, 4.3, 4.8), _u(rng, 1.45, 1.65), _u(rng, 3.9, 4.4)
        Lw, Ew = _u(rng, 4.6, 5.2), _u(rng, 2.3, 2.7)
        Bw, Sw, Ww, Kw = _u(rng, 3.9, 4.4), _u(rng, 2.1, 2.4), _u(rng, 2.1, 2.4), _u(rng, 3.4, 4.0)
        Dw = round(Bw + Sw + Ww + Kw - Lw - Ew, 2)
        if 3.7 <= Dw <= 5.2:
            break
    W = Lw + Ew + Dw
    Nk = _u(rng, 2.4, 2.7)
    kx = W - Kw
    rooms = [
        Room("entrance", "entrance", (Lw, 0.0), (Lw + Ew, B), H),
        Room("living_room", "living_room", (0.0, 0.0), (Lw, B), H),
        Room("dining_room", "dining_room", (Lw + Ew, 0.0), (W, B), H),
        Room("corridor", "hallway", (0.0, B), (kx, B + C), H),
        Room("kitchen", "kitchen", (kx, B), (W, B + C + T - Nk), H),
        Room("breakfast_nook", "breakfast_nook", (kx, B + C + T - Nk), (W, B + C + T), H),
        Room("bedroom", "bedroom", (0.0, B + C), (Bw, B + C + T), H),
        Room("ensuite_washroom", "washroom", (Bw, B + C), (Bw + Sw, B + C + T), H),
        Room("washroom", "washroom", (Bw + Sw, B + C), (kx, B + C + T), H),
    ]
    plan = FloorPlan(rooms, H)
    plan.exterior_door("entrance", "S", 1.0, _u(rng, 0.3, 0.7))
    if rng.random() < 0.5:
        plan.connect("entrance", "living_room", "open", _u(rng, 1.6, 2.2), rng, frac=_u(rng, 0.55, 0.95), height=2.3)
    else:
        plan.connect("entrance", "living_room", "doorway", _u(rng, 1.1, 1.4), rng, frac=_u(rng, 0.55, 0.95), height=2.15)
    # Side openings towards the back of the hall leave its front for a
    # bench and a console by the front door.
    plan.connect("entrance", "dining_room", "doorway", _u(rng, 1.1, 1.3), rng, frac=_u(rng, 0.55, 0.95), height=2.15)
    plan.connect("entrance", "corridor", "doorway", _u(rng, 1.05, 1.2), rng, height=2.15)
    plan.connect("dining_room", "kitchen", "doorway", _u(rng, 1.1, 1.3), rng, height=2.15)
    plan.connect("kitchen", "breakfast_nook", "open", round(Kw - 1.5, 2), rng, frac=0.5, height=2.3)
    plan.connect("bedroom", "corridor", "door", _u(rng, 1.0, 1.1), rng, height=2.15)
    plan.connect("ensuite_washroom", "bedroom", "door", 1.0, rng, height=2.15)
    plan.connect("washroom", "corridor", "door", 1.0, rng, height=2.15)
    if rng.random() < 0.5:
        plan.connect("living_room", "corridor", "doorway", _u(rng, 1.0, 1.2), rng, height=2.15)
    furnish = [
        ("entrance", lambda L, l, k: R.furnish_entrance(L, l, k)),
        ("living_room", lambda L, l, k: R.furnish_living_room(L, l, k, fireplace=rng.random() < 0.5)),
        ("dining_room", R.furnish_dining_room),
        ("corridor", R.furnish_hallway),
        ("kitchen", lambda L, l, k: R.furnish_kitchen(L, l, k)),
        ("breakfast_nook", R.furnish_breakfast_nook),
        ("bedroom", R.furnish_bedroom),
        ("ensuite_washroom", lambda L, l, k: R.furnish_washroom(L, l, k, tub=rng.random() < 0.5, shower=True)),
        ("washroom", lambda L, l, k: R.furnish_washroom(L, l, k, tub=False, shower=True, pedestal=rng.random() < 0.5)),
    ]
    return plan, furnish


def _plan_restaurant(rng) -> tuple[FloorPlan, list]:
    H = _u(rng, 2.85, 3.0)
    Ew, Ed = _u(rng, 3.0, 3.4), _u(rng, 2.8, 3.2)
    Hw, Dd = _u(rng, 8.2, 9.2), _u(rng, 7.4, 8.0)
    Bw = _u(rng, 3.9, 4.4)
    Kw, Kd, Sw = _u(rng, 8.0, 9.0), _u(rng, 4.2, 4.8), _u(rng, 3.0, 3.6)
    half = round((Dd - Ed) / 2, 2)
    rooms = [
        Room("entrance", "entrance", (0.0, 0.0), (Ew, Ed), H),
        Room("dining_hall", "dining_hall", (Ew, 0.0), (Ew + Hw, Dd), H),
        Room("bar", "bar", (Ew + Hw, 0.0), (Ew + Hw + Bw, Dd), H),
        Room("restroom_men", "restroom", (0.0, Ed), (Ew, Ed + half), H),
        Room("restroom_women", "restroom", (0.0, Ed + half), (Ew, Dd), H),
        Room("commercial_kitchen", "commercial_kitchen", (0.0, Dd), (Kw, Dd + Kd), H),
        Room("storage", "storage", (Kw, Dd), (Kw + Sw, Dd + Kd), H),
    ]
    plan = FloorPlan(rooms, H)
    plan.exterior_door("entrance", "S", 1.2, _u(rng, 0.3, 0.7), height=2.3)
    plan.connect("entrance", "dining_hall", "open", _u(rng, 1.6, 2.0), rng, height=2.4)
    plan.connect("dining_hall", "bar", "open", _u(rng, 2.8, 3.6), rng, height=2.5)
    plan.connect("restroom_men", "dining_hall", "door", 1.0, rng, height=2.15)
    plan.connect("restroom_women", "dining_hall", "door", 1.0, rng, height=2.15)
    plan.connect("commercial_kitchen", "dining_hall", "door", _u(rng, 1.1, 1.3), rng, height=2.2)
    plan.connect("storage", "commercial_kitchen", "door", 1.1, rng, height=2.2)
    furnish = [
        ("entrance", R.furnish_entrance_restaurant),
        ("dining_hall", R.furnish_dining_hall),
        ("bar", R.furnish_bar),
        ("restroom_men", lambda L, l, k: R.furnish_restroom(L, l, k, urinals=True)),
        ("restroom_women", lambda L, l, k: R.furnish_restroom(L, l, k, urinals=False)),
        ("commercial_kitchen", R.furnish_commercial_kitchen),
        ("storage", R.furnish_storage),
    ]
    return plan, furnish


def _plan_luxury(rng) -> tuple[FloorPlan, list]:
    H = _u(rng, 2.85, 3.0)
    Ew, Ed = _u(rng, 3.4, 3.8), _u(rng, 3.4, 3.8)
    Lw, Ld, Kw = _u(rng, 7.2, 8.0), _u(rng, 6.8, 7.4), _u(rng, 4.4, 5.0)
    Hd = _u(rng, 2.3, 2.6)
    W = Ew + Lw + Kw
    Mw, Bw = _u(rng, 5.6, 6.2), _u(rng, 3.4, 3.9)
    Td = _u(rng, 4.2, 4.8)
    y2 = Ld + Hd
    rooms = [
        Room("entrance", "entrance", (0.0, 0.0), (Ew, Ed), H),
        Room("study", "study", (0.0, Ed), (Ew, Ld), H),
        Room("living_area", "open_living_area", (Ew, 0.0), (Ew + Lw, Ld), H),
        Room("kitchen", "kitchen", (Ew + Lw, 0.0), (W, Ld), H),
        Room("hallway", "hallway", (0.0, Ld), (W, y2), H),
        Room("master_bedroom", "master_bedroom", (0.0, y2), (Mw, y2 + Td), H),
        Room("bathroom", "bathroom", (Mw, y2), (Mw + Bw, y2 + Td), H),
        Room("guest_bedroom", "bedroom", (Mw + Bw, y2), (W, y2 + Td), H),
    ]
    plan = FloorPlan(rooms, H)
    plan.exterior_door("entrance", "S", 1.2, _u(rng, 0.35, 0.65), height=2.3)
    plan.connect("entrance", "living_area", "open", _u(rng, 1.8, 2.4), rng, height=2.5)
    plan.connect("study", "hallway", "door", 1.0, rng, frac=_u(rng, 0.3, 0.7), height=2.2)
    plan.connect("living_area", "hallway", "doorway", _u(rng, 1.5, 1.9), rng, height=2.4)
    plan.connect("kitchen", "living_area", "open", round(Ld - 2.2, 2), rng, frac=0.5, height=2.6)
    plan.connect("kitchen", "hallway", "doorway", _u(rng, 1.1, 1.3), rng, frac=_u(rng, 0.1, 0.4), height=2.3)
    plan.connect("master_bedroom", "hallway", "door", 1.1, rng, height=2.2)
    plan.connect("bathroom", "master_bedroom", "door", 1.0, rng, height=2.2)
    plan.connect("bathroom", "hallway", "door", 1.0, rng, height=2.2)
    # The guest room door stays at the west end, leaving the east end of
    # the hallway's north wall to the stair.
    plan.connect("guest_bedroom", "hallway", "door", 1.1, rng, frac=_u(rng, 0.0, 0.15), height=2.2)
    furnish = [
        ("entrance", lambda L, l, k: R.furnish_entrance(L, l, k, luxury=True)),
        ("study", R.furnish_study),
        ("living_area", R.furnish_open_living_area),
        ("kitchen", lambda L, l, k: R.furnish_kitchen(L, l, k, modern=True, island=True)),
        ("hallway", lambda L, l, k: R.furnish_hallway(L, l, k, stairs=True)),
        ("master_bedroom", lambda L, l, k: R.furnish_bedroom(L, l, k, master=True)),
        ("bathroom", lambda L, l, k: R.furnish_washroom(L, l, k, tub=True, shower=True, luxury=True)),
        ("guest_bedroom", R.furnish_bedroom),
    ]
    return plan, furnish


_PLANS = {"cottage": _plan_cottage, "restaurant": _plan_restaurant, "luxury": _plan_luxury}


# ------------------------------------------------------------ exposure --
# Direct light reaching a room centre, summed over all lights with the
# renderer's fall-off 1 / (1 + 0.06 d^2).  The renderer draws no shadows,
# so lights in neighbouring rooms add up; scaling every intensity so that
# the average room receives EXPOSURE keeps big scenes from washing out.
EXPOSURE = 3.3
_FALLOFF_QUADRATIC = 0.06


def _normalise_exposure(rooms, lights: list[Light], target: float) -> None:
    if not lights:
        return
    P = np.array([l.position for l in lights])
    intensity = np.array([l.intensity for l in lights])
    received = []
    for r in rooms:
        c = r.center
        c[2] = r.floor_z + 1.2
        received.append(np.sum(intensity / (1.0 + _FALLOFF_QUADRATIC * np.sum((P - c) ** 2, axis=1))))
    scale = target / float(np.mean(received))
    for l in lights:
        l.intensity = round(float(l.intensity * scale), 3)


# ------------------------------------------------------------ entry point --
def generate_scene(kind: str, seed: int) -> SceneModel:
    """The scene of type `kind` ("cottage", "restaurant", "luxury") for `seed`."""
    if kind not in _PLANS:
        raise AcdcInputError(f"unknown scene kind {kind!r}: choose one of {', '.join(KINDS)}")
    try:
        seed = int(seed)
    except (TypeError, ValueError):
        raise AcdcInputError(f"scene seed must be an integer, got {seed!r}") from None
    if seed < 0:
        raise AcdcInputError(f"scene seed must be non-negative, got {seed}")
    # A few draws of sizes and placements cannot fit a required piece; then
    # the layout is drawn again from a sub-stream of the same seed, so the
    # result stays a deterministic function of (kind, seed).
    for attempt in range(_MAX_ATTEMPTS):
        rng = np.random.default_rng(seed if attempt == 0 else [seed, attempt])
        try:
            return _build(kind, seed, rng)
        except LayoutError as err:
            last = err
    raise RuntimeError(f"generator could not lay out {kind} seed {seed} in {_MAX_ATTEMPTS} attempts: {last}")


_MAX_ATTEMPTS = 6


def _build(kind: str, seed: int, rng: np.random.Generator) -> SceneModel:
    b = SceneBuilder()
    style_name = _pick(rng, sorted(STYLES[kind]))
    style = STYLES[kind][style_name]
    pal = _palette(b, rng, kind, style)
    plan, furnish = _PLANS[kind](rng)
    brightness = float(rng.uniform(0.75, 1.25))
    look = {
        "light_intensity": 0.8 * brightness,
        "fixture": _pick(rng, ["flush", "pendant"]) if kind != "luxury" else _pick(rng, ["flush", "chandelier"]),
        "windows": int(rng.integers(1, 3)),
        "curtains": bool(rng.random() < 0.6) if kind != "restaurant" else bool(rng.random() < 0.3),
    }
    room_mats = _room_materials(b, rng, plan, style, pal)
    build_shell(b, plan, room_mats, pal)
    lights: list[Light] = []
    for name, fn in furnish:
        room = plan.room(name)
        L = RoomLayout(b, plan, room, rng, pal, room_mats[name])
        fn(L, lights, look)
    _normalise_exposure(plan.rooms, lights, EXPOSURE * brightness)
    words = [style_name]
    words.append("bright" if brightness > 1.05 else "dim" if brightness < 0.88 else "softly lit")
    words.append("spacious" if sum((r.xy_max[0] - r.xy_min[0]) * (r.xy_max[1] - r.xy_min[1]) for r in plan.rooms) > {"cottage": 115, "restaurant": 180, "luxury": 215}[kind] else "compact")
    name = kind if seed == DEFAULT_SEEDS.get(kind, 0) else f"{kind}_{seed}"
    return SceneModel(name=name, kind=kind, seed=seed, rooms=plan.rooms, objects=b.objects, materials=b.materials,
                      lights=lights, style=words)
