"""Camera maths: poses, look-at, slerp and roll removal.

Conventions (see docs/frames.md): positions in metres in the world frame (ICRF axes, origin at the
solar-system barycentre); a rotation takes camera-local axes to world axes, OpenGL style: the camera
looks along local -Z and local +Y is up. Quaternions cross the API as ``(w, x, y, z)``; inside, the
rotations are :class:`scipy.spatial.transform.Rotation` objects.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation, Slerp

from domepilot.engine.frozen import freeze_arrays

LOCAL_FORWARD = np.array([0.0, 0.0, -1.0])
LOCAL_UP = np.array([0.0, 1.0, 0.0])
LOCAL_RIGHT = np.array([1.0, 0.0, 0.0])

# Below this |sin| between forward and up the up vector carries no roll information.
_DEGENERATE_SIN = 1e-9


def normalize(v: np.ndarray) -> np.ndarray:
    """``v`` scaled to unit length along its last axis (zero vectors stay zero)."""
    v = np.asarray(v, dtype=float)
    # Component-wise sums: the same bits for one vector as for a stack (einsum's order varies).
    n = np.sqrt(v[..., 0] * v[..., 0] + v[..., 1] * v[..., 1] + v[..., 2] * v[..., 2])[..., None]
    unit: npt.NDArray[np.float64] = np.divide(v, n, out=np.zeros_like(v), where=n > 0)
    return unit


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product along the last axis (3-vectors); several times faster than ``np.cross`` on
    the small arrays a per-frame pose works with."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Dot product of 3-vectors along the last axis (same bits for one vector as for a stack)."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    out: npt.NDArray[np.float64] = a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]
    return out


def any_perpendicular(v: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to ``v`` (deterministic choice)."""
    v = normalize(v)
    helper = np.array([0.0, 0.0, 1.0]) if abs(v[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    return normalize(cross(v, helper))


def look_at_rotation(forward: np.ndarray, up: np.ndarray) -> Rotation:
    """Rotation (camera -> world) looking along ``forward`` with ``up`` as close to local +Y as possible.

    Works on single vectors (3,) or stacks (n, 3). Where ``up`` is parallel to ``forward`` a
    perpendicular is chosen so the result is always a proper rotation.
    """
    f = normalize(np.atleast_2d(forward))
    u = np.broadcast_to(np.atleast_2d(np.asarray(up, dtype=float)), f.shape)
    right = cross(f, u)
    rn = np.sqrt(dot(right, right))
    bad = rn < _DEGENERATE_SIN * np.maximum(np.sqrt(dot(u, u)), 1e-300)
    if np.any(bad):
        right = right.copy()
        for i in np.flatnonzero(bad):
            right[i] = cross(f[i], any_perpendicular(f[i]))
    right = normalize(right)
    true_up = cross(right, f)
    # Columns are the world images of local +X, +Y, +Z (= -forward).
    m = np.stack([right, true_up, -f], axis=2)
    rot = Rotation.from_matrix(m)
    return rot[0] if np.ndim(forward) == 1 else rot


def _unit3(x: float, y: float, z: float) -> tuple[float, float, float, float]:
    """(unit vector, length) of one 3-vector in Python floats, as :func:`normalize` computes it."""
    n = math.sqrt(x * x + y * y + z * z)
    if n > 0:
        return x / n, y / n, z / n, n
    return 0.0, 0.0, 0.0, n


def look_at_quat(forward: npt.NDArray[np.float64] | Sequence[float],
                 up: npt.NDArray[np.float64] | Sequence[float]) -> tuple[float, float, float, float]:
    """Quaternion ``(x, y, z, w)`` of :func:`look_at_rotation` for one ``forward`` and ``up``.

    Python floats through the same operations as the vectorised function and as scipy's
    ``Rotation.from_matrix`` on the orthonormal matrix (Shepperd's choice of the largest of the
    diagonal and the trace, then normalisation), so the bits are the same (tests/path/test_pose_fast_path.py
    checks it against scipy); a tenth of the time for the single pose of a frame. Degenerate
    input (zero forward, up along forward) goes through :func:`look_at_rotation` itself.
    """
    fx, fy, fz, fn = _unit3(float(forward[0]), float(forward[1]), float(forward[2]))
    ux, uy, uz = float(up[0]), float(up[1]), float(up[2])
    rx, ry, rz = fy * uz - fz * uy, fz * ux - fx * uz, fx * uy - fy * ux
    rn = math.sqrt(rx * rx + ry * ry + rz * rz)
    un = math.sqrt(ux * ux + uy * uy + uz * uz)
    if not fn > 0 or rn < _DEGENERATE_SIN * max(un, 1e-300):
        q = look_at_rotation(np.array([fx, fy, fz]) if fn > 0 else np.asarray(forward, float),
                             np.asarray(up, float)).as_quat()
        return float(q[0]), float(q[1]), float(q[2]), float(q[3])
    rx, ry, rz, _ = _unit3(rx, ry, rz)
    tx, ty, tz = ry * fz - rz * fy, rz * fx - rx * fz, rx * fy - ry * fx
    # Matrix columns: right, true up, -forward.
    m00, m01, m02 = rx, tx, -fx
    m10, m11, m12 = ry, ty, -fy
    m20, m21, m22 = rz, tz, -fz
    tr = m00 + m11 + m22
    best = max(m00, m11, m22, tr)      # argmax takes the first of equal values
    if m00 == best:
        q = (1 - tr + 2 * m00, m10 + m01, m20 + m02, m21 - m12)
    elif m11 == best:
        q = (m10 + m01, 1 - tr + 2 * m11, m21 + m12, m02 - m20)
    elif m22 == best:
        q = (m20 + m02, m21 + m12, 1 - tr + 2 * m22, m10 - m01)
    else:
        q = (m21 - m12, m02 - m20, m10 - m01, 1 + tr)
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    return q[0] / n, q[1] / n, q[2] / n, q[3] / n


def rotation_from_unit_xyzw(q: npt.ArrayLike) -> Rotation:
    """Rotation from an already unit quaternion ``(x, y, z, w)``, kept as it is (no renormalising,
    which can change the last bit)."""
    return Rotation(np.array(q, dtype=float).reshape(-1, 4) if np.ndim(q) > 1 else np.array(q, dtype=float),
                    normalize=False, copy=False)


def quat_wxyz(rot: Rotation) -> np.ndarray:
    """Quaternion(s) ``(w, x, y, z)`` with w >= 0 (one hemisphere, for stable output)."""
    q = rot.as_quat(scalar_first=True)
    q = np.atleast_2d(q)
    q = np.where(q[:, :1] < 0, -q, q)
    return q[0] if rot.single else q


def rotation_from_wxyz(q: np.ndarray) -> Rotation:
    """Rotation from quaternion(s) ``(w, x, y, z)``; normalises the input."""
    return Rotation.from_quat(np.asarray(q, dtype=float), scalar_first=True)


def forward_of(rot: Rotation) -> np.ndarray:
    """World view direction(s): the image of local -Z."""
    out: npt.NDArray[np.float64] = rot.apply(LOCAL_FORWARD)
    return out


def up_of(rot: Rotation) -> np.ndarray:
    """World up vector(s): the image of local +Y."""
    out: npt.NDArray[np.float64] = rot.apply(LOCAL_UP)
    return out


def remove_roll(rot: Rotation, reference_up: np.ndarray) -> Rotation:
    """Same view direction(s), roll re-derived so up is as close to ``reference_up`` as possible.

    This is the thesis's roll removal (Broman & Rossing 2020, sec. 7.2): a look-at along each view
    direction with a fixed up vector.
    """
    return look_at_rotation(forward_of(rot), reference_up)


def slerp(r0: Rotation, r1: Rotation, u: np.ndarray | float) -> Rotation:
    """Spherical linear interpolation between two rotations at fraction(s) ``u`` in [0, 1]."""
    both = Rotation.concatenate([r0, r1])
    return Slerp([0.0, 1.0], both)(np.clip(u, 0.0, 1.0))


def angle_between(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Angle(s) in radians between vectors along the last axis (robust near 0 and pi)."""
    a = normalize(a)
    b = normalize(b)
    c = cross(a, b)
    # Component-wise norm: the same bits for one pair as for a stack.
    angle: npt.NDArray[np.float64] = np.arctan2(np.sqrt(dot(c, c)), dot(a, b))
    return angle


class Oriented:
    """View direction and up vector of anything with a ``rotation`` (camera -> world)."""

    rotation: Rotation

    @property
    def forward(self) -> np.ndarray:
        """Unit view direction (world)."""
        return forward_of(self.rotation)

    @property
    def up(self) -> np.ndarray:
        """Unit up vector (world)."""
        return up_of(self.rotation)


@dataclass(frozen=True, eq=False)
class Pose(Oriented):
    """A camera pose: ``position`` (world, m), ``rotation`` (camera -> world), ``anchor`` node id."""

    position: np.ndarray
    rotation: Rotation
    anchor: str | None = None

    def __post_init__(self) -> None:
        freeze_arrays(self)

    @classmethod
    def look_at(cls, position: np.ndarray, target: np.ndarray, up: np.ndarray,
                anchor: str | None = None) -> Pose:
        """A pose at ``position`` looking at world point ``target`` with ``up`` as reference."""
        position = np.asarray(position, dtype=float)
        return cls(position, look_at_rotation(np.asarray(target, float) - position, up), anchor)

    @property
    def quaternion(self) -> np.ndarray:
        """Rotation as ``(w, x, y, z)``, camera -> world."""
        return quat_wxyz(self.rotation)

    def to_json(self) -> dict[str, Any]:
        """The pose in the interfaces document's JSON shape (metres, world frame)."""
        return {
            "position": [float(x) for x in self.position],
            "forward": [float(x) for x in self.forward],
            "up": [float(x) for x in self.up],
            "rotation": [float(x) for x in self.quaternion],
            "anchor": self.anchor,
        }
