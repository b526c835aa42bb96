"""Regenerate galilean_meeus.csv: Io, Europa, Ganymede and Callisto from Jupiter, by Meeus's method.

Source: J. Meeus, *Astronomical Algorithms*, 2nd ed. (Willmann-Bell 1998), chapter 44, "higher
accuracy" method, which abridges Lieske's E5 theory (Lieske 1998, A&AS 129, 205): mean
longitudes l, perijoves pi, nodes omega, the periodic terms Sigma in the longitudes, B in the
latitudes and R in the radii, then the rotations from Jupiter's equator (inclination I on
Jupiter's orbit, node psi) through Jupiter's orbit (i, Omega) to the ecliptic. Meeus adds the
precession from B1950 to the date to L and psi and uses Jupiter's orbit of the date; here the
precession to J2000 is added instead and Jupiter's orbit on the fixed J2000 ecliptic (Meeus
table 31.B) is used, so the result is on the J2000 ecliptic and equinox; it is then turned to
the J2000 mean equator (obliquity 23.4392911 deg), which is ICRF to well under an arcsecond.
Positions are geometric (no light time, no perspective): the jovicentric position at the TDB
instant JDE. Nothing here reads domepilot's code: this is the independent side of the test.

The file also records, per date, the direction of each moon's mean longitude l (a point on
Jupiter's equator at l, through the same rotations): the catalogue's circular orbits follow l.
``--catalog`` prints l at J2000 as the angle the catalogue's orbits use (from the ascending node
of Jupiter's IAU equator on the ICRF equator, along that equator) and the periods from the rates.

Run: python tests/reference/make_meeus_galilean_reference.py [--catalog]
"""

from __future__ import annotations

import csv
import math
import sys
from pathlib import Path

import numpy as np

#: 24 instants from 1990 to 2040 (JDE, TDB), 797.3 days apart so that each moon is met at a
#: different phase each time.
JDE = [2447892.5 + 797.3 * k for k in range(24)]
MOONS = ("Io", "Europa", "Ganymede", "Callisto")
OBLIQUITY_J2000_DEG = 23.4392911  # Meeus eq. 22.2 at J2000 (84381.448")


def _sin(x_deg: float) -> float:
    return math.sin(math.radians(x_deg))


def _cos(x_deg: float) -> float:
    return math.cos(math.radians(x_deg))


def e5_arguments(t: float) -> dict[str, float]:
    """The fundamental arguments (deg) at ``t`` days from JDE 2443000.5 (Meeus ch. 44)."""
    gamma = 0.33033 * _sin(163.679 + 0.0010512 * t) + 0.03439 * _sin(34.486 - 0.0161731 * t)
    return {
        "l1": 106.07719 + 203.488955790 * t, "l2": 175.73161 + 101.374724735 * t,
        "l3": 120.55883 + 50.317609207 * t, "l4": 84.44459 + 21.571071177 * t,
        "p1": 97.0881 + 0.16138586 * t, "p2": 154.8663 + 0.04726307 * t,
        "p3": 188.1840 + 0.00712734 * t, "p4": 335.2868 + 0.00184000 * t,
        "w1": 312.3346 - 0.13279386 * t, "w2": 100.4411 - 0.03263064 * t,
        "w3": 119.1942 - 0.00717703 * t, "w4": 322.6186 - 0.00175934 * t,
        "phl": 199.6766 + 0.17379190 * t,        # phase of the free libration
        "psi": 316.5182 - 0.00000208 * t,        # node of Jupiter's equator (B1950)
        "G": 30.23756 + 0.0830925701 * t + gamma,  # mean anomaly of Jupiter
        "Gs": 31.97853 + 0.0334597339 * t,       # mean anomaly of Saturn
        "PI": 13.469942,                          # longitude of Jupiter's perihelion
    }


def _sigmas(a: dict[str, float]) -> tuple[float, float, float, float]:
    """Periodic terms in the longitudes, degrees (Meeus ch. 44, all four lists)."""
    l1, l2, l3, l4 = a["l1"], a["l2"], a["l3"], a["l4"]
    p1, p2, p3, p4 = a["p1"], a["p2"], a["p3"], a["p4"]
    w2, w3, w4 = a["w2"], a["w3"], a["w4"]
    phl, psi, G, Gs, PI = a["phl"], a["psi"], a["G"], a["Gs"], a["PI"]
    s = _sin
    s1 = (0.47259 * s(2 * (l1 - l2)) - 0.03478 * s(p3 - p4) + 0.01081 * s(l2 - 2 * l3 + p3)
          + 0.00738 * s(phl) + 0.00713 * s(l2 - 2 * l3 + p2) - 0.00674 * s(p1 + p3 - 2 * PI - 2 * G)
          + 0.00666 * s(l2 - 2 * l3 + p4) + 0.00445 * s(l1 - p3) - 0.00354 * s(l1 - l2)
          - 0.00317 * s(2 * psi - 2 * PI) + 0.00265 * s(l1 - p4) - 0.00186 * s(G)
          + 0.00162 * s(p2 - p3) + 0.00158 * s(4 * (l1 - l2)) - 0.00155 * s(l1 - l3)
          - 0.00138 * s(psi + w3 - 2 * PI - 2 * G) - 0.00115 * s(2 * (l1 - 2 * l2 + w2))
          + 0.00089 * s(p2 - p4) + 0.00085 * s(l1 + p3 - 2 * PI - 2 * G) + 0.00083 * s(w2 - w3)
          + 0.00053 * s(psi - w2))
    s2 = (1.06476 * s(2 * (l2 - l3)) + 0.04256 * s(l1 - 2 * l2 + p3) + 0.03581 * s(l2 - p3)
          + 0.02395 * s(l1 - 2 * l2 + p4) + 0.01984 * s(l2 - p4) - 0.01778 * s(phl)
          + 0.01654 * s(l2 - p2) + 0.01334 * s(l2 - 2 * l3 + p2) + 0.01294 * s(p3 - p4)
          - 0.01142 * s(l2 - l3) - 0.01057 * s(G) - 0.00775 * s(2 * (psi - PI))
          + 0.00524 * s(2 * (l1 - l2)) - 0.00460 * s(l1 - l3) + 0.00316 * s(psi - 2 * G + w3 - 2 * PI)
          - 0.00203 * s(p1 + p3 - 2 * PI - 2 * G) + 0.00146 * s(psi - w3) - 0.00145 * s(2 * G)
          + 0.00125 * s(psi - w4) - 0.00115 * s(l1 - 2 * l3 + p3) - 0.00094 * s(2 * (l2 - w2))
          + 0.00086 * s(2 * (l1 - 2 * l2 + w2)) - 0.00086 * s(5 * Gs - 2 * G + 52.225)
          - 0.00078 * s(l2 - l4) - 0.00064 * s(3 * l3 - 7 * l4 + 4 * p4) + 0.00064 * s(p1 - p4)
          - 0.00063 * s(l1 - 2 * l3 + p4) + 0.00058 * s(w3 - w4) + 0.00056 * s(2 * (psi - PI - G))
          + 0.00056 * s(2 * (l2 - l4)) + 0.00055 * s(2 * (l1 - l3))
          + 0.00052 * s(3 * l3 - 7 * l4 + p3 + 3 * p4) - 0.00043 * s(l1 - p3)
          + 0.00041 * s(5 * (l2 - l3)) + 0.00041 * s(p4 - PI) + 0.00032 * s(w2 - w3)
          + 0.00032 * s(2 * (l3 - G - PI)))
    s3 = (0.16490 * s(l3 - p3) + 0.09081 * s(l3 - p4) - 0.06907 * s(l2 - l3) + 0.03784 * s(p3 - p4)
          + 0.01846 * s(2 * (l3 - l4)) - 0.01340 * s(G) - 0.01014 * s(2 * (psi - PI))
          + 0.00704 * s(l2 - 2 * l3 + p3) - 0.00620 * s(l2 - 2 * l3 + p2) - 0.00541 * s(l3 - l4)
          + 0.00381 * s(l2 - 2 * l3 + p4) + 0.00235 * s(psi - w3) + 0.00198 * s(psi - w4)
          + 0.00176 * s(phl) + 0.00130 * s(3 * (l3 - l4)) + 0.00125 * s(l1 - l3)
          - 0.00119 * s(5 * Gs - 2 * G + 52.225) + 0.00109 * s(l1 - l2)
          - 0.00100 * s(3 * l3 - 7 * l4 + 4 * p4) + 0.00091 * s(w3 - w4)
          + 0.00080 * s(3 * l3 - 7 * l4 + p3 + 3 * p4) - 0.00075 * s(2 * l2 - 3 * l3 + p3)
          + 0.00072 * s(p1 + p3 - 2 * PI - 2 * G) + 0.00069 * s(p4 - PI)
          - 0.00058 * s(2 * l3 - 3 * l4 + p4) - 0.00057 * s(l3 - 2 * l4 + p4)
          + 0.00056 * s(l3 + p3 - 2 * PI - 2 * G) - 0.00052 * s(l2 - 2 * l3 + p1)
          - 0.00050 * s(p2 - p3) + 0.00048 * s(l3 - 2 * l4 + p3) - 0.00045 * s(2 * l2 - 3 * l3 + p4)
          - 0.00041 * s(p2 - p4) - 0.00038 * s(2 * G) - 0.00037 * s(p3 - p4 + w3 - w4)
          - 0.00032 * s(3 * l3 - 7 * l4 + 2 * p3 + 2 * p4) + 0.00030 * s(4 * (l3 - l4))
          + 0.00029 * s(l3 + p4 - 2 * PI - 2 * G) - 0.00028 * s(w3 + psi - 2 * PI - 2 * G)
          + 0.00026 * s(l3 - PI - G) + 0.00024 * s(l2 - 3 * l3 + 2 * l4) + 0.00021 * s(l3 - PI - G)
          - 0.00021 * s(l3 - p2) + 0.00017 * s(2 * (l3 - p3)))
    s4 = (0.84287 * s(l4 - p4) + 0.03431 * s(p4 - p3) - 0.03305 * s(2 * (psi - PI)) - 0.03211 * s(G)
          - 0.01862 * s(l4 - p3) + 0.01186 * s(psi - w4) + 0.00623 * s(l4 + p4 - 2 * G - 2 * PI)
          + 0.00387 * s(2 * (l4 - p4)) - 0.00284 * s(5 * Gs - 2 * G + 52.225)
          - 0.00234 * s(2 * (psi - p4)) - 0.00223 * s(l3 - l4) - 0.00208 * s(l4 - PI)
          + 0.00178 * s(psi + w4 - 2 * p4) + 0.00134 * s(p4 - PI) + 0.00125 * s(2 * (l4 - G - PI))
          - 0.00117 * s(2 * G) - 0.00112 * s(2 * (l3 - l4)) + 0.00107 * s(3 * l3 - 7 * l4 + 4 * p4)
          + 0.00102 * s(l4 - G - PI) + 0.00096 * s(2 * l4 - psi - w4) + 0.00087 * s(2 * (psi - w4))
          - 0.00085 * s(3 * l3 - 7 * l4 + p3 + 3 * p4) + 0.00085 * s(l3 - 2 * l4 + p4)
          - 0.00081 * s(2 * (l4 - psi)) + 0.00071 * s(l4 + p4 - 2 * PI - 3 * G)
          + 0.00061 * s(l1 - l4) - 0.00056 * s(psi - w3) - 0.00054 * s(l3 - 2 * l4 + p3)
          + 0.00051 * s(l2 - l4) + 0.00042 * s(2 * (psi - G - PI)) + 0.00039 * s(2 * (p4 - w4))
          + 0.00036 * s(psi + PI - p4 - w4) + 0.00035 * s(2 * Gs - G + 188.37)
          - 0.00035 * s(l4 - p4 + 2 * PI - 2 * psi) - 0.00032 * s(l4 + p4 - 2 * PI - G)
          + 0.00030 * s(2 * Gs - 2 * G + 149.15) + 0.00029 * s(3 * l3 - 7 * l4 + 2 * p3 + 2 * p4)
          + 0.00028 * s(l4 - p4 + 2 * psi - 2 * PI) - 0.00028 * s(2 * (l4 - w4))
          - 0.00027 * s(p3 - p4 + w3 - w4) - 0.00026 * s(5 * Gs - 3 * G + 188.37)
          + 0.00025 * s(w4 - w3) - 0.00025 * s(l2 - 3 * l3 + 2 * l4) - 0.00023 * s(3 * (l3 - l4))
          + 0.00021 * s(2 * l4 - 2 * PI - 3 * G) - 0.00021 * s(2 * l3 - 3 * l4 + p4)
          + 0.00019 * s(l4 - p4 - G) - 0.00019 * s(2 * l4 - p3 - p4) - 0.00018 * s(l4 - p4 + G)
          - 0.00016 * s(l4 + p3 - 2 * PI - 2 * G))
    return s1, s2, s3, s4


def _latitudes(a: dict[str, float], L: tuple[float, ...], sig: tuple[float, ...]) -> tuple[float, ...]:
    """Latitudes on Jupiter's equator, degrees (Meeus ch. 44: B = atan of the sums)."""
    l1, l2, l3 = a["l1"], a["l2"], a["l3"]
    w1, w2, w3, w4 = a["w1"], a["w2"], a["w3"], a["w4"]
    psi, G, PI = a["psi"], a["G"], a["PI"]
    L1, L2, L3, L4 = L
    s = _sin
    sig1, sig2, sig3 = sig[:3]
    b1 = (0.0006393 * s(L1 - w1) + 0.0001825 * s(L1 - w2) + 0.0000329 * s(L1 - w3)
          - 0.0000311 * s(L1 - psi) + 0.0000093 * s(L1 - w4)
          + 0.0000075 * s(3 * L1 - 4 * l2 - 1.9927 * sig1 + w2) + 0.0000046 * s(L1 + psi - 2 * PI - 2 * G))
    b2 = (0.0081004 * s(L2 - w2) + 0.0004512 * s(L2 - w3) - 0.0003284 * s(L2 - psi)
          + 0.0001160 * s(L2 - w4) + 0.0000272 * s(l1 - 2 * l3 + 1.0146 * sig2 + w2)
          - 0.0000144 * s(L2 - w1) + 0.0000143 * s(L2 + psi - 2 * PI - 2 * G)
          + 0.0000035 * s(L2 - psi + G) - 0.0000028 * s(l1 - 2 * l3 + 1.0146 * sig2 + w3))
    b3 = (0.0032402 * s(L3 - w3) - 0.0016911 * s(L3 - psi) + 0.0006847 * s(L3 - w4)
          - 0.0002797 * s(L3 - w2) + 0.0000321 * s(L3 + psi - 2 * PI - 2 * G)
          + 0.0000051 * s(L3 - psi + G) - 0.0000045 * s(L3 - psi - G) - 0.0000045 * s(L3 + psi - 2 * PI)
          + 0.0000037 * s(L3 + psi - 2 * PI - 3 * G) + 0.0000030 * s(2 * l2 - 3 * L3 + 4.03 * sig3 + w2)
          - 0.0000021 * s(2 * l2 - 3 * L3 + 4.03 * sig3 + w3))
    b4 = (-0.0076579 * s(L4 - psi) + 0.0044134 * s(L4 - w4) - 0.0005112 * s(L4 - w3)
          + 0.0000773 * s(L4 + psi - 2 * PI - 2 * G) + 0.0000104 * s(L4 - psi + G)
          - 0.0000102 * s(L4 - psi - G) + 0.0000088 * s(L4 + psi - 2 * PI - 3 * G)
          - 0.0000038 * s(L4 + psi - 2 * PI - G))
    return tuple(math.degrees(math.atan(b)) for b in (b1, b2, b3, b4))


def _radii(a: dict[str, float]) -> tuple[float, float, float, float]:
    """Radius vectors, Jupiter equatorial radii (Meeus ch. 44, the larger terms)."""
    l1, l2, l3, l4 = a["l1"], a["l2"], a["l3"], a["l4"]
    p1, p2, p3, p4 = a["p1"], a["p2"], a["p3"], a["p4"]
    w2, psi, G, PI = a["w2"], a["psi"], a["G"], a["PI"]
    c = _cos
    r1 = 5.90569 * (1 - 0.0041339 * c(2 * (l1 - l2)) - 0.0000387 * c(l1 - p3) - 0.0000214 * c(l1 - p4)
                    + 0.0000170 * c(l1 - l2) - 0.0000131 * c(4 * (l1 - l2)) + 0.0000106 * c(l1 - l3)
                    - 0.0000066 * c(l1 + p3 - 2 * PI - 2 * G))
    r2 = 9.39657 * (1 + 0.0093848 * c(l1 - l2) - 0.0003116 * c(l2 - p3) - 0.0001744 * c(l2 - p4)
                    - 0.0001442 * c(l2 - p2) + 0.0000553 * c(l2 - l3) + 0.0000523 * c(l1 - l3)
                    - 0.0000290 * c(2 * (l1 - l2)) + 0.0000164 * c(2 * (l2 - w2))
                    + 0.0000107 * c(l1 - 2 * l3 + p3) - 0.0000102 * c(l2 - p1) - 0.0000091 * c(2 * (l1 - l3)))
    r3 = 14.98832 * (1 - 0.0014388 * c(l3 - p3) - 0.0007919 * c(l3 - p4) + 0.0006342 * c(l2 - l3)
                     - 0.0001761 * c(2 * (l3 - l4)) + 0.0000294 * c(l3 - l4) - 0.0000156 * c(3 * (l3 - l4))
                     + 0.0000156 * c(l1 - l3) - 0.0000153 * c(l1 - l2) + 0.0000070 * c(2 * l2 - 3 * l3 + p3)
                     - 0.0000051 * c(l3 + p3 - 2 * PI - 2 * G))
    r4 = 26.36273 * (1 - 0.0073546 * c(l4 - p4) + 0.0001621 * c(l4 - p3) + 0.0000974 * c(l3 - l4)
                     - 0.0000543 * c(l4 + p4 - 2 * PI - 2 * G) - 0.0000271 * c(2 * (l4 - p4))
                     + 0.0000182 * c(l4 - PI) + 0.0000177 * c(2 * (l3 - l4)) - 0.0000167 * c(2 * l4 - psi - a["w4"])
                     + 0.0000167 * c(psi - a["w4"]) - 0.0000155 * c(2 * (l4 - PI - G))
                     + 0.0000142 * c(2 * (l4 - psi)) + 0.0000105 * c(l1 - l4) + 0.0000092 * c(l2 - l4)
                     - 0.0000089 * c(l4 - PI - G) - 0.0000062 * c(l4 + p4 - 2 * PI - 3 * G)
                     + 0.0000048 * c(2 * (l4 - a["w4"])))
    return r1, r2, r3, r4


def precession_b1950_to_j2000_deg() -> float:
    """Meeus's P (ch. 44) from B1950 to J2000: 1.3966626 T0 + 0.0003088 T0^2."""
    t0 = (2451545.0 - 2433282.423) / 36525.0
    return 1.3966626 * t0 + 0.0003088 * t0 * t0


def to_icrf(jde: float, longitude_deg: float, latitude_deg: float, radius: float, psi_deg: float) -> np.ndarray:
    """A point at ``longitude_deg`` (J2000 equinox, reckoned as Meeus's L) and ``latitude_deg`` on
    Jupiter's equator -> jovicentric ICRF (J2000 mean equator) in the radius's unit."""
    T = (jde - 2451545.0) / 36525.0
    incl_eq = math.radians(3.120262 + 0.0006 * (jde - 2415020.5) / 36525.0)   # I
    node = 100.464407 + 0.1767232 * T + 0.00090700 * T**2 - 0.000007272 * T**3   # Omega, table 31.B
    incl = math.radians(1.303267 - 0.0019877 * T + 0.00003320 * T**2 + 0.000000097 * T**3)  # i
    u, b = math.radians(longitude_deg - psi_deg), math.radians(latitude_deg)
    x, y, z = radius * math.cos(u) * math.cos(b), radius * math.sin(u) * math.cos(b), radius * math.sin(b)
    # Meeus's rotations: about x by I, about z by psi - Omega, about x by i, about z by Omega.
    y, z = y * math.cos(incl_eq) - z * math.sin(incl_eq), y * math.sin(incl_eq) + z * math.cos(incl_eq)
    phi = math.radians(psi_deg - node)
    x, y = x * math.cos(phi) - y * math.sin(phi), x * math.sin(phi) + y * math.cos(phi)
    y, z = y * math.cos(incl) - z * math.sin(incl), y * math.sin(incl) + z * math.cos(incl)
    om = math.radians(node)
    x, y = x * math.cos(om) - y * math.sin(om), x * math.sin(om) + y * math.cos(om)
    eps = math.radians(OBLIQUITY_J2000_DEG)   # ecliptic -> equator
    return np.array([x, y * math.cos(eps) - z * math.sin(eps), y * math.sin(eps) + z * math.cos(eps)])


def positions(jde: float) -> list[dict[str, float]]:
    """Each moon's jovicentric ICRF position (Jupiter radii) and the unit vector of its mean
    longitude at ``jde``."""
    a = e5_arguments(jde - 2443000.5)
    sig = _sigmas(a)
    mean = (a["l1"], a["l2"], a["l3"], a["l4"])
    true = tuple(m + s for m, s in zip(mean, sig))
    lat = _latitudes(a, true, sig)
    rad = _radii(a)
    p = precession_b1950_to_j2000_deg()
    rows = []
    for k in range(4):
        v = to_icrf(jde, true[k] + p, lat[k], rad[k], a["psi"] + p)
        m = to_icrf(jde, mean[k] + p, 0.0, 1.0, a["psi"] + p)
        rows.append({"x": float(v[0]), "y": float(v[1]), "z": float(v[2]),
                     "mean_x": float(m[0]), "mean_y": float(m[1]), "mean_z": float(m[2])})
    return rows


#: Jupiter's IAU pole at J2000 (Archinal et al. 2018), ICRF right ascension and declination, deg.
JUPITER_POLE_DEG = (268.056595, 64.495303)
RATES_DEG_PER_DAY = (203.488955790, 101.374724735, 50.317609207, 21.571071177)


def catalog_angles() -> None:
    """Print each mean longitude at J2000 (JDE 2451545.0) in the catalogue's orbit frame."""
    ra, dec = (math.radians(x) for x in JUPITER_POLE_DEG)
    pole = np.array([math.cos(dec) * math.cos(ra), math.cos(dec) * math.sin(ra), math.sin(dec)])
    node = np.array([-math.sin(ra), math.cos(ra), 0.0])
    third = np.cross(pole, node)
    for name, row, rate in zip(MOONS, positions(2451545.0), RATES_DEG_PER_DAY):
        m = np.array([row["mean_x"], row["mean_y"], row["mean_z"]])
        angle = math.degrees(math.atan2(m @ third, m @ node)) % 360.0
        print(f"{name:9s} mean longitude at J2000 {angle:9.4f} deg from the node on the ICRF equator; "
              f"period 360/n {360.0 / rate:.7f} d; off Jupiter's equator {math.degrees(math.asin(m @ pole)):.4f} deg")


def main() -> None:
    if "--catalog" in sys.argv[1:]:
        catalog_angles()
        return
    out = Path(__file__).with_name("galilean_meeus.csv")
    with out.open("w", newline="") as fh:
        fh.write("# Io, Europa, Ganymede, Callisto from Jupiter: Meeus, Astronomical Algorithms 2nd ed.,\n"
                 "# ch. 44 (higher accuracy; Lieske E5), geometric, at the TDB instant jde.\n"
                 "# x_rj, y_rj, z_rj: jovicentric ICRF (J2000 mean equator) in Jupiter equatorial radii;\n"
                 "# mean_x, mean_y, mean_z: unit vector (ICRF) of the moon's mean longitude l on Jupiter's equator.\n"
                 "# Written by tests/reference/make_meeus_galilean_reference.py.\n")
        w = csv.writer(fh)
        w.writerow(["jde", "moon", "x_rj", "y_rj", "z_rj", "mean_x", "mean_y", "mean_z"])
        for jde in JDE:
            for name, row in zip(MOONS, positions(jde)):
                w.writerow([f"{jde:.1f}", name] + [f"{row[k]:.6f}" for k in ("x", "y", "z")]
                           + [f"{row[k]:.7f}" for k in ("mean_x", "mean_y", "mean_z")])


if __name__ == "__main__":
    main()
