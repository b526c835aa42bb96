"""Where the other built-in moons are along their orbits, against two independent sources.

- The IAU rotational elements: Phobos, Deimos, Enceladus, Rhea, Triton and Charon keep one face
  to their planet, and the IAU's prime meridian of such a moon is its mean sub-planet meridian, so the
  planet-to-moon direction is the body-fixed -x axis. Values: the IAU 2009 report as NAIF's
  pck00010.tpc gives them (Phobos, Deimos, Enceladus, Rhea, Triton) and the IAU 2015 report (Archinal et
  al. 2018; Charon, with Pluto's pole as the catalogue uses it).
- Meeus, Astronomical Algorithms, 2nd ed., ch. 46: the mean longitudes of Enceladus and Rhea
  (tests/reference/meeus_saturn_angles.py).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from domepilot.engine.rotation_models import ROTATION_MODELS
from tests.reference import meeus_saturn_angles as meeus

DAY = 86400.0
YEARS = tuple(np.linspace(-50.0, 53.0, 61))   # from J2000: 1950-2053, every 1.7 years


def _sin(x_deg):
    return math.sin(math.radians(x_deg))


def _cos(x_deg):
    return math.cos(math.radians(x_deg))


def iau_pole_and_meridian(moon: str, d: float) -> tuple[float, float, float]:
    """Pole RA, pole Dec and prime meridian W (deg) at ``d`` days from J2000 TDB."""
    T = d / 36525.0
    if moon == "Phobos":
        m1, m2 = 169.51 - 0.4357640 * d, 192.93 + 1128.4096700 * d + 8.864 * T * T
        return (317.68 - 0.108 * T + 1.79 * _sin(m1), 52.90 - 0.061 * T - 1.08 * _cos(m1),
                35.06 + 1128.8445850 * d + 8.864 * T * T - 1.42 * _sin(m1) - 0.78 * _sin(m2))
    if moon == "Deimos":
        m3 = 53.47 - 0.0181510 * d
        return (316.65 - 0.108 * T + 2.98 * _sin(m3), 53.52 - 0.061 * T - 1.78 * _cos(m3),
                79.41 + 285.1618970 * d - 0.520 * T * T - 2.58 * _sin(m3) + 0.19 * _cos(m3))
    if moon == "Enceladus":
        return 40.66 - 0.036 * T, 83.52 - 0.004 * T, 6.32 + 262.7318996 * d
    if moon == "Rhea":
        s7 = 345.20 - 1016.3 * T
        return (40.38 - 0.036 * T + 3.10 * _sin(s7), 83.55 - 0.004 * T - 0.35 * _cos(s7),
                235.16 + 79.6900478 * d - 3.08 * _sin(s7))
    if moon == "Triton":
        n7 = 177.85 + 52.316 * T
        ra = 299.36 - sum(k * _sin(j * n7) for j, k in enumerate(
            (32.35, 6.28, 2.08, 0.74, 0.28, 0.11, 0.07, 0.02, 0.01), start=1))
        dec = 41.17 + sum(k * _cos(j * n7) for j, k in enumerate((22.55, 2.10, 0.55, 0.16, 0.05, 0.02, 0.01), start=1))
        w = 296.53 - 61.2572637 * d + sum(k * _sin(j * n7) for j, k in enumerate(
            (22.25, 6.73, 2.05, 0.74, 0.28, 0.11, 0.05, 0.02, 0.01), start=1))
        return ra, dec, w
    if moon == "Charon":
        return 132.993, -6.163, 122.695 + 56.3625225 * d
    raise KeyError(moon)


def _toward_moon(moon: str, d: float) -> tuple[np.ndarray, np.ndarray]:
    """(planet -> moon unit vector by the IAU prime meridian, the moon's IAU pole), ICRF."""
    ra, dec, w = iau_pole_and_meridian(moon, d)
    body = Rotation.from_euler("ZXZ", [90.0 + ra, 90.0 - dec, w % 360.0], degrees=True)
    return -body.apply([1.0, 0.0, 0.0]), body.apply([0.0, 0.0, 1.0])


def _angle_about(pole: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    a = a - (a @ pole) * pole
    b = b - (b @ pole) * pole
    return math.degrees(math.atan2(np.cross(a, b) @ pole, a @ b))


#: Degrees allowed between the catalogue's moon and its IAU sub-planet meridian. Phobos: its
#: periapsis stays where the elements put it but really turns every 1.13 years, so the orbit's
#: equation of centre (2e = 1.7 deg) can be off by twice that, and the IAU meridian has forced
#: librations of 1.42 and 0.78 deg: 7 deg (6.1 at worst over 1950-2053). Deimos: 2e = 0.02 deg, librations 2.6 deg: 3 deg.
#: Enceladus and Rhea: the IAU fixes their meridians by surface features, which put them 3.9
#: and 2.6 deg from Meeus's mean longitudes (Enceladus' W0 was 2.82 deg, 3.5 deg less, in the
#: 2006 report): 5 deg. Charon: 1.4 deg at J2000, and the table's period (6.387230 d against the
#: synchronous 6.3872273 d) drifts 0.022 deg a year: 3 deg over 1950-2053. Triton: its node
#: stays at its J2000 place while the real one turns once in 687 years (27 deg in 50 years, on
#: an orbit tilted 23 deg from Neptune's equator), 2.7 deg on average and 5.4 at worst: 7 deg.
IAU_TOL_DEG = {"Phobos": 7.0, "Deimos": 3.0, "Enceladus": 5.0, "Rhea": 5.0, "Charon": 3.0, "Triton": 7.0}


@pytest.mark.parametrize("moon", list(IAU_TOL_DEG))
def test_synchronous_moons_face_their_planet(scene, moon):
    worst = 0.0
    for years in YEARS:
        d = years * 365.25
        toward, pole = _toward_moon(moon, d)
        got = scene.local_offset(moon, [d * DAY])[0]
        worst = max(worst, abs(_angle_about(pole, toward, got)))
    assert worst < IAU_TOL_DEG[moon]


@pytest.mark.parametrize("moon", list(meeus.MEAN_ELEMENTS))
def test_saturn_moons_follow_meeus_mean_longitudes(scene, moon):
    # Same rates, so only the catalogue's four-decimal angle and the slow turn of Saturn's pole
    # (0.036 deg per century in RA) part them: 0.05 deg over a century.
    l0, n, node, inclination = meeus.MEAN_ELEMENTS[moon]
    for years in YEARS:
        jde = 2451545.0 + years * 365.25
        ref = meeus.icrf_direction(l0 + n * (jde - meeus.T1_EPOCH_JDE), node, inclination)
        t = (jde - 2451545.0) * DAY
        got = scene.local_offset(moon, [t])[0]
        pole = ROTATION_MODELS["Saturn"].rotation(t).apply([0.0, 0.0, 1.0])
        assert abs(_angle_about(pole, ref, got)) < 0.05
