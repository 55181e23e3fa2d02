"""Procedural textures: deterministic, tileable, cached as PNG."""

import numpy as np
import pytest

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.scene.textures import TEXTURE_NAMES, texture_image, texture_path


def test_every_texture_is_a_deterministic_tileable_rgb_image():
    for name in TEXTURE_NAMES:
        img = texture_image(name)
        assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
        assert img.shape[0] == img.shape[1] and img.shape[0] in (256, 512)
        assert img.std() > 1.0, f"{name} is flat"
        if name.startswith(("art_", "sky", "books")):
            # Pictures shown once per canvas or pane; book spines wrap on a
            # spine boundary, a hard edge like any other between two books.
            continue
        a = img.astype(float)
        # The seam between two tiles is not much stronger than the strongest edge
        # inside the texture at the same orientation (grout, mortar and
        # plank joints are edges by design; an untileable noise would jump).
        rows = np.mean(np.abs(np.diff(a, axis=0)), axis=(1, 2))
        cols = np.mean(np.abs(np.diff(a, axis=1)), axis=(0, 2))
        seam_v = np.mean(np.abs(a[0] - a[-1]))
        seam_u = np.mean(np.abs(a[:, 0] - a[:, -1]))
        assert seam_v <= 1.5 * rows.max() + 2 and seam_u <= 1.5 * cols.max() + 2, name
    assert np.array_equal(texture_image("wood_planks_oak"), texture_image("wood_planks_oak"))


def test_texture_path_writes_and_reuses_a_png(tmp_path, monkeypatch):
    import cv2

    monkeypatch.setenv("ACDC_CACHE_DIR", str(tmp_path))
    path = texture_path("tiles_checker")
    assert path.parent == tmp_path / "textures" and path.suffix == ".png"
    img = cv2.imread(str(path))[:, :, ::-1]
    assert np.array_equal(img, texture_image("tiles_checker"))
    mtime = path.stat().st_mtime_ns
    assert texture_path("tiles_checker") == path and path.stat().st_mtime_ns == mtime


def test_unknown_texture_is_an_input_error():
    with pytest.raises(AcdcInputError, match="plaid"):
        texture_path("plaid")


def test_scene_materials_name_known_textures():
    from acdc_drake.scene.generator import generate_scene

    for kind in ("cottage", "restaurant", "luxury"):
        scene = generate_scene(kind, 0)
        used = {m.texture for m in scene.materials.values() if m.texture}
        assert used <= set(TEXTURE_NAMES)
        assert len(used) >= 8
