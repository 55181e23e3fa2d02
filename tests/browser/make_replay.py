"""Write a small Meshcat replay for the browser test, cheaply: the cottage
with its ceilings, a short flight through three room centres (no planning,
no simulation: a straight-line flight at hover attitude), the vehicle model
animated along it, written by the same code as a mission's meshcat.html.

    python tests/browser/make_replay.py OUT.html

Prints one JSON line: the scene-tree paths the test must find.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO))

from acdc_drake.control.dynamics import hover_state  # noqa: E402
from acdc_drake.control.visual import record_vehicle_animation  # noqa: E402
from acdc_drake.core.vehicle import VehicleParams  # noqa: E402
from acdc_drake.scene import load_scene  # noqa: E402
from acdc_drake.scene.meshcat_replay import write_replay_html  # noqa: E402
from acdc_drake.scene.meshcat_view import publish_scene, start_meshcat  # noqa: E402

SPEED_M_S = 1.0
FPS = 10.0


def main(out: str) -> int:
    scene = load_scene("cottage")
    meshcat = start_meshcat()
    publish_scene(meshcat, scene)
    rooms = scene.rooms[:3]
    waypoints = np.array([[*r.center[:2], 1.3] for r in rooms])
    legs = np.linalg.norm(np.diff(waypoints, axis=0), axis=1)
    pass_times = np.concatenate([[0.0], np.cumsum(legs / SPEED_M_S)])
    times = np.linspace(0.0, pass_times[-1], int(pass_times[-1] * FPS) + 2)
    positions = np.column_stack([np.interp(times, pass_times, waypoints[:, j]) for j in range(3)])
    vehicle = VehicleParams()
    states = np.array([hover_state(vehicle, p, 0.0) for p in positions])
    record_vehicle_animation(meshcat, times, states, FPS)
    write_replay_html(meshcat, Path(out), scene, planned_xyz=positions, flown_xyz=positions + 0.05,
                      waypoints_xyz=waypoints)
    print(json.dumps({
        "html": str(out),
        "duration_s": float(times[-1]),
        "vehicle": "drake/visualizer",
        "path": ["flight", "planned_path"],
        "waypoints": len(waypoints),
        "rooms": ["scene"],
        "ceiling": ["scene_ceiling"],
    }))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "replay.html"))
