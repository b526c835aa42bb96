"""Image spin: the camera's angular velocity along the view axis (the whole image turning about
its centre), its limit in every display profile, and the default curve meeting it."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from domepilot.engine.camera import forward_of, look_at_rotation, normalize
from domepilot.engine.path import create_path
from domepilot.engine.path.build import comfort_violations
from domepilot.engine.path.quality import spin_deg_s
from domepilot.engine.profile import available_profiles, load_profile

FIGS = ("max_angular_speed_deg_s", "max_angular_accel_deg_s2", "max_size_change_per_s",
        "max_roll_rate_deg_s", "max_spin_deg_s")


@pytest.mark.parametrize("el_deg", [0.0, 30.0, 60.0])
def test_spin_of_a_level_pan_is_its_azimuth_rate_times_the_sine_of_elevation(el_deg):
    """A camera kept level with +Z panning at 10 deg/s at elevation el: omega = 10 deg/s about
    +Z, whose part along the view is 10 sin(el) deg/s (the textbook pan-tilt head)."""
    t = np.linspace(0.0, 2.0, 61)
    az = np.radians(10.0) * t
    el = np.radians(el_deg)
    fwd = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.full_like(t, np.sin(el))], axis=1)
    rot = look_at_rotation(fwd, [0.0, 0.0, 1.0])
    spin = spin_deg_s(rot, forward_of(rot), np.diff(t))
    # The exact rotation between samples, taken along the mid view: 1e-6 relative at 30 samples/s.
    assert spin == pytest.approx(np.full(60, 10.0 * np.sin(el)), rel=1e-5, abs=1e-9)


def test_a_roll_about_the_view_axis_is_all_spin():
    t = np.linspace(0.0, 1.0, 31)
    rot = Rotation.from_rotvec(np.outer(np.radians(5.0) * t, [0.0, 0.0, 1.0]))   # about local Z = -forward
    spin = spin_deg_s(rot, forward_of(rot), np.diff(t))
    assert spin == pytest.approx(np.full(30, 5.0), rel=1e-9)


def test_every_profile_has_a_spin_limit():
    limits = {name: load_profile(name).max_spin_deg_s for name in available_profiles()}
    assert limits["dome-unidirectional"] == limits["dome-omnidirectional"] == 3.0
    assert all(v > 0 for v in limits.values()), limits


@pytest.mark.slow
@pytest.mark.parametrize("start, target", [("Europa", "Callisto"), ("Earth", "ISS"), (None, "Saturn")])
def test_default_curve_meets_the_spin_limit_and_every_other(scene, start, target):
    """Europa -> Callisto passed near the up pole: the level horizon spun the image at 22.6 deg/s
    on the concentric dome. The report samples at 60 Hz, the solve at its own density."""
    prof = load_profile("dome-omnidirectional")
    path = create_path({"Instructions": [{"Target": target}]}, scene, start=start, profile=prof)
    q = path.quality()
    assert q["collisions"] == 0
    assert 0.0 < q["max_spin_deg_s"] <= prof.max_spin_deg_s
    figures = {k: q[k] for k in FIGS}
    assert not comfort_violations(figures, path.duration, prof)
    # The spin does not hide between report samples: 4 x denser sampling agrees within 5 %, or
    # within 1 % of the limit where the spin is a small part of it (Europa -> Callisto:
    # 0.193 / 0.203 deg/s at 60 / 240 Hz with the turn near the pole spread over its whole
    # stretch; 1.127 / 1.135 before).
    from domepilot.engine.path.quality import motion_series
    seg = path.segments[0]
    dense = motion_series(seg, 4 * int(np.ceil(seg.duration_s * 60)) + 1)
    peak = q["max_spin_deg_s"]
    assert dense["spin_deg_s"].max() <= max(1.05 * peak, peak + 0.01 * prof.max_spin_deg_s)


def test_an_explicit_duration_that_spins_too_fast_is_reported(scene):
    # Europa -> Callisto spins at 0.19 deg/s at its 49 s default duration (its turn near the pole
    # spread over the whole stretch; 1.13 before, when 8 s broke the limit): 2 s breaks it.
    prof = load_profile("dome-omnidirectional")
    path = create_path({"Instructions": [{"Target": "Callisto", "Duration": 2}]}, scene, start="Europa",
                       profile=prof)
    q = path.quality()
    figures = {k: q[k] for k in FIGS}
    spin = [v for v in comfort_violations(figures, path.duration, prof) if v["limit"] == "max_spin_deg_s"]
    assert spin and spin[0]["shortest_duration_s"] > 2.0


def _pass_near_pole(miss_deg, tau):
    """A view sweeping 120 degrees along a great circle that passes ``miss_deg`` from +Z."""
    a = np.radians(-60.0 + 120.0 * np.asarray(tau, float))
    m = np.radians(miss_deg)
    return np.stack([np.sin(a), np.cos(a) * np.sin(m), np.cos(a) * np.cos(m)], axis=1)


@pytest.mark.parametrize("miss_deg", [0.5, 2.0])
def test_the_up_near_the_pole_spins_the_image_evenly_between_its_knots(miss_deg):
    """Half a degree from the pole the level frame turns half a turn within a few knots of the
    up's table; the up is carried along the view between the knots, so 16 x as densely as the
    table the image turns at the even spread of the level frame's turn over the flight
    (180 degrees less a little in 60 s: 3 deg/s), not faster."""
    from domepilot.engine.path.orientation import TWIST_SAMPLES, pole_up

    up = np.array([0.0, 0.0, 1.0])
    knots = np.linspace(0.0, 1.0, TWIST_SAMPLES)
    table = pole_up(knots, _pass_near_pole(miss_deg, knots), np.broadcast_to(up, (len(knots), 3)))
    assert table is not None and table.carried.all()
    tau = np.linspace(0.0, 1.0, 16 * (TWIST_SAMPLES - 1) + 1)
    fwd = _pass_near_pole(miss_deg, tau)
    rot = look_at_rotation(fwd, table.at(tau, fwd, np.broadcast_to(up, fwd.shape)))
    assert np.allclose(forward_of(rot), fwd, atol=1e-12)
    spin = spin_deg_s(rot, forward_of(rot), np.diff(tau) * 60.0)
    assert spin.max() <= 3.0
    assert spin.min() >= 0.97 * spin.max()


def _rise_near_pole(tau):
    """A view panning 200 degrees in azimuth about +Z at 12 degrees of elevation, rising briefly
    to 17 degrees from the pole halfway: the whole flight lies within POLE_FREE_DEG of the pole,
    a fifth of it within POLE_FULL_DEG, and the level frame's turn comes mostly from the rise."""
    tau = np.asarray(tau, float)
    el = np.radians(12.0 + 61.0 * np.exp(-((tau - 0.5) / 0.06) ** 2))
    az = np.radians(200.0) * tau
    return np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], axis=1)


def test_the_up_near_the_pole_spreads_the_turn_over_the_whole_stretch():
    """Spread by the pole weight alone, the level frame's turn went to the fifth of the flight
    within POLE_FULL_DEG of the pole: 1.69 x its even spread over the stretch (a probe over
    Titan -> Apollo 11 spun the image at 3.01 / 3 deg/s at the 6 x cap that way). Ramped in and
    out over the stretch's ends in time it peaks at 1.06 x, and the up ends level."""
    from domepilot.engine.path.orientation import TWIST_SAMPLES, pole_up

    up = np.array([0.0, 0.0, 1.0])
    knots = np.linspace(0.0, 1.0, TWIST_SAMPLES)
    table = pole_up(knots, _rise_near_pole(knots), np.broadcast_to(up, (len(knots), 3)))
    assert table is not None
    tau = np.linspace(0.0, 1.0, 4 * (TWIST_SAMPLES - 1) + 1)
    fwd = _rise_near_pole(tau)
    rot = look_at_rotation(fwd, table.at(tau, fwd, np.broadcast_to(up, fwd.shape)))
    duration_s = 100.0
    spin = spin_deg_s(rot, forward_of(rot), np.diff(tau) * duration_s)
    # The image's whole turn over the flight (signed, along the view): the level frame's, less
    # whole turns; spread evenly over the 100 s it would be 0.60 deg/s.
    step = (rot[1:] * rot[:-1].inv()).as_rotvec()
    along = np.sum(step * normalize(fwd[:-1] + fwd[1:]), axis=1)
    even_deg_s = abs(float(np.degrees(np.sum(along)))) / duration_s
    assert 0.5 < even_deg_s < 0.7
    assert spin.max() <= 1.15 * even_deg_s
    end = look_at_rotation(fwd[-1:], up)
    assert float((rot[-1] * end.inv()).magnitude()[0]) < 1e-9     # level again at the end
