"""Cinematic priors of the description oracle, on views ray-cast in a box
room (depth from the geometry, no labels): floor area and median depth,
shot types, the height band (a low start ends within it), and config errors."""

import math

import numpy as np
import pytest

from acdc_drake.core.camera import CameraIntrinsics, camera_pose
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.refinement.config import RefinementConfig
from acdc_drake.refinement.oracles import View, horizon_tilt, median_depth, visible_floor_area
from acdc_drake.refinement.refiner import make_oracle, refine_pose, validate_config
from acdc_drake.refinement.spaces import YawPoseSpace

ROOM = (np.array([0.0, 0.0, 0.0]), np.array([6.0, 5.0, 2.6]))  # floor at z = 0


class BoxRoomViews:
    """Depth of an empty 6 x 5 x 2.6 m room by ray casting, at 64 x 48
    with a 90 deg field of view; colour is a flat grey (the encoder below
    ignores it)."""

    def __init__(self, width=64, height=48, fov_deg=90.0, pitch=0.0, roll=0.0):
        self.K = CameraIntrinsics(width, height, fov_deg).K()
        self.width, self.height, self.pitch, self.roll = width, height, pitch, roll

    def render(self, pose):
        X_WC = camera_pose(float(pose[0]), float(pose[1]), float(pose[2]), float(pose[3]), self.pitch, self.roll)
        R, p = X_WC.rotation().matrix(), X_WC.translation()
        v, u = np.mgrid[0 : self.height, 0 : self.width] + 0.5
        rays_C = np.stack([(u - self.K[0, 2]) / self.K[0, 0], (v - self.K[1, 2]) / self.K[1, 1], np.ones_like(u)])
        rays_W = np.einsum("ij,jhw->ihw", R, rays_C)
        lo, hi = ROOM
        t = np.full(u.shape, np.inf)
        for axis in range(3):
            d = rays_W[axis]
            with np.errstate(divide="ignore", invalid="ignore"):
                for bound in (lo[axis], hi[axis]):
                    s = (bound - p[axis]) / d
                    t = np.where((s > 1e-9) & (s < t), s, t)
        # t is along rays with unit camera-z component: the depth image itself.
        return View(np.full((self.height, self.width, 3), 128, np.uint8), t.astype(np.float32),
                    np.asarray(pose, float).copy(), K=self.K, R_WC=R)


class ConstantEncoder:
    """Every image and text embeds to the same unit vector: the text score
    is a constant, so only the priors decide."""

    def embed_images(self, images):
        return np.tile([1.0, 0.0], (len(images), 1))

    def embed_texts(self, texts):
        return np.tile([1.0, 0.0], (len(texts), 1))


def oracle_config(**kw):
    c = RefinementConfig(iterations=40, progress=False)
    for k, v in kw.items():
        setattr(c.oracle, k, v)
    return c


def test_floor_area_and_depth_from_the_depth_image():
    views = BoxRoomViews()
    corner = views.render([0.5, 0.5, 1.3, math.atan2(4.5, 5.5)])  # from a corner, looking across
    wall = views.render([5.5, 2.5, 1.3, 0.0])  # 0.5 m from a wall, facing it
    a_corner, a_wall = visible_floor_area(corner), visible_floor_area(wall)
    assert a_corner > 8.0 and a_wall < 1.0, (a_corner, a_wall)
    assert a_corner <= 30.0 + 1e-9  # never more than the room's floor
    assert median_depth(corner) > 3.0 > 0.6 > median_depth(wall)
    # Without depth there is nothing to measure.
    assert visible_floor_area(View(corner.color)) is None and median_depth(View(corner.color)) is None


def test_horizon_tilt_is_the_roll():
    assert horizon_tilt(BoxRoomViews().render([3, 2.5, 1.3, 0.4])) == pytest.approx(0.0, abs=1e-9)
    assert horizon_tilt(BoxRoomViews(roll=0.2).render([3, 2.5, 1.3, 0.4])) == pytest.approx(0.2, abs=1e-6)
    assert horizon_tilt(BoxRoomViews(pitch=0.3).render([3, 2.5, 1.3, 0.4])) == pytest.approx(0.0, abs=1e-6)


def test_wide_shots_prefer_the_view_across_the_room_close_shots_do_not_score_it():
    oracle = make_oracle(oracle_config(), encoder=ConstantEncoder())
    views = BoxRoomViews()
    across = views.render([0.5, 0.5, 1.3, math.atan2(4.5, 5.5)])
    at_wall = views.render([4.5, 2.5, 1.3, 0.0])  # 1.5 m from the wall: not "near", just a dull view
    wide = oracle.for_shot("establishing")
    assert wide.prefer(at_wall, across, "the living room") == 1
    assert oracle.for_shot("").priors is wide.priors  # no shot type: establishing
    assert oracle.for_shot("no such type").priors is wide.priors
    close = oracle.for_shot("close")
    t = close.terms(across, "the sofa")
    assert "floor_area_m2" not in t and "center" in t
    assert "center" not in wide.terms(across, "the living room")  # wide shots skip the centre crop


def test_shot_height_band_overrides_eye_level():
    c = oracle_config(shot_height_bands_m={"top_down": [1.9, 2.4]})
    oracle = make_oracle(c, encoder=ConstantEncoder())
    assert oracle.for_shot("top_down").eye_level_band_m == (1.9, 2.4)
    assert oracle.for_shot("establishing").eye_level_band_m == (1.0, 1.7)


@pytest.mark.parametrize("shot,band", [("establishing", (1.0, 1.7)), ("top_down", (1.8, 2.3))])
def test_a_low_start_ends_within_the_shot_band(shot, band):
    # The camera starts 0.5 m above the floor; the height term alone (the
    # text score is constant) must lift it into the shot's band.
    c = oracle_config()
    c.iterations, c.max_offset_m, c.z_max_m = 60, 0.0, 2.5
    oracle = make_oracle(c, encoder=ConstantEncoder())
    heights = []
    for seed in range(3):
        c.seed = seed
        res = refine_pose(np.array([3.0, 2.5, 0.5, 0.3]), "the living room", BoxRoomViews(), oracle, c,
                          shot_type=shot)
        heights.append(res.refined[2])
    assert all(band[0] - 1e-9 <= h <= band[1] + 1e-9 for h in heights), heights


@pytest.mark.parametrize(
    "field,value,match",
    [
        ("floor_weight", -0.1, "oracle.floor_weight"),
        ("floor_area_ref_m2", 0.0, "oracle.floor_area_ref_m2"),
        ("depth_weight", -1.0, "oracle.depth_weight"),
        ("depth_ref_m", -2.0, "oracle.depth_ref_m"),
        ("level_weight", -1.0, "oracle.level_weight"),
        ("default_shot_type", " ", "oracle.default_shot_type"),
        ("close_shot_types", ["establishing"], "oracle.close_shot_types"),
        ("shot_height_bands_m", {"top_down": [2.3, 1.8]}, "oracle.shot_height_bands_m.top_down"),
        ("shot_height_bands_m", {"low_angle": [0.5]}, "oracle.shot_height_bands_m.low_angle"),
    ],
)
def test_bad_prior_config_names_the_field(field, value, match):
    with pytest.raises(AcdcInputError, match=match):
        validate_config(oracle_config(**{field: value}))
