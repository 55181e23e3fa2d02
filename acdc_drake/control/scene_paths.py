"""Reference paths placed inside a scene without the planner (an orbit for the controller bench)."""

from __future__ import annotations

from acdc_drake.control import reference as refs
from acdc_drake.control.reference import NamedReference, ReferencePath
from acdc_drake.core.errors import AcdcInputError
from acdc_drake.core.vehicle import VehicleParams


def scene_orbit(scene, vehicle: VehicleParams, speed: float = 1.2, margin_m: float = 0.3,
                radii=(1.2, 1.0, 0.8, 0.6, 0.45), heights=(1.2, 1.5, 0.9)) -> NamedReference:
    """The widest circular orbit, camera on the centre, about the centre of one of the scene's rooms
    (largest room first) whose plan keeps `margin_m` beyond the vehicle's
    collision radius from every obstacle (SceneModel.signed_distance at every
    10th plan sample, i.e. every 2 cm or less)."""
    rooms = sorted(scene.rooms, key=lambda r: -(r.xy_max[0] - r.xy_min[0]) * (r.xy_max[1] - r.xy_min[1]))
    for room in rooms:
        c = room.center
        for z in heights:
            for radius in radii:
                cand = refs.circle(radius=radius, speed=speed, center=(c[0], c[1], room.floor_z + z), laps=1.0,
                                   look_at_center=True)
                path = ReferencePath(cand.position, cand.yaw)
                clearance = float(scene.signed_distance(path.p[::10]).min())
                if clearance >= vehicle.collision_radius_m + margin_m:
                    cand.name = f"{scene.name}_{room.name}_orbit"
                    cand.description = (f"orbit r={radius} m at z={z} m about the centre of room {room.name!r} of "
                                        f"scene {scene.name!r}, plan clearance {clearance:.2f} m")
                    return cand
    raise AcdcInputError(f"scene {scene.name!r}: no room has space for an orbit of radius >= {min(radii)} m "
                         f"with {margin_m} m clearance; give a reference trajectory instead")
