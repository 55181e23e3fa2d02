import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.perception.backends import make_encoder
from acdc_drake.perception.config import PerceptionConfig
from acdc_drake.perception.encoder import ImageTextEncoder
from acdc_drake.perception.lit import HEADS_FILE, REPO_ROOT, LitEncoder, load_heads, save_heads


@pytest.fixture(scope="module")
def encoder(random_heads_dir):
    return make_encoder(PerceptionConfig(lit_heads_dir=str(random_heads_dir)))


def test_shapes_and_unit_norm(encoder, synthetic_images):
    assert isinstance(encoder, ImageTextEncoder)
    img = encoder.embed_images(synthetic_images)
    txt = encoder.embed_texts(["the kitchen", "a television on the wall"])
    assert img.shape == (len(synthetic_images), encoder.dim) and img.dtype == np.float32
    assert txt.shape == (2, encoder.dim)
    np.testing.assert_allclose(np.linalg.norm(img, axis=1), 1.0, atol=1e-5)
    np.testing.assert_allclose(np.linalg.norm(txt, axis=1), 1.0, atol=1e-5)
    # Different images give different embeddings.
    assert np.abs(img[0] - img[1]).max() > 1e-3


def test_deterministic_and_batch_independent(encoder, synthetic_images):
    a = encoder.embed_images(synthetic_images)
    b = encoder.embed_images(synthetic_images[::-1])[::-1]
    c = np.concatenate([encoder.embed_images([im]) for im in synthetic_images])
    np.testing.assert_allclose(a, b, atol=2e-3)
    np.testing.assert_allclose(a, c, atol=2e-3)
    np.testing.assert_array_equal(encoder.embed_texts(["a sofa"]), encoder.embed_texts(["a sofa"]))


def test_full_resolution_frames(encoder):
    frame = np.zeros((480, 640, 3), np.uint8)
    frame[:, 320:] = 200
    e = encoder.embed_images([frame, frame[:, ::-1].copy()])
    assert e.shape == (2, encoder.dim)
    assert np.abs(e[0] - e[1]).max() > 1e-4  # left/right pooling sees the flip


def test_bad_inputs_raise_clear_errors(encoder):
    with pytest.raises(AcdcInputError, match="no images"):
        encoder.embed_images([])
    with pytest.raises(AcdcInputError, match=r"\(H, W, 3\)"):
        encoder.embed_images([np.zeros((64, 64, 4), np.uint8)])
    with pytest.raises(AcdcInputError, match=r"\(H, W, 3\)"):
        encoder.embed_images([np.zeros((64, 64), np.uint8)])
    with pytest.raises(AcdcInputError, match="uint8"):
        encoder.embed_images([np.zeros((64, 64, 3), np.float32)])
    with pytest.raises(AcdcInputError, match="no texts"):
        encoder.embed_texts([])
    with pytest.raises(AcdcInputError, match="non-empty"):
        encoder.embed_texts(["ok", "  "])
    with pytest.raises(AcdcInputError, match="list of strings"):
        encoder.embed_texts("the kitchen")


def test_heads_round_trip(random_heads_dir, tmp_path, synthetic_images):
    import torch

    heads, meta = load_heads(random_heads_dir / HEADS_FILE)
    save_heads(heads, tmp_path / HEADS_FILE, meta)
    again, meta2 = load_heads(tmp_path / HEADS_FILE)
    assert meta2 == meta
    for (k, v), (k2, v2) in zip(heads.state_dict().items(), again.state_dict().items()):
        assert k == k2
        torch.testing.assert_close(v, v2)
    a = LitEncoder(random_heads_dir / HEADS_FILE)
    b = LitEncoder(tmp_path / HEADS_FILE)
    np.testing.assert_allclose(a.embed_texts(["a bed"]), b.embed_texts(["a bed"]), atol=1e-6)
    assert a.identity() == b.identity()  # same bytes, same identity


def test_missing_or_corrupt_heads(tmp_path):
    with pytest.raises(AcdcInputError, match="train-encoder"):
        make_encoder(PerceptionConfig(lit_heads_dir=str(tmp_path)))
    (tmp_path / HEADS_FILE).write_bytes(b"not a torch file")
    with pytest.raises(AcdcInputError, match="could not be read"):
        make_encoder(PerceptionConfig(lit_heads_dir=str(tmp_path)))
    with pytest.raises(AcdcInputError, match="unknown backend"):
        make_encoder(PerceptionConfig(encoder="nope"))


def test_committed_heads_load():
    path = REPO_ROOT / "models" / "encoder" / HEADS_FILE
    if not path.exists():
        pytest.skip("no trained heads committed yet (run `acdc train-encoder`)")
    enc = make_encoder(PerceptionConfig())
    assert path.stat().st_size < 8e6
    t = enc.embed_texts(["the kitchen", "a sofa"])
    assert t.shape == (2, enc.dim)
    np.testing.assert_allclose(np.linalg.norm(t, axis=1), 1.0, atol=1e-5)


def test_auto_precision_is_bfloat16_only_where_the_cpu_has_it(monkeypatch, random_heads_dir):
    from acdc_drake.perception import lit

    monkeypatch.setattr(lit, "native_bfloat16", lambda: False)
    assert lit.resolve_tower_dtype("auto") == "float32"
    assert lit.LitEncoder(random_heads_dir / lit.HEADS_FILE, "auto").identity().endswith(":float32")
    monkeypatch.setattr(lit, "native_bfloat16", lambda: True)
    assert lit.resolve_tower_dtype("auto") == "bfloat16"
    assert lit.LitEncoder(random_heads_dir / lit.HEADS_FILE, "auto").identity().endswith(":bfloat16")
    assert lit.resolve_tower_dtype("float32") == "float32"
