"""The built-in solar system and beyond: node table with radii, tags and position models.

Sources:
- Planets, Sun, Moon, Pluto system barycentre: JPL DE421 (engine.ephemeris).
- Radii: IAU WGCCRE 2015 (Archinal et al. 2018), equatorial radii for the bounding spheres.
- Moons: JPL Solar System Dynamics "Planetary Satellite Mean Elements" (elements w.r.t. the
  local Laplace plane, applied here to the planet's IAU equator; no precession; epoch 2000-01-01.5
  TDB, but 1950-01-01.0 TT for Phobos and Deimos, whose table is MAR080's). Positions are good to a
  fraction of each orbit's radius, not to ephemeris accuracy.
- Enceladus, Rhea: circular orbits in Saturn's IAU equator at the mean longitudes and mean
  motions of Meeus, Astronomical Algorithms, 2nd ed., ch. 46 (the "mean anomaly" column holds the
  mean longitude at J2000 from the ascending node of Saturn's equator on the ICRF equator;
  ``python tests/reference/meeus_saturn_angles.py`` prints it).
- Io, Europa, Ganymede, Callisto: circular orbits in Jupiter's IAU equator at the mean longitudes
  of Lieske's E5 theory as Meeus gives them (Astronomical Algorithms, 2nd ed., ch. 44): the
  "mean anomaly" column holds the mean longitude at J2000 TDB, reckoned from the ascending node
  of Jupiter's equator on the ICRF equator (``python tests/reference/make_meeus_galilean_reference.py
  --catalog`` prints it); periods are the sidereal ones of NASA's Jovian satellite fact sheet.
  They keep the Laplace resonance (l_Io - 3 l_Europa + 2 l_Ganymede = 180 deg) and lie within
  the periodic terms left out (Io 0.5, Europa 1.1, Ganymede 0.3, Callisto 0.9 deg in longitude)
  of Meeus's positions over 1990-2040 (tests/foundation/test_galilean_moons.py).
- ISS: a two-line element set shipped in engine/data/iss.tle, propagated with SGP4.
- Surface sites: published landing coordinates (planetocentric, east longitude).
- JWST: Sun-Earth L2 with an approximate halo; Voyager 1: straight-line escape fitted to NASA's
  published distance (166.4 au on 2025-01-01, 16.99 km/s towards RA 258.25 deg, Dec +12.0 deg).
- Far targets: SIMBAD coordinates; distances: Alpha Centauri 1.3384 pc (Hipparcos 2),
  Sgr A* 8.178 kpc (GRAVITY 2019), M31 765 kpc (Riess et al. 2012 range; 2.36e22 m).
"""

from __future__ import annotations

from pathlib import Path

from domepilot.engine.motion import (
    AU_M,
    PARSEC_M,
    BarycentreToBody,
    EphemerisChain,
    Fixed,
    Kepler,
    LinearMotion,
    Origin,
    PositionModel,
    SunEarthL2Halo,
    SurfaceSite,
    TwoLineElements,
    radec_vector_m,
)
from domepilot.engine.node import Node
from domepilot.engine.timeutil import SECONDS_PER_DAY, parse_time

KM = 1000.0
DATA_DIR = Path(__file__).resolve().parent / "data"
ROOT_ID = "SolarSystemBarycenter"


def _node(id_: str, name: str, parent: str | None, kind: str, tags: tuple[str, ...], radius_m: float,
             model: PositionModel, color_rgb: tuple[float, float, float] = (0.7, 0.7, 0.7),
             valid_from: str | None = None) -> Node:
    """A built-in node; ``valid_from`` is an ISO-8601 UTC time or None."""
    return Node(id_, name, parent, kind, tags, radius_m, model, color_rgb,
                parse_time(valid_from) if valid_from else None)


def _planet(id_: str, naif_bary: int, naif_body: int | None, radius_km: float, tags: tuple[str, ...],
            color: tuple[float, float, float]) -> Node:
    segments = ((0, naif_bary), (naif_bary, naif_body)) if naif_body else ((0, naif_bary),)
    return _node(id_, id_, ROOT_ID, "planet", ("planet_solarSystem",) + tags, radius_km * KM,
                    EphemerisChain(segments), color)


# (id, parent, a_km, e, i_deg, node_deg, argp_deg, M_deg, period_days, radius_km, color)
_MOONS = (
    # Phobos and Deimos: JPL's MAR080 elements, epoch 1950 Jan 1.0 TT (_EPOCH_TDB_S); the
    # periods from the table's longitude rates n (1128.8447569 and 285.1618790 deg/day).
    ("Phobos", "Mars", 9376.0, 0.0151, 1.075, 207.784, 150.057, 91.059, 360.0 / 1128.8447569, 13.0,
     (0.45, 0.4, 0.35)),
    ("Deimos", "Mars", 23458.0, 0.0002, 1.788, 24.525, 260.729, 325.329, 360.0 / 285.1618790, 7.8,
     (0.55, 0.5, 0.45)),
    # The Galilean moons: circular, in Jupiter's equator, at Lieske's mean longitudes (below).
    ("Io", "Jupiter", 421800.0, 0.0, 0.0, 0.0, 0.0, 19.9063, 1.769138, 1821.49, (0.9, 0.8, 0.4)),
    ("Europa", "Jupiter", 671100.0, 0.0, 0.0, 0.0, 0.0, 214.5135, 3.551181, 1560.8, (0.85, 0.8, 0.7)),
    ("Ganymede", "Jupiter", 1070400.0, 0.0, 0.0, 0.0, 0.0, 221.8171, 7.154553, 2631.2, (0.6, 0.55, 0.5)),
    ("Callisto", "Jupiter", 1882700.0, 0.0, 0.0, 0.0, 0.0, 80.9086, 16.689017, 2410.3, (0.4, 0.37, 0.33)),
    # Enceladus and Rhea: circular, in Saturn's equator, at Meeus's mean longitudes (ch. 46).
    ("Enceladus", "Saturn", 238400.0, 0.0, 0.0, 0.0, 0.0, 182.2824, 360.0 / 262.7319002, 252.1,
     (0.95, 0.95, 0.97)),
    ("Rhea", "Saturn", 527100.0, 0.0, 0.0, 0.0, 0.0, 52.3966, 360.0 / 79.6900472, 763.5, (0.8, 0.78, 0.75)),
    ("Titan", "Saturn", 1221900.0, 0.0288, 0.306, 28.060, 180.532, 163.310, 15.945421, 2574.73, (0.85, 0.65, 0.3)),
    # Triton: JPL's argument of periapsis (66.142 deg) is kept although e = 0: it is part of the
    # longitude (node + argument + mean anomaly).
    ("Triton", "Neptune", 354759.0, 0.0000, 156.865, 177.608, 66.142, 352.257, 5.876854, 1352.6, (0.8, 0.75, 0.75)),
    ("Charon", "Pluto", 19591.0, 0.0002, 0.080, 26.928, 146.106, 131.070, 6.387230, 606.0, (0.6, 0.58, 0.55)),
)

# Element epochs other than J2000 TDB, J2000 seconds: MAR080's 1950 Jan 1.0 TT (JD 2433282.5;
# TT and TDB differ by under 2 ms).
_MAR080_EPOCH_TDB_S = (2433282.5 - 2451545.0) * SECONDS_PER_DAY
_EPOCH_TDB_S = {"Phobos": _MAR080_EPOCH_TDB_S, "Deimos": _MAR080_EPOCH_TDB_S}

# Charon / (Pluto + Charon) mass ratio (Brozovic et al. 2015: GM 105.88 and 869.3 km^3/s^2).
CHARON_MASS_RATIO = 105.88 / (869.3 + 105.88)


def builtin_nodes() -> list[Node]:
    """Every built-in node, parents before children."""
    nodes: list[Node] = [
        _node(ROOT_ID, "Solar System Barycenter", None, "barycenter", ("barycenter",), 0.0, Origin(), (0, 0, 0)),
        _node("Sun", "Sun", ROOT_ID, "star", ("star", "sun"), 695700.0 * KM,
                 EphemerisChain(((0, 10),)), (1.0, 0.95, 0.8)),
        _planet("Mercury", 1, 199, 2440.53, ("planet_terrestrial",), (0.6, 0.58, 0.55)),
        _planet("Venus", 2, 299, 6051.8, ("planet_terrestrial",), (0.9, 0.85, 0.7)),
        _planet("Earth", 3, 399, 6378.137, ("planet_terrestrial",), (0.25, 0.45, 0.85)),
        _node("Moon", "Moon", "Earth", "moon", ("moon_solarSystem", "moon_earth"), 1737.4 * KM,
                 EphemerisChain(((3, 301), (3, 399)), (1.0, -1.0)), (0.7, 0.7, 0.68)),
        _planet("Mars", 4, 499, 3396.19, ("planet_terrestrial",), (0.8, 0.45, 0.3)),
        _planet("Jupiter", 5, None, 71492.0, ("planet_giants",), (0.85, 0.75, 0.6)),
        _planet("Saturn", 6, None, 60268.0, ("planet_giants",), (0.9, 0.82, 0.6)),
        _planet("Uranus", 7, None, 25559.0, ("planet_giants",), (0.6, 0.85, 0.9)),
        _planet("Neptune", 8, None, 24764.0, ("planet_giants",), (0.35, 0.5, 0.95)),
        _node("Pluto", "Pluto", ROOT_ID, "dwarf_planet", ("dwarf_planet_solarSystem",), 1188.3 * KM,
                 BarycentreToBody(EphemerisChain(((0, 9),)), "Charon", CHARON_MASS_RATIO), (0.8, 0.72, 0.62)),
    ]
    for (id_, parent, a_km, e, inc, node, argp, m0, period_d, radius_km, color) in _MOONS:
        nodes.append(_node(
            id_, id_, parent, "moon", ("moon_solarSystem", f"moon_{parent.lower()}"), radius_km * KM,
            Kepler(a_km * KM, e, inc, node, argp, m0, period_d * SECONDS_PER_DAY, _EPOCH_TDB_S.get(id_, 0.0),
                   "equator", parent),
            color))
    nodes += [
        _node("ISS", "International Space Station", "Earth", "spacecraft", ("spacecraft", "earth_satellite"),
                 55.0, TwoLineElements(str(DATA_DIR / "iss.tle")), (0.9, 0.9, 0.9), "1998-11-20T00:00:00Z"),
        _node("JWST", "James Webb Space Telescope", "Earth", "spacecraft", ("spacecraft",), 11.0,
                 SunEarthL2Halo(), (0.95, 0.8, 0.3), "2022-01-24T00:00:00Z"),
        _node("Voyager_1", "Voyager 1", "Sun", "spacecraft", ("spacecraft",), 7.0, _voyager1(),
                 (0.9, 0.9, 0.85), "1981-01-01T00:00:00Z"),
        _node("Apollo11", "Apollo 11 landing site", "Moon", "surface_site", ("surface_site", "moon_site"), 5.0,
                 SurfaceSite("Moon", 0.67408, 23.47297, 0.0, 1737.4 * KM), (1.0, 0.85, 0.2), "1969-07-20T20:17:40Z"),
        _node("Curiosity", "Curiosity rover", "Mars", "surface_site", ("surface_site", "mars_site"), 2.0,
                 SurfaceSite("Mars", -4.5895, 137.4417, 0.0, 3396.19 * KM), (1.0, 0.5, 0.2), "2012-08-06T05:17:57Z"),
        _node("Perseverance", "Perseverance rover", "Mars", "surface_site", ("surface_site", "mars_site"), 2.0,
                 SurfaceSite("Mars", 18.4447, 77.4508, 0.0, 3396.19 * KM), (1.0, 0.6, 0.3), "2021-02-18T20:55:00Z"),
        _node("AlphaCentauri", "Alpha Centauri", ROOT_ID, "star", ("star", "star_nearby"), 1.2234 * 695700.0 * KM,
                 Fixed(radec_vector_m(219.90206, -60.83399, 1.3384 * PARSEC_M)), (1.0, 0.95, 0.8)),
        _node("GalacticCenter", "Galactic Centre", ROOT_ID, "region", ("galaxy_center", "milky_way"), 500.0 * PARSEC_M,
                 Fixed(radec_vector_m(266.41684, -29.00781, 8178.0 * PARSEC_M)), (1.0, 0.85, 0.6)),
        _node("Andromeda", "Andromeda Galaxy", ROOT_ID, "galaxy", ("galaxy",), 1.0e21,
                 Fixed(radec_vector_m(10.68479, 41.26906, 765.0e3 * PARSEC_M)), (0.85, 0.85, 1.0)),
    ]
    return nodes


def _voyager1() -> LinearMotion:
    epoch = parse_time("2025-01-01T00:00:00Z")
    direction = radec_vector_m(258.25, 12.0, 1.0)
    speed_m_s = 16.99e3
    x, y, z = direction
    return LinearMotion((166.4 * AU_M * x, 166.4 * AU_M * y, 166.4 * AU_M * z),
                        (speed_m_s * x, speed_m_s * y, speed_m_s * z), epoch)
