"""IAU rotation models: body-fixed frames of the Sun, planets, the Moon, Pluto and the large moons.

Source: Archinal et al. 2018, "Report of the IAU Working Group on Cartographic Coordinates and
Rotational Elements: 2015", Celest. Mech. Dyn. Astr. 130:22 (Tables 1-2). Pole right ascension
``alpha0`` and declination ``delta0`` (ICRF, degrees) and prime-meridian angle ``W`` (degrees) are
linear in ``T`` (Julian centuries TDB since J2000) and ``d`` (days); the Moon keeps its four
largest periodic terms (E1-E4), which leaves an error below about 0.05 degree; Neptune's periodic
pole term is kept; Io, Europa, Ganymede and Callisto keep their periodic terms in the Jupiter
system's angles J1..J8 (the values of NAIF's PCK ``pck00010.tpc``, IAU 2009 report, for the
Galilean satellites; ``pck00011.tpc`` for Titan:
``BODY501_POLE_RA`` ... ``BODY504_NUT_PREC_PM``, ``BODY5_NUT_PREC_ANGLES``), Titan has none. The body-fixed -> ICRF rotation is ``Rz(90 + alpha0) Rx(90 - delta0) Rz(W)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from domepilot.engine.timeutil import SECONDS_PER_DAY

DAYS_PER_CENTURY = 36525.0


@dataclass(frozen=True, eq=False)
class LinearRotationModel:
    """alpha0 = a0 + a1 T, delta0 = d0 + d1 T, W = w0 + w1 d (degrees; T centuries, d days)."""

    a0: float
    a1: float
    d0: float
    d1: float
    w0: float
    w1: float

    def angles_deg(self, t_tdb_s: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Pole RA, pole Dec and prime meridian angle, degrees, at J2000 TDB seconds."""
        d = np.asarray(t_tdb_s, dtype=float) / SECONDS_PER_DAY
        T = d / DAYS_PER_CENTURY
        return self.a0 + self.a1 * T, self.d0 + self.d1 * T, self.w0 + self.w1 * d

    def rotation(self, t_tdb_s: np.ndarray | float) -> Rotation:
        """Body-fixed -> ICRF rotation(s) at the given time(s)."""
        a, dec, w = self.angles_deg(t_tdb_s)
        angles = np.stack(np.broadcast_arrays(90.0 + a, 90.0 - dec, np.mod(w, 360.0)), axis=-1)
        return Rotation.from_euler("ZXZ", angles, degrees=True)


@dataclass(frozen=True, eq=False)
class MoonRotationModel(LinearRotationModel):
    """The Moon's IAU model with its largest periodic terms E1..E4."""

    def angles_deg(self, t_tdb_s: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        d = np.asarray(t_tdb_s, dtype=float) / SECONDS_PER_DAY
        T = d / DAYS_PER_CENTURY
        e = np.radians([
            125.045 - 0.0529921 * d,
            250.089 - 0.1059842 * d,
            260.008 + 13.0120009 * d,
            176.625 + 13.3407154 * d,
        ])
        a = self.a0 + self.a1 * T - 3.8787 * np.sin(e[0]) - 0.1204 * np.sin(e[1]) \
            + 0.0700 * np.sin(e[2]) - 0.0172 * np.sin(e[3])
        dec = self.d0 + self.d1 * T + 1.5419 * np.cos(e[0]) + 0.0239 * np.cos(e[1]) \
            - 0.0278 * np.cos(e[2]) + 0.0068 * np.cos(e[3])
        w = self.w0 + self.w1 * d + 3.5610 * np.sin(e[0]) + 0.1208 * np.sin(e[1]) \
            - 0.0642 * np.sin(e[2]) + 0.0158 * np.sin(e[3])
        return a, dec, w


@dataclass(frozen=True, eq=False)
class NeptuneRotationModel(LinearRotationModel):
    """Neptune's IAU model with its pole nutation term N = 357.85 + 52.316 T."""

    def angles_deg(self, t_tdb_s: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        d = np.asarray(t_tdb_s, dtype=float) / SECONDS_PER_DAY
        T = d / DAYS_PER_CENTURY
        n = np.radians(357.85 + 52.316 * T)
        return (self.a0 + 0.70 * np.sin(n), self.d0 - 0.51 * np.cos(n),
                self.w0 + self.w1 * d - 0.48 * np.sin(n))


@dataclass(frozen=True, eq=False)
class SatelliteRotationModel(LinearRotationModel):
    """A satellite's IAU model with periodic terms in its system's nutation-precession angles.

    ``angles``: the angles ``(a, b)`` as ``a + b T`` (degrees, degrees per Julian century);
    ``ra_sin``, ``dec_cos``, ``pm_sin``: one coefficient per angle (degrees), as the PCK's
    ``BODYnnn_NUT_PREC_RA / _DEC / _PM`` give them.
    """

    angles: tuple[tuple[float, float], ...] = ()
    ra_sin: tuple[float, ...] = ()
    dec_cos: tuple[float, ...] = ()
    pm_sin: tuple[float, ...] = ()

    def angles_deg(self, t_tdb_s: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        a, dec, w = super().angles_deg(t_tdb_s)
        T = np.asarray(t_tdb_s, dtype=float) / SECONDS_PER_DAY / DAYS_PER_CENTURY
        for (j0, j1), ra_k, dec_k, pm_k in zip(self.angles, self.ra_sin, self.dec_cos, self.pm_sin):
            j = np.radians(j0 + j1 * T)
            a = a + ra_k * np.sin(j)
            dec = dec + dec_k * np.cos(j)
            w = w + pm_k * np.sin(j)
        return a, dec, w


#: The Jupiter system's nutation-precession angles J1..J8 (BODY5_NUT_PREC_ANGLES).
JUPITER_ANGLES: tuple[tuple[float, float], ...] = (
    (73.32, 91472.9), (24.62, 45137.2), (283.90, 4850.7), (355.80, 1191.3),
    (119.90, 262.1), (229.80, 64.3), (352.25, 2382.6), (113.35, 6070.0),
)


def _jovian(a0: float, d0: float, w0: float, w1: float, ra: tuple[float, ...], dec: tuple[float, ...],
            pm: tuple[float, ...]) -> SatelliteRotationModel:
    return SatelliteRotationModel(a0, -0.009, d0, 0.003, w0, w1, JUPITER_ANGLES, ra, dec, pm)


ROTATION_MODELS: dict[str, LinearRotationModel] = {
    "Sun": LinearRotationModel(286.13, 0.0, 63.87, 0.0, 84.176, 14.1844000),
    "Mercury": LinearRotationModel(281.0103, -0.0328, 61.4155, -0.0049, 329.5988, 6.1385108),
    "Venus": LinearRotationModel(272.76, 0.0, 67.16, 0.0, 160.20, -1.4813688),
    "Earth": LinearRotationModel(0.00, -0.641, 90.00, -0.557, 190.147, 360.9856235),
    "Moon": MoonRotationModel(269.9949, 0.0031, 66.5392, 0.0130, 38.3213, 13.17635815),
    "Mars": LinearRotationModel(317.68143, -0.1061, 52.88650, -0.0609, 176.630, 350.89198226),
    "Jupiter": LinearRotationModel(268.056595, -0.006499, 64.495303, 0.002413, 284.95, 870.5360000),
    "Saturn": LinearRotationModel(40.589, -0.036, 83.537, -0.004, 38.90, 810.7939024),
    "Uranus": LinearRotationModel(257.311, 0.0, -15.175, 0.0, 203.81, -501.1600928),
    "Neptune": NeptuneRotationModel(299.36, 0.0, 43.46, 0.0, 249.978, 541.1397757),
    "Pluto": LinearRotationModel(132.993, 0.0, -6.163, 0.0, 302.695, 56.3625225),
    # The Galilean satellites (pck00010.tpc, IAU 2009 report) and Titan (pck00011.tpc, the PCK
    # OpenSpace loads): OpenSpace's IAU_IO ... IAU_TITAN frames. That pck00011 keeps the
    # Galilean values unchanged is not checked here.
    "Io": _jovian(268.05, 64.50, 200.39, 203.4889538, (0, 0, 0.094, 0.024), (0, 0, 0.040, 0.011),
                  (0, 0, -0.085, -0.022)),
    "Europa": _jovian(268.08, 64.51, 36.022, 101.3747235, (0, 0, 0, 1.086, 0.060, 0.015, 0.009),
                      (0, 0, 0, 0.468, 0.026, 0.007, 0.002), (0, 0, 0, -0.980, -0.054, -0.014, -0.008)),
    "Ganymede": _jovian(268.20, 64.57, 44.064, 50.3176081, (0, 0, 0, -0.037, 0.431, 0.091),
                        (0, 0, 0, -0.016, 0.186, 0.039), (0, 0, 0, 0.033, -0.389, -0.082)),
    "Callisto": _jovian(268.72, 64.83, 259.51, 21.5710715, (0, 0, 0, 0, -0.068, 0.590, 0, 0.010),
                        (0, 0, 0, 0, -0.029, 0.254, 0, -0.004), (0, 0, 0, 0, 0.061, -0.533, 0, -0.009)),
    "Titan": LinearRotationModel(39.4827, 0.0, 83.4279, 0.0, 186.5855, 22.5769768),
}
