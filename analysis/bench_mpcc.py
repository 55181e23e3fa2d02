"""Benchmark of the MPCC on the ideal simulation and the hardware-like rig.

    OMP_NUM_THREADS=1 python analysis/bench_mpcc.py --out F.json
    OMP_NUM_THREADS=1 python analysis/bench_mpcc.py --solver ipopt_nlp --out F.json

Pins itself to one CPU core.  With the default `--solver rti_osqp` it flies
5 indoor trajectories (<= 2 m/s, the default indoor quadrotor) and one fast
racing curve (the CPC quadrotor), plus the cottage scene trajectories, each
in the ideal simulation and on the hardware-like plant, with the
real-time-iteration MPCC, and writes the metrics plus PNG figures.

`--solver ipopt_nlp` flies the 5 analytic indoor trajectories (ideal and
hardware-like) with the full nonlinear MPCC (IPOPT) instead and writes its
metrics under the key "ipopt_nlp"; `--solver both` does both.  When F.json
exists, a run replaces only the sections it measured (the RTI rows or the
"ipopt_nlp" key) and keeps the other.  The IPOPT section is written after
every trajectory, so a run cut short leaves the flights it finished.

Solve times are reported as wall clock and as the thread's CPU time (the two
differ when other processes share the core).
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "analysis"))

from acdc_drake.control import reference as refs  # noqa: E402
from acdc_drake.control.config import ControllerConfig, HardwareConfig  # noqa: E402
from acdc_drake.control.figures import plot_flights, plot_hil_summary  # noqa: E402
from acdc_drake.control.flight import fly, tracking_metrics  # noqa: E402
from acdc_drake.control.reference import ReferencePath  # noqa: E402
from acdc_drake.core.vehicle import load_vehicle  # noqa: E402
from provenance import finish, start  # noqa: E402

RACING_OVERRIDES = {"weights.schedule": 2000.0, "osqp_polish": True}
TARGETS = {"solve_ms_median": 10.0, "solve_ms_p99": 25.0, "indoor_hardware_rmse_m": 0.05, "indoor_hardware_max_err_m": 0.15}


def scene_trajectory():
    """An orbit inside the cottage scene (see control.scene_paths.scene_orbit).
    Returns (NamedReference, scene) or (None, reason)."""
    try:
        from acdc_drake.control.scene_paths import scene_orbit
        from acdc_drake.scene import load_scene

        scene = load_scene("cottage")
        return scene_orbit(scene, load_vehicle("indoor_quad")), scene
    except Exception as exc:  # recorded in the JSON: the bench still measures the analytic paths
        return None, f"cottage orbit unavailable: {type(exc).__name__}: {exc}"


def planner_tour(scene, n_waypoints: int = 4):
    """A trajectory from the team's planner (acdc_drake.planning.plan_tour:
    A*, corridor boxes, time-optimal solve, yaw spline) through waypoints
    picked across the cottage's rooms by planning.tour_waypoints."""
    import math

    from acdc_drake.control.reference import NamedReference
    from acdc_drake.planning.config import PlannerConfig
    from acdc_drake.planning.tour import plan_tour
    from acdc_drake.planning.tour_waypoints import tour_waypoints
    from acdc_drake.scene.traversability import load_or_compute_traversability

    tmap = load_or_compute_traversability(scene)
    cfg = PlannerConfig()
    radius = cfg.safety_margin_m + math.sqrt(3.0) * tmap.resolution + 0.05
    waypoints = tour_waypoints(scene, tmap, n_waypoints, radius)
    plan = plan_tour(waypoints, tmap, cfg, vehicle=load_vehicle("indoor_quad"))
    return NamedReference(
        "cottage_planner_tour", plan.position_trajectory(), plan.yaw_trajectory(),
        f"planner tour through {n_waypoints} cottage waypoints (plan_tour, {plan.duration:.1f} s, status {plan.status})")


def hil_difference(a, b) -> dict:
    n = min(len(a.times), len(b.times))
    d = np.linalg.norm(a.positions[:n] - b.positions[:n], axis=1)
    return {"rms_m": float(np.sqrt(np.mean(d**2))), "max_m": float(d.max())}


def pct(values, q):
    return float(np.percentile(values, q)) if values else float("nan")


def ipopt_section(args, hw: HardwareConfig, write) -> dict:
    """The full nonlinear MPCC (IPOPT) on the analytic indoor trajectories,
    ideal and hardware-like; `write(section)` is called after each one."""
    period = args.ipopt_control_period
    base = ControllerConfig(solver="ipopt_nlp", control_period_s=period, ipopt_max_iter=args.ipopt_max_iter,
                            ipopt_max_wall_time_s=args.ipopt_max_wall_time)
    section = {
        "controller": {"solver": "ipopt_nlp: one MathematicalProgram (RK4 multiple shooting, exact tracking cost) "
                                 "solved by pydrake IpoptSolver (L-BFGS Hessian, SPRAL), warm-started",
                       "control_period_s": period, "horizon_steps": base.horizon_steps,
                       "horizon_s": base.horizon_steps * base.horizon_step_s, "ipopt_max_iter": base.ipopt_max_iter,
                       "ipopt_max_wall_time_s": base.ipopt_max_wall_time_s, "ipopt_tol": base.ipopt_tol,
                       "ipopt_accept_defect": base.ipopt_accept_defect,
                       "ipopt_lbfgs_history": base.ipopt_lbfgs_history},
        "note": ("same trajectories, hardware model and costs as the RTI rows; the control period is the one above "
                 "(the RTI rows use 0.01 s); solve = the IpoptSolver.Solve call"),
        "trajectories": [],
        "complete": False,
    }
    indoor = [refs.minimum_jerk(), refs.lemniscate(), refs.helix_orbit(), refs.figure_eight(), refs.circle()]
    if args.only:
        indoor = [r for r in indoor if r.name in set(args.only.split(","))]
    solve, solve_cpu, iterations = [], [], []
    vehicle = load_vehicle("indoor_quad")
    for ref in indoor:
        path = ReferencePath(ref.position, ref.yaw)
        row = {"trajectory": ref.name, "kind": "indoor", "vehicle": "indoor_quad", "duration_s": path.duration,
               "plan_max_speed_m_s": path.max_speed()}
        for label, hardware in (("ideal", None), ("hardware", hw)):
            cfg = dataclasses.replace(base, latency_compensation_s=0.0 if hardware is None else hardware.latency_s)
            t0, c0 = time.time(), time.process_time()
            flight = fly(path, vehicle, cfg, hardware, label=label)
            metrics = tracking_metrics(flight)
            metrics["flight_wall_s"], metrics["flight_cpu_s"] = time.time() - t0, time.process_time() - c0
            row[label] = metrics
            solve += flight.log.solve_ms
            solve_cpu += flight.log.solve_cpu_ms
            iterations += flight.log.solver_iterations
            print(f"[ipopt_nlp] {ref.name:>14s} {label:>8s}: rmse {100*metrics['rmse_m']:.2f} cm, max "
                  f"{100*metrics['max_err_m']:.2f} cm, solve median {metrics['solve_ms_median']:.0f} ms (cpu "
                  f"{metrics['solve_cpu_ms_median']:.0f}), p99 {metrics['solve_ms_p99']:.0f} ms, iterations median "
                  f"{metrics.get('solver_iterations_median', float('nan')):.0f}, failures {metrics['solver_failures']}, "
                  f"fallback {metrics['fallback_engaged']}", flush=True)
        section["trajectories"].append(row)
        hw_rows = [r["hardware"] for r in section["trajectories"]]
        section.update({
            "solve_ms_median": pct(solve, 50), "solve_ms_p99": pct(solve, 99),
            "solve_cpu_ms_median": pct(solve_cpu, 50), "solve_cpu_ms_p99": pct(solve_cpu, 99),
            "solver_iterations_median": pct(iterations, 50), "solver_iterations_max": max(iterations, default=0),
            "rmse_m": {r["trajectory"]: {k: r[k]["rmse_m"] for k in ("ideal", "hardware")} for r in section["trajectories"]},
            "max_err_m": {r["trajectory"]: {k: r[k]["max_err_m"] for k in ("ideal", "hardware")} for r in section["trajectories"]},
            "indoor_hardware_rmse_m_max": max(r["rmse_m"] for r in hw_rows),
            "indoor_hardware_max_err_m_max": max(r["max_err_m"] for r in hw_rows),
            "solver_failures_total": int(sum(r[k]["solver_failures"] for r in section["trajectories"] for k in ("ideal", "hardware"))),
            "fallback_engaged_any": any(r[k]["fallback_engaged"] for r in section["trajectories"] for k in ("ideal", "hardware")),
        })
        section["real_time_at_control_period"] = {
            "control_period_ms": 1e3 * period,
            "median": section["solve_ms_median"] <= 1e3 * period, "p99": section["solve_ms_p99"] <= 1e3 * period,
            "cpu_median": section["solve_cpu_ms_median"] <= 1e3 * period,
        }
        write(section)
    section["complete"] = not args.only
    write(section)
    return section


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", required=True, help="JSON file to write (sections this run does not measure are kept)")
    ap.add_argument("--figures", default=str(REPO / "analysis" / "figures" / "control"), help="folder for PNGs")
    ap.add_argument("--only", default="", help="comma-separated trajectory names (default: all)")
    ap.add_argument("--no-scene", action="store_true", help="skip the cottage scene trajectory")
    ap.add_argument("--solver", choices=("rti_osqp", "ipopt_nlp", "both"), default="rti_osqp",
                    help="which MPCC solver(s) to measure (default: the real-time-iteration QP)")
    ap.add_argument("--ipopt-control-period", type=float, default=ControllerConfig().control_period_s,
                    help="control period of the IPOPT flights, s")
    ap.add_argument("--ipopt-max-iter", type=int, default=ControllerConfig().ipopt_max_iter,
                    help="IPOPT iterations per control period")
    ap.add_argument("--ipopt-max-wall-time", type=float, default=0.0,
                    help="IPOPT wall-time limit per period, s (default 0: none, so that a busy machine does not "
                         "change the flights; the iteration cap bounds each solve)")
    args = ap.parse_args(argv)
    prov = start()
    try:
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    except (AttributeError, OSError):
        pass
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    previous = json.loads(out.read_text()) if out.exists() else {}
    hw = HardwareConfig()
    if args.solver in ("ipopt_nlp", "both"):
        def write(section):
            merged = dict(previous)
            merged["ipopt_nlp"] = section
            section["provenance"] = finish(prov)
            out.write_text(json.dumps(merged, indent=2, default=float))

        section = ipopt_section(args, hw, write)
        previous["ipopt_nlp"] = section
        print(json.dumps({"ipopt_nlp": {k: section[k] for k in (
            "solve_ms_median", "solve_ms_p99", "solve_cpu_ms_median", "solve_cpu_ms_p99", "solver_iterations_median",
            "rmse_m", "max_err_m", "solver_failures_total", "fallback_engaged_any", "real_time_at_control_period",
            "complete")}}, indent=1))
        if args.solver == "ipopt_nlp":
            return 0
    figures = Path(args.figures)
    figures.mkdir(parents=True, exist_ok=True)

    indoor = [refs.circle(), refs.figure_eight(), refs.lemniscate(), refs.helix_orbit(), refs.minimum_jerk()]
    cases = [(r, "indoor_quad", "indoor") for r in indoor]
    cases.append((refs.racing_ellipse(), "cpc_quad", "racing"))
    scene_note = "skipped (--no-scene)"
    scene = None
    if not args.no_scene:
        cand, scene_or_reason = scene_trajectory()
        if cand is None:
            scene_note = scene_or_reason
        else:
            scene = scene_or_reason
            cases.append((cand, "indoor_quad", "indoor_scene"))
            scene_note = cand.description
            try:
                tour = planner_tour(scene)
                cases.append((tour, "indoor_quad", "indoor_scene"))
                scene_note += "; " + tour.description
            except Exception as exc:  # recorded in the JSON: the bench still measures the other paths
                scene_note += f"; planner tour unavailable: {type(exc).__name__}: {exc}"
    if args.only:
        keep = set(args.only.split(","))
        cases = [c for c in cases if c[0].name in keep]

    rows, all_solve, all_solve_cpu, all_step, all_step_cpu = [], [], [], [], []
    load_before = os.getloadavg()
    t_start = time.time()
    for ref, vehicle_name, kind in cases:
        vehicle = load_vehicle(vehicle_name)
        path = ReferencePath(ref.position, ref.yaw)
        row = {"trajectory": ref.name, "kind": kind, "vehicle": vehicle_name, "description": ref.description,
               "duration_s": path.duration, "plan_max_speed_m_s": path.max_speed()}
        flights = []
        for label, hardware in (("ideal", None), ("hardware", hw)):
            cfg = ControllerConfig()
            cfg.latency_compensation_s = 0.0 if hardware is None else hardware.latency_s
            if kind == "racing":
                # Racing tuning: at ~10 m/s a small timing slip is a large
                # distance, so progress is held harder to the clock, and the
                # QP solution is polished (without it the inexact QP
                # solutions made the tracking error ~10x larger).
                cfg.weights.schedule = RACING_OVERRIDES["weights.schedule"]
                cfg.osqp_polish = RACING_OVERRIDES["osqp_polish"]
            row.setdefault("controller_overrides", dict(RACING_OVERRIDES) if kind == "racing" else {})
            flight = fly(path, vehicle, cfg, hardware, label=label)
            metrics = tracking_metrics(flight, scene if kind == "indoor_scene" else None)
            row[label] = metrics
            flights.append(flight)
            all_solve += flight.log.solve_ms
            all_solve_cpu += flight.log.solve_cpu_ms
            all_step += flight.log.step_ms
            all_step_cpu += flight.log.step_cpu_ms
            print(f"{ref.name:>22s} {label:>8s}: rmse {100*metrics['rmse_m']:.2f} cm, max {100*metrics['max_err_m']:.2f} cm, "
                  f"thrust ratio {metrics['max_rotor_thrust_ratio']:.2f}, solve median {metrics['solve_ms_median']:.2f} ms "
                  f"(cpu {metrics['solve_cpu_ms_median']:.2f}), collisions {metrics['collisions']}", flush=True)
        row["sim_vs_hardware"] = hil_difference(flights[0], flights[1])
        row["figure"] = str(plot_flights(flights, figures / f"mpcc_{ref.name}.png",
                                         f"{ref.name} ({vehicle_name}): {ref.description}").relative_to(REPO)) if figures.is_relative_to(REPO) else str(figures / f"mpcc_{ref.name}.png")
        rows.append(row)
    summary_png = plot_hil_summary(rows, figures / "mpcc_hil_summary.png")

    indoor_hw = [r["hardware"] for r in rows if r["kind"].startswith("indoor")]
    result = {
        "machine": {"platform": platform.platform(), "cpu_affinity": sorted(os.sched_getaffinity(0)),
                    "load_average_before": load_before, "load_average_after": os.getloadavg(),
                    "note": "wall-clock times include waiting for the core when other processes share it; "
                            "cpu times count only this thread's computation"},
        "controller": {"control_period_s": ControllerConfig().control_period_s,
                       "horizon_s": ControllerConfig().horizon_steps * ControllerConfig().horizon_step_s,
                       "horizon_steps": ControllerConfig().horizon_steps,
                       "solver": "rti_osqp: one QP per period, OSQP via pydrake OsqpSolver"},
        "solve_ms_median": pct(all_solve, 50),
        "solve_ms_p99": pct(all_solve, 99),
        "solve_cpu_ms_median": pct(all_solve_cpu, 50),
        "solve_cpu_ms_p99": pct(all_solve_cpu, 99),
        "step_ms_median": pct(all_step, 50),
        "step_ms_p99": pct(all_step, 99),
        "step_cpu_ms_median": pct(all_step_cpu, 50),
        "step_cpu_ms_p99": pct(all_step_cpu, 99),
        "solve_ms_definition": "solve = the OsqpSolver.Solve call; step = linearisation + coefficient updates + solve",
        "indoor_hardware_rmse_m_max": max(r["rmse_m"] for r in indoor_hw) if indoor_hw else None,
        "indoor_hardware_max_err_m_max": max(r["max_err_m"] for r in indoor_hw) if indoor_hw else None,
        "collisions_total": int(sum(r[k]["collisions"] for r in rows for k in ("ideal", "hardware"))),
        "scene_trajectory": scene_note,
        "scene_content_hash": scene.content_hash() if scene is not None else None,
        "hardware_model": {k: v for k, v in vars(hw).items()},
        "targets": TARGETS,
        "trajectories": rows,
        "hil_summary_figure": str(summary_png.relative_to(REPO)) if summary_png.is_relative_to(REPO) else str(summary_png),
        "wall_time_s": time.time() - t_start,
    }
    result["targets_met"] = {
        "solve_ms_median": result["solve_ms_median"] <= TARGETS["solve_ms_median"],
        "solve_ms_p99": result["solve_ms_p99"] <= TARGETS["solve_ms_p99"],
        "indoor_hardware_rmse_m": bool(indoor_hw) and result["indoor_hardware_rmse_m_max"] <= TARGETS["indoor_hardware_rmse_m"],
        "indoor_hardware_max_err_m": bool(indoor_hw) and result["indoor_hardware_max_err_m_max"] <= TARGETS["indoor_hardware_max_err_m"],
        "collisions": result["collisions_total"] == 0,
    }
    if "ipopt_nlp" in previous:
        result["ipopt_nlp"] = previous["ipopt_nlp"]
    result["provenance"] = finish(prov)
    out.write_text(json.dumps(result, indent=2, default=float))
    print(json.dumps({k: result[k] for k in ("solve_ms_median", "solve_ms_p99", "solve_cpu_ms_median", "solve_cpu_ms_p99",
                                             "step_ms_median", "step_ms_p99", "step_cpu_ms_median", "step_cpu_ms_p99",
                                             "indoor_hardware_rmse_m_max", "indoor_hardware_max_err_m_max",
                                             "collisions_total", "targets_met", "scene_trajectory")}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
