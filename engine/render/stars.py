"""Stars in 3D from the Hipparcos catalogue (ESA 1997, new reduction van Leeuwen 2007, CDS I/311).

domepilot ships a compact subset of ``hip2.dat`` in ``engine/data/hip2_subset.npz`` (every star
to Hp 7.5 and every star within 20 pc: 23,915 stars, 0.67 MB; ``tools/build_star_catalog.py``
rebuilds it from the catalogue and documents its columns and licence). Each star sits at its
ICRS direction (epoch J1991.25; proper motion over decades is far below a pixel on a dome) and
at the distance of its parallax, relative to the solar-system barycentre in the engine's ICRF
world frame (docs/frames.md).

Stars without a usable parallax (not positive, below three times its error, or under 1 mas) are
placed at ``DEFAULT_DISTANCE_PC`` (1 kpc, the reach of Hipparcos parallaxes): they move as
distant stars do and fade with the rest. Seen from the camera a star's magnitude is its
catalogue magnitude at its catalogue distance, moved by the inverse-square law:
``m = m_cat + 5 log10(d_camera / d_catalogue)``. Past the catalogue's reach (``FADE_START_PC`` to
``FADE_END_PC`` from the Sun) the stars fade out as a whole; the Milky Way is then drawn as a
galaxy (engine/render/deepsky.py). The Sun joins the stars when the camera is far from it
(``sun_star_weight``), with the solar absolute magnitude.

All geometry is float64 relative to the camera; only unit directions reach the GPU.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import numpy as np
import numpy.typing as npt

from domepilot.engine.frozen import freeze_arrays

PARSEC_M = 3.0856775814913673e16
AU_M = 1.495978707e11
DATA_FILE = Path(__file__).resolve().parents[1] / "data" / "hip2_subset.npz"
DEFAULT_DISTANCE_PC = 1000.0
MIN_PARALLAX_SNR = 3.0
FADE_START_PC = 1000.0
FADE_END_PC = 3000.0
# Parallaxes that replace the catalogue's: alpha Cen A and B at the pair's distance from Kervella
# et al. (2016, A&A 594, A107: 747.17 mas), the distance of the scene's AlphaCentauri node. hip2.dat
# gives A 754.81 +- 4.11 and B 796.92 +- 25.90 mas, which would put B 0.07 pc (14,000 au) in front
# of A although the two are 23 au apart.
PARALLAX_OVERRIDES_MAS = {71683: 747.17, 71681: 747.17}
# The Sun: absolute V 4.83 (IAU 2015 B3 nominal values give M_V = 4.81..4.83), B-V 0.65; Hp from V
# with the same Bessell (2000) colour term the catalogue's V estimates use (V - Hp = -0.134).
SUN_ABS_HP = 4.83 + 0.134
SUN_ABS_V = 4.83
SUN_BV = 0.65
# The Sun's glow sprite gives way to a star point between these distances from it.
SUN_STAR_FROM_M = 2.0e3 * AU_M
SUN_STAR_FULL_M = 2.0e4 * AU_M
# Recompute the star rows only when the camera has moved by this fraction of the nearest star's
# distance: the largest change of direction is then below 1e-4 rad (0.03 px on a 1024 px dome).
RECOMPUTE_FRACTION = 1e-4


@dataclass(frozen=True, eq=False)
class StarField:
    """Stars as arrays: ``directions`` (n, 3) ICRS unit vectors, ``mag`` (n,) Hp, ``bv`` (n,)."""

    directions: np.ndarray
    mag: np.ndarray
    bv: np.ndarray

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def brighter_than(self, mag_limit: float) -> StarField:
        keep = self.mag <= mag_limit
        return StarField(self.directions[keep], self.mag[keep], self.bv[keep])


@dataclass(frozen=True, eq=False)
class StarCatalog:
    """The shipped stars: ``hip`` numbers, ICRF ``positions_m`` (n, 3) from the barycentre,
    ``distance_m`` (n,), ``mag`` Hp at that distance, ``vmag`` (estimated V), ``bv``, and
    ``parallax_ok`` (False: placed at DEFAULT_DISTANCE_PC)."""

    hip: np.ndarray
    positions_m: np.ndarray
    distance_m: np.ndarray
    mag: np.ndarray
    vmag: np.ndarray
    bv: np.ndarray
    parallax_ok: np.ndarray

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def index(self, hip: int) -> int:
        """Row of a Hipparcos number (KeyError if the subset lacks it)."""
        rows = np.nonzero(self.hip == hip)[0]
        if not len(rows):
            raise KeyError(f"HIP {hip} is not in {DATA_FILE.name}")
        return int(rows[0])


def radec_unit(ra_rad: np.ndarray, dec_rad: np.ndarray) -> np.ndarray:
    """ICRS unit vectors (n, 3) for right ascension and declination in radians."""
    ra, dec = np.asarray(ra_rad, float), np.asarray(dec_rad, float)
    return np.stack([np.cos(dec) * np.cos(ra), np.cos(dec) * np.sin(ra), np.sin(dec)], axis=-1)


@cache
def load_catalog(path: Path = DATA_FILE) -> StarCatalog:
    """The shipped star subset (read once; 0.67 MB, no parsing)."""
    with np.load(path, allow_pickle=False) as z:
        plx = z["parallax_mas"].astype(float)
        for hip, mas in PARALLAX_OVERRIDES_MAS.items():
            plx[z["hip"] == hip] = mas
        err = z["parallax_error_mas"].astype(float)
        ok = (plx > 0) & (plx >= MIN_PARALLAX_SNR * err) & (plx >= 1000.0 / DEFAULT_DISTANCE_PC)
        dist_pc = np.where(ok, 1000.0 / np.where(ok, plx, 1.0), DEFAULT_DISTANCE_PC)
        dist_m = dist_pc * PARSEC_M
        pos = radec_unit(z["ra_rad"], z["dec_rad"]) * dist_m[:, None]
        return StarCatalog(z["hip"].copy(), pos, dist_m, z["hp_mag"].astype(float),
                           z["vmag"].astype(float), z["bv"].astype(float), ok)


def load_stars(mag_limit: float = 6.5) -> StarField:
    """The stars brighter than ``mag_limit`` (Hp) as seen from the solar system, as directions."""
    cat = load_catalog()
    d = cat.positions_m / cat.distance_m[:, None]
    return StarField(d.astype(np.float32), cat.mag.astype(np.float32),
                     cat.bv.astype(np.float32)).brighter_than(float(mag_limit))


def _smoothstep(a: float, b: float, x: float) -> float:
    t = min(max((x - a) / (b - a), 0.0), 1.0)
    return t * t * (3.0 - 2.0 * t)


def catalogue_weight(camera_from_sun_m: float) -> float:
    """1 inside the catalogue's reach, falling smoothly to 0 at FADE_END_PC from the Sun."""
    return 1.0 - _smoothstep(FADE_START_PC * PARSEC_M, FADE_END_PC * PARSEC_M, camera_from_sun_m)


def sun_star_weight(camera_from_sun_m: float) -> float:
    """0 near the Sun (its sphere and glow carry it), 1 from SUN_STAR_FULL_M on (log-smooth)."""
    if camera_from_sun_m <= SUN_STAR_FROM_M:
        return 0.0
    return _smoothstep(math.log(SUN_STAR_FROM_M), math.log(SUN_STAR_FULL_M), math.log(camera_from_sun_m))


def apparent_mag(abs_or_cat_mag: npt.ArrayLike, ref_distance_m: npt.ArrayLike,
                 distance_m: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Inverse square: a magnitude known at ``ref_distance_m`` seen from ``distance_m`` (numbers or
    arrays that broadcast)."""
    mag: npt.NDArray[np.float64] = np.asarray(abs_or_cat_mag, float) + 5.0 * np.log10(
        np.asarray(distance_m, float) / np.asarray(ref_distance_m, float))
    return mag


def bv_to_rgb(bv: np.ndarray) -> np.ndarray:
    """Approximate display colour (n, 3) in 0..1 for B-V colour indices.

    B-V -> effective temperature by Ballesteros (2012, EPL 97, 34008), then a fit to the
    black-body sRGB colour of that temperature (Helland's approximation of Charity's table),
    normalised so the brightest channel is 1.
    """
    bv = np.clip(np.nan_to_num(np.asarray(bv, dtype=float), nan=0.6), -0.4, 2.0)
    temp_k = 4600.0 * (1.0 / (0.92 * bv + 1.7) + 1.0 / (0.92 * bv + 0.62))
    t = temp_k / 100.0
    r = np.where(t <= 66, 255.0, 329.698727446 * np.power(np.maximum(t - 60, 1e-6), -0.1332047592))
    g = np.where(t <= 66, 99.4708025861 * np.log(t) - 161.1195681661,
                 288.1221695283 * np.power(np.maximum(t - 60, 1e-6), -0.0755148492))
    b = np.where(t >= 66, 255.0, np.where(t <= 19, 0.0,
                                          138.5177312231 * np.log(np.maximum(t - 10, 1e-6)) - 305.0447927307))
    rgb = np.clip(np.stack([r, g, b], axis=1), 0.0, 255.0) / 255.0
    # Desaturate: the eye sees star colours faintly.
    rgb = 0.55 * rgb + 0.45 * rgb.mean(axis=1, keepdims=True)
    out: npt.NDArray[np.float64] = rgb / rgb.max(axis=1, keepdims=True)
    return out


def point_rows(directions: np.ndarray, mag: np.ndarray, bv: np.ndarray, mag_limit: float,
               brightness: float = 1.0) -> np.ndarray:
    """Per-star vertex rows ``(x, y, z, r, g, b, size_px, intensity)`` as float32.

    Flux goes as 10^(-0.4 m); point area grows with flux and intensity saturates, so bright stars
    are bigger rather than clipped: size = 1.3 * f^0.25 px, intensity = min(1, f^0.8), where f is
    the flux relative to a star of magnitude ``mag_limit - 3`` (so the faintest stars are dim).
    """
    flux = np.power(10.0, -0.4 * (np.asarray(mag, float) - (mag_limit - 3.0)))
    size = np.clip(1.3 * np.power(flux, 0.25), 1.0, 9.0)
    intensity = np.clip(np.power(flux, 0.8), 0.02, 1.0) * brightness
    return np.column_stack([directions, bv_to_rgb(bv), size, intensity]).astype(np.float32)


def star_vertex_data(field: StarField, mag_limit: float, brightness: float = 1.0) -> np.ndarray:
    """:func:`point_rows` for a :class:`StarField` (directions as seen from the solar system)."""
    return point_rows(field.directions, field.mag, field.bv, mag_limit, brightness)


@dataclass(frozen=True, eq=False)
class ApparentStars:
    """The stars as seen from one camera position: unit ``directions`` (n, 3, float64 maths),
    apparent ``mag`` (Hp), ``bv``, ``hip`` (0 for the Sun), and the catalogue ``weight`` applied."""

    directions: np.ndarray
    mag: np.ndarray
    bv: np.ndarray
    hip: np.ndarray
    weight: float

    def __post_init__(self) -> None:
        freeze_arrays(self)


def apparent_stars(camera_m: np.ndarray, sun_m: np.ndarray, mag_limit: float,
                   catalog: StarCatalog | None = None) -> ApparentStars:
    """Stars brighter than ``mag_limit`` from ``camera_m`` (world ICRF, m), the Sun included when far."""
    cat = catalog or load_catalog()
    cam = np.asarray(camera_m, float)
    sun = np.asarray(sun_m, float)
    rel = cat.positions_m - cam                       # float64, camera-relative
    dist = np.linalg.norm(rel, axis=1)
    mag = apparent_mag(cat.mag, cat.distance_m, np.maximum(dist, 1.0))
    keep = mag <= mag_limit
    dirs, mags, bvs, hips = rel[keep] / dist[keep, None], mag[keep], cat.bv[keep], cat.hip[keep]
    d_sun = float(np.linalg.norm(sun - cam))
    w_sun = sun_star_weight(d_sun)
    if w_sun > 0.0:
        m_sun = float(apparent_mag(SUN_ABS_HP, 10.0 * PARSEC_M, d_sun)) - 2.5 * math.log10(w_sun)
        if m_sun <= mag_limit:
            dirs = np.vstack([dirs, ((sun - cam) / d_sun)[None, :]])
            mags = np.append(mags, m_sun)
            bvs = np.append(bvs, SUN_BV)
            hips = np.append(hips, 0)
    return ApparentStars(dirs, mags, bvs, hips, catalogue_weight(d_sun))


class StarRows:
    """Per-frame star vertex rows for a camera, recomputed only when the camera has moved enough."""

    def __init__(self, mag_limit: float, brightness: float, log2_dist: float) -> None:
        self.mag_limit = float(mag_limit)
        self.brightness = float(brightness)
        self.log2_dist = float(log2_dist)
        self._camera: np.ndarray | None = None
        self._sun: np.ndarray | None = None
        self._rows = np.zeros((0, 9), np.float32)

    def rows(self, camera_m: np.ndarray, sun_m: np.ndarray) -> tuple[np.ndarray, bool]:
        """``(rows, changed)``: rows ``(dir3, rgb, size, intensity, log2dist)`` float32."""
        cam = np.asarray(camera_m, float)
        sun = np.asarray(sun_m, float)
        if self._camera is not None:
            # the Sun moving relative to the camera counts like the camera moving
            moved = max(float(np.linalg.norm(cam - self._camera)),
                        float(np.linalg.norm((sun - cam) - (self._sun - self._camera))))
            nearest = float(np.min(np.linalg.norm(load_catalog().positions_m - cam, axis=1)))
            d_sun = float(np.linalg.norm(np.asarray(sun_m, float) - cam))
            if d_sun > SUN_STAR_FROM_M:
                nearest = min(nearest, d_sun)
            if moved < RECOMPUTE_FRACTION * nearest:
                return self._rows, False
        s = apparent_stars(cam, sun_m, self.mag_limit)
        base = point_rows(s.directions, s.mag, s.bv, self.mag_limit, self.brightness * s.weight)
        if s.weight <= 0.0:
            base = base[:0]
        self._rows = np.column_stack([base, np.full(len(base), self.log2_dist, np.float32)])
        self._camera, self._sun = cam, sun
        return self._rows, True


def angular_separation_deg(a: np.ndarray, b: np.ndarray) -> float:
    """Angle between two unit vectors in degrees (for tests and tools)."""
    return math.degrees(math.acos(float(np.clip(np.dot(a, b), -1.0, 1.0))))
