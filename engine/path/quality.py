"""The path report: collisions, clearance, angular rates, roll, speed, target visibility.

Every segment is sampled at ``fps`` (at least ``MIN_SAMPLES`` instants) over its motion; collisions
and clearance are checked on the straight pieces *between* samples too (segment-to-sphere distance
against every relevant body, pruned by bounding boxes so 100,000 bodies stay cheap). Angular speed
and acceleration are those of the view direction; roll is the angle of the camera's up vector
about the view axis away from the segment's start up vector (0 with roll removal), and the roll
rate its time derivative. All figures are documented in docs/path_engine.md.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation

from domepilot.engine.camera import angle_between, forward_of, normalize, up_of
from domepilot.engine.path.build import default_duration_s
from domepilot.engine.path.jump import JumpSegment
from domepilot.engine.path.lighting import end_lighting
from domepilot.engine.path.orientation import POLE_FREE_DEG
from domepilot.engine.path.segment import Segment, SegmentState
from domepilot.engine.path.waypoints import Waypoint
from domepilot.engine.spatial import RelevantIndex

if TYPE_CHECKING:  # the path's report is this module's; recorded flights import the path engine
    from domepilot.engine.formats.recorded_flight import RecordedSegment
    from domepilot.engine.path.path import Path

FloatArray = npt.NDArray[np.float64]


class _Speeds(Protocol):
    def speed_m_s(self, t_s: npt.ArrayLike) -> FloatArray: ...


class Flown(Protocol):
    """What :func:`motion_series` reads of a flight: a path segment or a recorded flight."""

    @property
    def duration_s(self) -> float: ...
    @property
    def start(self) -> Waypoint: ...
    @property
    def end(self) -> Waypoint: ...
    @property
    def speed(self) -> _Speeds: ...
    @property
    def bodies(self) -> tuple[FloatArray, FloatArray, list[str] | None]: ...
    def evaluate(self, t_local_s: FloatArray) -> SegmentState: ...
    def world_position_m(self, state: SegmentState) -> FloatArray: ...

MIN_SAMPLES = 241
THESIS_DURATION_FACTOR_S = 1.0   # s per e-fold of path length (m): the thesis's own numbers
ROLL_UNDEFINED_DEG = 2.0   # within this of the roll reference the roll angle is not defined
TARGET_CONE_DEG = 60.0     # full opening angle of the "target in view" cone
_CHUNK = 64


def _segment_point_distance(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Distances (m, k) between segments a[i]-b[i] (s, 3) and points c (k, 3): min over segments."""
    ab = b - a                                            # (s, 3)
    denom = np.maximum(np.sum(ab * ab, axis=1), 1e-300)   # (s,)
    ac = c[:, None, :] - a[None, :, :]                    # (k, s, 3)
    u = np.clip(np.einsum("ksj,sj->ks", ac, ab) / denom, 0.0, 1.0)
    d = np.linalg.norm(ac - u[..., None] * ab[None], axis=2)
    result: np.ndarray = d.min(axis=1)
    return result


def polyline_clearance(points_m: np.ndarray, centres_m: np.ndarray, radii_m: np.ndarray,
                       index: RelevantIndex | None = None, hits_only: bool = False) -> tuple[float, int, set[int]]:
    """(min clearance m, index of that body, indices of bodies the polyline enters) for a polyline.

    With ``index`` (a RelevantIndex over the same bodies) each chunk of the polyline asks the
    index's trees for candidates instead of testing every body; ``hits_only`` skips the search
    for the nearest body when only collisions matter (the clearance is then inf if none).
    """
    best, best_i, hits = math.inf, -1, set[int]()
    if len(centres_m) == 0:
        return best, best_i, hits
    pts = np.asarray(points_m, dtype=float)
    if len(pts) == 1:
        pts = np.vstack([pts, pts])
    for c0 in range(0, len(pts) - 1, _CHUNK):
        chunk = pts[c0:c0 + _CHUNK + 1]
        lo, hi = chunk.min(axis=0), chunk.max(axis=0)
        a, b = chunk[:-1], chunk[1:]
        if index is not None:
            centre = 0.5 * (lo + hi)
            half = 0.5 * float(np.linalg.norm(hi - lo))
            reach = half
            if not hits_only:
                _, ub = index.nearest_surface(chunk[0])
                reach = half + max(ub, 0.0)
            cand = index.near_point(centre, reach)
            if len(cand) == 0:
                continue
        else:
            gap = np.maximum(np.maximum(lo - centres_m, centres_m - hi), 0.0)
            lower = np.linalg.norm(gap, axis=1) - radii_m     # lower bound of each body's clearance
            j = int(np.argmin(lower))
            cj = float(_segment_point_distance(a, b, centres_m[j:j + 1])[0] - radii_m[j])
            cand = np.union1d(np.flatnonzero(lower <= max(cj, 0.0)), [j])  # j: round-off in the bound
        clear = _segment_point_distance(a, b, centres_m[cand]) - radii_m[cand]
        k = int(np.argmin(clear))
        if clear[k] < best:
            best, best_i = float(clear[k]), int(cand[k])
        hits.update(int(i) for i in cand[clear < 0.0])
    return best, best_i, hits


def spin_deg_s(rot: Rotation, forward: np.ndarray, dt: np.ndarray) -> np.ndarray:
    """Image spin (deg/s) per interval: |omega . forward|, the camera's angular velocity along
    the view axis, which turns the whole image about its centre. Each interval's rotation is the
    exact one between its two samples (``R1 R0^-1`` as a rotation vector, world axes) divided by
    its duration, taken along the view direction halfway between the samples."""
    if len(forward) < 2:
        return np.zeros(0)
    step = (rot[1:] * rot[:-1].inv()).as_rotvec()
    mid = normalize(forward[:-1] + forward[1:])
    result: np.ndarray = np.degrees(np.abs(np.sum(step * mid, axis=1)) / dt)
    return result


def _roll_deg(forward: np.ndarray, up: np.ndarray, reference_up: np.ndarray) -> np.ndarray:
    """Signed roll (deg) of camera up about the view axis away from ``reference_up``."""
    right = normalize(np.cross(forward, up))
    ref = reference_up - np.sum(reference_up * forward, axis=1, keepdims=True) * forward
    ref = normalize(ref)
    result: np.ndarray = np.degrees(np.arctan2(np.sum(right * ref, axis=1), np.sum(up * ref, axis=1)))
    return result


SIZE_MIN_DIAMETER_DEG = 2.0   # bodies smaller than this in view do not count for the size change


def motion_series(seg: Flown, n: int, min_diameter_deg: float = SIZE_MIN_DIAMETER_DEG) -> dict[str, Any]:
    """Sampled motion of one segment at ``n`` instants evenly over its motion (segment-local).

    Arrays: ``t`` (n,) s; ``position`` (n, 3) world m; ``forward``/``up`` (n, 3);
    per interval (n-1,): ``angular_speed_deg_s`` of the view direction, ``roll_rate_deg_s``,
    ``size_change_per_s`` (largest |d ln(surface distance)/dt| over the bodies near the path that
    look at least ``min_diameter_deg`` across); per inner instant (n-2,):
    ``angular_accel_deg_s2``; per instant: ``speed_m_s``, ``roll_deg``, ``in_view`` (end target
    in the cone), ``nearest_surface_m`` (to the bodies near the path).
    """
    t = np.linspace(0.0, seg.duration_s, n)
    state = seg.evaluate(t)
    pos = seg.world_position_m(state)
    rot = state.rotation
    fwd, up = forward_of(rot), up_of(rot)
    dt = np.diff(t)
    ang = angle_between(fwd[:-1], fwd[1:])
    axis = normalize(np.cross(fwd[:-1], fwd[1:]))
    omega = axis * (ang / dt)[:, None]                    # rad/s, per interval
    alpha = (np.linalg.norm(np.diff(omega, axis=0), axis=1) / (0.5 * (dt[:-1] + dt[1:]))
             if n > 2 else np.zeros(1))
    spin = spin_deg_s(rot, fwd, dt)
    roll = _roll_deg(fwd, up, seg.start.roll_reference)
    roll_rate = np.abs(np.diff(np.unwrap(roll, period=360.0))) / dt
    # Looking (nearly) along the reference up, roll is undefined: those instants do not count.
    cos_pole = np.abs(fwd @ normalize(seg.start.roll_reference))
    defined = cos_pole < np.cos(np.radians(ROLL_UNDEFINED_DEG))
    roll = np.where(defined, roll, 0.0)
    # The rate counts where the horizon is kept level (farther than POLE_FREE_DEG from the pole);
    # nearer, the up is chosen so the image does not spin (the spin figure covers it).
    level = cos_pole <= np.cos(np.radians(POLE_FREE_DEG))
    roll_rate = np.where(level[:-1] & level[1:], roll_rate, 0.0)
    to_target = seg.end.node_position_m - pos
    inside = np.degrees(angle_between(fwd, to_target)) <= 0.5 * TARGET_CONE_DEG
    # The start node counts as something of interest too (the view holds it while leaving).
    to_start = seg.start.node_position_m - pos
    inside_start = np.degrees(angle_between(fwd, to_start)) <= 0.5 * TARGET_CONE_DEG
    centres, radii, _ = seg.bodies
    size_rate = np.zeros(n - 1)
    nearest = np.full(n, np.inf)
    if len(radii):
        # Node-relative offsets keep metres near small end nodes; bodies are world positions.
        d = np.linalg.norm(pos[:, None, :] - centres[None], axis=2)
        surface = d - radii[None]
        nearest = surface.min(axis=1)
        visible = 2.0 * np.degrees(np.arcsin(np.clip(radii[None] / np.maximum(d, radii[None]), 0.0, 1.0))) \
            >= min_diameter_deg
        ok = surface > 0
        with np.errstate(invalid="ignore", divide="ignore"):
            ln = np.log(np.where(ok, surface, np.nan))
            rates = np.abs(np.diff(ln, axis=0)) / dt[:, None]
        counted = (visible[:-1] | visible[1:]) & ok[:-1] & ok[1:]
        rates = np.where(counted, rates, 0.0)
        size_rate = np.nan_to_num(rates.max(axis=1))
        # The end target from a default view: its own distance, measured relative to its node.
        te = np.linalg.norm(np.where(state.frame[:, None] == 1, state.offset_m, pos - seg.end.node_position_m),
                            axis=1) - seg.end.node_radius_m
        vis_e = np.degrees(2 * np.arcsin(np.clip(seg.end.node_radius_m / np.maximum(te + seg.end.node_radius_m,
                                                                                    seg.end.node_radius_m), 0, 1)))
        ok_e = te > 0
        with np.errstate(invalid="ignore", divide="ignore"):
            re = np.abs(np.diff(np.log(np.where(ok_e, te, np.nan)))) / dt
        use = ok_e[:-1] & ok_e[1:] & ((vis_e[:-1] >= min_diameter_deg) | (vis_e[1:] >= min_diameter_deg))
        size_rate = np.maximum(size_rate, np.where(use, np.nan_to_num(re), 0.0))
    return {"t": t, "position": pos, "forward": fwd, "up": up,
            "angular_speed_deg_s": np.degrees(ang / dt), "angular_accel_deg_s2": np.degrees(alpha),
            "roll_deg": roll, "roll_rate_deg_s": roll_rate, "spin_deg_s": spin,
            "size_change_per_s": size_rate,
            "speed_m_s": seg.speed.speed_m_s(t), "in_view": inside, "start_in_view": inside_start,
            "nearest_surface_m": nearest}


def _time_true_s(flags: np.ndarray, dt: np.ndarray) -> float:
    """Time (s) a per-instant flag is true (trapezoid over the sample intervals)."""
    return float(np.sum(0.5 * (flags[:-1].astype(float) + flags[1:]) * dt))


def _jump_report(path: Path, seg: JumpSegment) -> dict[str, Any]:
    """Figures for an instant jump (``Duration`` 0): no motion, the clearance of where it lands."""
    idx = path.scene.relevant
    at = np.array([seg.end.position_m, seg.end.position_m])
    clearance, body, hits = polyline_clearance(at, idx.positions_m, idx.radii_m, idx if len(idx) > 256 else None)
    out: dict[str, Any] = {
        "index": seg.index, "target": seg.target, "curve": seg.curve, "jump": True,
        "collisions": len(hits), "collision_bodies": sorted(idx.nodes[i].id for i in hits),
        "min_clearance_m": clearance, "min_clearance_body": idx.nodes[body].id if body >= 0 else None,
        "length_m": 0.0, "duration_s": 0.0, "target_in_view_s": 0.0, "start_or_target_in_view_s": 0.0,
        "arc_length_inversion_error_m": 0.0, "thesis_default_duration_s": 0.0,
        "profile_default_duration_s": 0.0,
    }
    for key in ("max_angular_speed_deg_s", "max_angular_accel_deg_s2", "max_roll_deg", "max_roll_rate_deg_s",
                "max_spin_deg_s", "max_speed_m_s", "max_size_change_per_s"):
        out[key] = 0.0
    out["end_lighting"] = end_lighting(path.scene, seg)
    return out


def segment_report(path: Path, seg: Segment | JumpSegment | RecordedSegment, fps: float) -> dict[str, Any]:
    """Figures for one segment (see module docstring); an instant jump has its own."""
    if isinstance(seg, JumpSegment):
        return _jump_report(path, seg)
    n = max(int(math.ceil(seg.duration_s * fps)) + 1, MIN_SAMPLES)
    m = motion_series(seg, n, getattr(seg, "size_min_diameter_deg", SIZE_MIN_DIAMETER_DEG))
    dt = np.diff(m["t"])
    idx = path.scene.relevant
    clearance, body, hits = polyline_clearance(m["position"], idx.positions_m, idx.radii_m,
                                               idx if len(idx) > 256 else None)
    in_view_s = _time_true_s(m["in_view"], dt)
    either_in_view_s = _time_true_s(m["in_view"] | m["start_in_view"], dt)
    out: dict[str, Any] = {
        "index": seg.index, "target": seg.target, "curve": seg.curve,
        "collisions": len(hits), "collision_bodies": sorted(idx.nodes[i].id for i in hits),
        "min_clearance_m": clearance, "min_clearance_body": idx.nodes[body].id if body >= 0 else None,
        "max_angular_speed_deg_s": float(m["angular_speed_deg_s"].max()),
        "max_angular_accel_deg_s2": float(m["angular_accel_deg_s2"].max()),
        "max_roll_deg": float(np.abs(m["roll_deg"]).max()),
        "max_roll_rate_deg_s": float(m["roll_rate_deg_s"].max()),
        "max_spin_deg_s": float(m["spin_deg_s"].max()),
        "max_speed_m_s": float(np.max(m["speed_m_s"])),
        "max_size_change_per_s": float(m["size_change_per_s"].max()),
        "length_m": seg.length_m, "duration_s": seg.duration_s,
        "target_in_view_s": in_view_s,
        "start_or_target_in_view_s": either_in_view_s,
        "arc_length_inversion_error_m": seg.arclength.max_inversion_error_m(1025),
        # The thesis's own rule (sec. 6.1, factor 1.0: 1e13 m about 30 s, 1e24 m about a minute);
        # the profile's default applies its duration_scale_s and speed_scale to the same rule.
        "thesis_default_duration_s": default_duration_s(seg.length_m, THESIS_DURATION_FACTOR_S),
        "profile_default_duration_s": seg.thesis_duration_s,
    }
    if seg.geometry.repairs:
        out["repairs"] = list(seg.geometry.repairs)
    if seg.geometry.clearance is not None:
        out["proved_min_clearance_m"] = seg.geometry.clearance["proved_min_clearance_m"]
        out["proved_min_clearance_body"] = seg.geometry.clearance["proved_min_clearance_body"]
    if seg.comfort:
        out["comfort"] = seg.comfort
    out["end_lighting"] = end_lighting(path.scene, seg)
    return out


def quality_report(path: Path, fps: float = 60.0) -> dict[str, Any]:
    """The whole path's report: worst figures over the segments, plus the per-segment list."""
    segs = [segment_report(path, seg, fps) for seg in path.segments]
    worst_clear = min(segs, key=lambda r: r["min_clearance_m"])
    return {
        "collisions": sum(r["collisions"] for r in segs),
        "collision_bodies": sorted({b for r in segs for b in r["collision_bodies"]}),
        "min_clearance_m": worst_clear["min_clearance_m"],
        "min_clearance_body": worst_clear["min_clearance_body"],
        "max_angular_speed_deg_s": max(r["max_angular_speed_deg_s"] for r in segs),
        "max_angular_accel_deg_s2": max(r["max_angular_accel_deg_s2"] for r in segs),
        "max_roll_deg": max(r["max_roll_deg"] for r in segs),
        "max_roll_rate_deg_s": max(r["max_roll_rate_deg_s"] for r in segs),
        "max_spin_deg_s": max(r["max_spin_deg_s"] for r in segs),
        "max_speed_m_s": max(r["max_speed_m_s"] for r in segs),
        "max_size_change_per_s": max(r["max_size_change_per_s"] for r in segs),
        "length_m": path.length_m,
        "duration_s": path.duration,
        "target_in_view_s": sum(r["target_in_view_s"] for r in segs),
        "start_or_target_in_view_s": sum(r["start_or_target_in_view_s"] for r in segs),
        "arc_length_inversion_error_m": max(r["arc_length_inversion_error_m"] for r in segs),
        "target_cone_deg": TARGET_CONE_DEG,
        "comfort_violations": [dict(v, segment=r["index"]) for r in segs
                               for v in r.get("comfort", {}).get("violations", [])],
        "sample_fps": fps,
        "segments": segs,
    }
