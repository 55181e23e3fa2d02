"""The frozen EfficientNet-Lite0 image embedding used by the reference oracle."""

import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError


@pytest.fixture(scope="module")
def embedder():
    pytest.importorskip("efficientnet_lite_pytorch")
    from acdc_drake.refinement.embedding import EfficientNetImageEmbedder

    return EfficientNetImageEmbedder(num_threads=1)


def test_unit_vectors_and_similarity_order(embedder):
    rng = np.random.default_rng(0)
    base = (rng.uniform(0, 255, (8, 8, 3))).astype(np.uint8).repeat(30, 0).repeat(40, 1)  # 240 x 320 blocks
    shifted = np.roll(base, 20, axis=1)
    other = np.full_like(base, 90)
    other[::2] = 200  # stripes
    e = embedder.embed_images([base, shifted, other, base])
    assert e.shape == (4, 1280)
    assert np.allclose(np.linalg.norm(e, axis=1), 1.0, atol=1e-5)
    assert e[0] @ e[3] == pytest.approx(1.0, abs=1e-5)
    assert e[0] @ e[1] > e[0] @ e[2]


def test_rejects_non_uint8_images(embedder):
    with pytest.raises(AcdcInputError, match="uint8"):
        embedder.embed_images([np.zeros((10, 10, 3), np.float32)])
