"""One segment of a path: geometry in two local frames, arc length, speed, orientation.

Evaluation at segment time ``t`` (s): travelled fraction ``f = s(t) / L`` from the closed-form
speed profile, arc length -> (piece, u) by :class:`ArcLengthTable`, position in the frame of the
nearer end node (start frame for ``f < 0.5``), rotation from the orientation model at ``f``. At
``t <= 0`` the start waypoint and at ``t >= duration`` the end waypoint are returned as they are,
so both ends are exact.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy.interpolate import PchipInterpolator
from scipy.spatial.transform import Rotation

from domepilot.engine.path.arclength import ArcLengthTable
from domepilot.engine.path.bezier import END, START, BezierSpline
from domepilot.engine.path.curves.base import CurveGeometry
from domepilot.engine.path.perceived import PerceivedDistance, PerceivedSpeedProfile
from domepilot.engine.path.spec import Stop
from domepilot.engine.path.speed import SpeedProfile, TransferFunction
from domepilot.engine.path.waypoints import Waypoint


def _phase_at_progress(progress: np.ndarray, ease: float) -> np.ndarray:
    """Time fractions at which the transfer function (ramps of ``ease``) reaches ``progress``."""
    tf = TransferFunction(ease)
    lo = np.zeros_like(progress)
    hi = np.ones_like(progress)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        below = tf.fraction(mid) < progress
        lo = np.where(below, mid, lo)
        hi = np.where(below, hi, mid)
    out: npt.NDArray[np.float64] = 0.5 * (lo + hi)
    return out


def _bezier_points(controls: np.ndarray, piece: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Points (n, 3) of cubic Bezier pieces at parameters ``u``: the Bernstein sum written out
    in order (einsum's order depends on the array shape), so that one instant gives the same bits
    as a stack and as :func:`_bezier_point_one`."""
    c = controls[np.asarray(piece)]
    u = np.asarray(u, dtype=float)[:, None]
    v = 1.0 - u
    out: npt.NDArray[np.float64] = (v * v * v * c[:, 0] + 3.0 * u * v * v * c[:, 1]) + 3.0 * u * u * v * c[:, 2] + u * u * u * c[:, 3]
    return out


def _bezier_point_one(controls: list[list[list[float]]], piece: int, u: float) -> tuple[float, float, float]:
    """:func:`_bezier_points` at one instant in Python floats (the same bits)."""
    c0, c1, c2, c3 = controls[piece]
    v = 1.0 - u
    w0, w1, w2, w3 = v * v * v, 3.0 * u * v * v, 3.0 * u * u * v, u * u * u
    x, y, z = ((w0 * c0[i] + w1 * c1[i]) + w2 * c2[i] + w3 * c3[i] for i in range(3))
    return x, y, z


def _reversed(controls: np.ndarray) -> np.ndarray:
    """The same curve run backwards: pieces and their control points in reverse order."""
    return np.ascontiguousarray(controls[::-1, ::-1, :])


# Samples over the flight at which a time-based orientation fixes its turn direction.
_PREPARE_SAMPLES = 257


@dataclass
class SegmentState:
    """Evaluated states of one segment (arrays over n instants)."""

    frame: np.ndarray          # (n,) 0 = relative to the start node, 1 = to the end node
    offset_m: np.ndarray       # (n, 3) camera position relative to that node (world axes)
    rotation: Rotation         # n rotations, camera -> world
    distance_m: np.ndarray     # (n,) travelled distance along the segment
    fraction: np.ndarray       # (n,) travelled fraction


class Segment:
    """A path segment from ``start`` to ``end`` along ``geometry``, ``duration_s`` long."""

    # Set by create_path: the bodies near the flight (centres, radii, ids) and the profile's
    # smallest apparent diameter (deg) that counts for the size change of the report.
    bodies: tuple[npt.NDArray[np.float64], npt.NDArray[np.float64], list[str] | None]
    size_min_diameter_deg: float

    def __init__(self, index: int, curve_name: str, target: str, start: Waypoint, end: Waypoint,
                 geometry: CurveGeometry, duration_s: float | None, stop: Stop,
                 default_duration: Callable[[float], float], bodies: tuple[np.ndarray, np.ndarray] | None = None,
                 waypoint_times_s: tuple[float | None, ...] = (), easing: str = "domepilot") -> None:
        self.index = index
        self.curve = curve_name
        self.target = target
        self.start = start
        self.end = end
        self.geometry = geometry
        self.stop = stop
        # The speed's shape off the perceived-speed curves: the thesis's two cubic easings, or
        # domepilot's smootherstep ramps with a cruise (docs/path_engine.md).
        self.easing = easing
        self.transfer = TransferFunction.thesis() if easing == "thesis" else TransferFunction()
        self.controls_start = geometry.to_controls(geometry.points.in_frame(START))
        self.controls_end = geometry.to_controls(geometry.points.in_frame(END))
        self.spline_start = BezierSpline(self.controls_start)
        self.spline_end = BezierSpline(self.controls_end)
        # Derivatives per piece from the frame whose coordinates are smaller there (exact handles).
        size_s = np.abs(self.controls_start).max(axis=(1, 2))
        size_e = np.abs(self.controls_end).max(axis=(1, 2))
        near = np.where((size_s <= size_e)[:, None, None], self.controls_start, self.controls_end)
        self.arclength = ArcLengthTable(BezierSpline(near))
        # The second half is walked backwards from the end (remaining distance, parameter 1 - u),
        # so that near the end neither the distance nor the parameter loses digits to the length.
        self.arclength_back = ArcLengthTable(BezierSpline(_reversed(near)))
        self.spline_end_back = BezierSpline(_reversed(self.controls_end))
        # Control points as Python floats for the one-instant evaluation (evaluate_one).
        self._controls_start_l = self.controls_start.tolist()
        self._controls_end_back_l = self.spline_end_back.controls_m.tolist()
        self.length_m = self.arclength.length_m
        self.duration_s = float(duration_s) if duration_s is not None else float(default_duration(self.length_m))
        self.thesis_duration_s = float(default_duration(self.length_m))
        self.explicit_duration = duration_s is not None
        self.perceived: PerceivedDistance | None = None
        self.waypoint_distances_m = np.zeros(0)
        self.waypoint_times_s = tuple(waypoint_times_s)
        if geometry.perceived_speed:
            mask = geometry.waypoint_mask
            if mask is not None and len(mask) > 2:
                knots = np.flatnonzero(mask)[1:-1]
                self.waypoint_distances_m = self.arclength.piece_start_m[knots]
            self.perceived = PerceivedDistance(self, bodies if bodies is not None else (np.zeros((0, 3)), np.zeros(0)),
                                               self.waypoint_distances_m)
        self.comfort: dict[str, Any] = {}
        self.start_time_s = 0.0   # set by the path
        self.set_duration(self.duration_s)

    def set_duration(self, duration_s: float) -> None:
        """(Re)time the motion to ``duration_s`` seconds (the geometry stays as it is)."""
        self.duration_s = float(duration_s)
        self.speed: SpeedProfile | PerceivedSpeedProfile
        if self.perceived is None:
            self.speed = SpeedProfile(self.length_m, self.duration_s, self.transfer)
            return
        warp = None
        if len(self.waypoint_distances_m):
            phases = _phase_at_progress(self.perceived.at_distance(self.waypoint_distances_m) / self.perceived.total,
                                        self.perceived.ease)
            given = self.waypoint_times_s
            if any(t is not None for t in given):
                taus = np.array([t / self.duration_s if t is not None else np.nan for t in given])
                known = np.concatenate([[0.0], taus, [1.0]])
                ph = np.concatenate([[0.0], phases, [1.0]])
                # Waypoints without a time keep their place between the timed ones.
                ok = np.isfinite(known)
                known[~ok] = np.interp(ph[~ok], ph[ok], known[ok])
                warp = PchipInterpolator(known, ph)
                taus = known[1:-1]
            else:
                taus = phases
            orient = self.geometry.orientation
            if hasattr(orient, "set_times"):
                orient.set_times(np.concatenate([[0.0], taus, [1.0]]))
        self.speed = PerceivedSpeedProfile(self.perceived, self.duration_s, warp=warp)
        orient = self.geometry.orientation
        if hasattr(orient, "prepare"):
            taus = np.linspace(0.0, 1.0, getattr(orient, "prepare_samples", _PREPARE_SAMPLES))
            frame, offset, _s, _f = self._positions(taus * self.duration_s)
            orient.prepare(taus, offset, frame)

    def position_at_distance_m(self, x_m: np.ndarray, from_end: bool = False) -> np.ndarray:
        """World positions (n, 3) at arc length ``x_m`` from the start (or from the end)."""
        x = np.atleast_1d(np.asarray(x_m, float))
        if from_end:
            piece, v = self.arclength_back.invert(x)
            out: npt.NDArray[np.float64] = self.end.node_position_m + self.spline_end_back.position(piece, v)
            return out
        piece, u = self.arclength.invert(x)
        out = self.start.node_position_m + self.spline_start.position(piece, u)
        return out

    @property
    def end_time_s(self) -> float:
        """Path time (s) at which the motion of this segment ends (before its stop)."""
        return self.start_time_s + self.duration_s

    @property
    def stop_s(self) -> float:
        """Time (s) the path holds at the end of this segment (0 for 'none' and 'wait' stops)."""
        return self.stop.duration_s if self.stop.kind.value == "duration" else 0.0

    def node_position_m(self, frame: int) -> np.ndarray:
        return self.start.node_position_m if frame == START else self.end.node_position_m

    def node_id(self, frame: int) -> str:
        return self.start.node_id if frame == START else self.end.node_id

    def _positions(self, t: npt.NDArray[np.float64]) -> tuple[npt.NDArray[np.int_], npt.NDArray[np.float64],
                                                             npt.NDArray[np.float64], npt.NDArray[np.float64]]:
        """(frame, offset from that frame's node (n, 3) m, distance m, distance fraction) at times t."""
        if isinstance(self.speed, PerceivedSpeedProfile):
            s, remaining_all, first = self.speed.distances_m(t)
            frame = (~first).astype(int)
            f = s / self.length_m
        else:
            f = self.speed.fraction(t)
            frame = (f >= 0.5).astype(int)
            s = f * self.length_m
        offset = np.empty((len(t), 3))
        ahead = frame == START
        if np.any(ahead):
            piece, u = self.arclength.invert(s[ahead])
            offset[ahead] = _bezier_points(self.controls_start, piece, u)
        behind = ~ahead
        if np.any(behind):
            if isinstance(self.speed, PerceivedSpeedProfile):
                remaining = remaining_all[behind] * (self.arclength_back.length_m / self.length_m)
            else:
                remaining = self.speed.remaining_fraction(t[behind]) * self.arclength_back.length_m
            piece, v = self.arclength_back.invert(remaining)
            offset[behind] = _bezier_points(self.spline_end_back.controls_m, piece, v)
            s[behind] = self.length_m - remaining
        return frame, offset, s, f

    def _position_one(self, t: float) -> tuple[int, tuple[float, float, float], float, float]:
        """:meth:`_positions` at one segment time in Python floats (the same bits)."""
        if isinstance(self.speed, PerceivedSpeedProfile):
            # The perceived-speed warp is evaluated by its own (vectorised) code.
            s_a, r_a, first_a = self.speed.distances_m(np.array([t]))
            s, remaining_all, frame = float(s_a[0]), float(r_a[0]), 0 if first_a[0] else 1
            f = s / self.length_m
        else:
            f = self.speed.transfer.fraction_one(t / self.duration_s)
            frame = 1 if f >= 0.5 else 0
            s = f * self.length_m
        if frame == START:
            piece, u = self.arclength.invert_one(s)
            return frame, _bezier_point_one(self._controls_start_l, piece, u), s, f
        if isinstance(self.speed, PerceivedSpeedProfile):
            remaining = remaining_all * (self.arclength_back.length_m / self.length_m)
        else:
            remaining = self.speed.transfer.remaining_one(t / self.duration_s) * self.arclength_back.length_m
        piece, v = self.arclength_back.invert_one(remaining)
        return frame, _bezier_point_one(self._controls_end_back_l, piece, v), self.length_m - remaining, f

    def evaluate_one(self, t_local_s: float) -> tuple[int, tuple[float, ...], tuple[float, ...], float, float]:
        """(frame, offset m, quaternion (x, y, z, w), distance m, fraction) at one segment time:
        the same bits as :meth:`evaluate` of ``[t_local_s]``, without numpy's per-call overhead."""
        t = float(t_local_s)
        if t <= 0.0:
            return START, tuple(self.start.offset_m), tuple(self._end_quats[0]), 0.0, 0.0
        if t >= self.duration_s:
            return END, tuple(self.end.offset_m), tuple(self._end_quats[1]), self.length_m, 1.0
        frame, offset, s, f = self._position_one(t)
        orient = self.geometry.orientation
        param = min(max(t / self.duration_s, 0.0), 1.0) if orient.by_time else f
        return frame, offset, orient.rotation_one(param, offset, frame), s, f

    @property
    def _end_quats(self) -> tuple[list[float], list[float]]:
        return self.start.rotation.as_quat().tolist(), self.end.rotation.as_quat().tolist()

    def evaluate(self, t_local_s: np.ndarray) -> SegmentState:
        """States at segment times ``t_local_s`` (s, clamped to [0, duration])."""
        t = np.atleast_1d(np.asarray(t_local_s, dtype=float))
        frame, offset, s, f = self._positions(t)
        orient = self.geometry.orientation
        param = np.clip(t / self.duration_s, 0.0, 1.0) if orient.by_time else f
        rot = orient.rotation(param, offset, frame)
        first = t <= 0.0
        last = t >= self.duration_s
        if np.any(first) or np.any(last):
            q = rot.as_quat()
            if np.any(first):
                frame[first] = START
                offset[first] = self.start.offset_m
                q[first] = self.start.rotation.as_quat()
                s[first], f[first] = 0.0, 0.0
            if np.any(last):
                frame[last] = END
                offset[last] = self.end.offset_m
                q[last] = self.end.rotation.as_quat()
                s[last], f[last] = self.length_m, 1.0
            # The quaternions are unit already: renormalising would change last bits of the
            # other instants depending on whether an end instant is in the same batch.
            rot = Rotation(q, normalize=False, copy=False)
        return SegmentState(frame, offset, rot, s, f)

    def world_position_m(self, state: SegmentState) -> np.ndarray:
        """World positions (m) of evaluated states."""
        base = np.where(state.frame[:, None] == START, self.start.node_position_m, self.end.node_position_m)
        out: npt.NDArray[np.float64] = base + state.offset_m
        return out

    def control_points_world_m(self) -> np.ndarray:
        """All control points (knots and handles) in world coordinates (m)."""
        pts = self.geometry.points
        base = np.where(pts.tags[:, None] == START, self.start.node_position_m, self.end.node_position_m)
        out: npt.NDArray[np.float64] = base + pts.offsets_m
        return out

    def to_json(self) -> dict[str, Any]:
        """The segment as in ``plan --json``."""
        out: dict[str, Any] = {"index": self.index, "curve": self.curve, "target": self.target,
               "start_time": self.start_time_s, "duration": self.duration_s,
               "length": self.length_m, "stop": self.stop.to_json()}
        if self.geometry.repairs:
            out["repairs"] = list(self.geometry.repairs)
        return out
