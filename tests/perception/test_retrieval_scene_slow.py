"""End to end on a held-out scene: render a scan, retrieve, check against
labels.  Slow (renders ~40 frames); run with `pytest -m slow`."""

import numpy as np
import pytest

from acdc_drake.perception.lit import HEADS_FILE, REPO_ROOT


@pytest.mark.slow
def test_room_retrieval_beats_random_on_held_out_scene(tmp_path, monkeypatch):
    if not (REPO_ROOT / "models" / "encoder" / HEADS_FILE).exists():
        pytest.skip("no trained heads committed")
    monkeypatch.setenv("ACDC_CACHE_DIR", str(tmp_path))
    from acdc_drake.perception.backends import make_encoder
    from acdc_drake.perception.captions import words
    from acdc_drake.perception.retrieval import FrameRetriever
    from acdc_drake.perception.views import render_scan
    from acdc_drake.scene import HELD_OUT_SEED_START, load_scene
    from acdc_drake.scene.traversability import load_or_compute_traversability

    scene = load_scene("luxury", HELD_OUT_SEED_START)
    scan = render_scan(scene, load_or_compute_traversability(scene), 40, seed=1)
    retriever = FrameRetriever(make_encoder(), scan.frames, [p.X_WC() for p in scan.poses])
    rooms = sorted({p.room_type for p in scan.poses})
    sets = retriever.retrieve([f"the {words(r)}" for r in rooms], k=3)
    hits = [any(scan.poses[f.index].room_type == r for f in s.frames) for r, s in zip(rooms, sets)]
    share = [np.mean([p.room_type == r for p in scan.poses]) for r in rooms]
    random_recall = np.mean([1 - (1 - s) ** 3 for s in share])
    assert np.mean(hits) > random_recall + 0.2
