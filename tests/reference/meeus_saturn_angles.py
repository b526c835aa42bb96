"""Print the catalogue's J2000 mean longitudes of Enceladus and Rhea from Meeus's ch. 46.

Source: J. Meeus, *Astronomical Algorithms*, 2nd ed. (Willmann-Bell 1998), chapter 46
("Positions of the satellites of Saturn", after Harper & Taylor and Dourneau): t1 = JDE -
2411093.0 days; Enceladus' mean longitude L = 200.317 + 262.7319002 t1 (deg) on Saturn's
equator (inclination 28.0817 deg, ascending node 168.8112 deg on the B1950 ecliptic); Rhea's
lambda' = 359.4727 + 79.6900472 t1 on its orbit (mean inclination 28.0362 deg, mean node 168.8447
deg on the B1950 ecliptic). Both are broken longitudes: from the B1950 equinox along the ecliptic
to the node, then along the orbit. The short periodic terms (W1, W2 and N terms, under 0.3 deg)
are left out, as they are from a mean longitude. The precession B1950 -> J2000 is added as a
longitude (Meeus's P, ch. 44), the ecliptic turned to ICRF with the J2000 obliquity.

Printed: each mean longitude at J2000 TDB as the catalogue's circular orbits use it (from the
ascending node of Saturn's IAU equator on the ICRF equator, along that equator: Archinal et al.
2018, pole RA 40.589, Dec 83.537 deg), the period 360/n, and how far the point lies off that
equator. Run: python tests/reference/meeus_saturn_angles.py
"""

from __future__ import annotations

import math

import numpy as np

OBLIQUITY_J2000_DEG = 23.4392911
SATURN_POLE_DEG = (40.589, 83.537)
T1_EPOCH_JDE = 2411093.0
#: name: (L0 deg, n deg/day, node on the B1950 ecliptic deg, inclination deg)
MEAN_ELEMENTS = {"Enceladus": (200.317, 262.7319002, 168.8112, 28.0817),
                 "Rhea": (359.4727, 79.6900472, 168.8447, 28.0362)}


def _precession_b1950_to_j2000_deg() -> float:
    t0 = (2451545.0 - 2433282.423) / 36525.0
    return 1.3966626 * t0 + 0.0003088 * t0 * t0


def icrf_direction(longitude_deg: float, node_deg: float, inclination_deg: float) -> np.ndarray:
    """Unit vector (ICRF) of the point at broken longitude ``longitude_deg`` on a plane with
    ``node_deg`` and ``inclination_deg`` on the B1950 ecliptic."""
    u = math.radians(longitude_deg - node_deg)
    x, y, z = math.cos(u), math.sin(u), 0.0
    i = math.radians(inclination_deg)
    y, z = y * math.cos(i) - z * math.sin(i), y * math.sin(i) + z * math.cos(i)
    om = math.radians(node_deg + _precession_b1950_to_j2000_deg())
    x, y = x * math.cos(om) - y * math.sin(om), x * math.sin(om) + y * math.cos(om)
    eps = math.radians(OBLIQUITY_J2000_DEG)
    return np.array([x, y * math.cos(eps) - z * math.sin(eps), y * math.sin(eps) + z * math.cos(eps)])


def main() -> None:
    ra, dec = (math.radians(x) for x in SATURN_POLE_DEG)
    pole = np.array([math.cos(dec) * math.cos(ra), math.cos(dec) * math.sin(ra), math.sin(dec)])
    node = np.array([-math.sin(ra), math.cos(ra), 0.0])
    third = np.cross(pole, node)
    t1 = 2451545.0 - T1_EPOCH_JDE
    for name, (l0, n, om, inc) in MEAN_ELEMENTS.items():
        m = icrf_direction(l0 + n * t1, om, inc)
        angle = math.degrees(math.atan2(m @ third, m @ node)) % 360.0
        print(f"{name:9s} mean longitude at J2000 {angle:9.4f} deg from the node on the ICRF equator; "
              f"period 360/n {360.0 / n:.7f} d; off Saturn's equator {math.degrees(math.asin(m @ pole)):.4f} deg")


if __name__ == "__main__":
    main()
