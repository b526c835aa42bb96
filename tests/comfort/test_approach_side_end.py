"""Default end state near a big body when the camera comes from the big body's side."""

import math

import numpy as np
import pytest

from domepilot.engine.camera import angle_between
from domepilot.engine.path import create_path
from domepilot.engine.path.waypoints import BIG_BODY_LIMB_MAX_DEG


def _end(scene, curve):
    path = create_path({"Instructions": [{"Target": "Phobos"}]}, scene, start="Curiosity",
                       profile="dome-unidirectional", curve=curve)
    return path, path.segments[0].end


def test_comfort_ends_on_the_side_flown_in_from_with_mars_beside_the_view(phobos_behind_mars):
    scene = phobos_behind_mars   # Phobos below the rover's horizon (conftest)
    path, end = _end(scene, "Comfort")
    phobos, mars = scene.position("Phobos"), scene.position("Mars")
    outward = phobos - mars
    start_dir = path.segments[0].start.position_m - phobos
    # On the rover's side of "behind Phobos", turned towards where the camera comes from.
    assert float(angle_between(end.offset_m, start_dir)) < float(angle_between(outward, start_dir)) - 0.5
    # Still looks at Phobos, from the default distance, outside Mars.
    assert float(angle_between(end.forward, phobos - end.position_m)) < 1e-9
    assert np.linalg.norm(end.offset_m) == pytest.approx(3 * scene.node("Phobos").radius_m, rel=1e-9)
    assert np.linalg.norm(end.position_m - mars) > 1.1 * scene.node("Mars").radius_m
    # Mars's near limb stays within the limit of the view axis: Mars is in the view beside Phobos.
    to_mars = mars - end.position_m
    limb = math.degrees(float(angle_between(end.forward, to_mars))
                        - math.asin(scene.node("Mars").radius_m / np.linalg.norm(to_mars)))
    assert limb <= BIG_BODY_LIMB_MAX_DEG + 0.5


@pytest.mark.parametrize("curve", ["Linear", "ZoomOutOverview", "AvoidCollision"])
def test_thesis_curves_keep_the_view_from_behind(phobos_behind_mars, curve):
    scene = phobos_behind_mars   # Phobos below the rover's horizon (conftest)
    _, end = _end(scene, curve)
    outward = scene.position("Phobos") - scene.position("Mars")
    assert float(angle_between(end.offset_m, outward)) < 1e-9


def test_curiosity_to_phobos_is_within_one_and_a_half_thesis_durations_nearly(phobos_behind_mars):
    scene = phobos_behind_mars   # Phobos below the rover's horizon (conftest)
    path, _ = _end(scene, "Comfort")
    seg = path.segments[0]
    # Was 2.25 x with the view from behind Phobos (the camera swung round it on arrival).
    assert seg.duration_s / seg.thesis_duration_s < 1.7
    assert path.quality()["collisions"] == 0


def test_earth_to_iss_from_the_day_side_is_within_one_and_a_half_thesis_durations(scene):
    # Leaving 10 radii out along the chord, not radially then bending (the bend swept the view
    # over Earth at the start: 85 deg/s^2 at the thesis duration, 1.69 x on the concentric dome).
    path = create_path({"Instructions": [{"Target": "ISS"}]}, scene, profile="dome-omnidirectional")
    seg = path.segments[0]
    assert seg.duration_s / seg.thesis_duration_s <= 1.5
    assert path.quality()["collisions"] == 0
