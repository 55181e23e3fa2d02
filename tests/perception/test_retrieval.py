import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.perception.retrieval import (
    FrameRetriever,
    cosine_similarities,
    embed_frames_cached,
    make_frame_retrieval_system,
    scan_cache_key,
    top_k_indices,
)


class CountingEncoder:
    """A stand-in encoder: embeds an image by its mean colour, a text by the
    colour it names; counts image calls to observe the cache."""

    dim = 3
    COLOURS = {"red": [1, 0, 0], "green": [0, 1, 0], "blue": [0, 0, 1]}

    def __init__(self, version="v1"):
        self.version = version
        self.image_calls = 0

    def identity(self):
        return f"counting:{self.version}"

    def embed_images(self, images):
        self.image_calls += 1
        e = np.array([im.reshape(-1, 3).mean(0) for im in images], np.float32) + 1e-3
        return e / np.linalg.norm(e, axis=1, keepdims=True)

    def embed_texts(self, texts):
        e = np.array([self.COLOURS[t] for t in texts], np.float32)
        return e / np.linalg.norm(e, axis=1, keepdims=True)


def _frames():
    out = []
    for c in ([200, 0, 0], [0, 200, 0], [0, 0, 200], [150, 20, 20], [20, 20, 150]):
        out.append(np.full((16, 16, 3), c, np.uint8))
    return out


def test_top_k_and_poses(tmp_path, monkeypatch):
    monkeypatch.setenv("ACDC_CACHE_DIR", str(tmp_path))
    poses = [f"pose{i}" for i in range(5)]
    r = FrameRetriever(CountingEncoder(), _frames(), poses)
    sets = r.retrieve(["red", "blue"], k=2)
    assert [f.index for f in sets[0].frames] == [0, 3]
    assert [f.index for f in sets[1].frames] == [2, 4]
    assert sets[0].frames[0].X_WC == "pose0"
    assert sets[0].frames[0].similarity >= sets[0].frames[1].similarity
    # k larger than the scan returns every frame, best first.
    assert len(r.retrieve(["green"], k=10)[0].frames) == 5
    with pytest.raises(AcdcInputError, match="top_k"):
        r.retrieve(["red"], k=0)
    with pytest.raises(AcdcInputError, match="no texts"):
        r.retrieve([])
    with pytest.raises(AcdcInputError, match="one pose per frame"):
        FrameRetriever(CountingEncoder(), _frames(), poses[:2])


def test_similarity_helpers():
    t = np.eye(3, dtype=np.float32)[:2]
    f = np.eye(3, dtype=np.float32)
    np.testing.assert_array_equal(cosine_similarities(t, f), t)
    np.testing.assert_array_equal(top_k_indices(np.array([[0.1, 0.5, 0.5, 0.2]]), 3), [[1, 2, 3]])
    with pytest.raises(ValueError):
        cosine_similarities(t, np.eye(4))


def test_cache_hit_and_invalidation(tmp_path):
    frames = _frames()
    enc = CountingEncoder("v1")
    a = embed_frames_cached(enc, frames, root=tmp_path)
    b = embed_frames_cached(enc, frames, root=tmp_path)
    assert enc.image_calls == 1  # second call read the cache
    np.testing.assert_array_equal(a, b)
    changed = [f.copy() for f in frames]
    changed[2][0, 0, 0] = 1  # one pixel
    embed_frames_cached(enc, changed, root=tmp_path)
    assert enc.image_calls == 2
    enc2 = CountingEncoder("v2")  # another encoder identity
    embed_frames_cached(enc2, frames, root=tmp_path)
    assert enc2.image_calls == 1
    assert scan_cache_key("x", frames) != scan_cache_key("x", frames[:-1])
    # A corrupt entry is recomputed, not trusted.
    for p in tmp_path.glob("*.npy"):
        p.write_bytes(b"garbage")
    embed_frames_cached(enc, frames, root=tmp_path)
    assert enc.image_calls == 3
    embed_frames_cached(enc, frames, enabled=False, root=tmp_path)
    assert enc.image_calls == 4


def test_cache_key_follows_trained_heads(random_heads_dir, tmp_path):
    import shutil

    import torch

    from acdc_drake.perception.lit import HEADS_FILE, LitEncoder, load_heads, save_heads

    a = LitEncoder(random_heads_dir / HEADS_FILE)
    heads, meta = load_heads(random_heads_dir / HEADS_FILE)
    with torch.no_grad():
        heads.text.net[0].weight.add_(0.1)
    save_heads(heads, tmp_path / HEADS_FILE, meta)
    b = LitEncoder(tmp_path / HEADS_FILE)
    assert a.identity() != b.identity()
    shutil.copy(random_heads_dir / HEADS_FILE, tmp_path / "copy.pt")
    assert LitEncoder(tmp_path / "copy.pt").identity() == a.identity()


def test_frame_retrieval_system(tmp_path, monkeypatch):
    monkeypatch.setenv("ACDC_CACHE_DIR", str(tmp_path))
    r = FrameRetriever(CountingEncoder(), _frames(), [f"pose{i}" for i in range(5)])
    system = make_frame_retrieval_system(r, k=1)
    context = system.CreateDefaultContext()
    system.get_input_port(0).FixValue(context, ["green"])
    out = system.get_output_port(0).Eval(context)
    assert len(out) == 1 and out[0].frames[0].index == 1 and out[0].frames[0].X_WC == "pose1"


def test_background_scan_embedding_fills_the_cache_the_retriever_reads(tmp_path, monkeypatch):
    """The scan's frames embedded by a second process land in the cache
    under the key the retriever computes, with the values it would compute."""
    import cv2

    from acdc_drake.perception.backends import make_encoder
    from acdc_drake.perception.config import PerceptionConfig
    from acdc_drake.perception.retrieval import BackgroundScanEmbedding, LazyFrames, embed_frames_cached, scan_embedding_key
    from acdc_drake.reconstruction.sequence import ScanSequence

    monkeypatch.setenv("ACDC_CACHE_DIR", str(tmp_path / "cache"))
    rng = np.random.default_rng(0)
    (tmp_path / "img").mkdir()
    names = []
    for i in range(3):
        cv2.imwrite(str(tmp_path / "img" / f"{i:05d}.jpg"), rng.integers(0, 255, (48, 64, 3), np.uint8))
        names.append(f"{i:05d}.jpg")
    sequence = ScanSequence(name="tiny", image_dir=tmp_path / "img", image_names=names, K=np.eye(3), width=64,
                            height=48, rate_hz=10.0, odometry=np.tile(np.eye(4), (2, 1, 1)))
    config = PerceptionConfig(num_threads=1)
    job = BackgroundScanEmbedding(config, sequence)
    job._process.join(300)
    assert job._process.exitcode == 0
    entries = list((tmp_path / "cache" / "embeddings").glob("*.npy"))
    assert len(entries) == 1
    encoder = make_encoder(config)
    frames = [sequence.read_color(i) for i in range(3)]
    direct = encoder.embed_images(frames)
    assert np.array_equal(np.load(entries[0]), direct.astype(np.float32))
    # The retriever's lookup reads that entry (same key) without decoding a frame.
    def no_decoding(i):
        raise AssertionError("a cached scan's frames were decoded")

    key = scan_embedding_key(sequence)
    read = embed_frames_cached(encoder, LazyFrames(no_decoding, 3), key=key)
    assert np.array_equal(read, np.load(entries[0]))
    assert len(list((tmp_path / "cache" / "embeddings").glob("*.npy"))) == 1
    # A scan whose frames differ has another key.
    (tmp_path / "img" / "00001.jpg").write_bytes((tmp_path / "img" / "00000.jpg").read_bytes())
    assert scan_embedding_key(sequence) != key
    job.stop()
