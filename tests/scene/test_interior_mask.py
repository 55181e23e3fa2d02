"""The building's inside, for map comparisons."""

import numpy as np

from acdc_drake.scene import load_scene
from acdc_drake.scene.traversability import interior_mask, load_or_compute_traversability


def test_interior_is_between_floor_and_ceiling_inside_the_walls():
    scene = load_scene("luxury")
    gt = load_or_compute_traversability(scene, 0.1)
    inside = interior_mask(scene, gt.origin, gt.shape, gt.resolution)
    assert inside.shape == gt.shape

    def at(p):
        i = gt.index_of(p)[0]
        return bool(inside[tuple(i)])

    for room in scene.rooms:
        x, y = (np.asarray(room.xy_min) + np.asarray(room.xy_max)) / 2
        assert at([x, y, room.floor_z + 1.2]), room.name
        assert not at([x, y, room.floor_z + room.height + 0.5]), room.name  # above its ceiling
        assert not at([x, y, room.floor_z - 0.05]), room.name  # in the floor slab
    # Nothing outside the grid's building is inside, and the scene's free
    # space above the ceilings is left out.
    assert not inside[:, :, -1].any() and not inside[:, :, 0].any()
    assert (gt.free & ~inside).sum() > 0
    # Most of the free space of the scene is inside.
    assert (gt.free & inside).sum() > 0.7 * gt.free.sum()
