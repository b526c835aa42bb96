"""Flights from probes a few metres across beside a planet or moon, found by the generated-flight
run (bench/flight_properties.py, seed 14): each now meets every limit of its profile within the
solve, and the camera stays outside the probe."""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))

from flight_properties import Case, fly, probe_scene, start_state  # noqa: E402


def unit(v):
    v = np.asarray(v, float)
    return tuple(float(x) for x in v / np.linalg.norm(v))


def flown(scene, case):
    sc = probe_scene(scene, case)
    problems, path = fly(sc, start_state(case), case.target, case.profile)
    return sc, problems, path


def test_leaving_a_probe_does_not_pass_back_through_it(scene):
    # A 3 m probe 770 m over Io, the camera 2.7 m off its surface, to Pluto: one cubic piece from
    # the 5.7 m leave handle to the 6e12 m chord turned within metres and took the camera 0.8 m
    # inside the probe (its surface distance changing at 270 per s for 0.8 allowed).
    case = Case("Io", 0.000423, unit([0.321, 0.628, -0.709]), 3.03, unit([-0.479, 0.563, 0.673]), 5.705,
                "Pluto", "hmd")
    sc, problems, path = flown(scene, case)
    assert problems == []
    seg = path.segments[0]
    t = np.linspace(0.0, 0.2 * seg.duration_s, 4001)
    gap = np.linalg.norm(path.sample(t).position - sc.position("Probe"), axis=1)
    assert gap.min() >= 0.999 * case.camera_m        # leaves straight out, never nearer the probe
    assert not seg.comfort.get("capped", False)


def test_a_grazing_leave_climbs_off_the_surface(scene):
    # A 1.4 m probe 100 m over Titan, the camera leaving nearly level: it skimmed Titan at 90 m
    # for 25 km, and the perceived distance of that skim took 90 % of the flight (the climb got
    # the last tenth: 2.7 per s for 0.7 allowed, capped at 4 x). It now climbs at 15 degrees.
    case = Case("Titan", 4.05e-05, unit([0.05, -0.621, 0.782]), 1.4, unit([-0.299, 0.741, 0.601]), 6.789,
                "Ganymede", "dome-unidirectional")
    _, problems, path = flown(scene, case)
    assert problems == []
    seg = path.segments[0]
    assert seg.duration_s / seg.thesis_duration_s < 2.5     # measured 2.0


def test_a_body_passed_on_the_way_slows_the_flight(scene):
    # Ganymede -> Apollo 11 passes the Earth at 7,800 km: a dip in the perceived distance far
    # narrower than the warp's grid there (1.6e8 m), so the surface rushed past at 0.86 per s
    # for 0.7 allowed, at the 4 x cap. The grid is now fine around every close approach.
    problems, path = fly(scene, "Ganymede", "Apollo11", "dome-unidirectional")
    assert problems == []
    seg = path.segments[0]
    assert seg.duration_s / seg.thesis_duration_s < 2.0     # measured 1.70


# A 2.8 m probe 0.05 radii over Triton -> Apollo 11 on the head-mounted profile (bench seed 14):
# 590 km over the Moon the view passes 4-7 degrees from the up reference's pole while it turns
# from the Moon's centre to the site. The look's blend from the centre to the site interpolated
# azimuth and elevation, so the site's bearing, whose azimuth swings through half a turn that near
# the pole, swung the view (21.7 deg/s, 37 deg/s^2), and the up's twist, interpolated linearly
# between its knots against a level frame turning at 130 deg/s, spun the image at 41 deg/s for
# 3 allowed: capped at 6 x, the limits needed 85 x.
TRITON_APOLLO = Case("Triton", 0.0491668, (0.163049, -0.613321, -0.772821), 2.79427,
                     (0.28634, -0.245135, 0.926239), 11.3447, "Apollo11", "hmd")


def test_a_view_passing_near_the_pole_over_the_moon_does_not_spin_the_image(scene):
    from domepilot.engine.path.quality import motion_series
    from domepilot.engine.profile import load_profile

    sc, problems, path = flown(scene, TRITON_APOLLO)
    assert problems == []
    prof = load_profile("hmd")
    seg = path.segments[0]
    assert not seg.comfort.get("capped", False)
    assert seg.duration_s / seg.thesis_duration_s < 4.0     # measured 3.16
    q = path.quality()
    assert 0.0 < q["max_spin_deg_s"] <= prof.max_spin_deg_s
    assert q["max_angular_speed_deg_s"] <= prof.max_angular_speed_deg_s
    # The pass near the pole (about 70 % of the time) sampled 8 x as densely as the report: the
    # spin does not hide between the report's samples.
    dense = motion_series(seg, 8 * int(np.ceil(seg.duration_s * 60.0)) + 1)
    assert dense["spin_deg_s"].max() <= 1.05 * prof.max_spin_deg_s
    up = np.asarray(seg.start.roll_reference, float)
    off_pole = np.degrees(np.arccos(np.abs(dense["forward"] @ (up / np.linalg.norm(up)))))
    assert off_pole.min() < 10.0          # it does pass near the pole


def test_the_pose_of_one_instant_near_the_pole_is_the_sampled_one(scene):
    """Frame by frame (Path.pose, Python floats) the up carried along the view near the pole has
    the same bits as the vectorised sample."""
    _, _, path = flown(scene, TRITON_APOLLO)
    seg = path.segments[0]
    t = np.linspace(0.69, 0.73, 401) * seg.duration_s
    s = path.sample(t)
    for i, ti in enumerate(t):
        assert np.array_equal(path.pose(ti).rotation.as_quat(), s.rotations[i].as_quat()), ti


def test_an_end_view_near_the_pole_turns_to_it_over_a_longer_arrival(scene):
    # A 1.4 m probe just over Uranus -> JWST on the head-mounted profile (bench seed 1): the end
    # view lies 25 degrees from the up reference's pole and is level by definition, so the level
    # frame's turn as the view swung up to it had to be undone within the last 15 % of the time
    # (the view dipped to the level band just before): spin 3.2 deg/s for 3 allowed at the 6 x
    # cap. The arrival turn takes the last 30 % where the end view is that near a pole.
    from domepilot.engine.profile import load_profile

    case = Case("Uranus", 0.000386193, (-0.46316, 0.302115, -0.833192), 1.39944,
                (0.104382, -0.0396217, 0.993748), 2.2923, "JWST", "hmd")
    _, problems, path = flown(scene, case)
    assert problems == []
    seg = path.segments[0]
    assert seg.geometry.orientation.arrive == 0.3
    assert seg.duration_s / seg.thesis_duration_s < 4.0     # measured 2.69
    assert path.quality()["max_spin_deg_s"] <= load_profile("hmd").max_spin_deg_s


def test_a_view_rising_near_the_pole_spreads_the_up_s_turn_over_the_whole_stretch(scene):
    # A 2.8 m probe just over Titan -> Apollo 11 on the tilted dome (bench seed 1): 2.9 to 1.3
    # Moon radii out the view rises to 17 degrees from the up reference's pole, within 85 degrees
    # of it for a third of the flight, within 60 for an eighth. The level frame's 2.4 rad turn
    # there, spread by the pole weight alone, went to that eighth: spin 3.01 / 3 deg/s at the 6 x
    # cap (6.21 x needed), the view's angular speed 6.2 / 15. Spread over the whole stretch
    # (ramped in and out in time) it meets every limit at 3.23 x.
    from domepilot.engine.profile import load_profile

    case = Case("Titan", 0.000772640, (-0.171336, -0.782935, 0.598044), 2.75910,
                (0.540961, -0.183528, 0.820779), 43.2385, "Apollo11", "dome-unidirectional")
    _, problems, path = flown(scene, case)
    assert problems == []
    seg = path.segments[0]
    assert not seg.comfort.get("capped", False)
    assert seg.duration_s / seg.thesis_duration_s < 4.0     # measured 3.23
    q = path.quality()
    assert 2.0 < q["max_spin_deg_s"] <= load_profile("dome-unidirectional").max_spin_deg_s
    # Level wherever the view is in the level band: where the stretch leaves it, the last knot's
    # twist is interpolated down to whole turns, a tilt of 6e-8 degrees (measured 4e-7 deg/s).
    assert q["max_roll_rate_deg_s"] < 1e-5


def test_leaving_a_probe_on_its_far_side_from_the_target_does_not_pass_through_it(scene):
    # A 4.7 m probe 18 km over Phobos, the camera 4.4 m off its surface on the side away from
    # Phobos, to Phobos's default view (bench seed 14, after Phobos was put at its place): the
    # probe is not tiny against the 8.8 km flight, so it was one cubic piece from the radial
    # handle, which bent back through the probe (0.92 m inside; its size changing at 68 per s for
    # 0.6 allowed, capped at 6 x). A radial end facing away from the chord now gets the graded
    # construction as a second candidate.
    case = Case("Phobos", 1.5809586, (-0.0169121, 0.385513, -0.922547), 4.70165,
                (0.588358, -0.359149, 0.724463), 9.13421, "Phobos", "dome-omnidirectional")
    sc, problems, path = flown(scene, case)
    assert problems == []
    t = np.linspace(0.0, path.duration, int(path.duration * 600.0) + 1)
    gap = np.linalg.norm(path.sample(t).position - sc.position("Probe"), axis=1) - case.probe_radius_m
    assert gap.min() > 0.0                      # measured 2.2 m
    seg = path.segments[0]
    assert seg.duration_s / seg.thesis_duration_s < 4.0     # measured 3.03


def test_a_chord_leave_low_over_a_body_climbs_off_it(scene):
    # A 2.9 m probe 70 m over the Moon, the camera 47 m from it (not a radial leave), to Callisto
    # near the probe's horizon: along the chord the camera skimmed the Moon at 100-1,000 m for
    # 100 km, the skim's perceived distance took 80 % of the flight, and the climb after it broke
    # the size-change limit at the 6 x cap (1.06 per s for 0.8 allowed, 8.2 x needed).
    case = Case("Moon", 4.0094771570835224e-05, unit([0.54696, 0.75617, 0.35922]), 2.8866430724604153,
                unit([-0.19402, 0.95831, -0.20976]), 47.25920686746681, "Callisto", "hmd")
    sc, problems, path = flown(scene, case)
    assert problems == []
    seg = path.segments[0]
    assert not seg.comfort.get("capped", False)
    # It climbs: 10 % into the flight's length from the start, the camera is a tenth of the way
    # (or more) as high above the Moon as it has come, where the skim had 2 %.
    t = np.linspace(0.0, seg.duration_s, 20001)
    pos = path.sample(t).position
    travelled = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pos, axis=0), axis=1))])
    height = np.linalg.norm(pos - sc.position("Moon"), axis=1) - sc.node("Moon").radius_m
    k = int(np.searchsorted(travelled, 2e4))
    assert height[k] / travelled[k] > 0.1


# A 3.1 m probe 36 m over Mars, the camera 369 m from it, to JWST on the unidirectional dome
# (bench seed 2026). JWST's end view lies on its Sun-lit side, 76 degrees round from the side the
# camera comes from, so the curve bends round JWST 1e9-1e10 m out; at the perceived speed of deep
# space (h up to FADE_CAP x the surface distance of the Earth, 1.7e9 m from JWST) JWST's bearing
# swept at up to 29 deg/s: 22 / 15 deg/s and 45 / 20 deg/s^2 at the 6 x cap, 9.26 x needed.
MARS_JWST = Case("Mars", 1.0427156627325769e-05, (-0.5780009842548159, 0.16279534913547408, 0.7996327510178176),
                 3.0577209668437444, (0.7610476555359571, -0.21256964241757936, 0.6128789547093992),
                 369.051379739067, "JWST", "dome-unidirectional")


def test_a_bend_round_a_far_target_is_flown_slowly_enough_for_its_bearing(scene):
    from domepilot.engine.path.perceived import BEARING_RATE

    sc, problems, path = flown(scene, MARS_JWST)
    assert problems == []
    seg = path.segments[0]
    assert seg.duration_s / seg.thesis_duration_s < 4.5     # measured 3.79
    # JWST's bearing turns at most BEARING_RATE radians per unit of perceived distance, where the
    # curve bends round it (sampled densely over the pass, 1e12 .. 1e8 m from JWST).
    t = np.linspace(0.0, seg.duration_s, 200001)
    pos = path.sample(t).position
    gap = np.linalg.norm(pos - sc.position("JWST"), axis=1)
    keep = (gap < 1e12) & (gap > 1e8)
    assert keep.sum() > 1000
    to = (sc.position("JWST") - pos) / gap[:, None]
    bearing = np.arctan2(np.linalg.norm(np.cross(to[1:], to[:-1]), axis=1), np.sum(to[1:] * to[:-1], axis=1))
    perceived = seg.perceived.total * seg.speed.progress(t)
    per_p = bearing / np.maximum(np.diff(perceived), 1e-300)
    assert np.max(per_p[keep[1:] & keep[:-1]]) <= 1.01 * BEARING_RATE
