"""OpenSpace's world axes: the SPICE frame "GALACTIC", and its rotation from ICRF.

domepilot's world frame has ICRF (J2000) axes. OpenSpace's has Galactic axes: its
``SpiceTranslation`` and ``SpiceRotation`` ask SPICE for positions and orientations in the frame
"GALACTIC" unless told otherwise (``modules/space/translation/spicetranslation.cpp``,
``modules/space/rotation/spicerotation.cpp``), so every world-axes vector OpenSpace writes or
reads (recording lines flagged ``-``, navigation states with ``ReferenceFrame = "Root"``, a
missing ``Up``) is Galactic. The two frames are 121.46 degrees apart.

The matrix is built here from SPICE's definition of the frame (its routine ``CHGIRF``), three
steps of published constants, every angle a passive rotation of the axes:

- J2000 -> B1950: IAU 1976 precession, ``R3(1152.84248596724") R2(-1002.26108439117")
  R3(1153.04066200330")`` (rightmost first);
- B1950 -> FK4: the FK4 equinox correction, ``R3(0.525")``;
- FK4 -> GALACTIC: the IAU 1958 system (Blaauw et al. 1960), galactic pole at B1950
  RA 192.25 deg, Dec 27.4 deg, ascending node at l = 33 deg: ``R3(327) R1(62.6) R3(282.25)``.

``tests/reference/spice_galactic.csv`` holds the matrix SPICE itself gives
(``pxform("J2000", "GALACTIC")``); the tests compare against it (5e-16) and against ERFA's
Hipparcos ICRS -> Galactic matrix (``eraIcrs2g``, within 3e-8: the Hipparcos definition ties
the same IAU 1958 system to ICRS directly and differs by a few milliarcseconds).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation

_ARCSEC_RAD = math.pi / (180.0 * 3600.0)
_DEG_RAD = math.pi / 180.0


def _r1(angle_rad: float) -> np.ndarray:
    """Passive rotation of the axes about x (SPICE's ``ROTATE(angle, 1)``)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, s], [0.0, -s, c]])


def _r2(angle_rad: float) -> np.ndarray:
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def _r3(angle_rad: float) -> np.ndarray:
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def _icrf_to_galactic_matrix() -> np.ndarray:
    j2000_to_b1950 = (_r3(1152.84248596724 * _ARCSEC_RAD) @ _r2(-1002.26108439117 * _ARCSEC_RAD)
                      @ _r3(1153.04066200330 * _ARCSEC_RAD))
    b1950_to_fk4 = _r3(0.525 * _ARCSEC_RAD)
    fk4_to_galactic = _r3(327.0 * _DEG_RAD) @ _r1(62.6 * _DEG_RAD) @ _r3(282.25 * _DEG_RAD)
    m = fk4_to_galactic @ b1950_to_fk4 @ j2000_to_b1950
    # Re-orthonormalise (the product of 7 rotations drifts by ~1e-16) so that the scipy Rotation
    # and the matrix are the same map to the last bit that matters.
    u, _s, vt = np.linalg.svd(m)
    result: np.ndarray = u @ vt
    return result


#: v_galactic = ICRF_TO_GALACTIC @ v_icrf (3x3, rows are the Galactic axes in ICRF).
ICRF_TO_GALACTIC: np.ndarray = _icrf_to_galactic_matrix()
ICRF_TO_GALACTIC.setflags(write=False)
#: The same map as a rotation (applied to ICRF vectors it gives their Galactic components).
# A writable copy: SciPy 1.14 cannot build a Rotation from a read-only array (fixed in later versions).
ICRF_TO_GALACTIC_ROTATION: Rotation = Rotation.from_matrix(ICRF_TO_GALACTIC.copy())


def to_galactic(vectors_icrf: npt.ArrayLike) -> np.ndarray:
    """ICRF components (..., 3) -> Galactic components (OpenSpace world axes)."""
    result: np.ndarray = np.asarray(vectors_icrf, float) @ ICRF_TO_GALACTIC.T
    return result


def from_galactic(vectors_galactic: npt.ArrayLike) -> np.ndarray:
    """Galactic components (OpenSpace world axes) (..., 3) -> ICRF components."""
    result: np.ndarray = np.asarray(vectors_galactic, float) @ ICRF_TO_GALACTIC
    return result


def rotation_to_galactic(rotation_icrf: Rotation) -> Rotation:
    """A camera -> world rotation with ICRF world axes, as camera -> Galactic world axes."""
    return ICRF_TO_GALACTIC_ROTATION * rotation_icrf


def rotation_from_galactic(rotation_galactic: Rotation) -> Rotation:
    """A camera -> Galactic world rotation, as camera -> ICRF world axes."""
    return ICRF_TO_GALACTIC_ROTATION.inv() * rotation_galactic


#: OpenSpace's world +Y (the default ``Up`` of a navigation state), in ICRF components.
WORLD_UP_ICRF: np.ndarray = from_galactic([0.0, 1.0, 0.0])
