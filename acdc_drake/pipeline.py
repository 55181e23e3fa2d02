"""The main job: a scenario in, the run's outputs on disk.

Stages run in paper order; each writes its figures into the output
directory.  A user error anywhere raises `AcdcInputError` before anything is
reported as a result.
"""

from __future__ import annotations

import json
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

from acdc_drake.scenario import Scenario


@dataclass
class RunOutputs:
    output_dir: Path
    files: dict[str, Path] = field(default_factory=dict)


def _log(message: str) -> None:
    print(f"[acdc] {message}", file=sys.stderr, flush=True)


def run(scenario: Scenario, serve_meshcat: bool = True) -> RunOutputs:
    from acdc_drake.scene.figures import room_views, save_montage, save_topdown_map
    from acdc_drake.scene_setup import build_scene

    out = RunOutputs(Path(scenario.output_dir))
    out.output_dir.mkdir(parents=True, exist_ok=True)
    t0 = time.time()
    _log(f"scene {scenario.scene!r}: generating and computing the traversability map")
    setup = build_scene(scenario)
    _log(f"scene ready: {len(setup.scene.objects)} primitives, {len(setup.scene.rooms)} rooms ({time.time() - t0:.1f} s)")

    out.files["map"] = save_topdown_map(setup.scene, setup.tmap, out.output_dir / "map_topdown.png")
    _log("rendering one view per room")
    views = room_views(setup.scene, setup.tmap, setup.renderer())
    out.files["room_views"] = save_montage(
        views, out.output_dir / "room_views.png", f"{setup.scene.name}: one view per room"
    )

    if scenario.visualization.meshcat:
        from acdc_drake.scene.meshcat_view import publish_scene, publish_traversability, start_meshcat, write_static_html

        meshcat = start_meshcat()
        publish_scene(meshcat, setup.scene)
        if scenario.visualization.show_traversability:
            publish_traversability(meshcat, setup.tmap)
        if scenario.visualization.write_html:
            out.files["meshcat_html"] = write_static_html(meshcat, out.output_dir / "meshcat.html")
        if serve_meshcat:
            _log(f"Meshcat at {meshcat.web_url()} (closes when the run ends)")

    summary = {
        "scenario": asdict(scenario),
        "scene": {"name": setup.scene.name, "seed": setup.scene.seed, "rooms": [r.name for r in setup.scene.rooms]},
        "seconds": round(time.time() - t0, 2),
        "files": {k: str(v) for k, v in out.files.items()},
    }
    path = out.output_dir / "summary.json"
    path.write_text(json.dumps(summary, indent=2))
    out.files["summary"] = path
    return out
