"""`acdc scan` and `acdc reconstruct`."""

from __future__ import annotations

import json
from pathlib import Path

from acdc_drake.core.errors import AcdcInputError


def _cmd_scan(args) -> int:
    from acdc_drake.scenario import scenario_from_args

    scenario = scenario_from_args(args)
    from acdc_drake.reconstruction.scan import load_or_simulate_scan
    from acdc_drake.scene.setup import build_scene

    setup = build_scene(scenario)
    rc = scenario.reconstruction
    seq = load_or_simulate_scan(setup.scene, setup.tmap, rc.scan, rc.odometry, setup.intrinsics,
                                processes=rc.render_processes)
    print(f"scan of {scenario.scene}: {seq.num_frames} frames at {seq.rate_hz:g} Hz in {seq.image_dir}")
    return 0


def _cmd_reconstruct(args) -> int:
    import numpy as np

    from acdc_drake.core.args import check_number
    from acdc_drake.core.outputs import check_output_folder, staged_files
    from acdc_drake.scenario import read_text_file, scenario_from_args

    scenario = scenario_from_args(args)
    rc = scenario.reconstruction
    out_dir = Path(args.out_dir)
    check_output_folder(out_dir, "--out_dir")
    check_number("--focal_px", args.focal_px, 0, 100000, lo_open=True)
    check_number("--rate_hz", args.rate_hz, 0, 1000, lo_open=True)
    # The reconstruction stack (pycolmap, GTSAM, Open3D) once the flags are good.
    from acdc_drake.reconstruction.geometry import ate_rmse
    from acdc_drake.reconstruction.mapping import map_iou
    from acdc_drake.reconstruction.pipeline import reconstruct
    from acdc_drake.reconstruction.sequence import load_image_sequence, read_open3d_log
    from acdc_drake.reconstruction.system import check_render_source, reconstruct_scene_scan

    check_render_source(rc)
    summary = {}
    if args.images:
        if not args.trajectory:
            raise AcdcInputError("--images needs --trajectory (an Open3D .log with one pose per frame)")
        if not Path(args.images).is_dir():
            raise AcdcInputError(f"--images: {args.images} is not a folder")
        if args.depth and not Path(args.depth).is_dir():
            raise AcdcInputError(f"--depth: {args.depth} is not a folder")
        read_text_file(Path(args.trajectory), "--trajectory")  # exists, readable, UTF-8
        try:
            poses = read_open3d_log(Path(args.trajectory))
        except (ValueError, IndexError, TypeError) as exc:
            raise AcdcInputError(f"--trajectory {args.trajectory}: not an Open3D .log ({exc})") from None
        if not np.all(np.isfinite(poses)):
            raise AcdcInputError(f"--trajectory {args.trajectory}: a pose holds a non-finite number")
        seq = load_image_sequence(
            Path(args.images),
            poses,
            focal_px=args.focal_px,
            rate_hz=args.rate_hz,
            odometry_config=rc.odometry,
            depth_dir=Path(args.depth) if args.depth else None,
            min_frames=rc.min_frames,
        )
        result = reconstruct(seq, rc, build_mesh=rc.render_source == "reconstructed_mesh")
        ref_map, up_axis, band, label = None, 1, (-0.3, 0.6), "reference trajectory"
    else:
        from acdc_drake.scene.setup import build_scene

        setup = build_scene(scenario)
        result, ref_map = reconstruct_scene_scan(setup.scene, rc, setup.intrinsics, scenario.scene_config.voxel_size_m)
        seq = result.sequence
        from acdc_drake.scene.traversability import interior_mask

        inside = interior_mask(setup.scene, ref_map.origin, ref_map.shape, ref_map.resolution)
        summary["map_iou"] = map_iou(result.traversability, ref_map, within=inside)
        up_axis, band, label = 2, (0.3, 1.8), "ground truth over ground-truth map"
    summary["frames"] = seq.num_frames
    summary["registered_fraction"] = result.registered_fraction
    summary["ate_rmse_m"] = ate_rmse(result.T_WC[:, :3, 3], seq.reference_T_WC[:, :3, 3])
    summary["seconds_when_computed"] = result.stats.get("seconds")
    with staged_files(out_dir) as staged:
        _write_reconstruction(staged, seq, result, ref_map, up_axis, band, label, summary)
    for k, v in summary.items():
        print(f"{k}: {v:.4f}" if isinstance(v, float) else f"{k}: {v}")
    print(f"wrote {out_dir / f'{seq.name}_topdown.png'}")
    return 0


def _write_reconstruction(out_dir: Path, seq, result, ref_map, up_axis, band, label, summary) -> None:
    import numpy as np

    from acdc_drake.reconstruction.figures import save_topdown_comparison

    save_topdown_comparison(
        out_dir / f"{seq.name}_topdown.png",
        seq.name,
        result.T_WC[:, :3, 3],
        result.traversability,
        seq.reference_T_WC[:, :3, 3],
        ref_map,
        up_axis=up_axis,
        band=band,
        reference_label=label,
    )
    np.savez_compressed(out_dir / f"{seq.name}_fused_trajectory.npz", T_WC=result.T_WC, registered=result.registered)
    (out_dir / f"{seq.name}_summary.json").write_text(json.dumps(summary, indent=1))


def register(subparsers) -> None:
    from acdc_drake.scenario import add_scenario_arguments

    p = subparsers.add_parser("scan", help="render (or load from the cache) the simulated exploration scan")
    add_scenario_arguments(p)
    p.set_defaults(handler=_cmd_scan)

    p = subparsers.add_parser(
        "reconstruct",
        help="SfM + pose graph + traversability map of the scene's simulated scan, or of a real image folder",
    )
    add_scenario_arguments(p)
    p.add_argument("--images", help="folder of .jpg/.png frames (real sequence); omit for the simulated scan")
    p.add_argument("--trajectory", help="Open3D .log reference trajectory, one pose per frame")
    p.add_argument("--depth", help="folder of 16-bit depth PNGs (mm), one per frame")
    p.add_argument("--focal_px", type=float, default=525.0, help="pinhole focal length of the frames (px)")
    p.add_argument("--rate_hz", type=float, default=30.0, help="frame rate of the real sequence")
    p.add_argument("--out_dir", default="analysis/figures/reconstruction")
    p.set_defaults(handler=_cmd_reconstruct)
