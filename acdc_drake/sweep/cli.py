"""`acdc sweep`: many runs from one sweep file, on Ray."""

from __future__ import annotations

import sys
from pathlib import Path

from acdc_drake.core.errors import AcdcInputError


def _cmd_sweep(args) -> int:
    from acdc_drake.core.args import check_number
    from acdc_drake.core.outputs import check_output_folder
    from acdc_drake.sweep.config import expand, load_sweep_file
    from acdc_drake.sweep.runner import SweepOptions, run_sweep

    sweep_file = Path(args.sweep_file)
    out = Path(args.out)
    check_output_folder(out, "--out")
    if args.workers is not None:
        check_number("--workers", args.workers, 1, 4096)
    if args.cache_dir is not None:
        check_output_folder(Path(args.cache_dir), "--cache_dir")
    if args.address is not None and not args.address.strip():
        raise AcdcInputError("--address: is empty; give 'auto' or a cluster address such as ray://host:10001")
    if args.cache_dir is not None:
        import os

        # This process reads the cache too (scene maps while validating).
        os.environ["ACDC_CACHE_DIR"] = str(Path(args.cache_dir).expanduser().absolute())
    sweep = load_sweep_file(sweep_file)
    # Every point is a full, validated scenario before anything runs.
    points = expand(sweep, sweep_file.resolve().parent, out)
    options = SweepOptions(out_dir=out, address=args.address, workers=args.workers,
                           cache_dir=Path(args.cache_dir) if args.cache_dir else None, max_retries=sweep.max_retries)
    try:
        outcome = run_sweep(points, options)
    except KeyboardInterrupt as e:
        name = getattr(e, "signal_name", "SIGINT")
        print(f"\nacdc sweep: interrupted ({name}); the finished points are in {out / 'manifest.jsonl'}: run the "
              "same command again to run only the rest", file=sys.stderr)
        return 130
    print(f"{outcome.points} points: {outcome.skipped} finished before, {outcome.ran} run now, "
          f"{outcome.failed} failed, {outcome.wall_s:.0f} s")
    for name, path in outcome.files.items():
        print(f"  {name}: {path}")
    return 0


def register(subparsers) -> None:
    p = subparsers.add_parser("sweep", help="run many scenarios (axes crossed from a sweep file) on Ray")
    p.add_argument("--sweep_file", required=True, help="YAML sweep file: base scenario and axes (acdc_drake/sweep/config.py)")
    p.add_argument("--out", default="outputs/sweep",
                   help="output folder: points/<id>/, results.parquet/.csv, timings.csv, summary.png, manifest.jsonl; "
                        "the same folder again skips the points already finished")
    p.add_argument("--address", default=None,
                   help="Ray cluster to run on: 'auto' (this machine's running cluster) or ray://host:10001 "
                        "(default: a Ray instance on this machine)")
    p.add_argument("--workers", type=int, default=None,
                   help="points run at once (default: this machine's cores, or the cluster's CPUs)")
    p.add_argument("--cache_dir", default=None,
                   help="content-hash cache of scans, embeddings and refinements for every worker (on a cluster, a "
                        "shared filesystem; default: ACDC_CACHE_DIR or the repository's .cache)")
    p.set_defaults(handler=_cmd_sweep)
