import numpy as np

from acdc_drake.planning.astar import ObstacleSurface, astar, shortcut
from acdc_drake.planning.corridor import build_corridor


def _corridor(scene, tmap, margin=0.25):
    res = tmap.resolution
    radius = margin + 0.5 * np.sqrt(3) * res
    s, g = np.array([1.0, 0.8, 1.4]), np.array([7.0, 2.2, 1.4])
    path = tmap.center_of(astar(tmap, s, g, min_clearance_m=radius + 0.5 * np.sqrt(3) * res))
    path[0], path[-1] = s, g
    surface = ObstacleSurface(tmap)
    poly = shortcut(path, surface, radius)
    return poly, build_corridor(poly, surface, radius, 0.5 * res, 1.0, 0.3), surface, radius


def test_boxes_are_free_of_obstacles_in_the_exact_geometry(scene, tmap):
    poly, boxes, surface, radius = _corridor(scene, tmap)
    rng = np.random.default_rng(0)
    for box in boxes:
        assert len(surface.points) and box.distance(surface.near(box.center, 10.0)).min() >= radius - 1e-12
        u = box.lo + rng.random((4000, 3)) * (box.hi - box.lo)
        pts = box.origin + u @ box.R.T
        pts = np.vstack([pts, box.corners()])
        assert scene.signed_distance(pts).min() >= 0.25


def test_consecutive_boxes_overlap_and_hold_their_segments(scene, tmap):
    poly, boxes, _, _ = _corridor(scene, tmap)
    assert len(boxes) == len(poly) - 1 >= 2  # the doorway forces a bend
    for i, box in enumerate(boxes):
        seg = poly[i] + np.linspace(0, 1, 50)[:, None] * (poly[i + 1] - poly[i])
        assert box.contains(seg).all()
    for a, b in zip(boxes[:-1], boxes[1:]):
        # A common volume: points near the shared vertex lie in both boxes.
        shared = b.origin
        assert a.contains(shared[None])[0] and b.contains(shared[None])[0]
        rng = np.random.default_rng(1)
        cloud = shared + 0.05 * rng.standard_normal((2000, 3))
        assert np.any(a.contains(cloud) & b.contains(cloud))


def test_box_polytope_matches_box(scene, tmap):
    _, boxes, _, _ = _corridor(scene, tmap)
    rng = np.random.default_rng(2)
    for box in boxes:
        pts = box.center + rng.uniform(-2, 2, (500, 3))
        poly = box.polytope()
        assert np.array_equal(poly.contains(pts, tol=1e-9), box.contains(pts, tol=1e-9))
