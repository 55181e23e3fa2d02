from pathlib import Path

import numpy as np
import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
SHARED = (REPO_ROOT / ".." / "shared").resolve()


@pytest.fixture(scope="session")
def synthetic_images():
    """A few distinct RGB images of different sizes (no renderer needed)."""
    rng = np.random.default_rng(0)
    imgs = []
    for h, w in [(240, 320), (480, 640), (224, 224), (100, 150)]:
        base = rng.integers(0, 255, size=3)
        img = np.tile(base, (h, w, 1)).astype(np.uint8)
        img[h // 4 : h // 2, w // 4 : w // 2] = rng.integers(0, 255, size=3)
        imgs.append(img)
    return imgs


@pytest.fixture(scope="session")
def random_heads_dir(tmp_path_factory):
    """Untrained heads written the way `acdc train-encoder` writes them."""
    import torch

    from acdc_drake.perception.lit import HEADS_FILE, make_heads, save_heads

    torch.manual_seed(0)
    heads = make_heads(6400, 384, hidden_dim=32, embed_dim=16)
    meta = {"format": 1, "image_dim": 6400, "text_dim": 384, "hidden_dim": 32, "embed_dim": 16,
            "image_height": 224, "image_width": 288, "tower_dtype": "bfloat16"}
    d = tmp_path_factory.mktemp("heads")
    save_heads(heads, d / HEADS_FILE, meta)
    return d
