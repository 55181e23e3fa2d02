"""Procedural, tileable textures written by our own numpy code.

`texture_path(name)` returns a PNG under `cache_dir()/textures/`, generating
it on first use.  Every texture is a deterministic function of its name (the
random generator is seeded from the name), so two machines produce the same
images.  Textures are periodic in both image axes: noise is synthesised in
the Fourier domain and cell patterns wrap around, so tiles join without
seams.  The renderer multiplies a texture by its material colour, so
textures meant to be tinted (painted wall, fabric, carpet) are near white.
"""

from __future__ import annotations

import colorsys
import zlib
from pathlib import Path

import numpy as np

from acdc_drake.core.errors import AcdcInputError

# Bump when any generator below changes, so stale cached PNGs are not reused.
_VERSION = 6


# ---------------------------------------------------------------- helpers --
def _rng(name: str) -> np.random.Generator:
    return np.random.default_rng(zlib.crc32(name.encode()))


def _periodic_noise(rng: np.random.Generator, n: int, sigma_u: float, sigma_v: float | None = None) -> np.ndarray:
    """Smooth periodic noise (n, n) with zero mean and unit std.

    `sigma_*` is the correlation length in pixels along columns (u) and rows
    (v); filtering white noise with a Gaussian in the Fourier domain keeps it
    exactly periodic."""
    sigma_v = sigma_u if sigma_v is None else sigma_v
    white = rng.standard_normal((n, n))
    fv = np.fft.fftfreq(n)[:, None]
    fu = np.fft.fftfreq(n)[None, :]
    gain = np.exp(-2.0 * (np.pi**2) * ((fu * sigma_u) ** 2 + (fv * sigma_v) ** 2))
    out = np.real(np.fft.ifft2(np.fft.fft2(white) * gain))
    out -= out.mean()
    return out / (out.std() + 1e-12)


def _fractal(rng, n, base_sigma, octaves=4):
    total, amp, norm = np.zeros((n, n)), 1.0, 0.0
    sigma = base_sigma
    for _ in range(octaves):
        total += amp * _periodic_noise(rng, n, sigma)
        norm += amp
        amp *= 0.5
        sigma /= 2.0
    return total / norm


def _rgb(img01: np.ndarray, color) -> np.ndarray:
    """A (n, n) intensity map in [0, 1]-ish times an RGB colour (0-255)."""
    return img01[..., None] * np.asarray(color, dtype=float)[None, None, :]


def _wrap_distance(n: int, centres: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For every pixel, the nearest and second-nearest distance to periodic
    cell centres (k, 2) and the index of the nearest."""
    yy, xx = np.mgrid[0:n, 0:n].astype(float)
    d = []
    for cy, cx in centres:
        dy = np.abs(yy - cy)
        dx = np.abs(xx - cx)
        dy = np.minimum(dy, n - dy)
        dx = np.minimum(dx, n - dx)
        d.append(np.hypot(dx, dy))
    d = np.stack(d)
    order = np.argsort(d, axis=0)
    nearest = np.take_along_axis(d, order[:1], 0)[0]
    second = np.take_along_axis(d, order[1:2], 0)[0]
    return nearest, second, order[0]


# -------------------------------------------------------------- textures --
def _wood_planks(name, base, n=512, planks=5, plank_len_frac=0.5):
    """Floor boards running along v (image rows), staggered ends."""
    rng = _rng(name)
    base = np.asarray(base, dtype=float)
    grain = _periodic_noise(rng, n, 1.5, 40.0)  # long streaks along v
    rings = np.sin(_periodic_noise(rng, n, 6.0, 60.0) * 6.0)
    fine = _periodic_noise(rng, n, 0.7)
    img = np.zeros((n, n, 3))
    width = n // planks
    length = int(n * plank_len_frac)
    for p in range(planks):
        u0, u1 = p * width, (p + 1) * width if p < planks - 1 else n
        offset = int(rng.integers(0, length))
        for seg in range(n // length + 1):
            tone = 1.0 + 0.12 * rng.standard_normal()
            hue = np.array([1.0, 1.0 + 0.012 * rng.standard_normal(), 1.0 + 0.02 * rng.standard_normal()])
            v0 = (offset + seg * length) % n
            rows = (np.arange(v0, v0 + length)) % n
            shade = tone * (1.0 + 0.10 * grain[rows, u0:u1] + 0.05 * rings[rows, u0:u1] + 0.03 * fine[rows, u0:u1])
            img[rows, u0:u1] = shade[..., None] * base * hue
            # Dark end joint.
            img[v0 % n, u0:u1] *= 0.45
            img[(v0 + 1) % n, u0:u1] *= 0.7
        img[:, u0] *= 0.45  # side gap
        img[:, (u0 + 1) % n] *= 0.75
    return img


def _wood_grain(name, base, n=256):
    rng = _rng(name)
    grain = _periodic_noise(rng, n, 1.2, 30.0)
    rings = np.sin(_periodic_noise(rng, n, 5.0, 50.0) * 8.0)
    img = 1.0 + 0.10 * grain + 0.06 * rings
    return _rgb(img, base)


def _tiles(name, colors, n=512, count=4, grout=(200, 200, 195), grout_px=4, checker=False, subway=False):
    rng = _rng(name)
    colors = [np.asarray(c, dtype=float) for c in colors]
    noise = _periodic_noise(rng, n, 3.0)
    img = np.zeros((n, n, 3))
    size = n // count
    rows = count * 2 if subway else count
    h = n // rows
    for r in range(rows):
        shift = (size // 2) * (r % 2) if subway else 0
        for c in range(count):
            if checker:
                col = colors[(r + c) % len(colors)]
            else:
                col = colors[int(rng.integers(0, len(colors)))]
            tone = 1.0 + 0.04 * rng.standard_normal()
            u0 = (c * size + shift) % n
            cols = np.arange(u0, u0 + size) % n
            rr = np.arange(r * h, (r + 1) * h)
            block = (tone + 0.03 * noise[np.ix_(rr, cols)])[..., None] * col
            img[np.ix_(rr, cols)] = block
            img[np.ix_(rr, cols[:grout_px])] = grout
        img[r * h : r * h + grout_px, :] = grout
    return img


def _painted_wall(name, n=256):
    rng = _rng(name)
    img = 0.95 + 0.012 * _fractal(rng, n, 20.0) + 0.008 * _periodic_noise(rng, n, 0.8)
    return _rgb(img, (255, 255, 255))


def _fabric(name, n=256, threads=64):
    rng = _rng(name)
    t = np.arange(n) * 2 * np.pi * threads / n
    warp = 0.5 + 0.5 * np.sin(t)[None, :]
    weft = 0.5 + 0.5 * np.sin(t)[:, None]
    checker = (np.floor(np.arange(n) * threads / n)[None, :] + np.floor(np.arange(n) * threads / n)[:, None]) % 2
    weave = np.where(checker > 0, warp, weft)
    img = 0.82 + 0.12 * weave + 0.04 * _periodic_noise(rng, n, 6.0)
    return _rgb(img, (255, 255, 255))


def _carpet(name, n=256):
    rng = _rng(name)
    img = 0.85 + 0.08 * _periodic_noise(rng, n, 0.6) + 0.05 * _periodic_noise(rng, n, 10.0)
    return _rgb(img, (255, 255, 255))


def _marble(name, base=(236, 234, 230), vein=(165, 163, 168), n=512):
    rng = _rng(name)
    turbulence = _fractal(rng, n, 70.0, 4)
    u = np.arange(n)[None, :] * 2 * np.pi * 1 / n
    v = np.arange(n)[:, None] * 2 * np.pi * 1 / n
    s = np.abs(np.sin(u + v + 1.6 * turbulence))
    veins = 0.7 * np.clip(1.0 - s, 0, 1) ** 10 + 0.25 * np.clip(_periodic_noise(rng, n, 25.0), 0, None) / 3
    # Soften the veins so they read as stone, not cracks.
    veins = np.real(np.fft.ifft2(np.fft.fft2(veins) * np.exp(-2.0 * (np.pi**2) * 2.0**2 * (np.fft.fftfreq(n)[:, None] ** 2 + np.fft.fftfreq(n)[None, :] ** 2))))
    img = _rgb(np.ones((n, n)), base) * (1 - veins[..., None]) + _rgb(veins, vein)
    return img * (1.0 + 0.02 * _periodic_noise(rng, n, 3.0))[..., None]


def _brushed_steel(name, n=256):
    rng = _rng(name)
    img = 0.84 + 0.035 * _periodic_noise(rng, n, 60.0, 0.6) + 0.02 * _periodic_noise(rng, n, 20.0)
    return _rgb(img, (205, 208, 212))


def _brick(name, n=512, base=(150, 70, 50), mortar=(190, 185, 175)):
    rng = _rng(name)
    rows, cols = 8, 4
    h, w = n // rows, n // cols
    noise = _periodic_noise(rng, n, 2.0)
    img = np.zeros((n, n, 3))
    for r in range(rows):
        shift = (w // 2) * (r % 2)
        for c in range(cols):
            tone = 1.0 + 0.13 * rng.standard_normal()
            col = np.asarray(base) * np.array([tone, tone * (1 + 0.05 * rng.standard_normal()), tone])
            cols_idx = np.arange(c * w + shift, (c + 1) * w + shift) % n
            rr = np.arange(r * h, (r + 1) * h)
            img[np.ix_(rr, cols_idx)] = (1 + 0.08 * noise[np.ix_(rr, cols_idx)])[..., None] * col
            img[np.ix_(rr, cols_idx[:6])] = mortar
        img[r * h : r * h + 6, :] = mortar
    return img


def _stone(name, n=512, count=18, base=(150, 145, 135)):
    rng = _rng(name)
    centres = rng.uniform(0, n, size=(count, 2))
    nearest, second, owner = _wrap_distance(n, centres)
    tones = 0.8 + 0.35 * rng.random(count)
    img = tones[owner] * (1.0 + 0.08 * _fractal(rng, n, 8.0))
    crack = np.clip((second - nearest) / 5.0, 0, 1)
    img = img * (0.45 + 0.55 * crack)
    return _rgb(img, base)


def _foliage(name, n=256, base=(70, 125, 55)):
    rng = _rng(name)
    leaves = _periodic_noise(rng, n, 4.0)
    img = 0.75 + 0.25 * np.tanh(1.5 * leaves) + 0.08 * _periodic_noise(rng, n, 1.0)
    out = _rgb(img, base)
    out[..., 0] *= 1.0 + 0.15 * _periodic_noise(rng, n, 12.0)  # yellowish patches
    return out


def _grass(name, n=256, base=(85, 140, 60)):
    rng = _rng(name)
    blades = _periodic_noise(rng, n, 0.6, 6.0)
    img = 0.8 + 0.15 * blades + 0.08 * _periodic_noise(rng, n, 20.0)
    return _rgb(img, base)


def _landscape_art(name, n=256):
    """A painting: sky, horizontally periodic hills, meadow.  Periodic in u
    so any horizontal crop of a wall-aligned canvas reads as a landscape."""
    rng = _rng(name)
    sky_top = rng.uniform([60, 110, 170], [130, 170, 230])
    sky_low = rng.uniform([200, 190, 170], [250, 230, 210])
    hill = rng.uniform([40, 80, 40], [110, 140, 90])
    far = hill * 0.6 + sky_low * 0.4
    ground = rng.uniform([120, 140, 50], [200, 180, 90])
    v = np.arange(n)[:, None] / n  # 0 at the top row
    t = np.clip(v / 0.55, 0, 1)
    img = np.broadcast_to((1 - t)[..., None] * sky_top + t[..., None] * sky_low, (n, n, 3)).copy()
    u = np.arange(n)[None, :] * 2 * np.pi / n
    far_line = 0.45 + 0.05 * np.sin(2 * u + rng.uniform(0, 6)) + 0.03 * np.sin(5 * u + rng.uniform(0, 6))
    near_line = 0.62 + 0.06 * np.sin(u + rng.uniform(0, 6)) + 0.03 * np.sin(3 * u + rng.uniform(0, 6))
    img[np.broadcast_to(v > far_line, (n, n))] = far
    img[np.broadcast_to(v > near_line, (n, n))] = hill
    img[np.broadcast_to(v > 0.8, (n, n))] = ground
    img *= (1.0 + 0.05 * _periodic_noise(rng, n, 2.0))[..., None]
    # A frame-like dark border at the top and bottom rows keeps the canvas edge crisp.
    img[:3] *= 0.6
    img[-3:] *= 0.6
    return img


def _abstract_art(name, n=256):
    """A painting: stacked soft colour fields on a ground, with a few
    brush marks; periodic in u so a wall-aligned canvas can crop it."""
    rng = _rng(name)
    hues = rng.uniform(0, 1, size=4)
    palette = []
    for h in hues:
        palette.append(np.array(colorsys.hsv_to_rgb(h, rng.uniform(0.35, 0.8), rng.uniform(0.45, 0.95))) * 255)
    ground = palette[0] * 0.6 + 40
    img = np.broadcast_to(ground, (n, n, 3)).copy()
    v = np.arange(n)[:, None]
    edges = np.sort(rng.uniform(0.1, 0.9, size=4)) * n
    wobble = 6.0 * _periodic_noise(rng, n, 20.0)
    for k, (top, bottom) in enumerate(((edges[0], edges[1]), (edges[2], edges[3]))):
        inside = (v > top + wobble) & (v < bottom + wobble)
        field = palette[1 + k] * (1.0 + 0.08 * _periodic_noise(rng, n, 4.0))[..., None]
        img[inside] = field[inside]
    marks = _periodic_noise(rng, n, 2.0, 14.0) > 1.6
    img[marks] = palette[3]
    img *= (1.0 + 0.05 * _periodic_noise(rng, n, 1.0))[..., None]
    img[:4] = img[-4:] = 30  # canvas edge
    return img


def _shelf_books(name, n=256):
    """Book spines in muted bookbinding colours, for blocks on shelves."""
    rng = _rng(name)
    colours = np.array([
        (120, 30, 35), (30, 50, 90), (40, 80, 50), (150, 120, 70), (90, 60, 40),
        (200, 190, 160), (60, 60, 65), (170, 80, 40), (100, 110, 130), (140, 40, 70),
    ], dtype=float)
    img = np.zeros((n, n, 3))
    u = 0
    while u < n:
        w = int(rng.integers(6, 16))
        col = colours[int(rng.integers(0, len(colours)))] * rng.uniform(0.85, 1.15)
        img[:, u : min(n, u + w)] = col
        band = int(rng.integers(20, 60))
        img[band : band + 4, u : min(n, u + w)] = (220, 200, 120)  # gilt title band
        img[:, min(n - 1, u + w - 1)] *= 0.5  # gap between spines
        u += w
    return img * (1.0 + 0.05 * _periodic_noise(rng, n, 2.0))[..., None]


def _sky(name, n=256):
    """Bright window view: pale sky with soft clouds."""
    rng = _rng(name)
    clouds = np.clip(_fractal(rng, n, 25.0, 4), 0, None)
    v = np.arange(n)[:, None] / n
    sky = (1 - v)[..., None] * np.array([150, 195, 245]) + v[..., None] * np.array([215, 232, 250])
    sky = np.broadcast_to(sky, (n, n, 3)).copy()
    return sky * (1 - 0.5 * clouds[..., None]) + 255 * 0.5 * clouds[..., None]


_GENERATORS = {
    "wood_planks_oak": lambda nm: _wood_planks(nm, (196, 156, 108)),
    "wood_planks_honey": lambda nm: _wood_planks(nm, (176, 118, 66)),
    "wood_planks_walnut": lambda nm: _wood_planks(nm, (104, 68, 44)),
    "wood_planks_grey": lambda nm: _wood_planks(nm, (158, 150, 140)),
    "wood_grain_light": lambda nm: _wood_grain(nm, (200, 160, 115)),
    "wood_grain_dark": lambda nm: _wood_grain(nm, (95, 62, 40)),
    "wood_grain_red": lambda nm: _wood_grain(nm, (140, 72, 45)),
    "tiles_white": lambda nm: _tiles(nm, [(238, 238, 236)], grout=(185, 185, 180)),
    "tiles_checker": lambda nm: _tiles(nm, [(235, 235, 230), (40, 40, 45)], checker=True, count=8, grout_px=2),
    "tiles_blue": lambda nm: _tiles(nm, [(90, 140, 185), (110, 160, 200), (80, 125, 170)], count=8, grout_px=3),
    "tiles_terracotta": lambda nm: _tiles(nm, [(178, 92, 58), (165, 85, 55), (190, 102, 66)], count=4, grout=(170, 160, 145)),
    "tiles_grey": lambda nm: _tiles(nm, [(150, 152, 155), (140, 142, 146)], count=2, grout=(110, 110, 110), grout_px=3),
    "tiles_green_subway": lambda nm: _tiles(nm, [(120, 170, 150), (110, 160, 140)], count=4, subway=True, grout_px=3),
    "tiles_white_subway": lambda nm: _tiles(nm, [(242, 242, 240)], count=4, subway=True, grout=(170, 170, 170), grout_px=3),
    "tiles_quarry_red": lambda nm: _tiles(nm, [(150, 60, 45), (140, 55, 42)], count=4, grout=(90, 80, 75)),
    "painted_wall": _painted_wall,
    "fabric_weave": _fabric,
    "carpet": _carpet,
    "marble": _marble,
    "marble_dark": lambda nm: _marble(nm, base=(60, 60, 65), vein=(150, 150, 150)),
    "brushed_steel": _brushed_steel,
    "brick": _brick,
    "stone": _stone,
    "foliage": _foliage,
    "grass": _grass,
    "books": _shelf_books,
    "sky": _sky,
    "art_landscape_0": _landscape_art,
    "art_landscape_1": _landscape_art,
    "art_landscape_2": _landscape_art,
    "art_abstract_0": _abstract_art,
    "art_abstract_1": _abstract_art,
    "art_abstract_2": _abstract_art,
}

TEXTURE_NAMES = tuple(sorted(_GENERATORS))


def texture_image(texture_name: str) -> np.ndarray:
    """The texture as an (n, n, 3) uint8 RGB array (not cached)."""
    if texture_name not in _GENERATORS:
        raise AcdcInputError(f"unknown texture {texture_name!r}: choose one of {', '.join(TEXTURE_NAMES)}")
    img = _GENERATORS[texture_name](texture_name)
    return np.clip(np.rint(img), 0, 255).astype(np.uint8)


def texture_path(texture_name: str) -> Path:
    """The cached PNG of `texture_name`, generated on first use."""
    from acdc_drake.core.paths import cache_dir

    if texture_name not in _GENERATORS:
        raise AcdcInputError(f"unknown texture {texture_name!r}: choose one of {', '.join(TEXTURE_NAMES)}")
    out = cache_dir() / "textures" / f"{texture_name}_v{_VERSION}.png"
    if out.exists():
        return out
    import cv2

    from acdc_drake.core.outputs import write_atomically

    rgb = texture_image(texture_name)
    # Several processes may generate it at once: each writes its own
    # temporary file, the same picture.
    return write_atomically(out, lambda tmp: cv2.imwrite(str(tmp), rgb[:, :, ::-1]), suffix=".png")
