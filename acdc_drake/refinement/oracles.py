"""Preference oracles: which of two rendered views better fits a description.

All oracles share one interface, `prefer(a, b, description) -> int`, the
index (0 or 1) of the preferred view.  Scored oracles also expose
`score(view, description)`, which the Bradley-Terry noise wrapper uses.

* `DescriptionOracle`: encoder similarity of the view (and of its centre
  crop, so the subject is framed rather than cut off at the border) to the
  description, minus composition penalties computed from the rendered images:
  the share of the view closer than `near_distance_m` (facing a wall at
  20 cm), the share of textureless blocks (a blank surface), and how far
  the camera's height above the visible floor (from the depth image and the
  camera's attitude, not its position) lies outside an eye-level band.
* `ReferenceViewOracle`: cosine similarity of image embeddings to a target
  view (the paper's robustness study).
* `VlmOracle`: asks a vision-language model behind an OpenAI-compatible
  chat-completions API (OpenAI, Gemini's OpenAI endpoint, Ollama, vLLM,
  llama.cpp server) for a JSON answer.
* `NoisyOracle`: wraps any oracle with seeded Bradley-Terry label noise.
"""

from __future__ import annotations

import copy
import json
import os
import re
from dataclasses import dataclass, field
from typing import Protocol, Sequence, runtime_checkable

import numpy as np

from acdc_drake.core.chat_api import ChatEndpoint, image_data_url
from acdc_drake.core.errors import AcdcInputError


@dataclass
class View:
    """A rendered view: colour (H, W, 3) uint8, optional depth (H, W) metres."""

    color: np.ndarray
    depth: np.ndarray | None = None
    pose: np.ndarray | None = None
    # Pinhole matrix of the render and the camera's attitude R_WC (Drake
    # camera frame: x right, y down, z forward); with the depth they give
    # each pixel's height relative to the camera.
    K: np.ndarray | None = None
    R_WC: np.ndarray | None = None
    # Per-view memo (embeddings), so a kept incumbent is embedded once.
    cache: dict = field(default_factory=dict, repr=False, compare=False)


class ImageEmbedder(Protocol):
    def embed_images(self, images: Sequence[np.ndarray]) -> np.ndarray: ...


@runtime_checkable
class PreferenceOracle(Protocol):
    def prefer(self, a: View, b: View, description: str) -> int:
        """0 if view a fits `description` better, 1 if view b does."""
        ...


@runtime_checkable
class ScoredOracle(PreferenceOracle, Protocol):
    def score(self, view: View, description: str) -> float: ...


def _embed(embedder, view: View, key: str, image: np.ndarray | None = None) -> np.ndarray:
    key = (id(embedder), key)  # one view may be judged by oracles with different encoders
    if key not in view.cache:
        img = view.color if image is None else image
        view.cache[key] = np.asarray(embedder.embed_images([img]), dtype=np.float64)[0]
    return view.cache[key]


# --- image-only composition terms ------------------------------------------------


def near_fraction(depth: np.ndarray | None, near_distance_m: float) -> float:
    """Share of pixels closer than `near_distance_m` (0 without depth)."""
    if depth is None:
        return 0.0
    d = np.asarray(depth, dtype=float)
    return float(np.mean(np.isfinite(d) & (d < near_distance_m)))


def _camera_relative_points(view: View, stride: int) -> np.ndarray | None:
    """(3, M) world-frame offsets from the camera of the pixels with a valid
    depth, on a `stride` lattice; None without depth, intrinsics or attitude."""
    if view.depth is None or view.K is None or view.R_WC is None:
        return None
    d = np.asarray(view.depth, dtype=float)[::stride, ::stride]
    v, u = np.mgrid[0 : view.depth.shape[0] : stride, 0 : view.depth.shape[1] : stride]
    ok = np.isfinite(d) & (d > 0)
    K = np.asarray(view.K, dtype=float)
    z = d[ok]
    p_C = np.stack([(u[ok] - K[0, 2]) * z / K[0, 0], (v[ok] - K[1, 2]) * z / K[1, 1], z])
    return np.asarray(view.R_WC, dtype=float) @ p_C


def height_above_floor(view: View, percentile: float = 99.0, stride: int = 4, room=None) -> float | None:
    """The camera's height above the floor.  With `room` (a
    `refinement.room.RoomFloor`, the map's view of the waypoint's room) and
    the view's pose: above the room's floor, as the depth pixels near the
    map's floor height place it.  Otherwise above the lowest surface in
    view: the `percentile` of the pixels' drop below the camera along
    world -z (the floor is the lowest thing a room shows; the percentile
    ignores a few stray pixels).  None without depth, intrinsics or
    attitude, or when no pixel has a depth."""
    p_W = _camera_relative_points(view, stride)
    if p_W is None or p_W.shape[1] == 0:
        return None
    if room is not None and view.pose is not None:
        camera_z = float(view.pose[2])
        return camera_z - floor_height_seen(p_W, camera_z, room.floor_z)
    return float(np.percentile(-p_W[2], percentile))


def floor_height_seen(p_W: np.ndarray, camera_z: float, map_floor_z: float, band_m: float = 0.15) -> float:
    """The floor's height as the view's depth places it: the median height
    of the pixels within `band_m` of the map's floor height (the map's
    voxels put it only to within a voxel); the map's where none is near."""
    z = camera_z + p_W[2]
    near = np.abs(z - map_floor_z) <= band_m
    return float(np.median(z[near])) if near.any() else float(map_floor_z)


def height_outside_band(height_m: float | None, low_m: float, high_m: float) -> float:
    """Metres by which `height_m` lies outside [low_m, high_m] (0 inside or unknown)."""
    if height_m is None:
        return 0.0
    return float(max(0.0, low_m - height_m) + max(0.0, height_m - high_m))


def floor_points(view: View, tolerance_m: float = 0.1, stride: int = 2, room=None) -> np.ndarray | None:
    """Horizontal offsets (x, y, in metres from the camera) of the pixels
    that see the floor: those whose drop below the camera lies within
    `tolerance_m` of the camera's height above the floor
    (`height_above_floor`).  With `room` and the view's pose, only the
    pixels over the room's floor count: a view out through a doorway shows
    the next room's floor, not its own.  From the depth image and the
    camera's attitude only; None without them."""
    p_W = _camera_relative_points(view, stride)
    if p_W is None:
        return None
    if p_W.shape[1] == 0:
        return np.zeros((0, 2))
    drop = -p_W[2]
    if room is not None and view.pose is not None:
        camera_z = float(view.pose[2])
        h = camera_z - floor_height_seen(p_W, camera_z, room.floor_z)
        keep = (np.abs(drop - h) <= tolerance_m) & room.contains(p_W[:2].T + np.asarray(view.pose[:2], dtype=float))
        return p_W[:2, keep].T
    h = float(np.percentile(drop, 99.0))
    return p_W[:2, drop >= h - tolerance_m].T


def visible_floor_area(view: View, cell_m: float = 0.25, tolerance_m: float = 0.1, room=None) -> float | None:
    """Floor area in view (m^2): the `cell_m` grid cells that floor pixels
    (`floor_points`, of `room` when given) fall in.  Counting cells rather
    than pixels weighs far floor (few pixels per square metre) like near
    floor."""
    pts = floor_points(view, tolerance_m, room=room)
    if pts is None:
        return None
    if len(pts) == 0:
        return 0.0
    cells = np.unique(np.floor(pts / cell_m).astype(np.int64), axis=0)
    return float(len(cells) * cell_m * cell_m)


def median_depth(view: View) -> float | None:
    """Median distance along the optical axis of the pixels with a depth."""
    if view.depth is None:
        return None
    d = np.asarray(view.depth, dtype=float)
    d = d[np.isfinite(d) & (d > 0)]
    return float(np.median(d)) if d.size else 0.0


def horizon_tilt(view: View) -> float:
    """|roll| of the camera (rad): the angle between the image's horizontal
    axis and the world's horizontal plane (0 without an attitude)."""
    if view.R_WC is None:
        return 0.0
    x_axis_z = float(np.asarray(view.R_WC, dtype=float)[2, 0])  # camera x (right) in world z
    return float(abs(np.arcsin(np.clip(x_axis_z, -1.0, 1.0))))


def flat_fraction(color: np.ndarray, block: int = 16, min_std: float = 3.0) -> float:
    """Share of block x block tiles whose grey-level standard deviation is
    below `min_std`: high when the camera faces a blank surface."""
    gray = np.asarray(color, dtype=float).mean(axis=2)
    h, w = (gray.shape[0] // block) * block, (gray.shape[1] // block) * block
    if h == 0 or w == 0:
        return 0.0
    tiles = gray[:h, :w].reshape(h // block, block, w // block, block)
    return float(np.mean(tiles.std(axis=(1, 3)) < min_std))


def center_crop(color: np.ndarray, fraction: float) -> np.ndarray:
    h, w = color.shape[:2]
    ch, cw = max(1, int(round(h * fraction))), max(1, int(round(w * fraction)))
    y0, x0 = (h - ch) // 2, (w - cw) // 2
    return np.ascontiguousarray(color[y0 : y0 + ch, x0 : x0 + cw])


@dataclass
class ShotPriors:
    """Cinematic priors of one kind of shot (OracleConfig documents them).

    `kind` "wide": the score gains floor_weight * min(floor area in view /
    floor_area_ref_m2, 1) + depth_weight * min(median depth / depth_ref_m,
    1) (a wide view shows much of its room); "close": no such terms, and the
    centre crop's text score counts with `center_weight` (the subject in
    the middle of the frame).  `eye_level_band_m` is the camera-height band
    the height term keeps the camera in."""

    kind: str = "wide"
    eye_level_band_m: tuple[float, float] = (1.0, 1.7)
    center_weight: float = 0.0
    center_crop_fraction: float = 0.6
    floor_weight: float = 0.0
    floor_area_ref_m2: float = 12.0
    depth_weight: float = 0.0
    depth_ref_m: float = 4.0


class DescriptionOracle:
    """Encoder score against the description plus composition terms and,
    per shot type (`for_shot`), cinematic priors."""

    # Names how the score is computed beyond the config's weights; part of
    # the refinement cache's key, so a change of rule refines anew.
    SCORE_RULES = "floor-of-the-map-room"

    def __init__(
        self,
        encoder,
        text_weight: float = 1.0,
        center_weight: float = 0.5,
        near_weight: float = 1.0,
        flat_weight: float = 0.5,
        near_distance_m: float = 0.5,
        center_crop_fraction: float = 0.6,
        height_weight: float = 0.0,
        eye_level_band_m: tuple[float, float] = (1.0, 1.7),
        level_weight: float = 0.0,
        shot_priors: dict[str, ShotPriors] | None = None,
        default_shot: str = "",
    ):
        if not 0.0 < center_crop_fraction <= 1.0:
            raise AcdcInputError(
                f"refinement.oracle.center_crop_fraction must be in (0, 1], got {center_crop_fraction}"
            )
        if height_weight < 0 or not 0 <= eye_level_band_m[0] < eye_level_band_m[1]:
            raise AcdcInputError(
                "refinement.oracle.height_weight must be non-negative and eye_level_min_m below eye_level_max_m, "
                f"got {height_weight} and [{eye_level_band_m[0]}, {eye_level_band_m[1]}]"
            )
        self.height_weight = float(height_weight)
        self.level_weight = float(level_weight)
        self.encoder = encoder
        self.text_weight = text_weight
        self.near_weight, self.flat_weight = near_weight, flat_weight
        self.near_distance_m = near_distance_m
        self.shot_priors = dict(shot_priors or {})
        self.default_shot = default_shot
        # Without shot priors: one "close"-like set, the oracle as it was
        # before them (centre crop on every view, the one height band).
        self.priors = self.shot_priors.get(default_shot) or ShotPriors(
            "close", (float(eye_level_band_m[0]), float(eye_level_band_m[1])), center_weight, center_crop_fraction
        )
        self._texts: dict[str, np.ndarray] = {}
        # The waypoint's room from the map (`for_room`); None: the floor
        # is the lowest surface in view and any floor pixel counts.
        self.room = None

    def for_shot(self, shot_type: str) -> "DescriptionOracle":
        """The same oracle (sharing its encoder and text memo) with the
        priors of `shot_type`; unknown or empty types get the default shot's."""
        if not self.shot_priors:
            return self
        other = copy.copy(self)
        other.priors = self.shot_priors.get(shot_type) or self.shot_priors[self.default_shot]
        return other

    def for_room(self, room) -> "DescriptionOracle":
        """The same oracle judging height and floor against `room` (a
        `refinement.room.RoomFloor`, or None for the view-only rule)."""
        other = copy.copy(self)
        other.room = room
        return other

    @property
    def eye_level_band_m(self) -> tuple[float, float]:
        return self.priors.eye_level_band_m

    def _text(self, description: str) -> np.ndarray:
        if not description or not description.strip():
            raise AcdcInputError("the waypoint description is empty: give each waypoint a description")
        if description not in self._texts:
            self._texts[description] = np.asarray(self.encoder.embed_texts([description]), dtype=np.float64)[0]
        return self._texts[description]

    def terms(self, view: View, description: str) -> dict[str, float]:
        t = self._text(description)
        pr = self.priors
        full = _embed(self.encoder, view, "full")
        out = {"text": float(full @ t)}
        if pr.center_weight:
            crop = center_crop(view.color, pr.center_crop_fraction)
            out["center"] = float(_embed(self.encoder, view, f"center{pr.center_crop_fraction:g}", crop) @ t)
        out["near"] = near_fraction(view.depth, self.near_distance_m)
        out["flat"] = flat_fraction(view.color)
        if self.height_weight:
            out["height_off"] = height_outside_band(height_above_floor(view, room=self.room), *pr.eye_level_band_m)
        if pr.floor_weight:
            area = visible_floor_area(view, room=self.room)
            out["floor_area_m2"] = 0.0 if area is None else area
        if pr.depth_weight:
            md = median_depth(view)
            out["median_depth_m"] = 0.0 if md is None else md
        if self.level_weight:
            out["tilt"] = horizon_tilt(view)
        return out

    def score(self, view: View, description: str) -> float:
        # Memoised on the view: the incumbent is scored again in every duel.
        key = ("score", id(self.priors), id(self.room), description)
        if key not in view.cache:
            view.cache[key] = self._score(view, description)
        return view.cache[key]

    def _score(self, view: View, description: str) -> float:
        k = self.terms(view, description)
        pr = self.priors
        return (
            self.text_weight * k["text"]
            + pr.center_weight * k.get("center", 0.0)
            - self.near_weight * k["near"]
            - self.flat_weight * k["flat"]
            - self.height_weight * k.get("height_off", 0.0)
            + pr.floor_weight * min(k.get("floor_area_m2", 0.0) / pr.floor_area_ref_m2, 1.0)
            + pr.depth_weight * min(k.get("median_depth_m", 0.0) / pr.depth_ref_m, 1.0)
            - self.level_weight * k.get("tilt", 0.0)
        )

    def prefer(self, a: View, b: View, description: str) -> int:
        return int(self.score(b, description) > self.score(a, description))


class ReferenceViewOracle:
    """Prefers the view whose embedding is closer (cosine) to the target view's."""

    def __init__(self, embedder, target_image: np.ndarray):
        self.embedder = embedder
        t = np.asarray(embedder.embed_images([target_image]), dtype=np.float64)[0]
        self.target = t / np.linalg.norm(t)

    def similarity(self, view: View) -> float:
        e = _embed(self.embedder, view, "full")
        return float(e @ self.target / np.linalg.norm(e))

    def score(self, view: View, description: str = "") -> float:
        return self.similarity(view)

    def prefer(self, a: View, b: View, description: str = "") -> int:
        return int(self.similarity(b) > self.similarity(a))


class NoisyOracle:
    """Seeded Bradley-Terry label noise around any oracle.

    For a scored oracle, view b wins with probability
    sigmoid((score_b - score_a) / temperature); for an oracle without scores
    the base answer is flipped with probability `flip_probability`."""

    def __init__(self, base, temperature: float = 0.05, seed: int = 0, flip_probability: float = 0.2):
        if temperature <= 0:
            raise AcdcInputError(f"refinement.oracle.noise_temperature must be positive, got {temperature}")
        self.base = base
        self.temperature = float(temperature)
        self.flip_probability = float(flip_probability)
        self.rng = np.random.default_rng(seed)

    def prefer(self, a: View, b: View, description: str) -> int:
        if hasattr(self.base, "score"):
            z = (self.base.score(b, description) - self.base.score(a, description)) / self.temperature
            p_b = 1.0 / (1.0 + np.exp(-np.clip(z, -50, 50)))
            return int(self.rng.uniform() < p_b)
        answer = self.base.prefer(a, b, description)
        return 1 - answer if self.rng.uniform() < self.flip_probability else answer


# --- VLM over an OpenAI-compatible chat-completions API -----------------------------

VLM_PROMPT = (
    "You are a film director choosing a camera view for a drone shot. "
    "The shot should show: {description}\n"
    "Image 1 and image 2 are two candidate views from the same place. "
    "Which one fits the shot better (subject visible and framed, not cut off, "
    "not facing a wall up close)? Answer only with JSON: "
    '{{"preferred": 1 or 2, "reason": "<one short sentence>"}}'
)


def parse_vlm_answer(text: str) -> int:
    """0/1 from a reply holding {"preferred": 1|2}; ValueError otherwise."""
    match = re.search(r"\{.*\}", text or "", flags=re.S)
    if not match:
        raise ValueError(f"no JSON object in the answer {text!r:.200}")
    data = json.loads(match.group(0))
    pref = data.get("preferred") if isinstance(data, dict) else None
    if isinstance(pref, str) and pref.strip() in ("1", "2"):
        pref = int(pref.strip())
    if pref not in (1, 2) or isinstance(pref, bool):
        raise ValueError(f'"preferred" must be 1 or 2, got {pref!r}')
    return pref - 1


class VlmOracle:
    """Preference from a vision-language model (OpenAI-compatible API)."""

    def __init__(
        self,
        base_url: str = "",
        model: str = "",
        api_key: str = "",
        timeout_s: float = 60.0,
        max_retries: int = 3,
        retry_backoff_s: float = 0.5,
    ):
        self.base_url = (base_url or os.environ.get("ACDC_VLM_BASE_URL", "")).rstrip("/")
        self.model = model or os.environ.get("ACDC_VLM_MODEL", "")
        self.api_key = api_key or os.environ.get("ACDC_VLM_API_KEY", "")
        if not self.base_url or not self.model:
            raise AcdcInputError(
                "the VLM oracle needs a base URL and a model: set refinement.oracle.vlm_base_url and "
                "refinement.oracle.vlm_model (or ACDC_VLM_BASE_URL / ACDC_VLM_MODEL), e.g. "
                "http://127.0.0.1:11434/v1 for Ollama"
            )
        if max_retries < 0:
            raise AcdcInputError(f"refinement.oracle.vlm_max_retries must be >= 0, got {max_retries}")
        self.endpoint = ChatEndpoint(self.base_url, self.model, self.api_key, timeout_s, max_retries, retry_backoff_s)

    def prefer(self, a: View, b: View, description: str) -> int:
        messages = [
            {
                "role": "user",
                "content": [
                    {"type": "text", "text": VLM_PROMPT.format(description=description)},
                    {"type": "text", "text": "Image 1:"},
                    {"type": "image_url", "image_url": {"url": image_data_url(a.color)}},
                    {"type": "text", "text": "Image 2:"},
                    {"type": "image_url", "image_url": {"url": image_data_url(b.color)}},
                ],
            }
        ]
        return self.endpoint.ask(messages, parse_vlm_answer, lambda last: (
            f"the VLM oracle at {self.base_url} (model {self.model!r}) gave no valid preference after "
            f"{self.endpoint.max_retries + 1} attempts: {last}; check the endpoint, model and key, or choose "
            "refinement.oracle.kind: description"
        ))
