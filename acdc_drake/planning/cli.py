"""`acdc plan-tour` and `acdc plan-race`."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.paths import shared_dir
from acdc_drake.planning.checks import check_plan_meets_constraints


def _finite(value, what: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise TypeError(f"{what} must be a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{what} must be finite, got {value!r}")
    return v


def _read_waypoints(path: Path):
    from acdc_drake.core.errors import quote
    from acdc_drake.core.waypoints import Waypoint
    from acdc_drake.scenario import load_yaml_file

    data = load_yaml_file(path, "--waypoints")
    items = data.get("waypoints") if isinstance(data, dict) else data
    if not isinstance(items, list) or not items:
        raise AcdcInputError(f"--waypoints {path}: expected a list of {{position: [x, y, z], yaw_deg: ...}}")
    if len(items) > 200:
        raise AcdcInputError(f"--waypoints {path}: {len(items)} waypoints; at most 200")
    out = []
    for k, item in enumerate(items):
        try:
            if not isinstance(item, dict):
                raise TypeError(f"expected a mapping, got {quote(item)}")
            unknown = set(item) - {"position", "yaw_deg", "description", "tolerance_m"}
            if unknown:
                raise KeyError(f"unknown key {quote(sorted(map(str, unknown))[0])}")
            if not isinstance(item["position"], list) or len(item["position"]) != 3:
                raise ValueError("position needs a list of three numbers")
            pos = [_finite(v, "position") for v in item["position"]]
            if any(abs(v) > 1000 for v in pos):
                raise ValueError(f"position {pos} is far outside any building")
            yaw_deg = _finite(item.get("yaw_deg", 0.0), "yaw_deg")
            tol = item.get("tolerance_m")
            if tol is not None:
                tol = _finite(tol, "tolerance_m")
                if not 0 <= tol <= 2:
                    raise ValueError(f"tolerance_m must be in [0, 2] m, got {tol:g}")
            description = item.get("description", "")
            if not isinstance(description, str) or len(description) > 500:
                raise ValueError("description must be text of at most 500 characters")
            out.append(Waypoint(np.array(pos), math.radians(yaw_deg), description, tol))
        except (KeyError, TypeError, ValueError) as exc:
            raise AcdcInputError(f"--waypoints {path}: entry {k} is malformed ({quote(str(exc))[1:-1]}); "
                                 "write {position: [x, y, z], yaw_deg: 90, description: '...'}") from None
    return out


def _write_outputs(plan, out_dir: Path, name: str, scene=None, solver=None) -> None:
    from acdc_drake.core.errors import AcdcSolverError
    from acdc_drake.core.outputs import staged_files
    from acdc_drake.planning.export import write_csv, write_json
    from acdc_drake.planning.figures import plot_plan

    check_plan_meets_constraints(plan, solver)
    samples = plan.samples(1000.0)
    if samples["violation_ratio"] > 0:
        raise AcdcSolverError(f"planner: the trajectory breaks a dynamic limit (violation ratio "
                              f"{samples['violation_ratio']:.3g}, {plan.status}); relax the limits")
    with staged_files(out_dir) as staged:
        csv = write_csv(staged / f"{name}.csv", samples)
        js = write_json(staged / f"{name}.json", plan.position, plan.yaw, plan.model, plan.chart,
                        extra={"pass_times": plan.pass_times.tolist()})
        png = plot_plan(plan, samples, staged / f"{name}.png", title=name, scene=scene)
    csv, js, png = (out_dir / p.name for p in (Path(csv), Path(js), Path(png)))
    w = samples["body_rates"]
    print(f"lap {plan.duration:.3f} s, solve {plan.solve_s:.2f} s, violation ratio {samples['violation_ratio']:.3g}, "
          f"rotor thrust [{samples['rotor_thrusts'].min():.3f}, {samples['rotor_thrusts'].max():.3f}] N, "
          f"|w_xy| <= {np.abs(w[:, :2]).max():.2f}, |w_z| <= {np.abs(w[:, 2]).max():.2f} rad/s")
    print(f"status: {plan.status}")
    print(f"wrote {csv}, {js}, {png}")


def _cmd_plan_tour(args) -> int:
    from acdc_drake.core.outputs import check_output_folder
    from acdc_drake.scenario import scenario_from_args

    scenario = scenario_from_args(args)
    check_output_folder(Path(args.out_dir), "--out_dir")
    waypoints = _read_waypoints(Path(args.waypoints)) if args.waypoints else None
    if waypoints is None and not 2 <= args.auto <= 30:
        raise AcdcInputError(f"--auto: {args.auto}; ask for 2 to 30 waypoints")
    if waypoints is not None and len(waypoints) < 2:
        raise AcdcInputError(f"--waypoints {args.waypoints}: the planner needs at least 2 waypoints, got "
                             f"{len(waypoints)}")
    from acdc_drake.scene.setup import setup_checked

    # Positions inside an obstacle or outside every room are refused from
    # the scene alone, before the traversability map is computed.
    setup = setup_checked(scenario, {f"--waypoints entry {k}": w.position for k, w in enumerate(waypoints or [])},
                          min_clearance_m=0.0)
    # The planner (Drake's solvers) once the inputs are known good.
    from acdc_drake.planning.tour import plan_tour
    from acdc_drake.planning.tour_waypoints import tour_waypoints

    cfg = scenario.planning
    if waypoints is None:
        radius = cfg.safety_margin_m + math.sqrt(3.0) * setup.tmap.resolution + 0.05
        waypoints = tour_waypoints(setup.scene, setup.tmap, args.auto, radius)
    plan = plan_tour(waypoints, setup.tmap, cfg)
    _write_outputs(plan, Path(args.out_dir), f"tour_{scenario.scene}_{len(waypoints)}wp", setup.scene, cfg.solver)
    return 0


def _check_track_numbers(data: dict, where: str) -> None:
    """Positions are three finite numbers, sizes positive, margins and
    lengths non-negative: the loader takes them as they come."""

    def vector(value, what):
        if not isinstance(value, list) or len(value) != 3:
            raise AcdcInputError(f"{where}: {what} must be a list of three numbers, got {value!r:.80}")
        for v in value:
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                raise AcdcInputError(f"{where}: {what} must hold finite numbers, got {value!r:.80}")

    for state in ("initState", "endState"):
        if isinstance(data.get(state), dict) and "pos" in data[state]:
            vector(data[state]["pos"], f"{state}.pos")
    orders = data.get("orders", [])
    for name in orders if isinstance(orders, list) else [orders]:
        gate = data.get(name)
        if not isinstance(gate, dict):
            raise AcdcInputError(f"{where}: gate {name!r} must be a mapping of its type, position and size")
        if "position" in gate:
            vector(gate["position"], f"{name}.position")
        if "rpy" in gate:
            vector(gate["rpy"], f"{name}.rpy")
        for key, positive in (("width", True), ("height", True), ("radius", True), ("length", False),
                              ("margin", False), ("marginW", False), ("marginH", False), ("midpoints", False)):
            if key not in gate:
                continue
            v = gate[key]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
                    or (v <= 0 if positive else v < 0) or abs(v) > 1000:
                raise AcdcInputError(f"{where}: {name}.{key} = {v!r:.40} must be a finite number "
                                     f"{'> 0' if positive else '>= 0'} (m)")


def _cmd_plan_race(args) -> int:
    from acdc_drake.planning.quadrotor import load_cpc_quadrotor
    from acdc_drake.planning.race import plan_race, racing_solver_config
    from acdc_drake.planning.racetrack import load_race_track
    from acdc_drake.planning.time_optimal import DynamicLimits

    from acdc_drake.core.outputs import check_output_folder
    from acdc_drake.scenario import load_yaml_file

    check_output_folder(Path(args.out_dir), "--out_dir")
    if args.solver not in ("ipopt", "snopt"):
        raise AcdcInputError(f"--solver {args.solver!r}: choose ipopt or snopt")
    # Malformed or non-UTF-8 files get one line here, before the loaders.
    for flag, path in (("--track", args.track), ("--quad", args.quad)):
        data = load_yaml_file(Path(path), flag)
        if not isinstance(data, dict):
            raise AcdcInputError(f"{flag} {path}: expected a YAML mapping")
        if flag == "--track":
            _check_track_numbers(data, f"--track {path}")
    from acdc_drake.core.errors import quote

    try:
        track = load_race_track(Path(args.track))
    except (AttributeError, TypeError, ValueError, KeyError, IndexError) as exc:
        raise AcdcInputError(f"--track {args.track}: malformed race track ({quote(str(exc))[1:-1]})") from None
    for gate in track.gates:
        for s in gate.crossings:
            values = np.concatenate([np.ravel(np.asarray(v, float)) for v in vars(s).values()
                                     if isinstance(v, (np.ndarray, float, int))] or [np.zeros(1)])
            if not np.all(np.isfinite(values)):
                raise AcdcInputError(f"--track {args.track}: gate {gate.name!r} has a non-finite number")
    if not np.all(np.isfinite(track.start)) or not np.all(np.isfinite(track.end)):
        raise AcdcInputError(f"--track {args.track}: initState/endState positions must be finite")
    try:
        model, lim = load_cpc_quadrotor(Path(args.quad))
        omega = lim["omega_max"]
        limits = DynamicLimits(lim["thrust_min_N"], lim["thrust_max_N"], omega[0], omega[2])
    except (AttributeError, TypeError, ValueError, KeyError, IndexError) as exc:
        raise AcdcInputError(f"--quad {args.quad}: malformed quadrotor file ({quote(str(exc))[1:-1]})") from None
    numbers = [model.mass_kg, model.gravity, model.arm_length_m, model.torque_coefficient, *model.inertia,
               lim["thrust_max_N"], *omega]
    if not all(math.isfinite(v) and v > 0 for v in numbers) or not (math.isfinite(lim["thrust_min_N"])
                                                                   and lim["thrust_min_N"] >= 0):
        raise AcdcInputError(f"--quad {args.quad}: mass, gravity, inertia, armLength, torCoeff, thrust_max and "
                             "omega_max must be finite and positive, thrust_min finite and >= 0")
    # The planner slows a lap until it meets the limits: a quadrotor that can
    # barely hover or turn would need a lap days long.
    if 4 * lim["thrust_max_N"] < 1.2 * model.mass_kg * model.gravity or min(omega) < 0.5:
        raise AcdcInputError(f"--quad {args.quad}: thrust_max must give at least 1.2 times the weight over four "
                             "rotors and every omega_max be at least 0.5 rad/s")
    plan = plan_race(track, model, limits, racing_solver_config(solver=args.solver))
    _write_outputs(plan, Path(args.out_dir), track.name)
    return 0


def register(subparsers) -> None:
    from acdc_drake.scenario import add_scenario_arguments

    p = subparsers.add_parser("plan-tour", help="plan a trajectory through waypoints in the scenario's scene")
    add_scenario_arguments(p)
    group = p.add_mutually_exclusive_group()
    group.add_argument("--waypoints", default=None,
                       help="YAML list of {position: [x, y, z], yaw_deg, description, tolerance_m}")
    group.add_argument("--auto", type=int, default=8, help="pick this many waypoints across the rooms")
    p.add_argument("--out_dir", default="analysis/figures/planner/cli")
    p.set_defaults(handler=_cmd_plan_tour)

    p = subparsers.add_parser("plan-race", help="time-optimal lap of a TOGT race track with its quadrotor limits")
    togt = shared_dir() / "benchmarks" / "togt"
    p.add_argument("--track", default=str(togt / "race_uzh_7g_multiprisma.yaml"))
    p.add_argument("--quad", default=str(togt / "cpc_quad.yaml"))
    p.add_argument("--solver", default="ipopt")
    p.add_argument("--out_dir", default="analysis/figures/planner/cli")
    p.set_defaults(handler=_cmd_plan_race)
