"""The dome frame: where a direction in the world appears on the dome, and back.

One rule, shared by the renderer (domemaster projection) and the stop behaviours (omni-orbit),
following SGCT's fisheye (which OpenSpace uses): ``tilt_deg`` is the elevation of the camera's
view direction on the dome.

- ``tilt_deg = 0``: the view direction (camera local -Z) is the audience's front at the
  springline; the zenith is the camera's up (local +Y); the audience's right is local +X.
- In general the zenith is the camera's up rotated towards the view direction by the tilt:
  ``zenith = cos t * up + sin t * forward``, ``front = cos t * forward - sin t * up``,
  ``right = right``. ``tilt_deg = 90`` puts the view direction at the zenith.

Dome azimuth is measured from the front towards the right (degrees); elevation from the
springline (0) to the zenith (90). Domemaster images (square, inscribed circle) put the zenith at
the centre, the front at the bottom centre, the right on the right, and elevation falls linearly
with radius (azimuthal equidistant) down to ``90 - fov_deg / 2`` at the rim.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt


def dome_axes_local(tilt_deg: float = 0.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(zenith, front, right) unit vectors in camera-local coordinates for a dome tilt."""
    t = math.radians(tilt_deg)
    zenith = np.array([0.0, math.cos(t), -math.sin(t)])
    front = np.array([0.0, -math.sin(t), -math.cos(t)])
    right = np.array([1.0, 0.0, 0.0])
    return zenith, front, right


def local_to_dome(direction_local: np.ndarray, tilt_deg: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Dome (azimuth, elevation) in degrees of camera-local direction(s) (..., 3)."""
    zenith, front, right = dome_axes_local(tilt_deg)
    d = np.asarray(direction_local, dtype=float)
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    el = np.degrees(np.arcsin(np.clip(d @ zenith, -1.0, 1.0)))
    az = np.degrees(np.arctan2(d @ right, d @ front))
    return az, el


def dome_to_local(azimuth_deg: npt.ArrayLike, elevation_deg: npt.ArrayLike, tilt_deg: float = 0.0) -> np.ndarray:
    """Camera-local unit direction(s) for dome azimuth/elevation in degrees."""
    zenith, front, right = dome_axes_local(tilt_deg)
    az = np.radians(np.asarray(azimuth_deg, dtype=float))[..., None]
    el = np.radians(np.asarray(elevation_deg, dtype=float))[..., None]
    result: np.ndarray = np.cos(el) * (np.cos(az) * front + np.sin(az) * right) + np.sin(el) * zenith
    return result


def dome_to_pixel(azimuth_deg: npt.ArrayLike, elevation_deg: npt.ArrayLike, size_px: int, fov_deg: float = 180.0) -> tuple[np.ndarray, np.ndarray]:
    """Domemaster pixel coordinates (x right, y down, pixel centres at +0.5) of dome directions."""
    radius = 0.5 * size_px * (90.0 - np.asarray(elevation_deg, dtype=float)) / (0.5 * fov_deg)
    az = np.radians(np.asarray(azimuth_deg, dtype=float))
    c = 0.5 * size_px
    return c + radius * np.sin(az), c + radius * np.cos(az)
