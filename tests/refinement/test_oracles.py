"""Oracles: description, reference view, noise wrapper, VLM over HTTP."""


import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.refinement.oracles import (
    DescriptionOracle,
    NoisyOracle,
    ReferenceViewOracle,
    View,
    VlmOracle,
    flat_fraction,
    near_fraction,
    parse_vlm_answer,
)


class ColourEncoder:
    """Fake image-text encoder: images embed as their mean colour, texts as
    the colour they name."""

    dim = 3
    COLOURS = {"red": [1, 0, 0], "green": [0, 1, 0], "blue": [0, 0, 1]}

    def embed_images(self, images):
        e = np.array([np.asarray(im, float).reshape(-1, 3).mean(0) + 1e-6 for im in images])
        return e / np.linalg.norm(e, axis=1, keepdims=True)

    def embed_texts(self, texts):
        e = np.array([[self.COLOURS.get(w, [0, 0, 0]) for w in t.split() if w in self.COLOURS][0] for t in texts], float)
        return e / np.linalg.norm(e, axis=1, keepdims=True)


def noisy_image(rgb, rng, h=48, w=64):
    img = np.clip(np.array(rgb, float)[None, None] + rng.normal(0, 20, (h, w, 3)), 0, 255)
    return img.astype(np.uint8)


def test_description_oracle_prefers_the_matching_view():
    rng = np.random.default_rng(0)
    red, blue = View(noisy_image([200, 30, 30], rng)), View(noisy_image([30, 30, 200], rng))
    o = DescriptionOracle(ColourEncoder())
    assert o.prefer(red, blue, "the red sofa") == 0
    assert o.prefer(red, blue, "the blue wall") == 1


def test_subject_cut_off_at_the_border_loses_to_a_centred_one():
    rng = np.random.default_rng(1)
    centred = noisy_image([30, 30, 200], rng)
    centred[12:36, 16:48] = [200, 30, 30]
    edge = noisy_image([30, 30, 200], rng)
    edge[:, :8] = [200, 30, 30]  # a sliver of the red subject at the border
    edge[:24, :32] = [200, 30, 30]
    o = DescriptionOracle(ColourEncoder(), center_weight=1.0)
    assert o.terms(View(centred), "red")["center"] > o.terms(View(edge), "red")["center"]


def test_facing_a_wall_up_close_is_penalised():
    rng = np.random.default_rng(2)
    img = noisy_image([200, 30, 30], rng)
    far = View(img, np.full(img.shape[:2], 3.0, np.float32))
    close = View(img.copy(), np.full(img.shape[:2], 0.2, np.float32))
    assert near_fraction(close.depth, 0.5) == 1.0 and near_fraction(far.depth, 0.5) == 0.0
    assert DescriptionOracle(ColourEncoder()).prefer(close, far, "red") == 1
    blank = np.full((48, 64, 3), 128, np.uint8)
    assert flat_fraction(blank) == 1.0 and flat_fraction(img) < 0.1


def test_empty_description_is_an_input_error():
    with pytest.raises(AcdcInputError, match="description"):
        DescriptionOracle(ColourEncoder()).score(View(np.zeros((8, 8, 3), np.uint8)), "  ")


def test_reference_view_oracle_prefers_the_closer_embedding():
    rng = np.random.default_rng(3)
    target = noisy_image([200, 100, 30], rng)
    o = ReferenceViewOracle(ColourEncoder(), target)
    near, far = View(noisy_image([190, 110, 40], rng)), View(noisy_image([30, 100, 200], rng))
    assert o.similarity(near) > 0.99 > o.similarity(far)
    assert o.prefer(far, near) == 1 and o.prefer(near, far) == 0


def test_noisy_oracle_is_seeded_and_follows_bradley_terry():
    class Fixed:
        def score(self, view, description):
            return float(view.pose[0])

        def prefer(self, a, b, description):
            return int(self.score(b, description) > self.score(a, description))

    a, b = View(None, None, np.array([0.0])), View(None, None, np.array([0.1]))
    answers1 = [NoisyOracle(Fixed(), 0.1, seed=7).prefer(a, b, "") for _ in range(1)]
    n1 = NoisyOracle(Fixed(), 0.1, seed=7)
    n2 = NoisyOracle(Fixed(), 0.1, seed=7)
    s1 = [n1.prefer(a, b, "") for _ in range(4000)]
    s2 = [n2.prefer(a, b, "") for _ in range(4000)]
    assert s1 == s2 and answers1[0] == s1[0]
    # P(b) = sigmoid(0.1 / 0.1) = 0.731
    assert np.mean(s1) == pytest.approx(1 / (1 + np.exp(-1.0)), abs=0.025)


# --- VLM over a local HTTP server ---------------------------------------------


def views():
    rng = np.random.default_rng(0)
    return View(noisy_image([200, 0, 0], rng, 24, 32)), View(noisy_image([0, 0, 200], rng, 24, 32))


def test_vlm_oracle_sends_images_and_reads_json(chat_stub):
    chat_stub.answers = [(200, 'Sure! ```json\n{"preferred": 2, "reason": "the sofa is framed"}\n```')]
    o = VlmOracle(chat_stub.url, "test-model", "secret", timeout_s=5, max_retries=0)
    assert o.prefer(*views(), "the living room sofa") == 1
    path, auth, body = chat_stub.requests[0]
    assert path == "/v1/chat/completions" and auth == "Bearer secret" and body["model"] == "test-model"
    parts = body["messages"][0]["content"]
    urls = [p["image_url"]["url"] for p in parts if p["type"] == "image_url"]
    assert len(urls) == 2 and all(u.startswith("data:image/png;base64,") for u in urls)
    assert "living room sofa" in parts[0]["text"]


def test_vlm_oracle_retries_invalid_answers(chat_stub):
    chat_stub.answers = [(200, "I like the first one"), (500, "oops"), (200, '{"preferred": "1"}')]
    o = VlmOracle(chat_stub.url, "m", timeout_s=5, max_retries=3, retry_backoff_s=0.0)
    assert o.prefer(*views(), "x") == 0
    assert len(chat_stub.requests) == 3


def test_vlm_oracle_gives_a_clear_error_when_answers_stay_invalid(chat_stub):
    chat_stub.answers = [(200, '{"preferred": 3}')] * 3
    o = VlmOracle(chat_stub.url, "m", timeout_s=5, max_retries=2, retry_backoff_s=0.0)
    with pytest.raises(AcdcInputError, match="no valid preference after 3 attempts"):
        o.prefer(*views(), "x")


def test_vlm_oracle_needs_an_endpoint(monkeypatch):
    monkeypatch.delenv("ACDC_VLM_BASE_URL", raising=False)
    monkeypatch.delenv("ACDC_VLM_MODEL", raising=False)
    with pytest.raises(AcdcInputError, match="vlm_base_url"):
        VlmOracle()


def test_vlm_oracle_times_out_on_a_silent_server():
    import socket

    silent = socket.socket()
    silent.bind(("127.0.0.1", 0))
    silent.listen(1)  # accepts the connection, never answers
    try:
        o = VlmOracle(f"http://127.0.0.1:{silent.getsockname()[1]}/v1", "m", timeout_s=0.3, max_retries=1, retry_backoff_s=0.0)
        with pytest.raises(AcdcInputError, match="no answer"):
            o.prefer(*views(), "x")
    finally:
        silent.close()


@pytest.mark.parametrize("text", ['{"preferred": 0}', '{"choice": 1}', "[1]", '{"preferred": true}'])
def test_parse_rejects_malformed_answers(text):
    with pytest.raises(ValueError):
        parse_vlm_answer(text)


# --- camera height above the visible floor -----------------------------------


def floor_view(height_m, yaw=0.3, pitch=0.0, w=64, h=48, wall_m=6.0):
    """Depth of a level floor `height_m` below the camera (a wall `wall_m`
    ahead where the floor is farther), cast ray by ray."""
    from acdc_drake.core.camera import CameraIntrinsics, camera_rotation

    K = CameraIntrinsics(w, h, 90.0).K()
    R = camera_rotation(yaw, pitch)
    v, u = np.mgrid[0:h, 0:w]
    rays_C = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u, dtype=float)])
    down = -(np.tensordot(R, rays_C, axes=1))[2]  # drop per unit z-depth
    depth = np.where(down > 0, height_m / np.where(down > 0, down, 1.0), np.inf)
    depth = np.minimum(depth, wall_m)
    return View(np.full((h, w, 3), 120, np.uint8), depth.astype(np.float32), K=K, R_WC=R)


@pytest.mark.parametrize("height,pitch", [(1.3, 0.0), (0.5, 0.0), (2.1, 0.0), (1.3, -0.25), (0.8, 0.2)])
def test_height_above_floor_from_depth_and_attitude(height, pitch):
    from acdc_drake.refinement.oracles import height_above_floor

    assert height_above_floor(floor_view(height, pitch=pitch)) == pytest.approx(height, abs=0.02)


def test_height_is_unknown_without_depth_or_camera():
    from acdc_drake.refinement.oracles import height_above_floor, height_outside_band

    v = floor_view(1.3)
    assert height_above_floor(View(v.color, None, K=v.K, R_WC=v.R_WC)) is None
    assert height_above_floor(View(v.color, v.depth)) is None
    assert height_outside_band(None, 1.0, 1.7) == 0.0
    assert height_outside_band(0.4, 1.0, 1.7) == pytest.approx(0.6)
    assert height_outside_band(2.0, 1.0, 1.7) == pytest.approx(0.3)


def test_description_oracle_prefers_eye_level_to_a_low_or_high_camera():
    o = DescriptionOracle(ColourEncoder(), height_weight=0.5, eye_level_band_m=(1.0, 1.7))
    eye, low, high, also_eye = floor_view(1.3), floor_view(0.5), floor_view(2.2), floor_view(1.6)
    assert o.prefer(low, eye, "the red sofa") == 1
    assert o.prefer(eye, high, "the red sofa") == 0
    assert o.terms(eye, "red")["height_off"] == 0.0 == o.terms(also_eye, "red")["height_off"]
    assert o.score(low, "red") == pytest.approx(o.score(eye, "red") - 0.5 * 0.5, abs=0.02)
    # weight 0 leaves the term out
    assert "height_off" not in DescriptionOracle(ColourEncoder()).terms(low, "red")


def test_bad_height_settings_are_clear_errors():
    with pytest.raises(AcdcInputError, match="height_weight"):
        DescriptionOracle(ColourEncoder(), height_weight=-1.0)
    with pytest.raises(AcdcInputError, match="eye_level_min_m"):
        DescriptionOracle(ColourEncoder(), height_weight=0.5, eye_level_band_m=(1.7, 1.0))


def test_supersampled_views_average_blocks_and_keep_the_view_camera():
    from acdc_drake.core.camera import CameraIntrinsics
    from acdc_drake.refinement.refiner import RendererViews, area_downsample
    from acdc_drake.refinement.spaces import YawPoseSpace

    class CheckerRenderer:
        intrinsics = CameraIntrinsics(8, 6, 90.0)

        def render_color(self, X_WC):
            img = np.zeros((6, 8, 3), np.uint8)
            img[::2, ::2] = 200  # one bright pixel per 2 x 2 block
            return img

        def render_depth(self, X_WC, intrinsics=None):
            size = intrinsics or self.intrinsics
            return np.arange(size.width * size.height, dtype=np.float32).reshape(size.height, size.width)

    v = RendererViews(CheckerRenderer(), YawPoseSpace(), supersample=2).render(np.array([0, 0, 1.0, 0.0]))
    assert v.color.shape == (3, 4, 3) and np.all(v.color == 50)
    # Depth is rendered at the view's size, not subsampled from the colour's.
    assert v.depth.shape == (3, 4) and np.array_equal(v.depth, np.arange(12, dtype=np.float32).reshape(3, 4))
    assert np.allclose(v.K, CameraIntrinsics(4, 3, 90.0).K())
    assert v.R_WC.shape == (3, 3)
    assert np.array_equal(area_downsample(v.color, 4, 3), v.color)
    with pytest.raises(AcdcInputError, match="render_supersample"):
        RendererViews(CheckerRenderer(), YawPoseSpace(), supersample=0)


def test_make_views_renders_at_the_supersampled_size_and_reports_the_view_size():
    from acdc_drake.core.camera import CameraIntrinsics
    from acdc_drake.refinement.config import RefinementConfig
    from acdc_drake.refinement.refiner import make_views
    from acdc_drake.refinement.spaces import YawPoseSpace

    asked = []

    class SizedRenderer:
        def __init__(self, intrinsics):
            asked.append(intrinsics)
            self.intrinsics = intrinsics

        def render_color(self, X_WC):
            return np.full((self.intrinsics.height, self.intrinsics.width, 3), 90, np.uint8)

        def render_depth(self, X_WC, intrinsics=None):
            size = intrinsics or self.intrinsics
            return np.ones((size.height, size.width), np.float32)

    config = RefinementConfig(render_supersample=3)
    views = make_views(config, SizedRenderer, 40, 30, 90.0, YawPoseSpace())
    assert (asked[0].width, asked[0].height) == (120, 90)
    v = views.render(np.array([0, 0, 1.0, 0.0]))
    assert v.color.shape == (30, 40, 3) and v.depth.shape == (30, 40)
    assert np.allclose(v.K, CameraIntrinsics(40, 30, 90.0).K())
    assert make_views(config, SizedRenderer, 40, 30, 90.0, YawPoseSpace(), with_depth=False).render(
        np.array([0, 0, 1.0, 0.0])).depth is None
    # A fractional factor renders at the rounded size and averages it down
    # to the view's exact size; depth comes at the view's size.
    asked.clear()
    v = make_views(RefinementConfig(render_supersample=1.5), SizedRenderer, 40, 30, 90.0, YawPoseSpace()).render(
        np.array([0, 0, 1.0, 0.0]))
    assert (asked[0].width, asked[0].height) == (60, 45)
    assert v.color.shape == (30, 40, 3) and np.all(v.color == 90) and v.depth.shape == (30, 40)
    assert np.allclose(v.K, CameraIntrinsics(40, 30, 90.0).K())
