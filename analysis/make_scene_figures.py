"""One view per room and the top-down traversability map for each scene.

    python analysis/make_scene_figures.py [--out_dir analysis/figures/scenes] [--seed N]

Writes <scene>_rooms.png and <scene>_map.png for cottage, restaurant, luxury.
"""

import argparse
from pathlib import Path

from acdc_drake.core.camera import CameraIntrinsics
from acdc_drake.scene import SCENE_KINDS, load_scene
from acdc_drake.scene.figures import room_views, save_montage, save_topdown_map
from acdc_drake.scene.renderer import SceneRenderer
from acdc_drake.scene.traversability import load_or_compute_traversability


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out_dir", default=str(Path(__file__).parent / "figures" / "scenes"))
    parser.add_argument("--seed", type=int, default=None, help="generator seed (default: each scene's fixed seed)")
    args = parser.parse_args()
    out = Path(args.out_dir)
    for kind in SCENE_KINDS:
        scene = load_scene(kind, args.seed)
        tmap = load_or_compute_traversability(scene)
        renderer = SceneRenderer(scene, CameraIntrinsics(480, 360, 90.0))
        suffix = "" if args.seed is None else f"_seed{args.seed}"
        title = f"{kind} (seed {scene.seed}, {', '.join(scene.style)}): one view per room"
        print(save_montage(room_views(scene, tmap, renderer), out / f"{kind}{suffix}_rooms.png", title))
        print(save_topdown_map(scene, tmap, out / f"{kind}{suffix}_map.png"))


if __name__ == "__main__":
    main()
