"""The main job: a scenario in, the run's outputs on disk.

Stages run in paper order inside one Drake diagram (`mission.py`); this
module sets up the scene, runs the mission and writes what a person wants to
look at: the footage, the Meshcat replay, the map with numbered waypoints,
the before/after views of the refinement, the plan and tracking figures and
a summary.  Everything is written into a temporary folder beside
`output_dir` that replaces it only once complete (outputs.run_folder), so a
failed or interrupted run leaves the previous run as it was.  Keys in the
scenario are never written: the summary holds them redacted.
"""

from __future__ import annotations

import json
import re
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from acdc_drake.core.errors import REDACTED, is_secret_field, redact
from acdc_drake.scenario import Scenario


@dataclass
class RunOutputs:
    output_dir: Path
    files: dict[str, Path] = field(default_factory=dict)
    # Seconds by stage, in the order they ran, and the whole run's "total".
    timings_s: dict[str, float] = field(default_factory=dict)


def _log(message: str) -> None:
    print(f"[acdc] {redact(message)}", file=sys.stderr, flush=True)


def redacted_dict(data):
    """A copy of asdict(...) data with every key's value replaced."""
    if isinstance(data, dict):
        return {k: (REDACTED if is_secret_field(str(k)) and v else redacted_dict(v)) for k, v in data.items()}
    if isinstance(data, list):
        return [redacted_dict(v) for v in data]
    if isinstance(data, str):
        return redact(data)
    return data


def run(scenario: Scenario, serve_meshcat: bool = True) -> RunOutputs:
    """Run the mission; the outputs appear in `scenario.output_dir` all at
    once when it succeeds, and nothing of it appears when it does not."""
    from acdc_drake.core.outputs import final_path, run_folder

    final = Path(scenario.output_dir)
    with run_folder(final) as staged:
        out = _run_into(scenario, staged, serve_meshcat)
    return RunOutputs(final, {k: final_path(v, staged, final.absolute()) for k, v in out.files.items()}, out.timings_s)


def _run_into(scenario: Scenario, staged: Path, serve_meshcat: bool) -> RunOutputs:
    from acdc_drake.mission import run_mission
    from acdc_drake.scene.figures import save_topdown_map
    from acdc_drake.scene.setup import build_scene

    out = RunOutputs(staged)
    t0 = time.time()
    _log(f"scene {scenario.scene!r}: generating and computing the traversability map")
    setup = build_scene(scenario)
    scene_s = time.time() - t0
    _log(f"scene ready: {len(setup.scene.objects)} primitives, {len(setup.scene.rooms)} rooms ({scene_s:.1f} s)")
    out.files["map"] = save_topdown_map(setup.scene, setup.tmap, out.output_dir / "map_topdown.png")

    meshcat = None
    if scenario.visualization.meshcat:
        from acdc_drake.scene.meshcat_view import publish_scene, publish_traversability, start_meshcat

        meshcat = start_meshcat()
        publish_scene(meshcat, setup.scene)
        if scenario.visualization.show_traversability:
            publish_traversability(meshcat, setup.tmap)
            meshcat.SetProperty("/traversability", "visible", False)
        if serve_meshcat:
            _log(f"Meshcat at {meshcat.web_url()} (closes when the run ends)")

    result = run_mission(scenario, setup, out.output_dir, meshcat)
    t_outputs = time.time()
    out.files.update(result.files)
    samples = result.plan.samples(1000.0)  # 1 kHz check, shared by the outputs and the summary
    out.files.update(_write_mission_outputs(scenario, setup, result, samples, out.output_dir, meshcat))
    if scenario.visualization.meshcat and scenario.visualization.write_html:
        from acdc_drake.scene.meshcat_replay import write_mission_replay

        out.files["meshcat_html"] = write_mission_replay(meshcat, out.output_dir / "meshcat.html", setup.scene, result)
    from acdc_drake.core.outputs import final_path

    out.files["summary"] = path = out.output_dir / "summary.json"
    final_files = {k: final_path(v, staged, Path(scenario.output_dir).absolute()) for k, v in out.files.items()}
    summary = _summary(scenario, setup, result, samples, time.time() - t0, final_files)
    path.write_text(json.dumps(summary, indent=2))
    out.timings_s = {"scene": scene_s, **{k: v for k, v in result.timings_s.items() if k != "total"},
                     "outputs": time.time() - t_outputs, "total": time.time() - t0}
    return out


def _write_mission_outputs(scenario, setup, result, samples: dict, out_dir: Path, meshcat) -> dict:
    from acdc_drake.control.figures import plot_flights
    from acdc_drake.mission_figures import save_before_after, save_waypoint_map
    from acdc_drake.planning.export import write_csv, write_json
    from acdc_drake.planning.figures import plot_plan
    from acdc_drake.scene.meshcat_view import draw_camera_frustum

    files = {}
    plan = result.plan
    files["trajectory_csv"] = write_csv(out_dir / "trajectory.csv", samples)
    files["trajectory_json"] = write_json(out_dir / "trajectory.json", plan.position, plan.yaw, plan.model, plan.chart,
                                          extra={"pass_times": plan.pass_times.tolist()})
    files["plan_figure"] = plot_plan(plan, samples, out_dir / "plan.png", title=f"{setup.scene.name} tour",
                                     scene=setup.scene)
    files["tracking_figure"] = plot_flights([result.flight], out_dir / "tracking.png",
                                            title=f"{setup.scene.name}: planned vs flown")
    files["waypoint_map"] = save_waypoint_map(
        setup.scene, setup.tmap, result.initial_waypoints, result.refined_waypoints, result.flight,
        out_dir / "waypoints_map.png", title=f"{setup.scene.name}: {scenario.prompt}",
    )
    files["refinement_views"] = save_before_after(
        result.view_renderer, result.initial_waypoints, result.refined_waypoints, out_dir / "refinement_before_after.png"
    )
    if getattr(result, "shot_list", None) is not None:
        # The director's shot list: subjects, shot types, pace, order, exclusions, warnings.
        files["plan"] = out_dir / "plan.json"
        plan_json = result.shot_list.to_json()
        # The turns that made the plan: the prompt, then each follow-up.
        plan_json["history"] = plan_json.get("history") or [{"prompt": scenario.prompt}]
        files["plan"].write_text(json.dumps({"prompt": scenario.prompt, "environment": result.environment_text,
                                             **plan_json}, indent=2))
    if meshcat is not None:
        from pydrake.geometry import Rgba

        for i, w in enumerate(result.refined_waypoints):
            draw_camera_frustum(meshcat, f"/waypoints/{i + 1:02d}", w.X_WC(), setup.intrinsics)
        for i, w in enumerate(result.initial_waypoints):
            draw_camera_frustum(meshcat, f"/waypoints_initial/{i + 1:02d}", w.X_WC(), setup.intrinsics,
                                rgba=Rgba(0.2, 0.4, 1.0, 1.0))
    return files


def _summary(scenario, setup, result, samples: dict, seconds: float, files: dict) -> dict:
    from acdc_drake.control.flight import tracking_metrics

    def wp(w):
        return {"description": w.description, "x": round(w.x, 3), "y": round(w.y, 3), "z": round(w.z, 3),
                "yaw_deg": round(float(np.degrees(w.yaw)), 1)}

    return {
        "scenario": redacted_dict(asdict(scenario)),
        "scene": {"name": setup.scene.name, "seed": setup.scene.seed},
        "environment": redact(result.environment_text),
        "initial_waypoints": [wp(w) for w in result.initial_waypoints],
        "refined_waypoints": [wp(w) for w in result.refined_waypoints],
        "plan": {"duration_s": round(result.plan.duration, 3), "status": result.plan.status,
                 "solve_s": round(result.plan.solve_s, 3), "violation_ratio": float(samples["violation_ratio"])},
        "flight": tracking_metrics(result.flight, setup.scene),
        "footage_frames": result.footage_frames,
        "dropped_waypoints": result.dropped_waypoints,
        "dropped_waypoint_details": result.dropped_waypoint_details,
        "unreachable_visited_rooms": result.unreachable_visited_rooms,
        "timings_s": {k: round(v, 1) for k, v in result.timings_s.items()},
        "seconds": round(seconds, 1),
        # CPU time of this process, all its threads (the footage encoder's
        # ffmpeg process aside).
        "cpu_seconds": round(time.process_time(), 1),
        "files": {k: str(v) for k, v in files.items()},
    }


_TURN_SUFFIX = re.compile(r"_turn\d+$")


def follow_up_scenario(from_dir, follow_up: str, scenario_texts=None, output_dir: str | None = None) -> Scenario:
    """The scenario of a follow-up turn on the run in `from_dir`: that run's
    scenario (its summary.json), the overrides given, the follow-up and the
    plan it changes, and its own output folder (`<from_dir>_turn<N>`
    unless `output_dir` is given).  Refuses, before any work, a follow-up
    that cannot apply to the earlier plan as written."""
    import yaml

    from acdc_drake.core.errors import AcdcInputError
    from acdc_drake.director.follow_up import precheck_follow_up
    from acdc_drake.scenario import load_scenario

    base = Path(from_dir)
    summary_path, plan_path = base / "summary.json", base / "plan.json"
    for path in (summary_path, plan_path):
        if not path.is_file():
            raise AcdcInputError(f"--from {base}: has no {path.name}; pass the output folder of an earlier acdc run")
    try:
        summary, plan = json.loads(summary_path.read_text()), json.loads(plan_path.read_text())
        earlier = summary["scenario"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise AcdcInputError(f"--from {base}: cannot read its summary.json or plan.json ({e})") from None
    precheck_follow_up(follow_up, plan)
    # Keys were redacted when the summary was written: the new run takes
    # them from the environment or the overrides again.
    earlier = json.loads(json.dumps(earlier).replace(json.dumps(REDACTED), '""'))
    turn = len(plan.get("history") or [{"prompt": plan.get("prompt", "")}]) + 1
    out = output_dir or str(base.with_name(f"{_TURN_SUFFIX.sub('', base.name)}_turn{turn}"))
    texts = [yaml.safe_dump(earlier), *(scenario_texts or []),
             yaml.safe_dump({"output_dir": out, "director": {"follow_up": follow_up,
                                                             "follow_up_plan": str(plan_path.resolve())}})]
    return load_scenario(None, None, texts)
