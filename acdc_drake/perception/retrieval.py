"""Prompt-to-frame retrieval (paper Sec. III-A): for each waypoint
description, the k frames of highest cosine similarity form its candidate
set C_k.

`FrameRetriever` is the pure core; `FrameRetrievalSystem` is its Drake
wrapper.  Frame embeddings of a scan are cached on disk, keyed by the
frames' content and the encoder's identity, so that changing either one
recomputes them.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from pathlib import Path
from collections.abc import Sequence

import numpy as np

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.progress import heartbeat
from acdc_drake.perception.encoder import ImageTextEncoder, check_images, check_texts
from acdc_drake.core.paths import cache_dir


@dataclass
class RetrievedFrame:
    index: int  # index of the frame in the scan
    similarity: float  # cosine similarity to the description
    X_WC: object = None  # the frame's camera pose (RigidTransform), if known


@dataclass
class CandidateSet:
    description: str
    frames: list[RetrievedFrame] = field(default_factory=list)


def cosine_similarities(text_embeddings: np.ndarray, frame_embeddings: np.ndarray) -> np.ndarray:
    """(T, N) cosine similarities of unit-norm embeddings."""
    t = np.asarray(text_embeddings, dtype=np.float32)
    f = np.asarray(frame_embeddings, dtype=np.float32)
    if t.ndim != 2 or f.ndim != 2 or t.shape[1] != f.shape[1]:
        raise ValueError(f"embedding shapes {t.shape} and {f.shape} do not match")
    return t @ f.T


def top_k_indices(similarities: np.ndarray, k: int) -> np.ndarray:
    """(T, min(k, N)) frame indices by decreasing similarity; ties go to
    the earlier frame."""
    if k < 1:
        raise AcdcInputError(f"perception.top_k: {k}; retrieve at least one frame")
    s = np.asarray(similarities)
    k = min(k, s.shape[1])
    return np.argsort(-s, axis=1, kind="stable")[:, :k]


def scan_cache_key(encoder_identity: str, frames: Sequence[np.ndarray]) -> str:
    """Hash of the encoder identity and every frame's shape and pixels."""
    h = hashlib.sha256(encoder_identity.encode())
    for f in frames:
        a = np.ascontiguousarray(f)
        h.update(repr((a.shape, str(a.dtype))).encode())
        h.update(a.tobytes())
    return h.hexdigest()[:24]


def scan_embedding_key(sequence) -> str:
    """What a scan's frame embeddings depend on besides the encoder: the
    scan's content hash (its frames' bytes), so that a cached entry is
    found without decoding a frame."""
    return f"scan:{sequence.name}:{sequence.content_hash()}:{sequence.num_frames}"


class LazyFrames(Sequence):
    """The frames of a scan, decoded when read (`read(i)` gives frame i)."""

    def __init__(self, read, count: int):
        self._read, self._count = read, int(count)

    def __len__(self) -> int:
        return self._count

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self._read(k) for k in range(*i.indices(self._count))]
        if not -self._count <= i < self._count:
            raise IndexError(i)
        return self._read(i % self._count)


def embed_frames_cached(
    encoder: ImageTextEncoder, frames: Sequence[np.ndarray], enabled: bool = True, root: Path | None = None,
    key: str | None = None,
) -> np.ndarray:
    """Frame embeddings, read from or written to
    `cache_dir()/embeddings/<hash>.npy`: the hash of the encoder and `key`
    (`scan_embedding_key`; the frames, a `LazyFrames`, are then decoded
    only to embed them), else of the encoder and every frame's pixels."""
    if not enabled:
        return encoder.embed_images(check_images(frames, "scan frames"))
    from acdc_drake.core.outputs import loaded_or_computed, write_atomically

    if key is None:
        frames = check_images(frames, "scan frames")
        name = scan_cache_key(encoder.identity(), frames)
    else:
        name = hashlib.sha256(f"{encoder.identity()}|{key}".encode()).hexdigest()[:24]
    root = Path(root) if root is not None else cache_dir() / "embeddings"
    path = root / f"{name}.npy"

    def cached():
        try:
            emb = np.load(path) if path.exists() else None
        except Exception:
            return None  # unreadable entry: embed again
        return emb if emb is not None and emb.shape == (len(frames), encoder.dim) else None

    def compute():
        images = check_images(frames, "scan frames")
        with heartbeat("perception", f"embedding {len(images)} scan frames"):
            emb = np.asarray(encoder.embed_images(images), dtype=np.float32)
        write_atomically(path, lambda tmp: np.save(tmp, emb), suffix=".npy")
        return emb

    # One process embeds a scan; another wanting it waits and reads it.
    return loaded_or_computed(path, cached, compute)


class FrameRetriever:
    """The frames of one scan, embedded once, queried by descriptions."""

    def __init__(
        self,
        encoder: ImageTextEncoder,
        frames: Sequence[np.ndarray],
        poses: Sequence | None = None,
        cache: bool = True,
        key: str | None = None,
    ):
        if poses is not None and len(poses) != len(frames):
            raise AcdcInputError(f"scan: {len(frames)} frames but {len(poses)} poses; give one pose per frame")
        self.encoder = encoder
        self.poses = list(poses) if poses is not None else None
        self.frame_embeddings = embed_frames_cached(encoder, frames, enabled=cache, key=key)

    def similarities(self, descriptions: Sequence[str]) -> np.ndarray:
        texts = check_texts(descriptions, "descriptions")
        return cosine_similarities(self.encoder.embed_texts(texts), self.frame_embeddings)

    def retrieve(self, descriptions: Sequence[str], k: int = 3) -> list[CandidateSet]:
        texts = check_texts(descriptions, "descriptions")
        sims = self.similarities(texts)
        out = []
        for j, row in enumerate(top_k_indices(sims, k)):
            frames = [RetrievedFrame(int(i), float(sims[j, i]), self.poses[i] if self.poses else None) for i in row]
            out.append(CandidateSet(texts[j], frames))
        return out


def make_frame_retrieval_system(retriever: FrameRetriever, k: int = 3):
    """A LeafSystem: input port "descriptions" (list[str]) -> output port
    "candidate_sets" (list[CandidateSet]) over the retriever's scan."""
    from pydrake.common.value import AbstractValue
    from pydrake.systems.framework import LeafSystem

    class FrameRetrievalSystem(LeafSystem):
        def __init__(self):
            super().__init__()
            self.DeclareAbstractInputPort("descriptions", AbstractValue.Make(list()))
            self.DeclareAbstractOutputPort(
                "candidate_sets", lambda: AbstractValue.Make(list()), self._calc_candidates
            )

        def _calc_candidates(self, context, output):
            descriptions = self.get_input_port(0).Eval(context)
            output.set_value(retriever.retrieve(descriptions, k) if descriptions else [])

    return FrameRetrievalSystem()


class BackgroundScanEmbedding:
    """A scan's frame embeddings computed into the cache by a second
    process, started while the reconstruction still runs (its mapper uses
    one core), so that retrieval later reads them instead of waiting for
    them.  Whoever asks for the embeddings first takes the entry's lock:
    the retriever waits for this process, or (if it failed or was not yet
    started) embeds on its own; the results are the same either way."""

    def __init__(self, config, sequence):
        import multiprocessing

        ctx = multiprocessing.get_context("spawn")
        self._process = ctx.Process(target=_embed_scan_into_cache, name="scan embedding", daemon=True,
                                    args=(config, sequence))
        self._process.start()

    def stop(self) -> None:
        """Stop the process if it still runs (nothing half-written stays:
        the entry is written to a temporary name and renamed)."""
        if self._process.is_alive():
            self._process.terminate()
        self._process.join(5.0)


def _embed_scan_into_cache(config, sequence) -> None:
    import os
    import signal

    # Ctrl-C reaches the whole process group; the main process stops this one.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # The encoder's threads share the cores with SfM's: waiting threads
    # sleep instead of spinning (set before torch loads; no effect on the
    # values, which keep the configured thread count's arithmetic).
    os.environ["OMP_WAIT_POLICY"] = "PASSIVE"
    from acdc_drake.perception.backends import make_encoder
    from acdc_drake.perception.encoder import set_torch_threads

    set_torch_threads(config.num_threads)
    encoder = make_encoder(config)
    embed_frames_cached(encoder, LazyFrames(sequence.read_color, sequence.num_frames),
                        key=scan_embedding_key(sequence))
