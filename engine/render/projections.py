"""Projection maths on the CPU: dome (fisheye) frame, pixel <-> direction, cube-map layout.

All directions here are in the camera's local frame (OpenGL convention: the camera looks along
local -Z, +Y is up, +X is right). Pixel coordinates are continuous: ``x`` to the right from the
image's left edge, ``y`` down from its top edge, so the pixel in row ``r``, column ``c`` has its
centre at ``(c + 0.5, r + 0.5)``. The GLSL final pass (``shaders/final.frag``) implements the same
formulas; tests check that both agree.

Dome convention (docs/rendering.md): the dome frame has zenith ``Z`` (image centre), front ``F``
(bottom centre of the rim) and the audience's right ``R`` (right side of the image). For a tilt
``t`` the zenith is the camera's up rotated towards its view direction by ``t``:
``Z = cos t * up + sin t * forward``, ``F = cos t * forward - sin t * up``, ``R = right``; the view
direction thus sits ``t`` degrees above the front springline, as in SGCT's fisheye (which rotates
its cube by ``90 - tilt`` about the camera's x axis).

Projector frame (docs/projector.md): the domemaster disc (unit radius, ``q`` with x right and y
down, the front at ``(0, 1)``) is turned by ``rotation_deg`` counter-clockwise as the frame is seen
on a monitor (90 puts the front at the right), then mirrored (``flip_x`` left-right, ``flip_y``
top-bottom, about the circle's centre), then scaled to the circle's diameter and placed with its
centre at ``center_px`` in a ``frame_px`` projector frame. The defaults (no turn, no flips, the
circle filling a square frame) are the plain domemaster.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

# GL cube-map faces in GL order (+X, -X, +Y, -Y, +Z, -Z): major axis and the directions of the
# face's s and t texture coordinates (OpenGL 4.5 core spec, table 8.19).
CUBE_FACES = (
    ((1, 0, 0), (0, 0, -1), (0, -1, 0)),
    ((-1, 0, 0), (0, 0, 1), (0, -1, 0)),
    ((0, 1, 0), (1, 0, 0), (0, 0, 1)),
    ((0, -1, 0), (1, 0, 0), (0, 0, -1)),
    ((0, 0, 1), (1, 0, 0), (0, -1, 0)),
    ((0, 0, -1), (-1, 0, 0), (0, -1, 0)),
)
FACE_NAMES = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")


def dome_basis(tilt_deg: float) -> np.ndarray:
    """3x3 matrix whose columns are the dome's R (right), F (front) and Z (zenith), camera-local."""
    t = math.radians(tilt_deg)
    right = np.array([1.0, 0.0, 0.0])
    front = np.array([0.0, -math.sin(t), -math.cos(t)])
    zenith = np.array([0.0, math.cos(t), -math.sin(t)])
    return np.stack([right, front, zenith], axis=1)


@dataclass(frozen=True)
class ProjectorFrame:
    """Where the domemaster disc sits in the projector's frame (pixels, x right, y down).

    ``frame_px``: the frame's (width, height); ``center_px``: the circle's centre; ``diameter_px``:
    the circle's diameter (it may reach past the frame: a truncated fisheye); ``rotation_deg``:
    the turn about the zenith, counter-clockwise on a monitor; ``flip_x`` / ``flip_y``: mirrors
    about the circle's centre, applied after the turn.
    """

    frame_px: tuple[int, int]
    center_px: tuple[float, float]
    diameter_px: float
    rotation_deg: float = 0.0
    flip_x: bool = False
    flip_y: bool = False

    @classmethod
    def square(cls, size_px: int, flip_x: bool = False, flip_y: bool = False) -> ProjectorFrame:
        """The plain domemaster: the circle fills a ``size_px`` square frame."""
        return cls((size_px, size_px), (size_px / 2.0, size_px / 2.0), float(size_px),
                   0.0, flip_x, flip_y)

    def turn_matrix(self) -> np.ndarray:
        """2x2 matrix taking domemaster disc coordinates to the turned picture (y down)."""
        a = math.radians(self.rotation_deg)
        c, s = math.cos(a), math.sin(a)
        return np.array([[c, s], [-s, c]])

    def disc_to_frame(self, q: np.ndarray) -> np.ndarray:
        """Frame pixel coordinates ``(n, 2)`` of domemaster disc points ``q`` (unit radius)."""
        t = np.atleast_2d(np.asarray(q, dtype=float)) @ self.turn_matrix().T
        if self.flip_x:
            t[:, 0] = -t[:, 0]
        if self.flip_y:
            t[:, 1] = -t[:, 1]
        out: npt.NDArray[np.float64] = np.asarray(self.center_px) + 0.5 * self.diameter_px * t
        return out

    def frame_to_disc(self, xy: np.ndarray) -> np.ndarray:
        """Domemaster disc coordinates of frame pixel coordinates (the inverse of the above)."""
        t = (np.atleast_2d(np.asarray(xy, dtype=float)) - np.asarray(self.center_px)) \
            / (0.5 * self.diameter_px)
        if self.flip_x:
            t[:, 0] = -t[:, 0]
        if self.flip_y:
            t[:, 1] = -t[:, 1]
        out: npt.NDArray[np.float64] = t @ self.turn_matrix()     # the inverse of a rotation is its transpose
        return out


def fisheye_pixel(dirs: np.ndarray, size_px: int, fov_deg: float, tilt_deg: float = 0.0,
                  flip_x: bool = False, flip_y: bool = False,
                  frame: ProjectorFrame | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Continuous pixel coordinates ``(n, 2)`` of camera-local directions, and an inside-fov mask.

    Azimuthal equidistant: the distance from the circle's centre is proportional to the angle from
    the zenith, reaching the rim at ``fov_deg / 2``. ``frame`` (default: the ``size_px`` square
    with the flips) places the circle in a projector frame.
    """
    frame = frame or ProjectorFrame.square(size_px, flip_x, flip_y)
    d = np.atleast_2d(np.asarray(dirs, dtype=float))
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    local = d @ dome_basis(tilt_deg)          # components along R, F, Z
    theta = np.arccos(np.clip(local[:, 2], -1.0, 1.0))
    horiz = np.hypot(local[:, 0], local[:, 1])
    safe = np.where(horiz > 0, horiz, 1.0)
    rho = theta / math.radians(fov_deg / 2.0)  # 0 at the centre, 1 at the rim
    q = np.stack([rho * np.where(horiz > 0, local[:, 0] / safe, 0.0),
                  rho * np.where(horiz > 0, local[:, 1] / safe, 0.0)], axis=1)
    return frame.disc_to_frame(q), rho <= 1.0


def fisheye_direction(xy: np.ndarray, size_px: int, fov_deg: float, tilt_deg: float = 0.0,
                      flip_x: bool = False, flip_y: bool = False,
                      frame: ProjectorFrame | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Camera-local unit directions for continuous pixel coordinates, and an inside-circle mask."""
    frame = frame or ProjectorFrame.square(size_px, flip_x, flip_y)
    q = frame.frame_to_disc(xy)
    u, v = q[:, 0], q[:, 1]
    rho = np.hypot(u, v)
    theta = rho * math.radians(fov_deg / 2.0)
    safe = np.where(rho > 0, rho, 1.0)
    s = np.sin(theta) / safe
    local = np.stack([u * s, v * s, np.cos(theta)], axis=1)
    return local @ dome_basis(tilt_deg).T, rho <= 1.0


def focal_px(width_px: int, fov_deg: float) -> float:
    """Pinhole focal length in pixels for a horizontal field of view."""
    return (width_px / 2.0) / math.tan(math.radians(fov_deg) / 2.0)


def perspective_pixel(dirs: np.ndarray, width_px: int, height_px: int,
                      fov_deg: float) -> tuple[np.ndarray, np.ndarray]:
    """Pinhole projection of camera-local directions (horizontal ``fov_deg``); mask = in front."""
    d = np.atleast_2d(np.asarray(dirs, dtype=float))
    depth = -d[:, 2]
    f = focal_px(width_px, fov_deg)
    safe = np.where(depth > 0, depth, 1.0)
    x = width_px / 2.0 + f * d[:, 0] / safe
    y = height_px / 2.0 - f * d[:, 1] / safe
    return np.stack([x, y], axis=1), depth > 0


def equirect_pixel(dirs: np.ndarray, width_px: int, height_px: int) -> np.ndarray:
    """Equirectangular (longitude right, latitude up) pixel coordinates; centre = view direction."""
    d = np.atleast_2d(np.asarray(dirs, dtype=float))
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    lon = np.arctan2(d[:, 0], -d[:, 2])
    lat = np.arcsin(np.clip(d[:, 1], -1.0, 1.0))
    x = (lon / (2.0 * math.pi) + 0.5) * width_px
    y = (0.5 - lat / math.pi) * height_px
    return np.stack([x, y], axis=1)


def cube_frame(projection: str, tilt_deg: float) -> np.ndarray:
    """Columns: the cube map's x, y, z axes in camera-local coordinates.

    For the fisheye the zenith lies along the diagonal between the cube's +X and +Y faces, so a
    hemisphere (180 degrees) needs only the +X, +Y, +Z and -Z faces (the four-face layout).
    """
    if projection != "fisheye":
        return np.eye(3)
    basis = dome_basis(tilt_deg)
    right, front, zenith = basis[:, 0], basis[:, 1], basis[:, 2]
    x_c = (zenith + right) / math.sqrt(2.0)
    y_c = (zenith - right) / math.sqrt(2.0)
    z_c = -front
    return np.stack([x_c, y_c, z_c], axis=1)


def face_eye_matrix(face: int) -> np.ndarray:
    """3x3 cube-frame -> eye matrix for a face: eye x along s, eye y along t, looking along -z."""
    major, s_axis, t_axis = (np.array(a, dtype=float) for a in CUBE_FACES[face])
    return np.stack([s_axis, t_axis, -major], axis=0)


def face_grid_directions(face: int, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Cube-frame unit directions on an ``n`` x ``n`` grid over a face, with their NDC (x, y)."""
    g = np.linspace(-1.0, 1.0, n)
    gx, gy = np.meshgrid(g, g)
    eye = np.stack([gx.ravel(), gy.ravel(), -np.ones(gx.size)], axis=1)
    cube = eye @ face_eye_matrix(face)          # eye -> cube (the matrix is orthonormal)
    return cube / np.linalg.norm(cube, axis=1, keepdims=True), np.stack([gx.ravel(), gy.ravel()], 1)


def needed_faces(projection: str, fov_deg: float, tilt_deg: float, face_px: int,
                 samples: int = 97) -> list[tuple[int, tuple[int, int, int, int]]]:
    """The cube faces a view needs, each with a scissor box ``(x, y, w, h)`` in face pixels.

    A face is needed where some direction on it lies inside the fisheye cap (angle from the zenith
    below ``fov_deg / 2``); the scissor box covers that part plus a two-pixel margin so linear
    filtering near the cap's edge reads rendered texels. Other projections need all six faces.
    """
    if projection != "fisheye":
        return [(f, (0, 0, face_px, face_px)) for f in range(6)]
    q = cube_frame(projection, tilt_deg)
    zenith_cube = q.T @ dome_basis(tilt_deg)[:, 2]
    cos_max = math.cos(math.radians(fov_deg / 2.0))
    step = 2.0 / (samples - 1)
    out = []
    for face in range(6):
        dirs, ndc = face_grid_directions(face, samples)
        inside = dirs @ zenith_cube > cos_max + 1e-9
        if not np.any(inside):
            continue
        lo = ndc[inside].min(axis=0) - step
        hi = ndc[inside].max(axis=0) + step
        x0 = max(0, int(math.floor((lo[0] + 1.0) / 2.0 * face_px)) - 2)
        y0 = max(0, int(math.floor((lo[1] + 1.0) / 2.0 * face_px)) - 2)
        x1 = min(face_px, int(math.ceil((hi[0] + 1.0) / 2.0 * face_px)) + 2)
        y1 = min(face_px, int(math.ceil((hi[1] + 1.0) / 2.0 * face_px)) + 2)
        out.append((face, (x0, y0, x1 - x0, y1 - y0)))
    return out


def image_polygon(settings: Any, sides: int = 64, margin_px: float = 1.0) -> np.ndarray:
    """A triangle fan (flat float32 ``x0, y0, x1, y1 ...``, image pixels, y down) around the
    fisheye circle of ``settings`` (an engine.render.RenderSettings): its centre, then
    ``sides + 1`` corners of a polygon whose sides touch a circle ``margin_px`` wider. Every
    pixel centre inside the circle lies inside it; the final pass draws only there."""
    frame = settings.projector_frame
    cx, cy = frame.center_px
    # The inscribed circle of a regular polygon has the apothem R cos(pi / sides).
    radius = (0.5 * frame.diameter_px + margin_px) / math.cos(math.pi / sides)
    a = np.linspace(0.0, 2.0 * math.pi, sides + 1)
    rim = np.stack([cx + radius * np.cos(a), cy + radius * np.sin(a)], axis=1)
    return np.concatenate([[[cx, cy]], rim]).astype(np.float32).ravel()


def default_face_px(projection: str, size_px: int, width_px: int, fov_deg: float = 180.0,
                    quality: float = 1.0) -> int:
    """Cube face resolution that matches the output's angular resolution at the face centres.

    A face spans NDC 2 over ``face_px`` pixels, i.e. 2 / face_px rad per pixel at its centre; the
    fisheye has fov / size rad per pixel, so face_px = 2 * size / fov (0.64 * size at 180 deg).
    """
    if projection == "fisheye":
        px = 2.0 * size_px / math.radians(fov_deg) * quality
    else:
        px = width_px / math.pi * quality   # equirectangular: 2 pi over width
    return max(16, int(math.ceil(px / 16.0)) * 16)
