"""The knowledge table's sentence embeddings, shipped beside the code.

Embedding the table's few hundred sentences takes seconds on a CPU, and the
prompt check at scenario load must answer before that. The embeddings are
therefore written once to `models/director/knowledge_embeddings.npz`, with
the SHA-256 of the sentences they belong to; a table that has changed since
is embedded afresh (and a test says to rewrite the file):

    python -m acdc_drake.director.knowledge_embeddings
"""

from __future__ import annotations

import hashlib
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from acdc_drake.core.paths import REPO_ROOT

SHIPPED = REPO_ROOT / "models" / "director" / "knowledge_embeddings.npz"


def texts_digest(texts: Sequence[str]) -> str:
    h = hashlib.sha256()
    for t in texts:
        h.update(t.encode("utf-8"))
        h.update(b"\0")
    return h.hexdigest()


def load_shipped(texts: Sequence[str], path: Path = SHIPPED) -> np.ndarray | None:
    """The shipped embeddings of exactly these sentences, or None."""
    try:
        with np.load(path) as data:
            if str(data["texts_sha256"]) != texts_digest(texts):
                return None
            embeddings = np.asarray(data["embeddings"], dtype=np.float32)
    except (OSError, KeyError, ValueError):
        return None
    return embeddings if embeddings.shape[0] == len(texts) else None


def knowledge_embeddings(texts: Sequence[str], embed: Callable[[list[str]], np.ndarray]) -> np.ndarray:
    shipped = load_shipped(texts)
    return shipped if shipped is not None else np.asarray(embed(list(texts)), dtype=np.float32)


def write_shipped(path: Path = SHIPPED) -> Path:
    from acdc_drake.director.knowledge import passages
    from acdc_drake.perception.minilm import shared_encoder

    texts = [p.text for p in passages()]
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp.npz")
    np.savez(tmp, texts_sha256=np.array(texts_digest(texts)), embeddings=shared_encoder().features(texts))
    tmp.replace(path)
    return path


if __name__ == "__main__":
    print(f"wrote {write_shipped()}")
