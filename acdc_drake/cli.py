"""The `acdc` command.

Subcommands of the core (`run`, `render`, `show`) live here; each pipeline
stage may add its own in `acdc_drake/<stage>/cli.py` through
`register(subparsers)`.  Every handler returns an exit code.  Exit codes:
2 for an input the user can change (one line on stderr naming it), 3 for a
solver or planner that cannot meet its constraints, 130 for SIGINT or
SIGTERM (after cleaning up), 1 only for a bug.  No traceback reaches the
user unless `--debug` is given; secrets are redacted from every message.
"""

from __future__ import annotations

import argparse
import importlib
import math
import os
import sys
from pathlib import Path

from acdc_drake.core.args import check_number, check_port, parse_pose
from acdc_drake.core.errors import (AcdcInputError, install_interrupt_handlers, interrupt_received, redact,
                                    register_secret)
from acdc_drake.scenario import add_scenario_arguments, scenario_from_args

STAGE_CLI_MODULES = (
    "acdc_drake.reconstruction.cli",
    "acdc_drake.perception.cli",
    "acdc_drake.director.cli",
    "acdc_drake.refinement.cli",
    "acdc_drake.planning.cli",
    "acdc_drake.control.cli",
    "acdc_drake.sweep.cli",
)


def _cmd_render(args) -> int:
    from acdc_drake.core.outputs import check_output_file
    from acdc_drake.scene.setup import setup_checked

    scenario = scenario_from_args(args)
    x, y, z, yaw_deg = parse_pose(args.pose)
    check_number("--pitch_deg", args.pitch_deg, -90, 90)
    out = Path(args.out)
    check_output_file(out, "--out", (".png", ".jpg", ".jpeg"))
    setup = setup_checked(scenario, {"--pose": (x, y, z)})
    import cv2
    import numpy as np

    from acdc_drake.core.camera import camera_pose
    from acdc_drake.scene.views import check_free_position

    check_free_position(setup.scene, setup.tmap, (x, y, z), what="--pose")
    X_WC = camera_pose(x, y, z, math.radians(yaw_deg), pitch=math.radians(args.pitch_deg))
    renderer = setup.renderer()
    if args.kind == "color":
        image = renderer.render_color(X_WC)
    elif args.kind == "depth":
        depth = renderer.render_depth(X_WC)
        finite = np.isfinite(depth)
        scaled = np.zeros(depth.shape, np.uint16)
        scaled[finite] = np.clip(depth[finite] * 1000.0, 0, 65535).astype(np.uint16)
        image = scaled  # 16-bit PNG, millimetres, like the ICL data
    elif args.kind == "label":
        from acdc_drake.scene.setup import colorize_labels

        image = colorize_labels(renderer.render_label(X_WC))
    out.parent.mkdir(parents=True, exist_ok=True)
    bgr = image[:, :, ::-1] if image.ndim == 3 else image
    # Written beside the target and renamed: an interrupt leaves no half image.
    tmp = out.with_name(f".tmp_{out.stem}_{os.getpid()}{out.suffix}")
    try:
        if not cv2.imwrite(str(tmp), bgr):
            raise AcdcInputError(f"--out: could not write {out}")
        os.replace(tmp, out)
    finally:
        tmp.unlink(missing_ok=True)
    print(f"wrote {out}")
    return 0


def _cmd_show(args) -> int:
    import time

    from acdc_drake.core.outputs import check_output_file

    scenario = scenario_from_args(args)
    check_port(args.port)
    check_number("--seconds", args.seconds, 0, 86400)
    out_dir = Path(scenario.output_dir)
    html_path = Path(args.html) if args.html else None
    if html_path is not None:
        check_output_file(html_path, "--html", (".html", ".htm"))
    from acdc_drake.scene.meshcat_view import publish_scene, publish_traversability, start_meshcat, write_static_html
    from acdc_drake.scene.setup import build_scene

    setup = build_scene(scenario)
    meshcat = start_meshcat(args.port)
    publish_scene(meshcat, setup.scene)
    if scenario.visualization.show_traversability:
        publish_traversability(meshcat, setup.tmap)
    html = write_static_html(meshcat, html_path or out_dir / f"{setup.scene.name}_scene.html")
    print(f"Meshcat: {meshcat.web_url()}")
    print(f"static HTML copy: {html}")
    if args.seconds is None:
        print("serving; press Ctrl-C to stop", flush=True)
        try:
            while True:
                time.sleep(1.0)
        except KeyboardInterrupt:
            pass
    else:
        time.sleep(args.seconds)
    return 0


def _cmd_run(args) -> int:
    from acdc_drake.pipeline import follow_up_scenario, run

    if (args.follow_up is None) != (args.from_dir is None):
        raise AcdcInputError("--follow_up and --from go together: acdc run --follow_up 'slower' --from outputs/default")
    if args.follow_up is not None:
        scenario = follow_up_scenario(args.from_dir, args.follow_up, args.scenario_text, args.output_dir)
    else:
        if args.output_dir is not None:
            import json

            args.scenario_text = (args.scenario_text or []) + [json.dumps({"output_dir": args.output_dir})]
        scenario = scenario_from_args(args)
    outputs = run(scenario, serve_meshcat=not args.no_meshcat)
    print(f"outputs in {outputs.output_dir.resolve()}:")
    for name, path in outputs.files.items():
        print(f"  {name}: {path}")
    if outputs.timings_s:
        print("time by stage:")
        for stage, seconds in outputs.timings_s.items():
            print(f"  {stage.replace('_', ' '):<22}{seconds:8.1f} s")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="acdc", description="Language-driven drone cinematography (ACDC) on Drake.")
    debug = argparse.ArgumentParser(add_help=False)
    debug.add_argument("--debug", action="store_true", help="print the traceback of an error")
    parser.add_argument("--debug", dest="debug_top", action="store_true", help="print the traceback of an error")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    add_parser = sub.add_parser

    def add_with_debug(*a, **kw):
        kw.setdefault("parents", []).append(debug)
        return add_parser(*a, **kw)

    sub.add_parser = add_with_debug

    p = sub.add_parser("run", help="run the pipeline on a scenario and write its outputs")
    add_scenario_arguments(p)
    p.add_argument(
        "--no_meshcat", action="store_true",
        help="do not announce a live Meshcat page (the replay is still written as static HTML; "
        "set visualization: {meshcat: false} to skip Meshcat entirely)",
    )
    p.add_argument("--follow_up", default=None,
                   help="change an earlier run's plan as this says ('slower, and skip the washroom'), replan and "
                        "refly; the scan and unchanged refinements come from the cache")
    p.add_argument("--from", dest="from_dir", default=None,
                   help="with --follow_up: the earlier run's output folder (its plan.json and summary.json)")
    p.add_argument("--output_dir", default=None,
                   help="where the outputs go (default: the scenario's output_dir; with --follow_up "
                        "<--from>_turn<N>)")
    p.set_defaults(handler=_cmd_run)

    p = sub.add_parser("render", help="render one view of the scenario's scene")
    add_scenario_arguments(p)
    p.add_argument("--pose", required=True, help="camera pose x,y,z,yaw_deg (m, m, m, degrees)")
    p.add_argument("--pitch_deg", type=float, default=0.0, help="camera pitch, positive looks up")
    p.add_argument("--kind", choices=("color", "depth", "label"), default="color")
    p.add_argument("--out", required=True, help="output image (.png or .jpg)")
    p.set_defaults(handler=_cmd_render)

    p = sub.add_parser("show", help="serve the scene in Meshcat and write a static HTML copy")
    add_scenario_arguments(p)
    p.add_argument("--port", type=int, default=None, help="Meshcat port (default: first free from 7000)")
    p.add_argument("--html", default=None, help="static HTML path (default: <output_dir>/<scene>_scene.html)")
    p.add_argument("--seconds", type=float, default=None, help="serve this long, then exit (default: until Ctrl-C)")
    p.set_defaults(handler=_cmd_show)

    for module_name in STAGE_CLI_MODULES:
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as e:
            if e.name == module_name:
                continue  # the stage has no commands (yet)
            raise
        module.register(sub)
    return parser


def _register_env_secrets() -> None:
    for name, value in os.environ.items():
        if any(w in name.upper() for w in ("API_KEY", "TOKEN", "SECRET", "PASSWORD")) and len(value) >= 8:
            register_secret(value)


def _one_line(text: str, limit: int = 600) -> str:
    text = " ".join(redact(str(text)).split())
    return text if len(text) <= limit else text[:limit] + " ..."


def main(argv: list[str] | None = None) -> int:
    os.environ.setdefault("HF_HUB_OFFLINE", "1")  # no model hub on our machines
    _register_env_secrets()
    install_interrupt_handlers()
    parser = build_parser()
    args = parser.parse_args(argv)
    debug = getattr(args, "debug", False) or getattr(args, "debug_top", False)
    try:
        return _main(args, debug)
    except Exception:
        # An interrupt raised inside an import or a C extension can surface
        # as another exception (ImportError: initialization failed).
        if interrupt_received():
            print(f"\nacdc {args.command}: interrupted ({interrupt_received()}); nothing was kept of this run",
                  file=sys.stderr)
            return 130
        raise


def _main(args, debug: bool) -> int:
    try:
        from acdc_drake.core.outputs import sweep_stale_cache_entries
        from acdc_drake.core.paths import cache_dir

        sweep_stale_cache_entries(cache_dir())
        return int(args.handler(args) or 0)
    except AcdcInputError as e:
        if debug:
            import traceback

            traceback.print_exc()
        print(f"acdc {args.command}: error: {_one_line(e)}", file=sys.stderr)
        return e.exit_code
    except KeyboardInterrupt as e:
        name = getattr(e, "signal_name", "SIGINT")
        print(f"\nacdc {args.command}: interrupted ({name}); nothing was kept of this run", file=sys.stderr)
        return 130
    except (OSError, UnicodeError, MemoryError) as e:
        # The file system or the machine refused (disk full, permissions, a
        # path under a file): the user can act on it.
        if interrupt_received():
            raise
        if debug:
            import traceback

            traceback.print_exc()
        where = f" ({e.filename})" if getattr(e, "filename", None) else ""
        kind = "out of memory" if isinstance(e, MemoryError) else type(e).__name__
        print(f"acdc {args.command}: error: {kind}{where}: {_one_line(getattr(e, 'strerror', None) or e)}",
              file=sys.stderr)
        return 2
    except Exception as e:  # a bug: one line, the traceback only with --debug
        if interrupt_received():
            raise  # an interrupt in disguise; main() reports it
        if debug:
            import traceback

            traceback.print_exc()
        print(f"acdc {args.command}: internal error ({type(e).__name__}: {_one_line(e, 300)}); "
              "this is a bug: rerun with --debug for the traceback and report it", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
