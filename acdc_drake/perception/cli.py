"""`acdc train-encoder` and `acdc retrieval-heatmap`."""

from __future__ import annotations

import math
from pathlib import Path

from acdc_drake.errors import AcdcInputError

REPO_ROOT = Path(__file__).resolve().parents[2]


def _cmd_train_encoder(args) -> int:
    from pydrake.common.yaml import yaml_load_typed

    from acdc_drake.perception.config import EncoderTrainingConfig
    from acdc_drake.perception.train import train_heads

    cfg = EncoderTrainingConfig()
    if args.config:
        try:
            cfg = yaml_load_typed(schema=EncoderTrainingConfig, filename=args.config, defaults=cfg)
        except Exception as exc:  # noqa: BLE001 - yaml errors name the field
            raise AcdcInputError(f"--config {args.config}: {exc}")
    if args.config_text:
        try:
            cfg = yaml_load_typed(schema=EncoderTrainingConfig, data=args.config_text, defaults=cfg)
        except Exception as exc:  # noqa: BLE001
            raise AcdcInputError(f"--config_text: {exc}")
    metrics = train_heads(cfg, Path(args.out_dir), tower_dtype=args.tower_dtype, num_threads=args.threads)
    for key in sorted(k for k in metrics if k.startswith("validation_recall")):
        print(f"{key}: {metrics[key]:.3f}")
    return 0


def _cmd_heatmap(args) -> int:
    import numpy as np

    from acdc_drake.perception.encoder import make_encoder
    from acdc_drake.perception.heatmap import plot_retrieval_heatmap
    from acdc_drake.perception.retrieval import FrameRetriever
    from acdc_drake.perception.views import render_scan
    from acdc_drake.scenario import scenario_from_args
    from acdc_drake.scene_setup import build_scene

    if not args.description.strip():
        raise AcdcInputError("--description: give a non-empty description such as 'a television on the wall'")
    if args.frames < 1:
        raise AcdcInputError(f"--frames: {args.frames}; render at least one frame")
    out = Path(args.out)
    if out.suffix.lower() != ".png":
        raise AcdcInputError(f"--out: {out} must end in .png")
    scenario = scenario_from_args(args)
    setup = build_scene(scenario)
    r = scenario.render
    scan = render_scan(setup.scene, setup.tmap, args.frames, scenario.random_seed, r.width, r.height)
    encoder = make_encoder(scenario.perception)
    retriever = FrameRetriever(encoder, scan.frames, [p.X_WC() for p in scan.poses], scenario.perception.cache_embeddings)
    sims = retriever.similarities([args.description])[0]
    xy = np.array([[p.x, p.y] for p in scan.poses])
    yaws = np.array([p.yaw for p in scan.poses])
    k = scenario.perception.top_k
    title = f'{setup.scene.name} (seed {setup.scene.seed}): "{args.description}"'
    plot_retrieval_heatmap(out, args.description, sims, xy, yaws, scan.frames, k, setup.scene, title)
    for c in retriever.retrieve([args.description], k)[0].frames:
        p = scan.poses[c.index]
        print(f"frame {c.index}: cos {c.similarity:.3f} at ({p.x:.2f}, {p.y:.2f}, {p.z:.2f}) "
              f"yaw {math.degrees(p.yaw):.0f} deg in {p.room}")
    print(f"wrote {out}")
    return 0


def register(subparsers) -> None:
    from acdc_drake.scenario import add_scenario_arguments

    p = subparsers.add_parser("train-encoder", help="train the offline LiT encoder heads on rendered scenes")
    p.add_argument("--out_dir", default=str(REPO_ROOT / "models" / "encoder"), help="where heads, config and metrics go")
    p.add_argument("--config", default=None, help="YAML file of EncoderTrainingConfig fields")
    p.add_argument("--config_text", default=None, help="YAML overrides, e.g. '{epochs: 10}'")
    p.add_argument("--tower_dtype", default="bfloat16", choices=["bfloat16", "float32"])
    p.add_argument("--threads", type=int, default=2, help="torch CPU threads")
    p.set_defaults(handler=_cmd_train_encoder)

    p = subparsers.add_parser(
        "retrieval-heatmap", help="per-frame similarity of one description on the floor plan, best frames as insets"
    )
    add_scenario_arguments(p)
    p.add_argument("--description", required=True, help="e.g. 'a television on the wall'")
    p.add_argument("--frames", type=int, default=150, help="scan frames to render")
    p.add_argument("--out", default="analysis/figures/perception/heatmap.png")
    p.set_defaults(handler=_cmd_heatmap)
