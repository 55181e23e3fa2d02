"""The waypoint's room from the map: its place and floor height, and the
wide-shot priors and height band measured against it."""

import math

import numpy as np
import pytest
from acdc_drake.refinement.config import RefinementConfig
from acdc_drake.refinement.oracles import View, height_above_floor, visible_floor_area
from acdc_drake.refinement.refiner import make_oracle, refine_pose
from acdc_drake.refinement.room import RoomFloor, room_floor_at
from acdc_drake.scene.places import floor_heights

from .test_shot_priors import BoxRoomViews, ConstantEncoder


def test_the_room_is_the_map_place_around_the_waypoint_with_its_floor(two_room_voxel_map):
    tmap = two_room_voxel_map
    heights = floor_heights(tmap)
    assert heights[20, 20] == pytest.approx(0.05) and np.isnan(heights[0, 0])  # solid outside the building
    room = room_floor_at(tmap, [2.5, 2.5, 1.4])
    assert room.floor_z == pytest.approx(0.05)
    inside = room.contains(np.array([[1.0, 1.0], [4.4, 4.4], [2.5, 2.5]]))
    assert inside.all()
    # The other room, through the doorway, is not this room's floor.
    assert not room.contains(np.array([[7.5, 2.5], [9.0, 1.0]])).any()
    assert 16.0 <= room.area_m2 <= 16.0 + 4 * 4.0 * 0.2 + 1.0  # the room plus its wall margin (and the doorway)
    other = room_floor_at(tmap, [7.5, 2.5, 1.4])
    assert other.contains(np.array([[7.5, 2.5]]))[0] and not other.contains(np.array([[2.5, 2.5]]))[0]
    assert room_floor_at(None, [2.5, 2.5, 1.4]) is None


def half_room(views_room_floor_z: float = 0.0) -> RoomFloor:
    """The box room of `BoxRoomViews` (6 x 5 m) cut at x = 3 m: a camera in
    the near half looks through an opening at the far half's floor."""
    cells = np.zeros((64, 54), bool)
    cells[:32, :] = True  # x from -0.2 to 3 m: the margin along the walls that room_floor_at adds
    return RoomFloor(views_room_floor_z, cells, np.array([-0.2, -0.2]), 0.1)


def test_only_the_rooms_floor_counts_towards_the_wide_shot():
    view = BoxRoomViews().render([0.5, 2.5, 1.3, 0.0])  # looking down the room's length
    everywhere = visible_floor_area(view)
    own = visible_floor_area(view, room=half_room())
    assert own < everywhere - 3.0, (own, everywhere)
    assert own <= 15.0 + 1e-9
    # A view of the room's own half counts the same either way.
    near = BoxRoomViews(pitch=-0.6).render([2.0, 2.5, 1.3, math.pi])
    assert visible_floor_area(near, room=half_room()) == pytest.approx(visible_floor_area(near), rel=0.05)


def plane_view(drop_m: float, camera_z: float, w=64, h=48):
    """A level camera at `camera_z` that sees only a horizontal surface
    `drop_m` below it (a counter top, or the floor), 4 m of it ahead."""
    from acdc_drake.core.camera import CameraIntrinsics, camera_rotation

    K = CameraIntrinsics(w, h, 90.0).K()
    R = camera_rotation(0.0, 0.0)
    v, u = np.mgrid[0:h, 0:w]  # the pixel convention of the oracle's back-projection
    rays = np.stack([(u - K[0, 2]) / K[0, 0], (v - K[1, 2]) / K[1, 1], np.ones_like(u)])
    down = -np.tensordot(R, rays, axes=1)[2]
    depth = np.where(down > 0, drop_m / np.where(down > 0, down, 1.0), np.inf)
    depth = np.where(depth <= 4.0, depth, np.inf).astype(np.float32)
    return View(np.full((h, w, 3), 120, np.uint8), depth, np.array([1.0, 1.0, camera_z, 0.0]), K=K, R_WC=R)


def test_height_is_over_the_rooms_floor_not_the_lowest_surface_in_view():
    room = RoomFloor(0.05, np.ones((60, 60), bool), np.array([-1.0, -1.0]), 0.1)  # the map puts the floor at 5 cm
    counter = plane_view(drop_m=1.1, camera_z=2.0)  # a surface 0.9 m above the floor fills the lower half
    assert height_above_floor(counter) == pytest.approx(1.1, abs=0.05)  # the lowest surface, taken as the floor
    assert height_above_floor(counter, room=room) == pytest.approx(1.95)  # no floor in view: the map's height
    floor = plane_view(drop_m=1.98, camera_z=2.0)  # the floor itself, at z = 0.02
    assert height_above_floor(floor, room=room) == pytest.approx(1.98, abs=0.02)  # the depth refines the map's
    no_pose = View(floor.color, floor.depth, None, K=floor.K, R_WC=floor.R_WC)
    assert height_above_floor(no_pose, room=room) == pytest.approx(1.98, abs=0.02)  # without a pose: the view's rule


def test_refinement_judges_against_the_room_of_the_waypoint(box_map):
    seen = []

    class RecordingOracle:
        def for_room(self, room):
            seen.append(room)
            return self

        def prefer(self, a, b, description):
            return 0

    c = RefinementConfig(iterations=2, progress=False)
    refine_pose(np.array([1.0, 1.0, 1.3, 0.0]), "the room", BoxRoomViews(), RecordingOracle(), c, box_map)
    assert len(seen) == 1 and seen[0] is not None
    assert seen[0].floor_z == pytest.approx(0.0, abs=0.06) and seen[0].contains(np.array([[1.0, 1.0]]))[0]
    # The description oracle carries the room into its terms.
    oracle = make_oracle(c, encoder=ConstantEncoder()).for_shot("establishing").for_room(half_room())
    t = oracle.terms(BoxRoomViews().render([0.5, 2.5, 1.3, 0.0]), "the room")
    assert t["floor_area_m2"] == pytest.approx(visible_floor_area(BoxRoomViews().render([0.5, 2.5, 1.3, 0.0]),
                                                                  room=half_room()))
