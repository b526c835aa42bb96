"""Moons, surface sites, spacecraft and far targets: the hard cases for camera paths."""

from __future__ import annotations

import math

import numpy as np
import pytest

from domepilot.engine.errors import NodeNotFoundError
from domepilot.engine.rotation_models import ROTATION_MODELS
from domepilot.engine.scene import Scene

DAY = 86400.0


def test_iss_altitude_over_a_day(scene):
    times = scene.t_tdb_s + np.linspace(0, DAY, 200)
    r = np.linalg.norm(scene.positions("ISS", times) - scene.positions("Earth", times), axis=1)
    alt_km = (r - 6378137.0) / 1e3
    assert alt_km.min() > 370 and alt_km.max() < 460


def test_iss_orbital_period(scene):
    # ~92.9 min for 15.5 revolutions a day: the angle swept in one period is ~360 degrees.
    t0 = scene.t_tdb_s
    period = DAY / 15.5
    a = scene.local_offset("ISS", [t0])[0]
    b = scene.local_offset("ISS", [t0 + period])[0]
    ang = math.degrees(math.acos(np.dot(a, b) / np.linalg.norm(a) / np.linalg.norm(b)))
    assert ang < 3.0


def test_curiosity_turns_with_mars(scene):
    mars_pole = ROTATION_MODELS["Mars"].rotation(scene.t_tdb_s).apply([0, 0, 1])
    sol_sidereal = 360.0 / 350.89198226 * DAY
    t = scene.t_tdb_s + np.array([0.0, sol_sidereal / 4, sol_sidereal])
    rel = scene.positions("Curiosity", t) - scene.positions("Mars", t)
    # On the surface of the sphere.
    assert np.allclose(np.linalg.norm(rel, axis=1), 3396.19e3, rtol=0, atol=1e-3)
    # Latitude stays -4.5895 deg with respect to the IAU pole.
    lat = np.degrees(np.arcsin(rel @ mars_pole / np.linalg.norm(rel, axis=1)))
    assert np.allclose(lat, -4.5895, atol=0.01)
    # A quarter of a sidereal sol turns the site 90 degrees about the pole; a whole one brings it back.
    def azimuth(v):
        v = v - np.dot(v, mars_pole) * mars_pole
        return v / np.linalg.norm(v)
    quarter = math.degrees(math.acos(np.clip(np.dot(azimuth(rel[0]), azimuth(rel[1])), -1, 1)))
    assert abs(quarter - 90.0) < 0.01
    assert np.linalg.norm(rel[2] - rel[0]) < 50.0  # metres: pole drift over one sol only


def test_mars_pole_matches_iau():
    pole = ROTATION_MODELS["Mars"].rotation(0.0).apply([0, 0, 1])
    ra = math.degrees(math.atan2(pole[1], pole[0])) % 360
    dec = math.degrees(math.asin(pole[2]))
    assert abs(ra - 317.68143) < 1e-6 and abs(dec - 52.88650) < 1e-6


def test_moon_keeps_one_face_to_earth(scene):
    # Synchronous rotation: the sub-Earth point stays within the libration range (< 10 degrees).
    times = scene.t_tdb_s + np.linspace(0, 27.3 * DAY, 12)
    rot = ROTATION_MODELS["Moon"].rotation(times)
    to_earth = scene.positions("Earth", times) - scene.positions("Moon", times)
    local = rot.inv().apply(to_earth / np.linalg.norm(to_earth, axis=1)[:, None])
    lon = np.degrees(np.arctan2(local[:, 1], local[:, 0]))
    assert np.all(np.abs(lon) < 10.0)


@pytest.mark.parametrize("moon,parent,a_km,e,period_d", [
    ("Io", "Jupiter", 421800, 0.0, 1.769138), ("Titan", "Saturn", 1221900, 0.0288, 15.945421),
    ("Phobos", "Mars", 9376, 0.0151, 360 / 1128.8447569), ("Triton", "Neptune", 354759, 0.0, 5.876854),
    ("Charon", "Pluto", 19591, 0.0002, 6.387230)])
def test_moon_orbits(scene, moon, parent, a_km, e, period_d):
    t = scene.t_tdb_s + np.linspace(0, period_d * DAY, 50)
    r = np.linalg.norm(scene.positions(moon, t) - scene.positions(parent, t), axis=1) / 1e3
    assert r.min() >= a_km * (1 - e) - 1 and r.max() <= a_km * (1 + e) + 1
    start, end = scene.local_offset(moon, [t[0], t[-1]])
    # Back where it started after one period (Neptune's pole nutation moves Triton's plane a little).
    assert np.linalg.norm(end - start) < 5e-6 * a_km * 1e3


def test_moons_orbit_in_the_equator_plane(scene):
    pole = ROTATION_MODELS["Jupiter"].rotation(scene.t_tdb_s).apply([0, 0, 1])
    for moon in ("Io", "Europa", "Ganymede", "Callisto"):
        rel = scene.position(moon) - scene.position("Jupiter")
        assert abs(math.degrees(math.asin(np.dot(rel, pole) / np.linalg.norm(rel)))) < 0.6
    triton_orbit = np.cross(scene.local_offset("Triton", [0.0])[0], scene.local_offset("Triton", [3600.0])[0])
    neptune_pole = ROTATION_MODELS["Neptune"].rotation(0.0).apply([0, 0, 1])
    assert np.dot(triton_orbit, neptune_pole) < 0  # retrograde


def test_pluto_charon_barycentre(scene):
    from domepilot.engine.ephemeris import segment_position_m

    bary = segment_position_m(0, 9, scene.t_tdb_s)
    pluto, charon = scene.position("Pluto"), scene.position("Charon")
    q = 105.88 / (869.3 + 105.88)
    assert np.allclose((1 - q) * pluto + q * charon, bary, atol=1.0)


def test_spacecraft_and_far_targets(scene):
    au = 1.495978707e11
    v1 = np.linalg.norm(scene.position("Voyager 1") - scene.position("Sun")) / au
    assert 168 < v1 < 176  # ~170.7 au at the end of 2026
    jwst = np.linalg.norm(scene.position("JWST") - scene.position("Earth"))
    assert 0.6e9 < jwst < 1.8e9
    andromeda = np.linalg.norm(scene.position("Andromeda"))
    assert 2.2e22 < andromeda < 2.5e22
    assert scene.node("Galactic Centre").id == "GalacticCenter"


def test_nodes_that_did_not_exist_are_absent():
    old = Scene.default(at="1960-01-01T00:00:00Z")
    assert "Voyager_1" not in old and "ISS" not in old and "Curiosity" not in old
    assert "Earth" in old


def test_lookup_by_display_name_and_suggestions(scene):
    assert scene.node("Voyager 1").id == "Voyager_1"
    assert scene.node("voyager_1").id == "Voyager_1"
    with pytest.raises(NodeNotFoundError) as err:
        scene.node("Jupitr")
    assert "Jupiter" in str(err.value)
    assert err.value.suggestions[0] == "Jupiter"


def test_at_keeps_extra_nodes_and_restores_dropped_ones(scene):
    old = Scene.default(at="1960-01-01T00:00:00Z")
    new = old.at("2026-12-14T20:00:00Z")
    assert "ISS" in new
    assert np.allclose(new.position("Earth"), scene.position("Earth"))
