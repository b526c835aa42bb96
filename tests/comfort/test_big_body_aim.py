"""A small end node beside a big body: the middle of the flight looks at the big body's centre."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from domepilot.engine.camera import angle_between, look_at_rotation
from domepilot.engine.path import create_path
from domepilot.engine.path.orientation import AIM_END, AIM_START, ARRIVE_FRACTION, ComfortOrientation

UP = np.array([0.0, 0.0, 1.0])


def _rot(forward):
    q = look_at_rotation(np.asarray(forward, float), UP).as_quat().reshape(-1, 4)[0]
    return Rotation.from_quat(q)


def _orientation(end_big_m):
    # End node 1e9 m along +y, the big body 3e6 m beyond it along +x (a surface site's planet).
    return ComfortOrientation(np.array([0.0, 1e9, 0.0]), _rot([0.0, 1.0, 0.0]), _rot([1.0, 0.0, 0.0]),
                              end_big_m=end_big_m)


def test_middle_phase_looks_at_the_big_body_then_at_the_end_node():
    big = np.array([3e6, 0.0, 0.0])
    cam = np.array([[2e7, 4e7, 1e6]])       # offset from the start node (frame 0), beside the path
    to_big = np.array([0.0, 1e9, 0.0]) + big - cam[0]
    to_node = np.array([0.0, 1e9, 0.0]) - cam[0]
    frame = np.array([0])
    with_big, plain = _orientation(big), _orientation(None)
    # The look target of the turn (before the final turn to the end view): the big body's centre
    # up to AIM_START, the end node from AIM_END; without a big body always the end node.
    b_start = with_big._phases(np.array([AIM_START]), cam, frame)[1][0]
    assert float(angle_between(b_start, to_big)) < 1e-12
    assert float(angle_between(plain._phases(np.array([AIM_START]), cam, frame)[1][0], to_node)) < 1e-12
    b_mid = with_big._phases(np.array([0.5 * (AIM_START + AIM_END)]), cam, frame)[1][0]
    assert 0.0 < float(angle_between(b_mid, to_node)) < float(angle_between(to_big, to_node))
    # Both models end exactly on the end view, the one with a big body after a longer final turn.
    assert with_big.arrive > plain.arrive == ARRIVE_FRACTION
    for o in (with_big, plain):
        f_end = o.forward(np.array([1.0]), np.array([[0.0, 0.0, 0.0]]), np.array([1]))[0]
        assert float(angle_between(f_end, np.array([1.0, 0.0, 0.0]))) < 1e-9


def test_one_instant_fast_path_is_bit_identical_with_a_big_body():
    orient = _orientation(np.array([3e6, -1e6, 2e5]))
    rng = np.random.default_rng(5)
    taus = np.concatenate([rng.uniform(0.0, 1.0, 400), [0.0, AIM_START, AIM_END, 0.7, 1.0]])
    offsets = rng.normal(scale=5e8, size=(len(taus), 3))
    frames = rng.integers(0, 2, len(taus))
    whole = orient.rotation(taus, offsets, frames).as_quat()
    for i in range(len(taus)):
        assert orient.rotation_one(taus[i], offsets[i], int(frames[i])) == tuple(whole[i]), taus[i]


def test_big_body_is_found_for_surface_sites_and_moons_only(scene):
    def end_big(target):
        path = create_path({"Instructions": [{"Target": target}]}, scene, profile="dome-unidirectional")
        return path.segments[0].geometry.orientation.end_big

    assert np.allclose(end_big("Curiosity"), scene.position("Mars") - scene.position("Curiosity"), rtol=1e-9)
    assert np.allclose(end_big("Phobos"), scene.position("Mars") - scene.position("Phobos"), rtol=1e-9)
    assert end_big("Saturn") is None and end_big("Mars") is None


@pytest.mark.parametrize("profile, start, limit", [
    ("dome-unidirectional", None, 1.3), ("dome-omnidirectional", None, 1.3),
    ("dome-unidirectional", "Perseverance", 1.75), ("dome-omnidirectional", "Perseverance", 1.75)])
def test_flights_to_curiosity_are_shorter_and_meet_the_limits(scene, profile, start, limit):
    # Before the big-body aim: Earth -> Curiosity 1.67 / 1.71 x the thesis duration,
    # Perseverance -> Curiosity 1.78 / 1.83 x (the view tracked Curiosity past Mars).
    path = create_path({"Instructions": [{"Target": "Curiosity"}]}, scene, start=start, profile=profile)
    seg = path.segments[0]
    assert path.duration / seg.thesis_duration_s < limit
    q = path.quality()
    assert q["collisions"] == 0
    from domepilot.engine.path.build import comfort_violations
    from domepilot.engine.profile import load_profile
    figures = {k: q[k] for k in ("max_angular_speed_deg_s", "max_angular_accel_deg_s2",
                                 "max_size_change_per_s", "max_roll_rate_deg_s", "max_spin_deg_s")}
    assert not comfort_violations(figures, path.duration, load_profile(profile))


@pytest.mark.parametrize("profile", ["dome-unidirectional", "dome-omnidirectional"])
def test_curiosity_to_phobos_turns_to_its_end_view_earlier_and_is_shorter(phobos_behind_mars, profile):
    scene = phobos_behind_mars   # Phobos below the rover's horizon (conftest)
    # Before: 1.62 / 1.67 x the thesis duration, peak angular speed at 87 % of the flight.
    path = create_path({"Instructions": [{"Target": "Phobos"}]}, scene, start="Curiosity", profile=profile)
    assert path.duration / path.segments[0].thesis_duration_s < 1.4
