"""The shipped knowledge embeddings belong to the current knowledge table."""

import numpy as np

from acdc_drake.director import knowledge_embeddings as ke
from acdc_drake.director.knowledge import passages


def test_shipped_embeddings_match_the_knowledge_table():
    texts = [p.text for p in passages()]
    shipped = ke.load_shipped(texts)
    assert shipped is not None, (
        "models/director/knowledge_embeddings.npz is missing or was written for another knowledge table; "
        "rewrite it with: python -m acdc_drake.director.knowledge_embeddings")
    assert shipped.shape == (len(texts), 384)
    assert np.allclose(np.linalg.norm(shipped, axis=1), 1.0, atol=1e-4)


def test_a_changed_table_is_embedded_afresh(tmp_path):
    texts = ["a kitchen is for cooking", "a bedroom is for sleeping"]
    calls = []

    def embed(batch):
        calls.append(list(batch))
        return np.eye(2, 384, dtype=np.float32)

    assert ke.load_shipped(texts, path=tmp_path / "none.npz") is None
    out = ke.knowledge_embeddings(texts, embed)
    assert calls == [texts] and out.shape == (2, 384)


def test_a_stale_file_is_not_used(tmp_path):
    path = tmp_path / "k.npz"
    np.savez(path, texts_sha256=np.array(ke.texts_digest(["old sentence"])), embeddings=np.ones((1, 384), np.float32))
    assert ke.load_shipped(["old sentence"], path=path) is not None
    assert ke.load_shipped(["new sentence"], path=path) is None
