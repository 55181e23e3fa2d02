"""`acdc refine`: refine one waypoint of the scenario's scene.

    acdc refine --pose 3.0,2.0,1.3,90 --description "the sofa by the window"
    acdc refine --pose 3.0,2.0,1.3,90 --oracle reference_view --target_pose 3.4,1.8,1.3,120

Writes `<output_dir>/refinement/refine_<name>.json` (initial and refined
pose, the incumbent per iteration) and a before/after PNG.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from acdc_drake.core.errors import AcdcInputError


def register(subparsers) -> None:
    from acdc_drake.scenario import add_scenario_arguments

    p = subparsers.add_parser("refine", help="refine one waypoint pose by preference-based Bayesian optimisation")
    add_scenario_arguments(p)
    p.add_argument("--pose", required=True, help="initial camera pose x,y,z,yaw_deg (m, m, m, degrees)")
    p.add_argument("--description", default="", help="what the view should show (description and VLM oracles)")
    p.add_argument(
        "--oracle", choices=("description", "reference_view", "vlm"), default=None,
        help="preference oracle (default: the scenario's refinement.oracle.kind)",
    )
    p.add_argument("--target_pose", default=None, help="reference_view oracle: target pose x,y,z,yaw_deg")
    p.add_argument("--iterations", type=int, default=None, help="comparisons (default: refinement.iterations)")
    p.add_argument("--shot_type", default="", help="description oracle: shot type for the cinematic priors "
                   "(e.g. establishing, close, top_down; default: refinement.oracle.default_shot_type)")
    p.add_argument("--name", default="waypoint", help="name used in output file names")
    p.set_defaults(handler=cmd_refine)


def cmd_refine(args) -> int:
    import re

    import numpy as np

    from acdc_drake.core.args import check_number, parse_pose
    from acdc_drake.core.errors import quote
    from acdc_drake.core.outputs import check_output_folder
    from acdc_drake.scenario import scenario_from_args

    scenario = scenario_from_args(args)
    config = scenario.refinement
    if args.oracle:
        config.oracle.kind = args.oracle
    if args.iterations is not None:
        check_number("--iterations", args.iterations, 1, 10000, integer=True)
        config.iterations = args.iterations
    config.seed = scenario.random_seed
    if not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,63}", args.name):
        raise AcdcInputError(f"--name: {quote(args.name)}; use 1-64 letters, digits, '_', '.' or '-' "
                             "(it becomes part of file names)")
    if len(args.description) > 500:
        raise AcdcInputError(f"--description: {len(args.description)} characters; at most 500: {quote(args.description)}")
    if config.six_dof:
        raise AcdcInputError("acdc refine takes a 4-DoF --pose; set refinement.six_dof: false")
    x, y, z, yaw_deg = parse_pose(args.pose)
    initial = np.array([x, y, z, math.radians(yaw_deg)])
    if config.oracle.kind == "reference_view" and not args.target_pose:
        raise AcdcInputError("--oracle reference_view needs --target_pose x,y,z,yaw_deg")
    if config.oracle.kind in ("description", "vlm") and not args.description.strip():
        raise AcdcInputError(f"--oracle {config.oracle.kind} needs --description \"what the view should show\"")
    target = parse_pose(args.target_pose, "--target_pose") if args.target_pose else None
    out_dir = Path(scenario.output_dir) / "refinement"
    check_output_folder(out_dir, "output_dir")
    from acdc_drake.scene.setup import setup_checked

    setup = setup_checked(scenario, {"--pose": (x, y, z), **({"--target_pose": target[:3]} if target else {})})
    if target is not None:
        from acdc_drake.scene.views import check_free_position

        check_free_position(setup.scene, setup.tmap, target[:3], what="--target_pose")
    # The refiner brings torch; imported once the inputs are known good.
    from acdc_drake.refinement.refiner import make_oracle, make_space, make_views, refine_pose
    from acdc_drake.scene.renderer import SceneRenderer

    w = config.render_width or scenario.render.width
    h = config.render_height or scenario.render.height
    space = make_space(config)
    views = make_views(
        config, lambda intrinsics: SceneRenderer(setup.scene, intrinsics), w, h, scenario.render.fov_x_deg, space,
        with_depth=config.oracle.kind == "description",
    )

    encoder = embedder = reference = None
    if config.oracle.kind == "description":
        from acdc_drake.perception.backends import make_encoder

        encoder = make_encoder(scenario.perception)
    elif config.oracle.kind == "reference_view":
        tx, ty, tz, tyaw = target
        from acdc_drake.refinement.embedding import make_reference_embedder

        embedder = make_reference_embedder(config.oracle, num_threads=scenario.perception.num_threads or None)
        reference = views.render(np.array([tx, ty, tz, math.radians(tyaw)])).color
    oracle = make_oracle(config, encoder=encoder, reference_image=reference, embedder=embedder)
    result = refine_pose(initial, args.description, views, oracle, config, setup.tmap, label=args.name,
                         shot_type=args.shot_type)

    r = result.refined
    summary = {
        "scene": scenario.scene,
        "description": args.description,
        "oracle": config.oracle.kind,
        "initial_pose": {"x": x, "y": y, "z": z, "yaw_deg": yaw_deg},
        "refined_pose": {"x": r[0], "y": r[1], "z": r[2], "yaw_deg": math.degrees(r[3])},
        "shot_type": args.shot_type or config.oracle.default_shot_type,
        "comparisons": len(result.trace.duels),
        "stop_reason": result.trace.stop_reason,
        "wall_s": result.wall_s,
        "challenger_wins": int(sum(d.challenger_won for d in result.trace.duels)),
        "incumbents": [p.tolist() for p in result.trace.incumbents],
    }
    from acdc_drake.core.outputs import staged_files

    with staged_files(out_dir) as staged:
        (staged / f"refine_{args.name}.json").write_text(json.dumps(summary, indent=1))
        _write_before_after(staged / f"refine_{args.name}.png", views.render(initial).color, views.render(r).color,
                            args.description)
    print(
        f"refined {args.name}: ({x:.2f}, {y:.2f}, {z:.2f}, {yaw_deg:.0f} deg) -> "
        f"({r[0]:.2f}, {r[1]:.2f}, {r[2]:.2f}, {math.degrees(r[3]):.0f} deg); outputs in {out_dir}"
    )
    return 0


def _write_before_after(path: Path, before, after, title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(8, 3.3))
    for ax, img, name in zip(axes, (before, after), ("initial", "refined")):
        ax.imshow(img)
        ax.set_title(name)
        ax.axis("off")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
