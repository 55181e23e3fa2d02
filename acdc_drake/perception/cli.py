"""`acdc train-encoder` and `acdc retrieval-heatmap`."""

from __future__ import annotations

import math
from pathlib import Path

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.paths import REPO_ROOT


def _load_training_config(args):
    """Defaults, then --config, then --config_text, type-checked field by
    field and range-checked before any rendering."""
    import yaml
    from pydrake.common.yaml import yaml_load_typed

    from acdc_drake.core.errors import quote
    from acdc_drake.perception.config import EncoderTrainingConfig
    from acdc_drake.scenario import _check, load_yaml_file, parse_yaml
    from acdc_drake.validation import check_fields

    cfg = EncoderTrainingConfig()
    sources = []
    if args.config:
        sources.append(("--config " + args.config, load_yaml_file(Path(args.config), "--config")))
    if args.config_text:
        sources.append(("--config_text", parse_yaml(args.config_text, "--config_text")))
    for where, data in sources:
        if data is None:
            continue
        try:
            _check(data, EncoderTrainingConfig, "")
            cfg = yaml_load_typed(schema=EncoderTrainingConfig, data=yaml.safe_dump(data), defaults=cfg)
        except AcdcInputError as e:
            raise AcdcInputError(f"{where}: {e}") from None
        except Exception as e:  # Drake's own checks, should ours miss one
            raise AcdcInputError(f"{where}: {quote(str(e))[1:-1]}") from None
    check_fields(cfg, "", _training_rules())
    if cfg.height_min_m > cfg.height_max_m:
        raise AcdcInputError(f"height_min_m ({cfg.height_min_m:g}) must be at most height_max_m ({cfg.height_max_m:g})")
    from acdc_drake.scene import SCENE_KINDS

    for i, kind in enumerate(cfg.scene_kinds):
        if kind not in SCENE_KINDS:
            raise AcdcInputError(f"scene_kinds[{i}]: unknown scene {quote(kind)}; choose from {', '.join(SCENE_KINDS)}")
    return cfg


def _training_rules():
    from acdc_drake.validation import COUNT, PIXELS, SEED, Range, between, gt

    return {
        "scene_kinds": Range(nonempty=True),
        "scene_seeds": Range(0, 999, nonempty=True, why="seeds >= 1000 are held-out scenes"),
        "views_per_scene": between(1, 100000),
        "render_width": PIXELS,
        "render_height": PIXELS,
        "height_min_m": between(0.1, 5, unit="m"),
        "height_max_m": between(0.1, 5, unit="m"),
        "min_clearance_m": between(0, 2, unit="m"),
        "pitch_std_deg": between(0, 45, unit="deg"),
        "embed_dim": between(1, 8192),
        "hidden_dim": between(1, 8192),
        "epochs": between(1, 10000),
        "batch_size": COUNT,
        "learning_rate": gt(0, 10),
        "weight_decay": between(0, 10),
        "initial_temperature": gt(0, 10),
        "validation_fraction": Range(0, 1, hi_open=True),
        "seed": SEED,
    }


def _cmd_train_encoder(args) -> int:
    from acdc_drake.core.args import check_number
    from acdc_drake.core.outputs import check_output_folder, staged_files

    cfg = _load_training_config(args)
    check_number("--threads", args.threads, 1, 256, integer=True)
    out_dir = Path(args.out_dir)
    check_output_folder(out_dir, "--out_dir")
    from acdc_drake.perception.train import train_heads  # torch
    with staged_files(out_dir) as staged:
        metrics = train_heads(cfg, staged, tower_dtype=args.tower_dtype, num_threads=args.threads)
    for key in sorted(k for k in metrics if k.startswith("validation_recall")):
        print(f"{key}: {metrics[key]:.3f}")
    return 0


def _cmd_heatmap(args) -> int:
    import numpy as np

    from acdc_drake.core.errors import quote
    from acdc_drake.core.outputs import check_output_file
    from acdc_drake.scenario import scenario_from_args

    if not args.description.strip():
        raise AcdcInputError("--description: give a non-empty description such as 'a television on the wall'")
    if len(args.description) > 500:
        raise AcdcInputError(f"--description: {len(args.description)} characters; at most 500: {quote(args.description)}")
    if not 1 <= args.frames <= 5000:
        raise AcdcInputError(f"--frames: {args.frames}; render 1 to 5000 frames")
    out = Path(args.out)
    check_output_file(out, "--out", (".png",))
    scenario = scenario_from_args(args)
    # Torch and the renderer once the inputs are known good.
    from acdc_drake.perception.backends import make_encoder
    from acdc_drake.perception.heatmap import plot_retrieval_heatmap
    from acdc_drake.perception.retrieval import FrameRetriever
    from acdc_drake.perception.views import render_scan
    from acdc_drake.scene.setup import build_scene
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
    p.add_argument("--tower_dtype", default="bfloat16", choices=["auto", "bfloat16", "float32"],
                   help="precision the heads are trained on (the committed heads: bfloat16)")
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
