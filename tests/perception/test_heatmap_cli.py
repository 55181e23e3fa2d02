import numpy as np

from acdc_drake.perception.heatmap import plot_retrieval_heatmap, plot_top_frames
from acdc_drake.scene.model import Material, Room, SceneModel, SceneObject


def _room_scene():
    objs = [
        SceneObject("living_room/wall_0", "wall", "living_room", "box", [4, 0.1, 2.7], [2, 0, 1.35]),
        SceneObject("living_room/sofa_0/body", "sofa", "living_room", "box", [2, 0.9, 0.8], [2, 2.5, 0.4]),
        SceneObject("floor", "floor", "", "box", [4, 3, 0.1], [2, 1.5, -0.05]),
    ]
    return SceneModel("hand", "cottage", 0, [Room("living_room", "living_room", (0, 0), (4, 3))], objs,
                      {"default": Material("default")})


def test_heatmap_png(tmp_path):
    rng = np.random.default_rng(0)
    n = 12
    xy = rng.uniform([0.3, 0.3], [3.7, 2.7], (n, 2))
    sims = rng.uniform(-0.2, 0.6, n)
    frames = [np.full((48, 64, 3), 20 * i, np.uint8) for i in range(n)]
    out = plot_retrieval_heatmap(tmp_path / "h.png", "a sofa", sims, xy, rng.uniform(-3, 3, n), frames, 3,
                                 _room_scene())
    assert out.exists() and out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    grid = plot_top_frames(tmp_path / "g.png", [("a sofa", [("f0", frames[0], 0.5), ("f1", frames[1], 0.4)])])
    assert grid.stat().st_size > 1000


def test_cli_rejects_bad_arguments(tmp_path, capsys):
    from acdc_drake.cli import main

    assert main(["retrieval-heatmap", "--description", "  ", "--out", str(tmp_path / "x.png")]) == 2
    assert "--description" in capsys.readouterr().err
    assert main(["retrieval-heatmap", "--description", "a sofa", "--out", str(tmp_path / "x.jpg")]) == 2
    assert main(["train-encoder", "--out_dir", str(tmp_path), "--config_text", "{scene_seeds: [1000]}"]) == 2
    assert "held-out" in capsys.readouterr().err
    assert main(["train-encoder", "--out_dir", str(tmp_path), "--config_text", "{no_such_field: 1}"]) == 2
