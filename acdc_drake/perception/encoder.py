"""The image-text encoder interface and the input checks every backend shares.

Every backend maps images and texts into one space of unit vectors, so that
the cosine similarity of a description and a frame is a dot product.
"""

from __future__ import annotations

from typing import Protocol, Sequence, runtime_checkable

import numpy as np

from acdc_drake.core.errors import AcdcInputError

BACKENDS = ("lit", "open_clip", "hf")


@runtime_checkable
class ImageTextEncoder(Protocol):
    """Embeds images and texts in one space of unit-norm vectors."""

    #: Width of the embedding.
    dim: int

    def embed_images(self, images: Sequence[np.ndarray]) -> np.ndarray:
        """(N, dim) float32 unit vectors of N (H, W, 3) uint8 RGB images."""
        ...

    def embed_texts(self, texts: Sequence[str]) -> np.ndarray:
        """(N, dim) float32 unit vectors of N non-empty strings."""
        ...

    def identity(self) -> str:
        """A string that changes whenever the embeddings would change
        (backend, weights, preprocessing); keys the embedding cache."""
        ...


def check_images(images, what: str = "images") -> list[np.ndarray]:
    """Validate a list of RGB uint8 images; raise a clear error otherwise."""
    if isinstance(images, np.ndarray) and images.ndim == 4:
        images = list(images)
    if images is None or len(images) == 0:
        raise AcdcInputError(f"{what}: got no images; pass at least one (H, W, 3) uint8 RGB image")
    out = []
    for i, image in enumerate(images):
        a = np.asarray(image)
        if a.ndim != 3 or a.shape[2] != 3 or a.shape[0] < 8 or a.shape[1] < 8:
            raise AcdcInputError(
                f"{what}[{i}]: shape {a.shape} is not an (H, W, 3) RGB image of at least 8x8 pixels; "
                "drop the alpha channel or convert grey images to RGB"
            )
        if a.dtype != np.uint8:
            raise AcdcInputError(f"{what}[{i}]: dtype {a.dtype}, expected uint8 RGB (0-255)")
        out.append(a)
    return out


def check_texts(texts, what: str = "texts") -> list[str]:
    if isinstance(texts, str):
        raise AcdcInputError(f"{what}: expected a list of strings, got one string {texts!r}; wrap it in a list")
    if texts is None or len(texts) == 0:
        raise AcdcInputError(f"{what}: got no texts; pass at least one non-empty description")
    out = []
    for i, t in enumerate(texts):
        if not isinstance(t, str) or not t.strip():
            raise AcdcInputError(f"{what}[{i}]: {t!r} is not a non-empty string; write a description")
        out.append(t.strip())
    return out


def normalize_rows(x: np.ndarray) -> np.ndarray:
    x = np.asarray(x, dtype=np.float32)
    return x / np.maximum(np.linalg.norm(x, axis=1, keepdims=True), 1e-12)


def set_torch_threads(num_threads: int) -> None:
    if num_threads > 0:
        import torch

        torch.set_num_threads(num_threads)
