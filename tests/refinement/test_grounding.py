"""Finding the subject in the refined view: the best-scoring window of a
lattice, and the bearing the refinement stage hands to the planner."""

import numpy as np
import pytest

from acdc_drake.core.waypoints import InitialWaypoint
from acdc_drake.refinement.config import RefinementConfig
from acdc_drake.refinement.grounding import subject_bearing
from acdc_drake.refinement.oracles import View
from acdc_drake.refinement.system import refine_waypoints


class BrightnessEncoder:
    """Embeds an image by how bright it is and every text alike: the
    brightest window scores highest."""

    def embed_images(self, images):
        return np.array([[float(np.asarray(im, float).mean()) / 255.0, 1.0] for im in images])

    def embed_texts(self, texts):
        return np.array([[1.0, 0.0] for _ in texts])


def view_with_bright_patch(x0, y0, w=96, h=72, size=24):
    img = np.zeros((h, w, 3), np.uint8)
    img[y0:y0 + size, x0:x0 + size] = 255
    return img


@pytest.mark.parametrize("x0,y0,expect", [(70, 46, (0.75, 0.75)), (2, 2, (0.25, 0.25)), (36, 24, (0.5, 0.5)),
                                          (70, 2, (0.75, 0.25))])
def test_the_bearing_is_the_centre_of_the_window_that_shows_the_subject(x0, y0, expect):
    u, v = subject_bearing(view_with_bright_patch(x0, y0), "the sofa", BrightnessEncoder())
    assert (u, v) == pytest.approx(expect, abs=0.01)


def test_bad_lattice_is_refused():
    with pytest.raises(ValueError, match="grid"):
        subject_bearing(view_with_bright_patch(0, 0), "x", BrightnessEncoder(), grid=0)


class PatchViews:
    """Every pose shows the subject in the lower right of the frame."""

    def __init__(self):
        self.renders = 0

    def render(self, pose):
        self.renders += 1
        return View(view_with_bright_patch(70, 46), None, np.array(pose, dtype=float))


class KeepOracle:
    def __init__(self):
        self.encoder = BrightnessEncoder()

    def prefer(self, a, b, description):
        return 0


def test_moving_shots_carry_the_bearing_and_held_shots_do_not(box_map):
    config = RefinementConfig(iterations=3, progress=False)
    wps = [InitialWaypoint("the sofa", 1.0, 1.0, 1.3, 0.0, name="a", shot_type="orbit"),
           InitialWaypoint("the sofa", 3.0, 1.0, 1.3, 0.0, name="b", shot_type="establishing")]
    out = refine_waypoints(wps, PatchViews(), KeepOracle(), config, box_map)
    assert out[0].subject_bearing == pytest.approx([0.75, 0.75], abs=0.01)
    assert out[1].subject_bearing is None
    # A judge without an image encoder leaves the subject at the view's centre.
    # A refined moving shot is grounded in the view its last duel rendered.
    views = PatchViews()
    dolly = refine_waypoints([InitialWaypoint("the sofa", 1.0, 1.0, 1.3, 0.0, name="c", shot_type="dolly_in")],
                             views, KeepOracle(), config, box_map)[0]
    assert dolly.subject_bearing == pytest.approx([0.75, 0.75], abs=0.01) and views.renders == dolly.renders
    bare = KeepOracle()
    bare.encoder = None
    assert refine_waypoints(wps[:1], PatchViews(), bare, config, box_map)[0].subject_bearing is None
