"""A Meshcat replay of a flight that opens on the flight.

`write_replay_html` turns a Meshcat holding the scene and a recorded flight
into a static page that a person can open and understand at once:

- the camera frames the whole building from above at an angle (Meshcat's
  default camera sits near the world origin, inside a wall or under the
  floor of our scenes);
- ceilings stay hidden, with their visibility toggle (`scene_ceiling` in the
  control panel's scene tree), so the rooms can be seen from above;
- the planned path (black), the flown path (red) and the waypoints (numbered
  order from green to blue spheres) are drawn under `/flight`;
- the animation is loaded at its first frame, paused and ready to play,
  with the control panel open so that its play button and time scrubber
  are in view.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from pydrake.geometry import Meshcat, Rgba, Sphere
from pydrake.math import RigidTransform

from acdc_drake.scene.meshcat_view import CEILING_CLASSES, write_static_html
from acdc_drake.scene.model import SceneModel

# Meshcat's default perspective camera has a 75 deg vertical field of view.
MESHCAT_FOV_DEG = 75.0
# Look down at 50 deg: steep enough to see into rooms over their walls,
# shallow enough that walls still read as walls.
VIEW_ELEVATION_DEG = 50.0
# From the south-west corner, so that x runs to the right and y away from the viewer.
VIEW_AZIMUTH_DEG = -120.0
PLANNED_RGBA = Rgba(0.05, 0.05, 0.05, 1.0)
FLOWN_RGBA = Rgba(0.85, 0.1, 0.1, 1.0)
WAYPOINT_RADIUS_M = 0.12

# Runs in the page: opens the control panel (ceiling toggle, play button),
# and once the recorded animation has been decoded, enables its actions at
# time 0 without starting the clock.  Meshcat only enables them on Play, so
# a paused animation would otherwise ignore its time scrubber.
_PAGE_JS = """<script>
window.addEventListener('load', () => {
  viewer.gui.open();
  let tries = 0;
  const arm = setInterval(() => {
    const animator = viewer.animator;
    if (animator.actions.length === 0 && ++tries < 600) return;
    clearInterval(arm);
    for (const action of animator.actions) action.play();
    animator.seek(0);
  }, 100);
});
</script>
"""


def building_view(scene: SceneModel) -> tuple[np.ndarray, np.ndarray]:
    """Camera position and target (world frame) that frame the scene's
    floor plan from above at an angle, ceilings excluded from the extent."""
    boxes = [o.aabb() for o in scene.objects if o.object_class not in CEILING_CLASSES] or [scene.bounds()]
    lo = np.min([b[0] for b in boxes], axis=0)
    hi = np.max([b[1] for b in boxes], axis=0)
    target = np.array([0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), lo[2]])
    # Distance at which a sphere around the floor plan fits the field of view.
    radius = 0.5 * float(np.linalg.norm(hi[:2] - lo[:2]))
    distance = 1.05 * radius / math.sin(math.radians(0.5 * MESHCAT_FOV_DEG))
    el, az = math.radians(VIEW_ELEVATION_DEG), math.radians(VIEW_AZIMUTH_DEG)
    direction = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)])
    return target + distance * direction, target


def draw_flight(meshcat: Meshcat, planned_xyz=None, flown_xyz=None, waypoints_xyz=()) -> None:
    """Planned and flown paths as lines, waypoints as spheres coloured from
    green (first) to blue (last), under /flight."""
    if planned_xyz is not None and len(planned_xyz) > 1:
        meshcat.SetLine("/flight/planned_path", np.asarray(planned_xyz, float).T.copy(), 3.0, PLANNED_RGBA)
    if flown_xyz is not None and len(flown_xyz) > 1:
        meshcat.SetLine("/flight/flown_path", np.asarray(flown_xyz, float).T.copy(), 3.0, FLOWN_RGBA)
    waypoints = np.asarray(waypoints_xyz, float).reshape(-1, 3)
    for i, p in enumerate(waypoints):
        s = i / max(1, len(waypoints) - 1)
        path = f"/flight/waypoints/{i + 1:02d}"
        meshcat.SetObject(path, Sphere(WAYPOINT_RADIUS_M), Rgba(0.1, 0.8 - 0.5 * s, 0.2 + 0.7 * s, 1.0))
        meshcat.SetTransform(path, RigidTransform(p))


def write_replay_html(meshcat: Meshcat, path: Path, scene: SceneModel, planned_xyz=None, flown_xyz=None,
                      waypoints_xyz=()) -> Path:
    """Draw the flight, frame the building, hide the ceilings, load the
    recorded animation paused at its start, and write the static page."""
    draw_flight(meshcat, planned_xyz, flown_xyz, waypoints_xyz)
    meshcat.SetProperty("/scene_ceiling", "visible", False)
    camera, target = building_view(scene)
    meshcat.SetCameraPose(camera, target)
    recording = meshcat.get_mutable_recording()
    recording.set_autoplay(False)
    meshcat.PublishRecording()
    path = write_static_html(meshcat, path)
    html = path.read_text()
    at = html.rfind("</body>")
    path.write_text(html[:at] + _PAGE_JS + html[at:] if at >= 0 else html + _PAGE_JS)
    return path


def write_mission_replay(meshcat: Meshcat, path: Path, scene: SceneModel, result) -> Path:
    """`write_replay_html` for a mission's result (its plan, flight and
    refined waypoints)."""
    plan = result.plan
    position = plan.position_trajectory()
    times = np.linspace(position.start_time(), position.end_time(), max(2, int(plan.duration * 20)))
    planned = position.vector_values(times).T
    waypoints = [(w.x, w.y, w.z) for w in result.refined_waypoints]
    return write_replay_html(meshcat, path, scene, planned, result.flight.positions[::5], waypoints)
