"""Position models: where a node is relative to its parent, as a function of time.

Every model answers ``offset_m(ctx, t_tdb_s) -> (n, 3)``: the node's position minus its parent's,
in ICRF axes, metres, for an array of J2000 TDB seconds. ``ctx`` is the scene evaluator, for models
that depend on other nodes (a surface site turns with its body; JWST follows the Sun-Earth line).
Composition is checked by the scene: a model names the parent it is relative to.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from scipy.spatial.transform import Rotation

from domepilot.engine.ephemeris import segment_position_m
from domepilot.engine.errors import SceneError
from domepilot.engine.timeutil import SECONDS_PER_DAY, parse_time, timescale

AU_M = 149_597_870_700.0
PARSEC_M = 3.0856775814913673e16
LIGHT_YEAR_M = 9.4607304725808e15


class Evaluator(Protocol):
    """What a position model may ask of the scene while it is being evaluated."""

    def positions(self, node_id: str, t_tdb_s: np.ndarray) -> np.ndarray: ...
    def body_rotation(self, node_id: str, t_tdb_s: np.ndarray | float | None = None) -> Rotation | None: ...
    def equator_rotation(self, node_id: str, t_tdb_s: np.ndarray) -> Rotation: ...
    def local_offset(self, node_id: str, t_tdb_s: np.ndarray) -> np.ndarray: ...


class PositionModel(Protocol):
    """A node's motion relative to its parent."""

    def offset_m(self, ctx: Evaluator, t_tdb_s: np.ndarray) -> np.ndarray: ...


@dataclass(frozen=True)
class Origin:
    """The root of the scene graph (the solar-system barycentre): always at zero."""

    def offset_m(self, ctx: Evaluator, t_tdb_s: np.ndarray) -> np.ndarray:
        return np.zeros((np.size(t_tdb_s), 3))


@dataclass(frozen=True)
class EphemerisChain:
    """Sum of DE421 segments, e.g. ((0, 3), (3, 399)) for Earth relative to the barycentre.

    ``sign`` per segment allows differences such as Moon - Earth = (3->301) - (3->399).
    """

    segments: tuple[tuple[int, int], ...]
    signs: tuple[float, ...] = ()

    def offset_m(self, ctx: Evaluator, t_tdb_s: np.ndarray) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t_tdb_s, dtype=float))
        total = np.zeros((t.size, 3))
        signs = self.signs or (1.0,) * len(self.segments)
        for (center, target), s in zip(self.segments, signs):
            total += s * np.atleast_2d(segment_position_m(center, target, t))
        return total


@dataclass(frozen=True)
class Fixed:
    """A constant offset from the parent (ICRF axes, m)."""

    offset: tuple[float, float, float]

    def offset_m(self, ctx: Evaluator, t_tdb_s: np.ndarray) -> np.ndarray:
        return np.broadcast_to(np.asarray(self.offset, dtype=float), (np.size(t_tdb_s), 3)).copy()


def radec_vector_m(ra_deg: float, dec_deg: float, distance_m: float) -> tuple[float, float, float]:
    """ICRF Cartesian position from right ascension, declination (degrees) and distance (m)."""
    ra, dec = math.radians(ra_deg), math.radians(dec_deg)
    return (distance_m * math.cos(dec) * math.cos(ra),
            distance_m * math.cos(dec) * math.sin(ra),
            distance_m * math.sin(dec))


def solve_kepler(mean_anomaly_rad: np.ndarray, e: float) -> np.ndarray:
    """Eccentric anomaly E from M = E - e sin E (Newton, converges for e < 0.99)."""
    m = np.mod(mean_anomaly_rad, 2.0 * np.pi)
    ecc = m + e * np.sin(m) if e < 0.8 else np.full_like(m, np.pi)
    for _ in range(30):
        step = (ecc - e * np.sin(ecc) - m) / (1.0 - e * np.cos(ecc))
        ecc = ecc - step
        if np.max(np.abs(step)) < 1e-14:
            break
    result: np.ndarray = ecc
    return result


@dataclass(frozen=True, eq=False)
class Kepler:
    """A Keplerian orbit about the parent with fixed elements (no precession).

    Elements are referred to a reference plane: ``"equator"`` = the parent's IAU equator (its
    rotation model's pole, node on the ICRF equator), ``"ecliptic"`` = the J2000 ecliptic, or
    ``"icrf"``. Angles in degrees, ``semi_major_axis_m`` in metres, ``period_s`` in seconds,
    mean anomaly at ``epoch_tdb_s``.
    """

    semi_major_axis_m: float
    eccentricity: float
    inclination_deg: float
    ascending_node_deg: float
    argument_of_periapsis_deg: float
    mean_anomaly_deg: float
    period_s: float
    epoch_tdb_s: float = 0.0
    plane: str = "equator"
    parent: str = ""

    @cached_property
    def _orbit_rotation(self) -> Rotation:
        # Perifocal -> reference plane: Rz(node) Rx(i) Rz(argp).
        return Rotation.from_euler(
            "ZXZ", [self.ascending_node_deg, self.inclination_deg, self.argument_of_periapsis_deg],
            degrees=True)

    def perifocal_m(self, t_tdb_s: np.ndarray) -> np.ndarray:
        """Position in the orbit's perifocal frame (x to periapsis), metres, (n, 3)."""
        t = np.atleast_1d(np.asarray(t_tdb_s, dtype=float))
        n = 2.0 * np.pi / self.period_s
        m = math.radians(self.mean_anomaly_deg) + n * (t - self.epoch_tdb_s)
        e = self.eccentricity
        ecc = solve_kepler(m, e)
        a = self.semi_major_axis_m
        x = a * (np.cos(ecc) - e)
        y = a * math.sqrt(1.0 - e * e) * np.sin(ecc)
        return np.stack([x, y, np.zeros_like(x)], axis=-1)

    def offset_m(self, ctx: Evaluator, t_tdb_s: np.ndarray) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t_tdb_s, dtype=float))
        in_plane: np.ndarray = self._orbit_rotation.apply(self.perifocal_m(t))
        if self.plane == "equator":
            result: np.ndarray = ctx.equator_rotation(self.parent, t).apply(in_plane)
            return result
        if self.plane == "ecliptic":
            result = ECLIPTIC_TO_ICRF.apply(in_plane)
            return result
        return in_plane


# Mean obliquity of the ecliptic at J2000 (IAU 2006): 84381.406 arcsec.
ECLIPTIC_TO_ICRF = Rotation.from_euler("X", 84381.406 / 3600.0, degrees=True)


@dataclass(frozen=True)
class BarycentreToBody:
    """A planet's centre from its system barycentre minus a moon's share of the offset.

    Pluto's centre lies ``q = M_moon / (M_planet + M_moon)`` of the Pluto-Charon vector away from
    the barycentre that DE421 gives; ``moon`` names the moon node (relative to this body).
    """

    barycentre: EphemerisChain
    moon: str
    mass_ratio: float

    def offset_m(self, ctx: Evaluator, t_tdb_s: np.ndarray) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t_tdb_s, dtype=float))
        moon_offset = ctx.local_offset(self.moon, t)
        return self.barycentre.offset_m(ctx, t) - self.mass_ratio * moon_offset


@dataclass(frozen=True, eq=False)
class SurfaceSite:
    """A point on a body at planetocentric latitude/longitude (deg, east-positive) and altitude (m).

    The site turns with the parent body's IAU rotation model; altitude is above the body's
    bounding-sphere radius ``body_radius_m``.
    """

    body: str
    latitude_deg: float
    longitude_deg: float
    altitude_m: float
    body_radius_m: float

    def body_fixed_m(self) -> np.ndarray:
        """The site in the body-fixed frame, metres."""
        lat, lon = math.radians(self.latitude_deg), math.radians(self.longitude_deg)
        r = self.body_radius_m + self.altitude_m
        return r * np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)])

    def offset_m(self, ctx: Evaluator, t_tdb_s: np.ndarray) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t_tdb_s, dtype=float))
        rot = ctx.body_rotation(self.body, t)
        if rot is None:
            raise SceneError(f"a surface site on {self.body}: that body has no rotation model")
        return np.atleast_2d(rot.apply(self.body_fixed_m()))


@dataclass(frozen=True)
class TwoLineElements:
    """An Earth satellite from a two-line element set, propagated with SGP4 (via Skyfield).

    Skyfield converts SGP4's TEME output to GCRS, whose axes agree with ICRF to milliarcseconds.
    """

    tle_file: str

    @cached_property
    def _satellite(self) -> Any:   # skyfield.sgp4lib.EarthSatellite (no type hints)
        from skyfield.api import EarthSatellite

        lines = [ln.strip() for ln in Path(self.tle_file).read_text().splitlines() if ln.strip()]
        name, l1, l2 = (lines[0], lines[1], lines[2]) if len(lines) >= 3 else ("", lines[0], lines[1])
        return EarthSatellite(l1, l2, name, timescale())

    def epoch_tdb_s(self) -> float:
        """The element set's epoch, J2000 TDB seconds."""
        t = self._satellite.epoch
        return float(((t.whole - 2451545.0) + t.tdb_fraction) * SECONDS_PER_DAY)

    def offset_m(self, ctx: Evaluator, t_tdb_s: np.ndarray) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t_tdb_s, dtype=float))
        ts = timescale()
        sky_t = ts.tdb_jd(2451545.0, t / SECONDS_PER_DAY)
        pos = self._satellite.at(sky_t).position.m
        return np.atleast_2d(np.moveaxis(np.asarray(pos), 0, -1))


@dataclass(frozen=True)
class LinearMotion:
    """Straight-line motion: ``position_m + velocity_m_s * (t - epoch)`` relative to the parent."""

    position_m: tuple[float, float, float]
    velocity_m_s: tuple[float, float, float]
    epoch_tdb_s: float

    def offset_m(self, ctx: Evaluator, t_tdb_s: np.ndarray) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t_tdb_s, dtype=float))
        result: np.ndarray = np.asarray(self.position_m) + np.outer(t - self.epoch_tdb_s, self.velocity_m_s)
        return result


@dataclass(frozen=True)
class SunEarthL2Halo:
    """A spacecraft near the Sun-Earth L2 point on an approximate halo orbit (relative to Earth).

    L2 lies ``l2_distance_m`` beyond Earth on the Sun-Earth line; the halo adds a circle of
    ``halo_radius_m`` about that line with period ``halo_period_s`` (JWST: ~1.5e9 m, ~0.8e9 m,
    ~180 days). An approximation good to a fraction of the halo radius in shape, not in phase.
    """

    l2_distance_m: float = 1.5e9
    halo_radius_m: float = 8.0e8
    halo_period_s: float = 180.0 * SECONDS_PER_DAY
    epoch_tdb_s: float = field(default_factory=lambda: parse_time("2022-01-24T00:00:00Z"))

    def offset_m(self, ctx: Evaluator, t_tdb_s: np.ndarray) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t_tdb_s, dtype=float))
        away = ctx.positions("Earth", t) - ctx.positions("Sun", t)
        away /= np.linalg.norm(away, axis=1, keepdims=True)
        ecliptic_pole = ECLIPTIC_TO_ICRF.apply([0.0, 0.0, 1.0])
        side = np.cross(ecliptic_pole, away)
        side /= np.linalg.norm(side, axis=1, keepdims=True)
        phase = 2.0 * np.pi * (t - self.epoch_tdb_s) / self.halo_period_s
        halo: np.ndarray = (self.l2_distance_m * away
                            + self.halo_radius_m * (np.cos(phase)[:, None] * side
                                                    + np.sin(phase)[:, None] * ecliptic_pole))
        return halo
