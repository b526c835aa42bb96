"""The Comfort curve: proved clearance, perceived speed, exact durations, the profiles' limits."""

import numpy as np
import pytest

from domepilot.engine.galactic import to_galactic
from domepilot.engine.navstate import NavigationState
from domepilot.engine.path import DEFAULT_CURVE, create_path
from domepilot.engine.path.build import comfort_violations
from domepilot.engine.path.certify import required_clearance_m, spline_check
from domepilot.engine.path.perceived import effective_distance_m
from domepilot.engine.profile import load_profile

DOMES = ["dome-unidirectional", "dome-omnidirectional"]
FIGS = ("max_angular_speed_deg_s", "max_angular_accel_deg_s2", "max_size_change_per_s", "max_roll_rate_deg_s",
        "max_spin_deg_s")


def _cases(scene):
    e, m = scene.position("Earth"), scene.position("Moon")
    d = (m - e) / np.linalg.norm(m - e)
    return {
        "Apollo 11 -> Earth (fig. 8.5)": ("Apollo11", "Earth"),
        "Moon far side -> Earth": (NavigationState.from_dict({"Anchor": "Moon", "ReferenceFrame": "Root",
                                                              "Position": list(3 * 1737400.0 * to_galactic(d))}), "Earth"),
        "ISS -> Moon": ("ISS", "Moon"),
        "Earth -> Andromeda": (None, "Andromeda"),
        "Sun -> Pluto": ("Sun", "Pluto"),
        "Io -> Jupiter": ("Io", "Jupiter"),
    }


def test_comfort_is_the_default():
    assert DEFAULT_CURVE == "Comfort"


@pytest.mark.parametrize("profile", DOMES)
def test_subset_meets_every_dome_limit_without_collisions(scene, profile):
    prof = load_profile(profile)
    for name, (start, target) in _cases(scene).items():
        path = create_path({"Target": target}, scene, start=start, profile=profile)
        q = path.quality()
        assert q["collisions"] == 0, name
        figs = {k: q[k] for k in FIGS}
        assert comfort_violations(figs, path.duration, prof) == [], (name, figs)
        assert path.duration <= 1.5 * path.segments[0].thesis_duration_s + 1e-9, name


def test_fig_8_5_the_chordal_spline_overshoots_and_comfort_does_not(scene):
    # Apollo 11 -> Earth: the chordal Catmull-Rom's long piece leaves along the short first chord
    # (straight up from the landing site) with a handle a third of the way to Earth and swings far
    # off the line; Comfort's handles are capped at the local scale.
    def swing(path):
        seg = path.segments[0]
        x = path.sample(np.linspace(0, path.duration, 4001)).position
        a, b = seg.start.position_m, seg.end.position_m
        u = (b - a) / np.linalg.norm(b - a)
        d = x - a
        return np.linalg.norm(d - np.outer(d @ u, u), axis=1).max() / np.linalg.norm(b - a)

    thesis = create_path({"Target": "Earth"}, scene, start="Apollo11", curve="AvoidCollision")
    ours = create_path({"Target": "Earth"}, scene, start="Apollo11")
    assert swing(thesis) > 0.1
    assert swing(ours) < 0.03
    seg = ours.segments[0]
    assert seg.geometry.clearance["unrepaired"] == []
    assert ours.quality()["collisions"] == 0


def test_fig_8_6_no_view_whip(scene):
    # The aim interpolation of ZoomOutOverview turns the view fast mid-flight; the Comfort
    # orientation turns at most limit x time in any window.
    start = _cases(scene)["Moon far side -> Earth"][0]
    zoom = create_path({"Target": "Earth"}, scene, start=start, curve="ZoomOutOverview", profile="dome-unidirectional")
    ours = create_path({"Target": "Earth"}, scene, start=start, profile="dome-unidirectional")
    assert zoom.quality()["max_angular_speed_deg_s"] > 15.0
    t = np.linspace(0, ours.duration, 3001)
    f = ours.sample(t).forward
    turn = np.degrees(np.arccos(np.clip(np.sum(f[:-30] * f[30:], axis=1), -1, 1)))
    window = t[30] - t[0]
    assert turn.max() <= 15.0 * window


def test_proved_clearance_is_a_true_lower_bound(phobos_behind_mars):
    scene = phobos_behind_mars   # Phobos below the rover's horizon (conftest)
    path = create_path({"Target": "Phobos"}, scene, start="Curiosity")
    seg = path.segments[0]
    idx = scene.relevant
    controls = seg.controls_start + seg.start.node_position_m
    req = required_clearance_m(idx, 0.1, seg.start.position_m, seg.end.position_m)
    viol, lower, body = spline_check(idx, controls, req)
    assert viol == []
    pts = path.sample(np.linspace(0, path.duration, 20001)).position
    sampled = np.min(np.linalg.norm(pts[:, None] - idx.positions_m[None], axis=2) - idx.radii_m[None])
    assert lower <= sampled + 1e-6
    assert seg.geometry.repairs, "the straight way from Curiosity to Phobos goes through Mars"


def test_explicit_duration_is_exact_and_speed_follows_the_nearest_surface(scene):
    path = create_path({"Target": "Jupiter", "Duration": 40.0}, scene)
    seg = path.segments[0]
    assert seg.duration_s == 40.0 and path.duration == 40.0
    assert np.array_equal(path.pose(40.0).position, seg.end.position_m)
    t = np.linspace(0.0, 40.0, 4001)
    d = seg.speed.distance_m(t)
    assert np.all(np.diff(d) >= 0) and d[0] == 0.0 and d[-1] == pytest.approx(seg.length_m, rel=1e-12)
    # In the cruise (between the ease ramps) speed / h is constant: perceived speed.
    tc = np.linspace(0.2 * 40, 0.8 * 40, 200)
    h = effective_distance_m(path.sample(tc).position, *seg.bodies[:2])
    ratio = seg.speed.speed_m_s(tc) / h
    assert np.std(ratio) / np.mean(ratio) < 0.05
    # Metric speed spans orders of magnitude while the perceived rate is steady.
    assert seg.speed.speed_m_s(np.array([20.0]))[0] > 100 * seg.speed.speed_m_s(np.array([3.0]))[0]


def test_impossible_duration_names_the_limit_and_the_shortest_duration(scene):
    prof = load_profile("dome-unidirectional")
    path = create_path({"Target": "Moon", "Duration": 8.0}, scene, profile=prof)
    q = path.quality()
    v = {x["limit"]: x for x in comfort_violations({k: q[k] for k in FIGS}, 8.0, prof)}
    assert "max_angular_speed_deg_s" in v and v["max_angular_speed_deg_s"]["over_by"] > 0
    shortest = max(x["shortest_duration_s"] for x in v.values())
    again = create_path({"Target": "Moon", "Duration": shortest * 1.03}, scene, profile=prof).quality()
    assert comfort_violations({k: again[k] for k in FIGS}, shortest, prof) == []


@pytest.mark.parametrize("profile", DOMES)
def test_earth_to_curiosity_meets_every_dome_limit(scene, profile):
    # The path bends round Mars through a repair knot; with a G1 spline the curvature jumped there
    # and the view's angular acceleration peaked at 44.5 deg/s^2 whatever the duration.
    prof = load_profile(profile)
    path = create_path({"Instructions": [{"TargetType": "Node", "Target": "Curiosity"}]}, scene,
                       profile=profile)
    q = path.quality()
    assert q["collisions"] == 0
    figs = {k: q[k] for k in FIGS}
    assert comfort_violations(figs, path.duration, prof) == [], figs
    assert not path.segments[0].comfort.get("capped", False)


def test_angular_speed_is_continuous_through_the_knots(scene):
    # Sampled at 240 fps, the view's angular speed never steps by more than the acceleration
    # limit allows in one frame (a curvature jump at a knot is a step that no duration removes).
    prof = load_profile("dome-unidirectional")
    path = create_path({"Target": "Curiosity"}, scene, profile=prof)
    seg = path.segments[0]
    assert len(seg.geometry.points) > 3          # bends through repair and graded knots
    dt = 1.0 / 240.0
    t = np.arange(0.0, path.duration, dt)
    f = path.sample(t).forward
    w = np.degrees(np.arccos(np.clip(np.sum(f[:-1] * f[1:], axis=1), -1.0, 1.0))) / dt
    assert np.abs(np.diff(w)).max() <= prof.max_angular_accel_deg_s2 * dt
