"""Camera orientation along a segment as a function of the travelled-distance fraction ``f``.

Two models, as in the thesis (sec. 7): :class:`SlerpOrientation` (slerp between the start and end
rotations, optionally held still near both ends) and :class:`AimOrientation` (the look-at aim
interpolation of fig. 7.3: the camera looks at an aim point that moves between given points in
phases). Both end exactly on the end rotation (to round-off) at ``f = 1`` and start on the start
rotation at ``f = 0``.

Roll removal (thesis sec. 7.2, on by default): every orientation is re-derived with a look-at
along its view direction and a reference up vector. The reference is the start camera's up vector;
only where the end state is rolled against it (a navigation state with its own ``Up``) does the
reference turn from the start up to the end up, with the same easing as the slerp, so that the end
state is still met exactly.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from bisect import bisect_right
from dataclasses import dataclass
from functools import cached_property
from typing import TypeVar

import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation, RotationSpline, Slerp

from domepilot.engine import easing
from domepilot.engine.camera import (
    angle_between,
    any_perpendicular,
    cross,
    dot,
    forward_of,
    look_at_quat,
    look_at_rotation,
    normalize,
    slerp,
    up_of,
)
from domepilot.engine.frozen import freeze_arrays

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]
FloatArray = npt.NDArray[np.float64]
_Phi = TypeVar("_Phi", np.float64, FloatArray)

# Where the reference up of roll removal already reproduces the end rotation, keep it constant.
_SAME_ROLL_RAD = 1e-9


def _held_weight_one(f: float, hold: float, linear: bool = False) -> float:
    """:func:`held_weight` of one fraction in Python floats (the same bits)."""
    if hold <= 0.0:
        return min(max(f, 0.0), 1.0)
    x = (f - hold) / (1.0 - 2.0 * hold)
    return min(max(x, 0.0), 1.0) if linear else easing.smootherstep(x)


# Three-vector helpers on tuples of Python floats, the operations of engine.camera's dot, cross
# and normalize in the same order (same bits), for the one pose of a frame.
def _dot3(a: Vec3, b: Vec3) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross3(a: Vec3, b: Vec3) -> Vec3:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _unit3(v: Vec3) -> Vec3:
    n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    if n > 0:
        return (v[0] / n, v[1] / n, v[2] / n)
    return (0.0, 0.0, 0.0)


def _vec3(v: npt.NDArray[np.float64] | Vec3 | list[float]) -> Vec3:
    return (float(v[0]), float(v[1]), float(v[2]))


def held_weight(f: npt.ArrayLike, hold: float, linear: bool = False) -> FloatArray:
    """Interpolation weight: 0 for f <= hold, 1 for f >= 1 - hold, smootherstep between (or,
    ``linear``, the thesis's plain slerp weight: the fraction between the holds)."""
    if hold <= 0.0:
        clipped: FloatArray = np.clip(np.asarray(f, dtype=np.float64), 0.0, 1.0)
        return clipped
    x = (np.asarray(f, dtype=float) - hold) / (1.0 - 2.0 * hold)
    if linear:
        plain: FloatArray = np.clip(x, 0.0, 1.0)
        return plain
    return easing.smootherstep_array(x)


@dataclass(frozen=True, eq=False)
class ReferenceUp:
    """Reference up vector(s) for roll removal along a segment."""

    start_up: np.ndarray
    end_up: np.ndarray
    constant: bool
    hold: float = 0.0
    linear: bool = False          # the thesis's plain weight between the holds (held_weight)

    def __post_init__(self) -> None:
        freeze_arrays(self)

    @classmethod
    def between(cls, r_start: Rotation, r_end: Rotation, hold: float = 0.0,
                start_up: np.ndarray | None = None, end_up: np.ndarray | None = None,
                linear: bool = False) -> ReferenceUp:
        up0 = up_of(r_start) if start_up is None else normalize(np.asarray(start_up, float))
        up1 = up_of(r_end) if end_up is None else normalize(np.asarray(end_up, float))
        rerolled = look_at_rotation(forward_of(r_end), up0)
        constant = float((rerolled.inv() * r_end).magnitude()) < _SAME_ROLL_RAD
        return cls(up0, up1, constant, hold, linear)

    @cached_property
    def _start_up_3(self) -> Vec3:
        return _vec3(self.start_up)

    def at_one(self, f: float) -> Vec3:
        """Reference up at one fraction (the same bits as :meth:`at`)."""
        if self.constant:
            return self._start_up_3
        return _vec3(self.at(np.array([f]))[0])

    def at(self, f: np.ndarray) -> np.ndarray:
        """Reference up (n, 3) at fractions ``f``."""
        f = np.atleast_1d(np.asarray(f, dtype=float))
        if self.constant:
            return np.broadcast_to(self.start_up, (len(f), 3))
        axis = cross(self.start_up, self.end_up)
        angle = float(angle_between(self.start_up, self.end_up))
        if np.linalg.norm(axis) < 1e-12:
            axis = any_perpendicular(self.start_up)
        axis = normalize(axis)
        w = held_weight(f, self.hold, self.linear)
        up: FloatArray = Rotation.from_rotvec(np.outer(w * angle, axis)).apply(np.array(self.start_up))  # writable: Rotation.apply
        return up


class OrientationModel(ABC):
    """Rotation (camera -> world) at distance fractions, given the camera positions there.

    ``by_time``: the model takes the segment's *time* fraction instead of the distance fraction.
    """

    by_time = False

    @abstractmethod
    def rotation(self, f: np.ndarray, offsets_m: np.ndarray, frame: np.ndarray) -> Rotation:
        """Rotations at fractions ``f`` (n,); ``offsets_m`` (n, 3) are camera positions relative
        to the node of ``frame`` (n,) (0 = start node, 1 = end node)."""

    def rotation_one(self, f: float, offset_m: Vec3, frame: int) -> Quat:
        """The quaternion ``(x, y, z, w)`` of :meth:`rotation` at one instant, the same bits.

        Models override it with a Python-float evaluation (a frame needs one pose, and numpy's
        per-call overhead on one-element arrays is most of the cost); this default goes through
        the vectorised code.
        """
        rot = self.rotation(np.array([f]), np.array([offset_m], dtype=float), np.array([frame]))
        q = rot.as_quat().reshape(-1, 4)[0]
        return float(q[0]), float(q[1]), float(q[2]), float(q[3])


@dataclass(frozen=True, eq=False)
class SlerpOrientation(OrientationModel):
    """Slerp from ``r_start`` to ``r_end``, held still for ``hold`` of the distance at each end."""

    r_start: Rotation
    r_end: Rotation
    hold: float = 0.0
    roll_removal: bool = True
    start_up: np.ndarray | None = None     # roll-removal references (default: the rotations' ups)
    end_up: np.ndarray | None = None
    linear: bool = False                   # the thesis's plain slerp between the holds (no easing)

    def __post_init__(self) -> None:
        freeze_arrays(self)

    @cached_property
    def _slerp(self) -> Slerp:
        return Slerp([0.0, 1.0], Rotation.concatenate([self.r_start, self.r_end]))

    @cached_property
    def _reference(self) -> ReferenceUp:
        return ReferenceUp.between(self.r_start, self.r_end, self.hold, self.start_up, self.end_up, self.linear)

    def rotation(self, f: npt.ArrayLike, offsets_m: np.ndarray | None = None,
                 frame: np.ndarray | None = None) -> Rotation:
        f = np.atleast_1d(np.asarray(f, dtype=float))
        rot = self._slerp(np.clip(held_weight(f, self.hold, self.linear), 0.0, 1.0))
        if not self.roll_removal:
            return rot
        return look_at_rotation(forward_of(rot), self._reference.at(f))

    def rotation_one(self, f: float, offset_m: Vec3 | None = None, frame: int | None = None) -> Quat:
        f = float(f)
        rot = self._slerp(np.array([min(max(_held_weight_one(f, self.hold, self.linear), 0.0), 1.0)]))
        if not self.roll_removal:
            q = rot.as_quat()[0]
            return float(q[0]), float(q[1]), float(q[2]), float(q[3])
        return look_at_quat(forward_of(rot)[0], self._reference.at_one(f))


@dataclass(frozen=True, eq=False)
class AimOrientation(OrientationModel):
    """Look-at aim interpolation (thesis fig. 7.3).

    ``aims`` holds, per frame (0 start node, 1 end node), the aim points (p+1, 3) as offsets from
    that frame's node; ``breaks`` (p+1,) are the distance fractions where the aim sits exactly on
    each point; between two breaks the aim moves from one point to the next with smootherstep
    (``linear``: at a constant rate, the thesis's shape). The up vector is the roll-removal reference, or (without roll removal) the up of the slerp
    between the end rotations.
    """

    aims: tuple[np.ndarray, np.ndarray]
    breaks: np.ndarray
    r_start: Rotation
    r_end: Rotation
    roll_removal: bool = True
    start_up: np.ndarray | None = None
    end_up: np.ndarray | None = None
    linear: bool = False

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def aim_points(self, f: np.ndarray, frame: np.ndarray) -> np.ndarray:
        """Aim point (n, 3) relative to the node of ``frame``."""
        f = np.clip(np.atleast_1d(np.asarray(f, dtype=float)), 0.0, 1.0)
        b = self.breaks
        k = np.clip(np.searchsorted(b, f, side="right") - 1, 0, len(b) - 2)
        x = (f - b[k]) / (b[k + 1] - b[k])
        w = (np.clip(x, 0.0, 1.0) if self.linear else easing.smootherstep_array(x))[:, None]
        a = np.where(frame[:, None] == 0, self.aims[0][k], self.aims[1][k])
        c = np.where(frame[:, None] == 0, self.aims[0][k + 1], self.aims[1][k + 1])
        out: FloatArray = a + w * (c - a)
        return out

    @cached_property
    def _reference(self) -> ReferenceUp:
        return ReferenceUp.between(self.r_start, self.r_end, 0.0, self.start_up, self.end_up)

    @cached_property
    def _tables(self) -> tuple[list[float], tuple[list[Vec3], list[Vec3]]]:
        """Breaks and aim points as Python floats, for :meth:`rotation_one`."""
        return ([float(x) for x in self.breaks],
                ([_vec3(p) for p in self.aims[0]], [_vec3(p) for p in self.aims[1]]))

    def rotation(self, f: npt.ArrayLike, offsets_m: np.ndarray, frame: np.ndarray) -> Rotation:
        f = np.atleast_1d(np.asarray(f, dtype=float))
        frame = np.broadcast_to(np.asarray(frame, dtype=int), f.shape)
        forward = self.aim_points(f, frame) - np.asarray(offsets_m, dtype=float).reshape(-1, 3)
        if self.roll_removal:
            up = self._reference.at(f)
        else:
            up = up_of(slerp(self.r_start, self.r_end, f))
        return look_at_rotation(forward, up)

    def rotation_one(self, f: float, offset_m: Vec3, frame: int) -> Quat:
        if not self.roll_removal:
            return super().rotation_one(f, offset_m, frame)
        f = float(f)
        b, aims = self._tables
        fc = min(max(f, 0.0), 1.0)
        k = min(max(bisect_right(b, fc) - 1, 0), len(b) - 2)
        x = (fc - b[k]) / (b[k + 1] - b[k])
        w = min(max(x, 0.0), 1.0) if self.linear else easing.smootherstep(x)
        pts = aims[0] if frame == 0 else aims[1]
        a, c = pts[k], pts[k + 1]
        fwd = (a[0] + w * (c[0] - a[0]) - float(offset_m[0]), a[1] + w * (c[1] - a[1]) - float(offset_m[1]),
               a[2] + w * (c[2] - a[2]) - float(offset_m[2]))
        return look_at_quat(fwd, self._reference.at_one(f))


# Phases of ComfortOrientation, as fractions of the segment's duration.
SWITCH_START = 0.15        # the view turns from the held start view to the end node ...
SWITCH_END = 0.85          # ... over the middle 70 % of the time
ARRIVE_FRACTION = 0.15     # from looking at the end node to the end view
# A small end node beside a big body (a surface site, a moon by its planet): the middle phase looks
# at the big body's centre (its bearing sweeps slowly as the camera passes; the small node's swept
# up to 14.5 deg/s over Mars on Perseverance -> Curiosity) ...
AIM_START = 0.5           # the look eases from the big body's centre to the end node over
AIM_END = 0.85            # this part of the time (Earth -> Curiosity: 1.67 -> 1.12 x thesis)
# along the great circle between the two bearings: blending their azimuths and elevations swung the
# view where the node's bearing passed near the up pole (its azimuth turning half a turn in a
# second: Triton -> Apollo 11, 590 km over the Moon, 21.7 deg/s at 6 x the default duration).
# ... and the final turn to the end view starts earlier: a moon's end view is turned well away
# from its planet, a turn over the last 15 % was the fastest of the flight (Curiosity -> Phobos:
# peak at 87 %, 1.62 -> 1.29 x thesis).
# The same where the end view lies within POLE_FULL_DEG of a pole of the roll reference: the end
# view is level by definition, so the up's twist near the pole (pole_up) must be spread over the
# part of the arrival that comes near the pole, and a turn over the last 15 % spun the image at
# the even spread of the level frame's turn over that short stretch (a probe over Uranus -> JWST
# on the hmd profile: 3.2 deg/s for 3 allowed at the 6 x cap; 2.69 x with the longer turn).
ARRIVE_NEAR_BIG_FRACTION = 0.3
# A level horizon spins the image at the pan's azimuth rate times the sine of the elevation, and
# whips near the up pole (the issue measured Europa -> Callisto at 22.6 deg/s about the view
# axis). Within POLE_FREE_DEG of either pole the camera's up is free: over each stretch of the
# flight that comes this close, the level frame's turn about the view axis is spread evenly in
# time (the shorter way round; an even spread has the lowest peak for a given turn), over the
# whole stretch but its ramps (SPREAD_RAMP) and at least with the pole weight, which is full
# within POLE_FULL_DEG and falls to the level horizon at POLE_FREE_DEG. Measured with
# bench/scenarios.py (Comfort, both dome profiles, 43 scenarios): 45 / 80 degrees left 37 / 38
# flights within 1.5 x the thesis duration, 60 / 85 leaves 40 / 40, every limit met in each.
POLE_FULL_DEG = 60.0
POLE_FREE_DEG = 85.0
TWIST_SAMPLES = 1025          # the up near the poles is tabulated at this many time fractions (PoleUp)
# Over each stretch near a pole the level frame's turn is spread over the whole stretch, ramped in
# and out over this fraction of its duration at each end (_spread_weight).
SPREAD_RAMP = 0.15


class ComfortOrientation(OrientationModel):
    """Hold the start view, turn to the end node over the middle of the flight, end on the end view.

    The start view is held as a fixed direction for the first 15 % of the time (it does not track
    the start node: a camera leaving sideways past the body it looked at would sweep its view
    with that body's bearing). A function of the *time* fraction ``tau`` (``by_time``): the turn
    is spread over 70 % of the duration, so its angular speed and acceleration scale as 1/T and 1/T^2 and the duration can
    be solved for the profile's limits. Each look-at is at a node (fixed in the frame), never an
    aim point moving through space, so the view cannot "catch up" and whip round (thesis fig.
    8.6). Turns interpolate azimuth (about the roll reference) and elevation: a level pan and a
    tilt, no roll (the look's blend from a big body's centre to the small end node beside it
    follows the great circle between their bearings). Which way round the camera pans when the end target is nearly behind it is
    decided once per segment (:meth:`prepare`, at the middle of the flight), so a target straight
    behind can never flip the turn from one frame to the next.
    """

    by_time = True
    prepare_samples = TWIST_SAMPLES

    def __init__(self, node_delta_m: np.ndarray, r_start: Rotation, r_end: Rotation,
                 roll_removal: bool = True, start_up: np.ndarray | None = None,
                 end_up: np.ndarray | None = None, end_big_m: np.ndarray | None = None) -> None:
        self.delta = np.asarray(node_delta_m, float)
        # The big body's centre as an offset from the end node (None: no big body near the end).
        self.end_big = None if end_big_m is None else np.asarray(end_big_m, float)
        self.r_start, self.r_end = r_start, r_end
        self.f0 = forward_of(r_start)
        self.f1 = forward_of(r_end)
        self.roll_removal = roll_removal
        self.reference = ReferenceUp.between(r_start, r_end, 0.0, start_up, end_up)
        end_pole_cos = abs(float(dot(self.f1, self.reference.at(np.array([1.0]))[0])))
        near = end_big_m is not None or end_pole_cos > math.cos(math.radians(POLE_FULL_DEG))
        self.arrive = ARRIVE_NEAR_BIG_FRACTION if near else ARRIVE_FRACTION
        self._helper = _helper_axis(self.reference.start_up)
        self.switch_centre = 0.0     # centre (rad) of the window the pan angle is taken in
        self._centre_taus: np.ndarray | None = None   # ... and how it follows the flight
        self._centre_rad: np.ndarray | None = None
        self._pole_up: PoleUp | None = None           # the up near the poles (pole_up)
        self._slerp: Slerp | None = None

    def _up(self, tau: FloatArray) -> FloatArray:
        if self.roll_removal:
            return self.reference.at(tau)
        if self._slerp is None:
            self._slerp = Slerp([0.0, 1.0], Rotation.concatenate([self.r_start, self.r_end]))
        return up_of(self._slerp(np.clip(tau, 0.0, 1.0)))

    def _looks(self, offsets_m: npt.ArrayLike,
               frame: np.ndarray) -> tuple[FloatArray, FloatArray | tuple[FloatArray, FloatArray]]:
        p = np.asarray(offsets_m, dtype=float).reshape(-1, 3)
        start_node = np.where(frame[:, None] == 0, 0.0, -self.delta)
        end_node = np.where(frame[:, None] == 0, self.delta, 0.0)
        look_e = normalize(end_node - p)
        if self.end_big is None:
            return normalize(start_node - p), look_e
        # Near a big body the small end node's bearing sweeps fast as the camera passes; its
        # centre's bearing sweeps slowly. Look at the centre until the camera is close to the node.
        look_big = normalize(end_node + self.end_big - p)
        return normalize(start_node - p), (look_big, look_e)

    def prepare(self, taus: np.ndarray, offsets_m: np.ndarray, frames: np.ndarray) -> None:
        """Fix the pan direction along the whole flight from camera positions at time fractions.

        The middle of the flight decides which way round the camera pans (the shorter way there);
        from there the azimuth difference of the turn is followed continuously (unwrapped) along
        the flight, and each evaluation takes the branch next to that reference. A window fixed
        once for the whole flight would jump by a full turn wherever the targets' relative
        azimuth drifts across its edge: a one-frame whip of the view.
        """
        taus_all = np.asarray(taus, dtype=float)
        offsets_all = np.asarray(offsets_m, dtype=float).reshape(-1, 3)
        frames_all = np.broadcast_to(np.asarray(frames, dtype=int), taus_all.shape)
        # The pan's window follows every ``step``-th fraction (the 257 of the older table).
        step = max(1, (len(taus_all) - 1) // 256)
        taus = taus_all[::step]
        a, b, up, basis = self._phases(taus, offsets_all[::step], frames_all[::step])
        az_a, _ = _az_el(a, up, self._helper, basis)
        az_b, _ = _az_el(b, up, self._helper, basis)
        diff = np.unwrap(az_b - az_a)
        mid = int(np.argmin(np.abs(taus - 0.5)))
        diff += float(_wrap(diff[mid], 0.0)) - diff[mid]
        self._centre_taus, self._centre_rad = taus, diff
        self.switch_centre = float(diff[mid])
        self._pole_up = None
        if self.roll_removal:
            fwd = self.forward(taus_all, offsets_all, frames_all)
            self._pole_up = pole_up(taus_all, fwd, np.broadcast_to(self._up(taus_all), fwd.shape))

    def _free_up(self, tau: np.ndarray, fwd: np.ndarray) -> np.ndarray:
        up = np.broadcast_to(self._up(tau), fwd.shape)
        return up if self._pole_up is None else self._pole_up.at(tau, fwd, up)

    def _centre(self, tau: FloatArray) -> float | FloatArray:
        if self._centre_taus is None or self._centre_rad is None:
            return self.switch_centre
        centre: FloatArray = np.interp(tau, self._centre_taus, self._centre_rad)
        return centre

    def _phases(self, tau: npt.ArrayLike, offsets_m: npt.ArrayLike,
                frame: npt.ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray, tuple[FloatArray, FloatArray]]:
        """The leave-phase and arrive-phase directions a, b (n, 3), the up reference and its basis."""
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        frame = np.broadcast_to(np.asarray(frame, dtype=int), tau.shape)
        n = len(tau)
        up = np.broadcast_to(self._up(tau), (n, 3))
        _, look_e = self._looks(offsets_m, frame)
        h = self._helper
        basis = _basis(up, h)   # the same azimuth frame for both pans
        if isinstance(look_e, tuple):
            look_big, look_node = look_e
            w_node = easing.smootherstep_array((tau - AIM_START) / (AIM_END - AIM_START))
            look_e = great_circle(look_big, look_node, w_node)
        # The start view is held as a fixed direction (no tracking of the start node): a camera
        # leaving sideways past the body it looked at swept its view with the body's bearing
        # (Earth -> Curiosity: 19 deg/s at 11 % of the flight, 2.1 x the thesis duration).
        a = np.broadcast_to(self.f0, (n, 3))
        b = _turn(look_e, np.broadcast_to(self.f1, (n, 3)),
                  easing.smootherstep_array((tau - 1.0 + self.arrive) / self.arrive), up, h, 0.0, basis)
        return a, b, up, basis

    def forward(self, tau: np.ndarray, offsets_m: np.ndarray, frame: np.ndarray) -> np.ndarray:
        """View directions (n, 3) at time fractions ``tau``."""
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        a, b, up, basis = self._phases(tau, offsets_m, frame)
        w = easing.smootherstep_array((tau - SWITCH_START) / (SWITCH_END - SWITCH_START))
        return _turn(a, b, w, up, self._helper, self._centre(tau), basis)

    def rotation(self, f: npt.ArrayLike, offsets_m: np.ndarray, frame: np.ndarray) -> Rotation:
        tau = np.atleast_1d(np.asarray(f, dtype=float))
        fwd = self.forward(tau, offsets_m, frame)
        if not self.roll_removal:
            return look_at_rotation(fwd, self._up(tau))
        return look_at_rotation(fwd, self._free_up(tau, fwd))

    @cached_property
    def _constants(self) -> tuple[Vec3, Vec3, Vec3, Vec3]:
        return _vec3(self.delta), _vec3(self.f0), _vec3(self.f1), _vec3(self._helper)

    @cached_property
    def _big_3(self) -> Vec3:
        assert self.end_big is not None   # read only where there is a big body
        return _vec3(self.end_big)

    def rotation_one(self, f: float, offset_m: Vec3, frame: int) -> Quat:
        """:meth:`rotation` at one time fraction in Python floats: the same operations in the
        same order (numpy's ufuncs for the transcendental functions, whose bits differ from the
        math module's), so the same bits."""
        if not self.roll_removal:
            return super().rotation_one(f, offset_m, frame)
        tau = float(f)
        delta, f0, f1, h = self._constants
        up = self.reference.at_one(tau)
        p = _vec3(offset_m)
        node = delta if frame == 0 else (0.0, 0.0, 0.0)
        to_node = (node[0] - p[0], node[1] - p[1], node[2] - p[2])
        look_e = _unit3(to_node)
        k = _dot3(h, up)
        e1 = _unit3((h[0] - k * up[0], h[1] - k * up[1], h[2] - k * up[2]))
        basis = (e1, _cross3(up, e1))
        if self.end_big is not None:
            big = self._big_3
            look_big = _unit3((node[0] + big[0] - p[0], node[1] + big[1] - p[1], node[2] + big[2] - p[2]))
            w_node = easing.smootherstep((tau - AIM_START) / (AIM_END - AIM_START))
            look_e = _great_circle_one(look_big, look_e, w_node)
        a = f0
        b = _turn_one(look_e, f1, easing.smootherstep((tau - 1.0 + self.arrive) / self.arrive), up, 0.0,
                      basis)
        w = easing.smootherstep((tau - SWITCH_START) / (SWITCH_END - SWITCH_START))
        centre = (self.switch_centre if self._centre_taus is None or self._centre_rad is None
                  else float(np.interp(tau, self._centre_taus, self._centre_rad)))
        fwd = _turn_one(a, b, w, up, centre, basis)
        if self._pole_up is not None:
            up = self._pole_up.at_one(tau, fwd, up)
        return look_at_quat(fwd, up)


def _pole_weight(fwd: np.ndarray, up: np.ndarray) -> np.ndarray:
    """1 within ``POLE_FULL_DEG`` of either pole of ``up``, 0 beyond ``POLE_FREE_DEG`` (C2 between)."""
    off_pole = np.degrees(np.arccos(np.clip(np.abs(dot(fwd, up)), 0.0, 1.0)))
    weight: FloatArray = 1.0 - easing.smootherstep_array((off_pole - POLE_FULL_DEG) / (POLE_FREE_DEG - POLE_FULL_DEG))
    return weight


def _transport(v: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """``v`` (n, 3) turned by the smallest rotation that takes unit ``a`` onto unit ``b`` (n, 3):
    Rodrigues with the axis ``a x b`` unnormalised, ``v + k x v + k x (k x v) / (1 + a . b)``
    (no transcendental function; ``a`` and ``b`` are never opposite between two samples)."""
    k = cross(a, b)
    kv = cross(k, v)
    out: FloatArray = v + kv + cross(k, kv) / (1.0 + dot(a, b))[:, None]
    return out


def _transport_one(v: Vec3, a: Vec3, b: Vec3) -> Vec3:
    """:func:`_transport` for one vector in Python floats (the same bits)."""
    k = _cross3(a, b)
    kv = _cross3(k, v)
    kkv = _cross3(k, kv)
    d = 1.0 + _dot3(a, b)
    return (v[0] + kv[0] + kkv[0] / d, v[1] + kv[1] + kkv[1] / d, v[2] + kv[2] + kkv[2] / d)


def _turn_about(v: FloatArray, axis: FloatArray, phi: FloatArray) -> FloatArray:
    """``v`` (n, 3), perpendicular to the unit ``axis`` (n, 3), turned by ``phi`` (rad, n) about it."""
    out: FloatArray = v * np.cos(phi)[:, None] + cross(axis, v) * np.sin(phi)[:, None]
    return out


@dataclass(frozen=True, eq=False)
class PoleUp:
    """The up along a flight whose view comes near a pole of the roll reference (:func:`pole_up`):
    the twist of the up about the view axis against the level horizon, and the camera's up, at
    knots ``taus`` (time fractions).

    Between two knots the twist is interpolated linearly against the level horizon, except in
    intervals next to a knot within ``POLE_FULL_DEG`` of a pole (``carried``): there the level
    frame's own turn about the view axis (the pan's azimuth rate times the sine of the elevation,
    without bound at the pole) can change many times over within an interval (a view passing
    7 degrees from the pole turned it at 130 deg/s for a second, and the linear twist left
    41 deg/s of spin between the knots on Triton -> Apollo 11). There each knot's up is carried to
    the view of the moment by the smallest rotation of the view (parallel transport along its
    short arc: no turn about the view axis) and the image turns evenly from the one carried up to
    the other, so the spin between the knots is their own step over the time between them; the
    level frame does not enter. Both give the knots' ups exactly at the knots.
    """

    taus: FloatArray          # (m,) time fractions of the knots
    twist: FloatArray         # (m,) twist (rad) of the up about the view axis against the level horizon
    fwd: FloatArray           # (m, 3) view directions at the knots
    up: FloatArray            # (m, 3) camera ups at the knots (perpendicular to ``fwd``)
    carried: npt.NDArray[np.bool_]   # (m - 1,) intervals where the ups are carried along the view

    def __post_init__(self) -> None:
        freeze_arrays(self)

    @cached_property
    def _lists(self) -> tuple[list[float], list[Vec3], list[Vec3], list[bool]]:
        return ([float(x) for x in self.taus], [_vec3(v) for v in self.fwd], [_vec3(v) for v in self.up],
                [bool(x) for x in self.carried])

    def at(self, tau: FloatArray, fwd: FloatArray, level_up: FloatArray) -> FloatArray:
        """Reference ups (n, 3) for a look-at along ``fwd`` (n, 3) at time fractions ``tau``;
        ``level_up`` (n, 3) is the roll reference there."""
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        fwd = np.asarray(fwd, dtype=float).reshape(-1, 3)
        out = twist_up(np.broadcast_to(level_up, fwd.shape), fwd, np.interp(tau, self.taus, self.twist))
        k = np.clip(np.searchsorted(self.taus, tau, side="right") - 1, 0, len(self.taus) - 2)
        on = self.carried[k]
        if not np.any(on):
            return out
        k, t, f = k[on], tau[on], fwd[on]
        u = np.clip((t - self.taus[k]) / (self.taus[k + 1] - self.taus[k]), 0.0, 1.0)
        p = _transport(self.up[k], self.fwd[k], f)
        q = _transport(self.up[k + 1], self.fwd[k + 1], f)
        theta = np.arctan2(dot(cross(p, q), f), dot(p, q))
        out[on] = _turn_about(p, f, u * theta)
        return out

    def at_one(self, tau: float, fwd: Vec3, level_up: Vec3) -> Vec3:
        """:meth:`at` for one instant in Python floats (the same bits)."""
        taus, fwds, ups, carried = self._lists
        k = min(max(bisect_right(taus, tau) - 1, 0), len(taus) - 2)
        if not carried[k]:
            return _twist_up_one(level_up, fwd, float(np.interp(tau, self.taus, self.twist)))
        u = min(max((tau - taus[k]) / (taus[k + 1] - taus[k]), 0.0), 1.0)
        p = _transport_one(ups[k], fwds[k], fwd)
        q = _transport_one(ups[k + 1], fwds[k + 1], fwd)
        phi = u * float(np.arctan2(_dot3(_cross3(p, q), fwd), _dot3(p, q)))
        c, s = float(np.cos(phi)), float(np.sin(phi))
        fxp = _cross3(fwd, p)
        return (p[0] * c + fxp[0] * s, p[1] * c + fxp[1] * s, p[2] * c + fxp[2] * s)


def pole_up(taus: np.ndarray, fwd: np.ndarray, up: np.ndarray) -> PoleUp | None:
    """The up near the poles of the roll reference ``up`` (n, 3) along the view ``fwd`` (n, 3) at
    time fractions ``taus`` (:class:`PoleUp`), or None where the view never comes near one.

    The level frame (a look-at with ``up``) turns about the view axis by ``sigma`` from one knot
    to the next: the angle from the previous knot's level up, carried along the view's short arc,
    to this knot's. Over each stretch of the flight where the pole weight ``g`` is positive the
    twist adds ``w (c - sigma)`` per interval, so the image turns by ``(1 - w) sigma + w c``: the
    level frame's turn spread evenly by ``c``, chosen so that the stretch's twist sums to whole
    turns (the shorter way round): the up is back on the level horizon where the stretch ends.
    The weight ``w`` (:func:`_spread_weight`) is 1 over the stretch but its ramps in time at both
    ends, and never less than ``g``.
    """
    taus = np.asarray(taus, dtype=float)
    g = _pole_weight(fwd, up)
    if not np.any(g > 0.0):
        return None
    level = up_of(look_at_rotation(fwd, up))
    carried = _transport(level[:-1], fwd[:-1], fwd[1:])
    sigma = np.arctan2(dot(cross(carried, level[1:]), fwd[1:]), dot(carried, level[1:]))
    gc = 0.5 * (g[:-1] + g[1:])
    twist = np.zeros(len(fwd))
    on = gc > 0.0
    edges = np.flatnonzero(np.diff(np.concatenate([[0], on.astype(int), [0]])))
    for i0, i1 in zip(edges[::2], edges[1::2]):
        w, sg = _spread_weight(taus[i0:i1 + 1], g[i0:i1 + 1]), sigma[i0:i1]
        turn = float(np.sum(w * sg))
        whole = round(turn / (2.0 * np.pi))
        c = (turn - 2.0 * np.pi * whole) / float(np.sum(w))
        twist[i0 + 1:i1 + 1] = np.cumsum(w * (c - sg))
        # The stretch ends on whole turns (-whole of them): exactly, so the up is exactly level.
        twist[i1] = -2.0 * np.pi * whole
        twist[i1 + 1:] = twist[i1]
    phi = _reduced(twist)
    knot_up = np.where((phi == 0.0)[:, None], level, _turn_about(level, fwd, phi))
    near = g >= 1.0
    return PoleUp(taus, twist, np.array(fwd, dtype=float), knot_up, near[:-1] | near[1:])


def _spread_weight(taus: FloatArray, g: FloatArray) -> FloatArray:
    """Weights (m,) with which the twist of one stretch near a pole is spread over its ``m``
    intervals (knots ``taus`` (m + 1,) and their pole weights ``g`` (m + 1,)): the larger of the
    intervals' pole weight and a ramp in time, 0 at both ends of the stretch and 1 from
    ``SPREAD_RAMP`` of its duration in (smootherstep). An interval with a knot in the level band
    (``g`` = 0: where the stretch enters or leaves it) keeps its pole weight, so that the horizon
    is as level there as before.

    Weighted by the pole weight alone, the turn went to the few intervals within
    ``POLE_FULL_DEG`` of the pole, however long the stretch: a view rising to 17 degrees from the
    pole for a third of the flight spun the image by the level frame's 2.4 rad over the eighth of
    the flight that came that close (a probe over Titan -> Apollo 11: 3.01 / 3 deg/s at the 6 x
    cap). The ramp spreads it over the whole stretch, and where it ends the up is level again.
    """
    gc = 0.5 * (g[:-1] + g[1:])
    span = float(taus[-1] - taus[0])
    if span <= 0.0:
        return gc
    mid = 0.5 * (taus[:-1] + taus[1:])
    ramp = easing.smootherstep_array(np.minimum(mid - taus[0], taus[-1] - mid) / (SPREAD_RAMP * span))
    inner = (g[:-1] > 0.0) & (g[1:] > 0.0)
    weight: FloatArray = np.where(inner, np.maximum(gc, ramp), gc)
    return weight


def _reduced(phi: _Phi) -> _Phi:
    """``phi`` (rad) less whole turns: exactly 0 for a whole number of turns (2 pi k)."""
    return phi - 2.0 * np.pi * np.round(phi / (2.0 * np.pi))


def twist_up(up: np.ndarray, fwd: np.ndarray, phi: np.ndarray) -> np.ndarray:
    """``up`` (n, 3) turned by ``phi`` (rad, n) about the view directions ``fwd`` (Rodrigues)."""
    phi = _reduced(np.asarray(phi, float))
    c = np.cos(phi)[:, None]
    sn = np.sin(phi)[:, None]
    k = dot(fwd, up)[:, None]
    turned = up * c + cross(fwd, up) * sn + fwd * (k * (1.0 - c))
    out: FloatArray = np.where((phi == 0.0)[:, None], up, turned)
    return out


def _twist_up_one(up: Vec3, fwd: Vec3, phi: float) -> Vec3:
    """:func:`twist_up` for one instant in Python floats (the same bits)."""
    phi = float(_reduced(np.float64(phi)))
    if phi == 0.0:
        return up
    c, sn = float(np.cos(phi)), float(np.sin(phi))
    k = _dot3(fwd, up)
    fxu = _cross3(fwd, up)
    return (up[0] * c + fxu[0] * sn + fwd[0] * (k * (1.0 - c)),
            up[1] * c + fxu[1] * sn + fwd[1] * (k * (1.0 - c)),
            up[2] * c + fxu[2] * sn + fwd[2] * (k * (1.0 - c)))


def _turn_one(a: Vec3, b: Vec3, w: float, up: Vec3, centre: float, basis: tuple[Vec3, Vec3]) -> Vec3:
    """:func:`_turn` for one pair of directions in Python floats (the same bits)."""
    e1, e2 = basis
    az_a = float(np.arctan2(_dot3(a, e2), _dot3(a, e1)))
    el_a = float(np.arcsin(min(max(_dot3(a, up), -1.0), 1.0)))
    az_b = float(np.arctan2(_dot3(b, e2), _dot3(b, e1)))
    el_b = float(np.arcsin(min(max(_dot3(b, up), -1.0), 1.0)))
    g = (easing.smootherstep(float(np.cos(el_a)) / _POLE_COS)
         * easing.smootherstep(float(np.cos(el_b)) / _POLE_COS))
    az = az_a + w * float(_wrap(az_b - az_a, centre))
    el = el_a + w * (el_b - el_a)
    c, ca, sa, se = float(np.cos(el)), float(np.cos(az)), float(np.sin(az)), float(np.sin(el))
    level = (c * (ca * e1[0] + sa * e2[0]) + se * up[0], c * (ca * e1[1] + sa * e2[1]) + se * up[1],
             c * (ca * e1[2] + sa * e2[2]) + se * up[2])
    if g >= 1.0:
        return level
    gc = _great_circle_one(a, b, w)
    return _unit3((g * level[0] + (1.0 - g) * gc[0], g * level[1] + (1.0 - g) * gc[1],
                   g * level[2] + (1.0 - g) * gc[2]))


def _great_circle_one(a: Vec3, b: Vec3, w: float) -> Vec3:
    """:func:`great_circle` for one pair in Python floats (the same bits)."""
    na, nb = _unit3(a), _unit3(b)
    c = _cross3(na, nb)
    omega = float(np.arctan2(math.sqrt(_dot3(c, c)), _dot3(na, nb)))
    sin_o = float(np.sin(omega))
    if sin_o < 1e-9:
        ka, kb = 1.0 - w, w
    else:
        ka, kb = float(np.sin((1.0 - w) * omega)) / sin_o, float(np.sin(w * omega)) / sin_o
    return _unit3((ka * a[0] + kb * b[0], ka * a[1] + kb * b[1], ka * a[2] + kb * b[2]))


def _helper_axis(up: np.ndarray) -> np.ndarray:
    return any_perpendicular(up)


def _wrap(x: npt.ArrayLike, centre: float | FloatArray) -> FloatArray:
    """``x`` (rad) moved by whole turns into [centre - pi, centre + pi)."""
    out: FloatArray = (np.asarray(x, dtype=np.float64) - centre + np.pi) % (2.0 * np.pi) - np.pi + centre
    return out


# Within this cosine of elevation (15 degrees of the pole) the level pan blends into a great circle:
# wide enough that a target passing near the pole swings the view slowly.
_POLE_COS = 0.26


def _basis(up: np.ndarray, helper: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors (n, 3) spanning the plane perpendicular to ``up``: azimuth 0 and 90 deg."""
    e1 = normalize(helper - dot(helper, up)[:, None] * up)
    return e1, cross(up, e1)


def _az_el(v: np.ndarray, up: np.ndarray, helper: np.ndarray,
           basis: tuple[FloatArray, FloatArray] | None = None) -> tuple[FloatArray, FloatArray]:
    """Azimuth about ``up`` (from ``helper`` projected) and elevation (rad) of unit vectors (n, 3)."""
    e1, e2 = _basis(up, helper) if basis is None else basis
    z = np.clip(dot(v, up), -1.0, 1.0)
    return np.arctan2(dot(v, e2), dot(v, e1)), np.arcsin(z)


def _turn(a: FloatArray, b: FloatArray, w: FloatArray, up: FloatArray, helper: FloatArray,
          centre: float | FloatArray, basis: tuple[FloatArray, FloatArray] | None = None) -> FloatArray:
    """Directions a fraction ``w`` from ``a`` to ``b``: azimuth and elevation interpolated, the
    azimuth difference taken in the window around ``centre`` (rad)."""
    up = np.broadcast_to(up, a.shape)
    e1, e2 = basis = _basis(up, helper) if basis is None else basis
    az_a, el_a = _az_el(a, up, helper, basis)
    az_b, el_b = _az_el(b, up, helper, basis)
    # At the pole (looking along the up reference, e.g. straight down at the node just left) an
    # azimuth is noise that flips by half a turn as the camera passes over. Near it, blend the
    # level pan into a great-circle turn (slerp of the directions), which has no pole.
    g = easing.smootherstep_array(np.cos(el_a) / _POLE_COS) * easing.smootherstep_array(np.cos(el_b) / _POLE_COS)
    az = az_a + w * _wrap(az_b - az_a, centre)
    el = el_a + w * (el_b - el_a)
    c = np.cos(el)[:, None]
    level = c * (np.cos(az)[:, None] * e1 + np.sin(az)[:, None] * e2) + np.sin(el)[:, None] * up
    if np.all(g >= 1.0):
        return level
    # Per instant (not per batch): where g is 1 the level pan stands as it is, so an instant
    # gives the same bits alone as among others.
    blended = normalize(g[:, None] * level + (1.0 - g[:, None]) * great_circle(a, b, w))
    out: FloatArray = np.where((g >= 1.0)[:, None], level, blended)
    return out


def great_circle(a: np.ndarray, b: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Unit directions a fraction ``w`` along the great circle from unit ``a`` to unit ``b`` (n, 3)."""
    omega = angle_between(a, b)
    sin_o = np.sin(omega)
    small = sin_o < 1e-9
    safe = np.where(small, 1.0, sin_o)
    ka = np.where(small, 1.0 - w, np.sin((1.0 - w) * omega) / safe)
    kb = np.where(small, w, np.sin(w * omega) / safe)
    return normalize(ka[:, None] * a + kb[:, None] * b)


class SplineOrientation(OrientationModel):
    """Rotations through the waypoints' rotations at their times: a C2 rotation spline
    (``scipy.spatial.transform.RotationSpline``: continuous angular velocity and acceleration),
    re-levelled by roll removal. A function of the time fraction; the waypoint times are set by
    the segment once its speed is known (:meth:`set_times`)."""

    by_time = True

    def __init__(self, r_start: Rotation, r_end: Rotation, middle: tuple[Rotation, ...],
                 roll_removal: bool = True, start_up: np.ndarray | None = None,
                 end_up: np.ndarray | None = None) -> None:
        self.rotations = Rotation.concatenate([r_start, *middle, r_end])
        self.roll_removal = roll_removal
        self.reference = ReferenceUp.between(r_start, r_end, 0.0, start_up, end_up)
        self.set_times(np.linspace(0.0, 1.0, len(self.rotations)))

    def set_times(self, taus: np.ndarray) -> None:
        """Time fractions (strictly increasing, 0 ... 1) at which the waypoints' rotations are met."""
        self.times = np.asarray(taus, float)
        self.spline = RotationSpline(self.times, self.rotations)

    def rotation(self, f: npt.ArrayLike, offsets_m: np.ndarray | None = None,
                 frame: np.ndarray | None = None) -> Rotation:
        tau = np.clip(np.atleast_1d(np.asarray(f, dtype=float)), 0.0, 1.0)
        rot = self.spline(tau)
        if not self.roll_removal:
            return rot
        return look_at_rotation(forward_of(rot), self.reference.at(tau))
