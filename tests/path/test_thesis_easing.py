"""``"Easing": "thesis"``: the thesis curves ease with the thesis's own shapes (fig. 8.6).

The thesis's speed is two cubic easings meeting at the middle of the time, ``4x^3`` then its
mirror image (no cruise); its slerp and aim weights are plain fractions between the holds and
phases. domepilot's default is a smootherstep ramp over 25 % of the time, a cruise and the
mirrored ramp, with smootherstep weights (docs/path_engine.md).
"""

import dataclasses

import numpy as np
import pytest

from domepilot.engine.errors import ProfileError, SpecError
from domepilot.engine.path import create_path
from domepilot.engine.profile import load_profile


def fly(scene, easing=None, curve="Linear", target="Moon", duration=40.0):
    spec = {"Instructions": [{"Target": target, "Duration": duration, "PathType": curve}]}
    if easing is not None:
        spec["Easing"] = easing
    return create_path(spec, scene, start="Earth", profile="monitor")


def travelled(path, taus):
    seg = path.segments[0]
    return path.sample(np.asarray(taus) * seg.duration_s).distance_m / seg.length_m


def test_thesis_speed_is_the_two_cubic_easings(scene):
    path = fly(scene, "thesis")
    # Speed ~ c(2 tau) over the first half, c the cubic ease (4x^3, then 1 + 4(x - 1)^3): the
    # fraction of the way is C(2 tau) with C its integral, x^4 below 1/2 and x - 1/2 + (x - 1)^4
    # above; the second half is the mirror image.
    taus = np.array([0.1, 0.2, 0.25, 0.4, 0.5, 0.6, 0.75, 0.9])
    expected = [0.0016, 0.0256, 0.0625, 0.3 + 0.2**4, 0.5, 0.7 - 0.2**4, 0.9375, 0.9984]
    assert travelled(path, taus) == pytest.approx(expected, abs=1e-12)
    # Speed: 2 L/T x c(2 tau): L/T at a quarter of the time, a peak of 2 L/T at the middle (no cruise).
    seg = path.segments[0]
    t = np.array([0.25, 0.5, 0.75]) * seg.duration_s
    v = seg.speed.speed_m_s(t)
    assert v / (seg.length_m / seg.duration_s) == pytest.approx([1.0, 2.0, 1.0], rel=1e-12)
    # Differentiated from the samples: the same speeds.
    h = 1e-4
    fd = (travelled(path, (t + h) / seg.duration_s) - travelled(path, (t - h) / seg.duration_s)) / (2 * h)
    assert fd * seg.duration_s == pytest.approx([1.0, 2.0, 1.0], rel=1e-5)


def test_default_speed_keeps_its_quintic_ramps_and_cruise(scene):
    path = fly(scene)
    seg = path.segments[0]
    t = np.array([0.25, 0.5, 0.75]) * seg.duration_s
    # Cruise at L / (T (1 - 0.25)) from 25 % to 75 % of the time.
    assert seg.speed.speed_m_s(t) / (seg.length_m / seg.duration_s) == pytest.approx([4 / 3] * 3, rel=1e-12)
    # The first quarter: 0.25 x integral of smootherstep = 0.125 of the time-weighted way, / 0.75.
    assert travelled(path, [0.25])[0] == pytest.approx(0.125 / 0.75, abs=1e-12)


def test_thesis_slerp_between_the_holds_is_plain(scene):
    path = fly(scene, "thesis", curve="AvoidCollision", target="Mars", duration=60.0)
    eased = fly(scene, None, curve="AvoidCollision", target="Mars", duration=60.0)
    f = np.linspace(0.0, 1.0, 1001)
    for p, weight in ((path, np.clip((f - 0.1) / 0.8, 0.0, 1.0)), (eased, None)):
        o = dataclasses.replace(p.segments[0].geometry.orientation, roll_removal=False)
        turned = np.array([(o.r_start.inv() * r).magnitude() for r in o.rotation(f)])
        total = (o.r_start.inv() * o.r_end).magnitude()
        assert total > 0.1
        if weight is not None:
            # The thesis: held for the first and last 10 % of the way, a plain slerp in between.
            assert turned == pytest.approx(weight * total, abs=1e-9)
        else:
            # domepilot: smootherstep between the holds, behind the plain weight in the first half.
            x = (f - 0.1) / 0.8
            s3 = np.clip(x, 0, 1) ** 3 * (np.clip(x, 0, 1) * (6 * np.clip(x, 0, 1) - 15) + 10)
            assert turned == pytest.approx(s3 * total, abs=1e-9)
            inner = (f > 0.12) & (f < 0.45)
            assert np.all(turned[inner] < x[inner] * total)
    # The view of the thesis curve with roll removal follows the same slerp's view directions.
    o = path.segments[0].geometry.orientation
    plain = dataclasses.replace(o, roll_removal=False)
    fwd = o.rotation(f).apply([0.0, 0.0, -1.0])
    ref = plain.rotation(f).apply([0.0, 0.0, -1.0])
    assert np.max(np.linalg.norm(fwd - ref, axis=1)) < 1e-9


def test_thesis_aim_weights_are_plain(scene):
    path = fly(scene, "thesis", curve="ZoomOutOverview", target="Mars", duration=60.0)
    o = path.segments[0].geometry.orientation
    b = o.breaks
    f = np.linspace(b[1], b[2], 101)
    frame = np.zeros(len(f), dtype=int)
    aim = o.aim_points(f, frame)
    a, c = o.aims[0][1], o.aims[0][2]
    w = (f - b[1]) / (b[2] - b[1])
    assert np.max(np.linalg.norm(aim - (a + w[:, None] * (c - a)), axis=1)) < 1e-6 * np.linalg.norm(c - a)


def test_easing_key_is_checked(scene):
    with pytest.raises(SpecError, match=r"Easing: must be one of 'domepilot', 'thesis', got 'cubic'"):
        fly(scene, "cubic")


def test_profile_easing_key(tmp_path, scene):
    good = tmp_path / "thesis.toml"
    good.write_text('easing = "thesis"\n')
    prof = load_profile(good)
    assert prof.easing == "thesis"
    path = create_path({"Instructions": [{"Target": "Moon", "Duration": 40, "PathType": "Linear"}]},
                       scene, start="Earth", profile=prof)
    assert travelled(path, [0.25])[0] == pytest.approx(0.0625, abs=1e-12)
    # The spec's key wins over the profile's.
    path = create_path({"Easing": "domepilot", "Instructions": [{"Target": "Moon", "Duration": 40,
                                                                 "PathType": "Linear"}]},
                       scene, start="Earth", profile=prof)
    assert travelled(path, [0.25])[0] == pytest.approx(0.125 / 0.75, abs=1e-12)
    bad = tmp_path / "bad.toml"
    bad.write_text('easing = "cubic"\n')
    with pytest.raises(ProfileError, match="key 'easing': must be one of domepilot, thesis"):
        load_profile(bad)
