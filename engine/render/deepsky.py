"""Deep-sky objects as discs at their true size and orientation: galaxies and the Milky Way.

A galaxy is an emitting, optically thin disc: an exponential disc (scale length ``R / 5``, scale
height ``thickness * R``) with two logarithmic spiral arms and a faint outer disc (1 % of the
centre's surface brightness) out to ``R``, and a Gaussian bulge, inside a sphere
of the galaxy's radius ``R``. The fragment shader (shaders/galaxy.frag) integrates the light along
each pixel's ray through the disc's slab, so the disc has its true angular size and shape from
every viewpoint and grows as the camera approaches; seen edge-on from inside it is a band.
Everything is prepared camera-relative in float64 (unit direction to the centre, radius over
distance, log2 distance), as for bodies.

Orientation: a galaxy's disc normal comes from its inclination ``i`` and the position angle
``PA`` of its major axis (north through east) as seen from the solar system:
``normal = -cos(i) u + sin(i) (-sin(PA) north + cos(PA) east)`` with ``u`` the direction to it
(which side is near is not known from i and PA alone; this picks one).

- Andromeda (M31): i = 77 deg (Corbelli et al. 2010, A&A 511, A89: 77.5), PA = 38 deg (de
  Vaucouleurs et al. 1991, RC3: 35; Corbelli: 38); drawn out to the node's radius (1e21 m,
  4.9 deg across from Earth); its brighter part, inside 2/3 of it, spans the RC3 D25 of
  3.2 x 1 deg.
- The Milky Way: centred on the GalacticCenter node, in the Galactic plane (IAU 1958 system in
  the Hipparcos realisation, ESA 1997 Vol. 1 eq. 1.5.11), radius 15 kpc, bar and arms fixed in
  Galactic coordinates. It appears as the camera leaves the Hipparcos stars' reach
  (engine/render/stars.py: 1 to 3 kpc from the Sun) and is not drawn nearer the Sun.
- Any other galaxy node: radius = the node's, inclination 50 deg, PA 0.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from domepilot.engine.frozen import freeze_arrays
from domepilot.engine.render.instances import InstanceBuffers
from domepilot.engine.render.programs import program
from domepilot.engine.render.stars import PARSEC_M, catalogue_weight

# ICRS -> Galactic (rows: towards the Galactic Centre, towards l = 90 deg, the north Galactic pole).
ICRS_TO_GALACTIC = np.array([
    [-0.0548755604, -0.8734370902, -0.4838350155],
    [+0.4941094279, -0.4448296300, +0.7469822445],
    [-0.8676661490, -0.1980763734, +0.4559837762],
])
MILKY_WAY_RADIUS_M = 15.0e3 * PARSEC_M
FULLSCREEN_DEG = 40.0
_ROW_FLOATS = 3 + 3 + 3 + 3 + 4 + 3


@dataclass(frozen=True, eq=False)
class GalaxyView:
    """A galaxy disc: ``position_m`` (world centre), ``radius_m``, unit ``normal`` and in-plane
    ``axis`` (phase of the arms, world), ``thickness`` (scale height / radius), ``bulge`` (bulge
    radius / radius), ``intensity`` 0..1, ``catalogue_fade``: drawn only past the stars' reach."""

    id: str
    position_m: np.ndarray
    radius_m: float
    normal: np.ndarray
    axis: np.ndarray
    color_rgb: tuple[float, float, float] = (0.9, 0.88, 0.95)
    thickness: float = 0.02
    bulge: float = 0.08
    intensity: float = 1.0
    catalogue_fade: bool = False

    def __post_init__(self) -> None:
        freeze_arrays(self)


# Known orientations: inclination and position angle (deg) of the major axis, seen from here.
ORIENTATION_DEG = {"Andromeda": (77.0, 38.0)}
DEFAULT_ORIENTATION_DEG = (50.0, 0.0)


def sky_basis(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(north, east) unit vectors on the sky at the unit direction ``u`` (ICRF)."""
    z = np.array([0.0, 0.0, 1.0])
    east = np.cross(z, u)
    n = np.linalg.norm(east)
    east = np.array([0.0, 1.0, 0.0]) if n < 1e-12 else east / n
    return np.cross(u, east), east


def disc_orientation(direction: np.ndarray, inclination_deg: float, pa_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """(normal, major axis) of a disc seen in ``direction`` with an inclination and position angle."""
    u = np.asarray(direction, float) / np.linalg.norm(direction)
    north, east = sky_basis(u)
    pa, inc = math.radians(pa_deg), math.radians(inclination_deg)
    major = math.cos(pa) * north + math.sin(pa) * east
    minor = -math.sin(pa) * north + math.cos(pa) * east
    normal = -math.cos(inc) * u + math.sin(inc) * minor
    return normal / np.linalg.norm(normal), major


def milky_way(galactic_centre_m: np.ndarray) -> GalaxyView:
    """The Milky Way around the Galactic Centre, in the Galactic plane; arms phased on the bar,
    which points about 27 deg from the Sun-centre line (Wegg et al. 2015)."""
    gal = ICRS_TO_GALACTIC
    to_sun = -gal[0]                                  # from the centre towards the Sun (l = 180)
    a = math.radians(27.0)
    axis = math.cos(a) * to_sun + math.sin(a) * gal[1]
    return GalaxyView("MilkyWay", np.asarray(galactic_centre_m, float), MILKY_WAY_RADIUS_M,
                      gal[2].copy(), axis, (1.0, 0.93, 0.82), thickness=0.02, bulge=0.07,
                      intensity=1.0, catalogue_fade=True)


def galaxy_for_node(node: Any, position_m: np.ndarray) -> GalaxyView:
    """A :class:`GalaxyView` for a scene node of kind ``galaxy`` (seen from the solar system)."""
    inc, pa = ORIENTATION_DEG.get(node.id, DEFAULT_ORIENTATION_DEG)
    p = np.asarray(position_m, float)
    normal, major = disc_orientation(p, inc, pa)
    r, g, b = node.color_rgb
    return GalaxyView(node.id, p, float(node.radius_m), normal, major,
                      (float(r), float(g), float(b)), thickness=0.02, bulge=0.06)


def galaxy_rows(galaxies: Sequence[GalaxyView], camera_m: np.ndarray, sun_m: np.ndarray,
                pixel_rad: float) -> tuple[np.ndarray, np.ndarray]:
    """Instance rows for billboard galaxies and for galaxies filling much of the view (float32).

    Row: centre direction (3), normal (3), axis (3), ``k = R / d``, ``1 - k^2``, log2 d, inside
    flag (4 with the shape), thickness, bulge, intensity (3), colour (3).
    """
    small: list[np.ndarray] = []
    large: list[np.ndarray] = []
    cam = np.asarray(camera_m, float)
    fade = catalogue_weight(float(np.linalg.norm(np.asarray(sun_m, float) - cam)))
    for g in galaxies:
        weight = g.intensity * ((1.0 - fade) if g.catalogue_fade else 1.0)
        if weight <= 0.0 or g.radius_m <= 0.0:
            continue
        c = np.asarray(g.position_m, float) - cam
        dist = float(np.linalg.norm(c))
        if dist <= 0.0:
            continue
        k = g.radius_m / dist
        # A galaxy smaller than a couple of pixels is drawn at that size (still a faint smudge).
        k_draw = max(k, math.sin(2.0 * pixel_rad)) if k < 1.0 else k
        inside = 1.0 if k_draw >= 1.0 else 0.0
        one_minus_k2 = (1.0 - k_draw) * (1.0 + k_draw)
        row = np.concatenate([c / dist, g.normal, g.axis,
                              [k_draw, one_minus_k2, math.log2(dist), inside,
                               g.thickness, g.bulge, weight * min(1.0, k / k_draw) ** 2],
                              g.color_rgb])
        big = inside > 0.5 or math.degrees(math.asin(min(k_draw, 1.0))) > FULLSCREEN_DEG
        (large if big else small).append(row)

    def pack(rows: list[np.ndarray]) -> np.ndarray:
        return np.array(rows, dtype=np.float32).reshape(-1, _ROW_FLOATS)

    return pack(small), pack(large)


class GalaxyLayer:
    """GL side of the galaxies: one instanced program, billboards and full-target quads."""

    _layout = "3f 3f 3f 4f 3f 3f"  # per instance (InstanceBuffers adds the /i)
    _names = ("i_center", "i_normal", "i_axis", "i_shape", "i_params", "i_color")

    def __init__(self, ctx: Any, quad: Any) -> None:
        self.ctx = ctx
        self.quad = quad
        self.prog = program(ctx, "galaxy.vert", "galaxy.frag")
        self._rows = InstanceBuffers(ctx, quad, self.prog, self._layout, self._names)

    def upload(self, small: np.ndarray, large: np.ndarray) -> None:
        self._rows.upload("small", small)
        self._rows.upload("large", large)

    def draw(self) -> None:
        for key, full in (("small", 0), ("large", 1)):
            if self._rows.count(key):
                self.prog["u_fullscreen"].value = full
                self._rows.draw(key)

    def release(self) -> None:
        self._rows.release()
        self.prog.release()
