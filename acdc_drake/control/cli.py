"""`acdc fly`: fly a reference with the MPCC (ideal or hardware-like) and
write metrics, a figure, the onboard footage and a Meshcat replay."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path


ANALYTIC = ("circle", "figure_eight", "lemniscate", "helix_orbit", "min_jerk", "racing_ellipse", "hover")


def _reference(name: str):
    from acdc_drake.control import reference as refs

    table = {"circle": refs.circle, "figure_eight": refs.figure_eight, "lemniscate": refs.lemniscate,
             "helix_orbit": refs.helix_orbit, "min_jerk": refs.minimum_jerk, "racing_ellipse": refs.racing_ellipse,
             "hover": refs.hover_reference}
    return table[name]()


def _cmd_fly(args) -> int:
    from acdc_drake.core.outputs import check_output_folder, staged_files
    from acdc_drake.core.vehicle import load_vehicle
    from acdc_drake.scenario import scenario_from_args
    from acdc_drake.validation import check_vehicle_params

    scenario = scenario_from_args(args)
    config = scenario.control
    vehicle = load_vehicle(args.vehicle or config.vehicle.vehicle)
    check_vehicle_params(vehicle, f"--vehicle {args.vehicle or config.vehicle.vehicle}")
    out_dir = Path(args.out_dir or Path(scenario.output_dir) / "flight")
    check_output_folder(out_dir, "--out_dir")
    # The flight stack (Drake systems, matplotlib) once the inputs are good.
    from acdc_drake.control.config import HardwareConfig
    from acdc_drake.control.figures import plot_flights
    from acdc_drake.control.flight import fly, tracking_metrics
    from acdc_drake.control.reference import ReferencePath

    scene = None
    if args.trajectory == "scene_orbit" or args.video or args.in_scene:
        from acdc_drake.scene import load_scene

        scene = load_scene(scenario.scene, scenario.scene_config.seed)
    if args.trajectory == "scene_orbit":
        from acdc_drake.control.scene_paths import scene_orbit

        named = scene_orbit(scene, vehicle)
    else:
        named = _reference(args.trajectory)
    path = ReferencePath(named.position, named.yaw)
    hardware = HardwareConfig(seed=scenario.random_seed) if args.hardware else None
    flights = [fly(path, vehicle, config, None, label="ideal")]
    if hardware is not None:
        # The controller on the rig knows the rig's nominal latency.
        rig_config = dataclasses.replace(config, latency_compensation_s=hardware.latency_s)
        flights.append(fly(path, vehicle, rig_config, hardware, label="hardware"))
    with staged_files(out_dir) as staged:
        metrics = {f.label: tracking_metrics(f, scene) for f in flights}
        metrics["trajectory"] = named.description
        (staged / "flight_metrics.json").write_text(json.dumps(metrics, indent=2, default=float))
        plot_flights(flights, staged / "flight.png", named.description)
        flown = flights[-1]
        notes = []
        if args.video:
            from acdc_drake.control.footage import write_onboard_video
            from acdc_drake.core.camera import CameraIntrinsics

            r = scenario.render
            info = write_onboard_video(flown, scene, staged / "onboard.mp4", 30.0,
                                       CameraIntrinsics(r.width, r.height, r.fov_x_deg))
            notes.append(f"wrote {out_dir / 'onboard.mp4'} ({info['frames']} frames)")
        if args.html:
            from acdc_drake.control.visual import record_flight_html

            record_flight_html(flown, staged / "flight.html",
                               scene if args.in_scene or args.trajectory == "scene_orbit" else None,
                               extra_flights=flights[:-1])
            notes.append(f"wrote {out_dir / 'flight.html'}")
    print(f"wrote {out_dir / 'flight_metrics.json'} and {out_dir / 'flight.png'}")
    for label, m in metrics.items():
        if isinstance(m, dict):
            print(f"  {label}: rmse {100 * m['rmse_m']:.2f} cm, max {100 * m['max_err_m']:.2f} cm, "
                  f"collisions {m['collisions']}, fallback {m['fallback_engaged']}")
    for note in notes:
        print(note)
    return 0


def register(subparsers) -> None:
    from acdc_drake.scenario import add_scenario_arguments

    p = subparsers.add_parser("fly", help="fly a reference with the MPCC; write metrics, figure, footage, Meshcat replay")
    add_scenario_arguments(p)
    p.add_argument("--trajectory", choices=ANALYTIC + ("scene_orbit",), default="scene_orbit",
                   help="analytic curve, or an orbit placed in the scenario's scene")
    p.add_argument("--vehicle", default=None, help="vehicle name under models/vehicle or a YAML path (default: scenario)")
    p.add_argument("--hardware", action="store_true", help="also fly the hardware-like rig (model errors, latency, noise, gusts)")
    p.add_argument("--video", action="store_true", help="render the onboard footage (30 fps MP4) in the scene")
    p.add_argument("--html", action="store_true", help="record the flight in Meshcat and write a static HTML page")
    p.add_argument("--in_scene", action="store_true", help="show the scene in the Meshcat replay / collision check")
    p.add_argument("--out_dir", default=None, help="output folder (default: <output_dir>/flight)")
    p.set_defaults(handler=_cmd_fly)
