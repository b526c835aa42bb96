"""Io, Europa, Ganymede and Callisto against Meeus's theory (Lieske E5) and the fact sheets.

The reference, tests/reference/galilean_meeus.csv, comes from Meeus's formulas alone
(tests/reference/make_meeus_galilean_reference.py; it was checked against the book's worked
example 44.b, 1992 Dec 16: X and Y within 0.005 Jupiter radii of the printed values once the
perspective factor the file leaves out is allowed for).
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from domepilot.engine.rotation_models import ROTATION_MODELS

REF = Path(__file__).resolve().parents[1] / "reference" / "galilean_meeus.csv"
DAY = 86400.0
J2000_JD = 2451545.0
JUPITER_RADIUS_KM = 71492.0

#: Sidereal periods, days: NASA Goddard's Jovian satellite fact sheet.
FACT_SHEET_PERIOD_D = {"Io": 1.769138, "Europa": 3.551181, "Ganymede": 7.154553, "Callisto": 16.689017}

#: Degrees the true longitude of Meeus's theory may lie from a circular orbit at the mean
#: longitude: the sum of the amplitudes of the periodic terms Sigma (Meeus ch. 44; Io's is
#: mostly its forced eccentricity, 0.47 deg, Europa's 1.06 deg, Callisto's 0.84 deg, Ganymede's
#: 0.16 + 0.09 deg), plus 0.4 deg for the fact sheets' rounded periods (Io drifts 0.37 deg from
#: Meeus's rate between J2000 and 2040).
TRUE_LONGITUDE_TOL_DEG = {"Io": 0.6 + 0.4, "Europa": 1.4 + 0.4, "Ganymede": 0.5 + 0.4, "Callisto": 1.0 + 0.4}

#: Degrees the catalogue's orbit may lie from Meeus's mean longitude: the period rounding above
#: (0.37 deg at most over 1990-2040), 0.01 deg between Lieske's Jupiter equator and the IAU's,
#: and the catalogue's four-decimal angles.
MEAN_LONGITUDE_TOL_DEG = 0.45


def _rows():
    with REF.open() as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


def _pole(t_tdb_s: float) -> np.ndarray:
    return ROTATION_MODELS["Jupiter"].rotation(t_tdb_s).apply([0.0, 0.0, 1.0])


def _angle_about(pole: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Signed angle (deg, -180..180) from ``a`` to ``b`` about ``pole``, both projected on the
    plane normal to it (Jupiter's equator)."""
    a = a - (a @ pole) * pole
    b = b - (b @ pole) * pole
    return math.degrees(math.atan2(np.cross(a, b) @ pole, a @ b))


def _equator_longitudes(scene, moon: str, t_tdb_s: np.ndarray) -> np.ndarray:
    """The moon's angle (deg) in Jupiter's equator from a fixed direction, at each time."""
    offsets = scene.local_offset(moon, t_tdb_s)
    pole = _pole(0.0)
    x = np.cross([0.0, 0.0, 1.0], pole)
    x /= np.linalg.norm(x)
    y = np.cross(pole, x)
    return np.degrees(np.arctan2(offsets @ y, offsets @ x))


@pytest.mark.parametrize("row", _rows(), ids=lambda r: f"{r['moon']}-{r['jde']}")
def test_position_around_jupiter_matches_meeus(scene, row):
    t = (float(row["jde"]) - J2000_JD) * DAY
    moon = row["moon"]
    got = scene.local_offset(moon, [t])[0]
    true = np.array([float(row[f"{c}_rj"]) for c in "xyz"]) * JUPITER_RADIUS_KM * 1e3
    mean = np.array([float(row[f"mean_{c}"]) for c in "xyz"])
    pole = _pole(t)
    assert abs(_angle_about(pole, true, got)) < TRUE_LONGITUDE_TOL_DEG[moon]
    assert abs(_angle_about(pole, mean, got)) < MEAN_LONGITUDE_TOL_DEG
    # In Jupiter's equator; Meeus's latitudes are at most 0.5 deg (Europa, Callisto).
    lat_got = math.degrees(math.asin(got @ pole / np.linalg.norm(got)))
    lat_ref = math.degrees(math.asin(true @ pole / np.linalg.norm(true)))
    assert abs(lat_got) < 0.01 and abs(lat_ref) < 0.7
    # Radius: the catalogue's semi-major axes (JPL) against Meeus's radii, which swing by the
    # forced eccentricities (Europa's the most, 0.94 %) about means within 0.15 % of them.
    assert abs(np.linalg.norm(got) / np.linalg.norm(true) - 1.0) < 0.012


@pytest.mark.parametrize("year", [1905, 1950, 1976, 1990, 2000, 2001, 2010, 2026, 2040, 2050])
def test_laplace_resonance(scene, year):
    # lambda_Io - 3 lambda_Europa + 2 lambda_Ganymede = 180 deg (Laplace): the mean longitudes
    # the catalogue's orbits follow keep it exactly in Lieske's theory, the rounded fact-sheet
    # periods let it drift 0.42 deg in 40 years.
    t = np.array([(year - 2000.0) * 365.25 * DAY])
    io, europa, ganymede = (_equator_longitudes(scene, m, t)[0] for m in ("Io", "Europa", "Ganymede"))
    laplace = (io - 3.0 * europa + 2.0 * ganymede) % 360.0
    assert abs(laplace - 180.0) < 1.0


@pytest.mark.parametrize("moon", list(FACT_SHEET_PERIOD_D))
def test_sidereal_period_matches_fact_sheet(scene, moon):
    # After 1,000 fact-sheet periods the moon is back at the same angle in Jupiter's equator: a
    # period off by 1e-6 d would leave it 360 * 1000 * 1e-6 / P deg away (0.2 deg for Io).
    period_s = FACT_SHEET_PERIOD_D[moon] * DAY
    t = np.array([0.0, 1000.0 * period_s, period_s / 4.0])
    start, end, quarter = _equator_longitudes(scene, moon, t)
    assert abs((end - start + 180.0) % 360.0 - 180.0) < 360.0 * 1000 * 2e-7 / FACT_SHEET_PERIOD_D[moon]
    assert abs((quarter - start) % 360.0 - 90.0) < 0.01   # prograde, uniform
