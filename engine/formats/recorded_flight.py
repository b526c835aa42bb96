"""A recorded camera track flown as a path: OpenSpace recordings, Gaia Sky paths, domepilot tracks.

:func:`read_any_track` reads a recording by its kind (``.osrectxt`` / ``.osrec``: OpenSpace
session recording; ``.gsc``: Gaia Sky camera path; ``.csv`` / ``.json``: domepilot camera track).
:func:`recorded_path` turns a track into an :class:`engine.path.Path` whose segments replay it
(:class:`RecordedSegment`: one per run of samples with the same anchor), so the show runner's
traversal (GO, PAUSE eased, CONTINUE), reports and hand-over treat it as any planned flight.
:func:`joined_path` puts a planned flight to the recording's first pose in front when the camera
is not there.

Replay is anchor-relative: each sample keeps its offset from its anchor node (ICRF axes, m), so
the recording follows its anchor at the show's simulation time. The replay passes through every
sample exactly; between samples the offset follows a cubic spline (SciPy's ``CubicSpline``) and
the rotation a rotation spline (``RotationSpline``), both with continuous velocity and
acceleration. OpenSpace itself interpolates linearly and by slerp: at 60 samples a second the two
differ by little, but a 10 fps recording replayed linearly turns its view in steps ten times a
second, which a dome audience sees as judder and the path report as angular accelerations many
times the recorded motion's. The recording's own time (``t_s``) is the replay time.
"""

from __future__ import annotations

from pathlib import Path as FilePath
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline

from domepilot.engine.camera import Pose, rotation_from_wxyz
from domepilot.engine.formats.csv_track import read_track
from domepilot.engine.formats.errors import FormatError
from domepilot.engine.formats.gaiasky_path import ORIGIN, parse_camera_path, read_camera_path
from domepilot.engine.formats.openspace_nodes import domepilot_node
from domepilot.engine.formats.openspace_recording import read_recording, read_recording_file
from domepilot.engine.formats.text import read_text_file
from domepilot.engine.formats.track import CameraTrack, anchor_positions
from domepilot.engine.navstate import NavigationState
from domepilot.engine.path import create_path
from domepilot.engine.path.build import LIMITS, comfort_violations
from domepilot.engine.path.path import Path
from domepilot.engine.path.quality import motion_series, polyline_clearance
from domepilot.engine.path.segment import SegmentState
from domepilot.engine.path.spec import Stop
from domepilot.engine.path.waypoints import Waypoint, valid_radius_m

if TYPE_CHECKING:
    from domepilot.engine.profile import Profile
    from domepilot.engine.scene import Scene

#: File name endings -> recording kind.
KINDS = {".osrectxt": "openspace", ".osrec": "openspace", ".gsc": "gaiasky", ".csv": "track", ".json": "track"}
#: The camera counts as at the recording's first pose within this (m, and rad).
AT_START_M = 1.0e-3
AT_START_RAD = 1.0e-6


def recording_kind(path: str | FilePath) -> str:
    """``openspace``, ``gaiasky`` or ``track`` for a recording file's name; FormatError if none."""
    kind = KINDS.get(FilePath(path).suffix.lower())
    if kind is None:
        raise FormatError(f"{path}: not a recording this program reads (by its name): use "
                          f"{', '.join(sorted(KINDS))}")
    return kind


def read_any_track(path: str | FilePath, scene: Scene) -> CameraTrack:
    """The world-frame (ICRF) track of a recording file of any kind :data:`KINDS` names."""
    kind = recording_kind(path)
    if kind == "openspace":
        return read_recording(path, scene)
    if kind == "gaiasky":
        return read_camera_path(path, scene)

    return read_track(path)


class _Speed:
    """Speed along a recorded segment (m/s), from its samples (for the path report)."""

    def __init__(self, t_s: np.ndarray, offsets_m: np.ndarray) -> None:
        self.t, self.off = t_s, offsets_m

    def speed_m_s(self, t_s: npt.ArrayLike) -> np.ndarray:
        t = np.atleast_1d(np.asarray(t_s, float))
        if len(self.t) < 2:
            return np.zeros(len(t))
        v = np.linalg.norm(np.diff(self.off, axis=0), axis=1) / np.maximum(np.diff(self.t), 1e-12)
        k = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(v) - 1)
        speeds: np.ndarray = v[k]
        return speeds


class _Replayed:
    """What the path report asks of a segment's geometry and arc length: a replay has no
    collision repairs, no proved clearance and no arc-length inversion. Every recorded sample is
    a knot (the replay passes through each; debug drawings read ``knot_mask``)."""

    repairs: tuple[str, ...] = ()
    clearance: dict[str, Any] | None = None

    def __init__(self, n_samples: int) -> None:
        self.knot_mask = np.ones(n_samples, dtype=bool)

    @staticmethod
    def max_inversion_error_m(_n: int) -> float:
        return 0.0


class RecordedSegment:
    """Replays samples of one anchor as a path segment (duck-types ``engine.path.segment.Segment``
    where the path, its traversal and its report use it)."""

    curve = "Recording"
    explicit_duration = True

    def __init__(self, index: int, scene: Scene, anchor: str, t_s: np.ndarray, offsets_m: np.ndarray,
                 rotations: Rotation) -> None:
        node = scene.node(anchor)
        centre = scene.position(node.id)
        self.index = index
        self.target = node.id
        self.t = np.asarray(t_s, float) - float(t_s[0])
        self.offsets = np.asarray(offsets_m, float)
        self.rotations = rotations
        self.geometry = self.arclength = _Replayed(len(self.t))
        self.duration_s = float(self.t[-1])
        self.thesis_duration_s = self.duration_s
        steps = np.linalg.norm(np.diff(self.offsets, axis=0), axis=1)
        self.cumulative_m = np.concatenate([[0.0], np.cumsum(steps)])
        self.length_m = float(self.cumulative_m[-1])
        radius = valid_radius_m(node)
        # Roll is measured against the recording's mean up (a camera kept level by roll removal
        # has every up a projection of one reference vector; their mean points along it).
        ups = rotations.apply([0.0, 1.0, 0.0])
        mean_up = ups.sum(axis=0)
        reference = mean_up / np.linalg.norm(mean_up) if np.linalg.norm(mean_up) > 1e-9 else ups[0]
        self.start = Waypoint(node.id, centre, radius, self.offsets[0].copy(), rotations[0], reference)
        self.end = Waypoint(node.id, centre, radius, self.offsets[-1].copy(), rotations[-1], reference)
        self.stop = Stop()
        self.start_time_s = 0.0
        self.speed = _Speed(self.t, self.offsets)
        idx = scene.relevant
        self.bodies = (idx.positions_m, idx.radii_m, None)
        self._offset_spline = CubicSpline(self.t, self.offsets, axis=0) if len(self.t) > 1 else None
        self._rotation_spline = RotationSpline(self.t, rotations) if len(self.t) > 1 else None
        self.comfort: dict[str, Any] = {}

    @property
    def end_time_s(self) -> float:
        return self.start_time_s + self.duration_s

    @property
    def stop_s(self) -> float:
        return 0.0

    def _state(self, t_local_s: npt.ArrayLike) -> tuple[np.ndarray, Rotation, np.ndarray]:
        """(offsets (n, 3) from the anchor's centre, m; rotations; travelled distances (n,), m)."""
        t = np.clip(np.atleast_1d(np.asarray(t_local_s, float)), 0.0, self.duration_s)
        if self._offset_spline is None or self._rotation_spline is None:
            n = len(t)
            return (np.tile(self.offsets[0], (n, 1)), Rotation.from_quat(np.tile(self.rotations[0].as_quat(), (n, 1))),
                    np.zeros(n))
        k = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, len(self.t) - 2)
        w = ((t - self.t[k]) / np.maximum(self.t[k + 1] - self.t[k], 1e-300))[:, None]
        # At a sample's own time the sample itself, bit for bit (the splines round at the 1e-16 level).
        sample = np.where(t == self.t[k + 1], k + 1, k)
        at = t == self.t[sample]
        offset = np.where(at[:, None], self.offsets[sample], self._offset_spline(t))
        rot = self._rotation_spline(t)
        if at.any():
            q = rot.as_quat()
            q[at] = self.rotations[sample[at]].as_quat()
            rot = Rotation.from_quat(q)
        # The travelled distance (for the report's fractions) between samples: along the chords.
        distance = self.cumulative_m[k] * (1.0 - w[:, 0]) + self.cumulative_m[k + 1] * w[:, 0]
        return offset, rot, distance

    def evaluate_one(self, t_local_s: float) -> tuple[int, tuple[float, ...], tuple[float, ...], float, float]:
        offset, rot, distance = self._state(np.array([float(t_local_s)]))
        f = distance[0] / self.length_m if self.length_m > 0 else 1.0
        return 0, tuple(float(x) for x in offset[0]), tuple(float(x) for x in rot.as_quat()[0]), float(distance[0]), f

    def evaluate(self, t_local_s: np.ndarray) -> SegmentState:
        offset, rot, distance = self._state(t_local_s)
        frac = distance / self.length_m if self.length_m > 0 else np.ones(len(distance))
        return SegmentState(np.zeros(len(distance), dtype=int), offset, rot, distance, frac)

    def world_position_m(self, state: SegmentState) -> np.ndarray:
        position: np.ndarray = self.start.node_position_m + state.offset_m
        return position

    def control_points_world_m(self) -> np.ndarray:
        """The recorded samples, world m at the scene's time (for drawing; each is a knot)."""
        points: np.ndarray = self.start.node_position_m + self.offsets
        return points

    def to_json(self) -> dict[str, Any]:
        return {"index": self.index, "curve": self.curve, "target": self.target, "start_time": self.start_time_s,
                "duration": self.duration_s, "length": self.length_m, "stop": self.stop.to_json()}


def recorded_segments(track: CameraTrack, scene: Scene, first_index: int = 0) -> list[RecordedSegment]:
    """One :class:`RecordedSegment` per run of samples with the same anchor. A run ends on the
    next run's first sample, taken relative to this run's anchor (from the recorded world
    position), so the runs meet without a gap in time or place."""

    if len(track) < 2:
        raise FormatError("recording: a recorded flight needs at least two camera samples")
    if not track.t_s[-1] > track.t_s[0]:
        raise FormatError("recording: its samples span no time")
    offsets = track.anchor_offsets(scene)
    rot = rotation_from_wxyz(track.rotation_wxyz)
    anchors = list(track.anchor)
    starts = [0] + [i for i in range(1, len(anchors)) if anchors[i] != anchors[i - 1]]
    out: list[RecordedSegment] = []
    for r, s0 in enumerate(starts):
        last = starts[r + 1] if r + 1 < len(starts) else len(anchors) - 1
        idx = np.arange(s0, last + 1)
        # Samples at the same recording time as the one before add nothing to replay (and slerp
        # needs increasing times): the first of them is kept.
        idx = idx[np.concatenate([[True], np.diff(track.t_s[idx]) > 0])]
        off = offsets[idx].copy()
        if r + 1 < len(starts) and idx[-1] == last:
            off[-1] = track.position_m[last] - anchor_positions(scene, [anchors[s0]], track.t_tdb_s[last:last + 1])[0]
        if track.t_s[last] > track.t_s[s0]:
            out.append(RecordedSegment(first_index + len(out), scene, anchors[s0], track.t_s[idx], off, rot[idx]))
    return out


def recorded_path(track: CameraTrack, scene: Scene, profile_name: str = "monitor") -> Path:
    """An :class:`engine.path.Path` replaying ``track``."""

    return Path(recorded_segments(track, scene), scene, profile_name)


def first_pose(track: CameraTrack, scene: Scene) -> Pose:
    """The recording's first pose at the scene's time (its anchor where the scene has it)."""
    off = track.anchor_offsets(scene)[0]
    return Pose(scene.position(track.anchor[0]) + off, rotation_from_wxyz(track.rotation_wxyz[0]), track.anchor[0])


def at_first_pose(pose: Pose, track: CameraTrack, scene: Scene) -> bool:
    """True when ``pose`` is the recording's first pose (within :data:`AT_START_M` / ``_RAD``)."""
    first = first_pose(track, scene)
    return (float(np.linalg.norm(np.asarray(pose.position) - first.position)) <= AT_START_M
            and float((pose.rotation.inv() * first.rotation).magnitude()) <= AT_START_RAD)


def joined_path(track: CameraTrack, scene: Scene, start: Pose, profile: str | FilePath | Profile = "monitor",
                curve: str | None = None) -> Path:
    """The recorded flight from ``start``: a planned flight to its first pose first when the camera
    is not there, then the recording (one Path, so the runner flies it as one cue)."""

    if at_first_pose(start, track, scene):
        name = getattr(profile, "name", profile)
        return recorded_path(track, scene, name if isinstance(name, str) else "monitor")
    first = first_pose(track, scene)
    target = NavigationState.from_pose(first, scene, track.anchor[0])
    join = create_path({"Instructions": [{"TargetType": "NavigationState", "NavigationState": target.to_dict()}]},
                       scene, start=start, profile=profile, curve=curve)
    segments = list(join.segments) + recorded_segments(track, scene, len(join.segments))
    return Path(segments, scene, join.profile, join.start_jump)


def recording_report(path: Path, profile: Profile) -> dict[str, Any]:
    """The report of a recorded path's recorded segments as they were made: collisions with the
    scene's bodies (between samples too), and the comfort figures from the recorded samples
    themselves (not from the replay's interpolation between them), with the profile's limits
    they break."""

    # Every figure the profile limits: "max_X" is the largest value of motion_series' "X".
    figs = {key: 0.0 for key in LIMITS}
    collisions: set[str] = set()
    clearance = np.inf
    duration = 0.0
    idx = path.scene.relevant
    for seg in path.segments:
        if not isinstance(seg, RecordedSegment):
            continue
        m = motion_series(seg, max(len(seg.t), 3))
        for key in figs:
            series = m[key.removeprefix("max_")]
            figs[key] = max(figs[key], float(np.max(series)) if len(series) else 0.0)
        c, _body, hits = polyline_clearance(m["position"], idx.positions_m, idx.radii_m,
                                            idx if len(idx) > 256 else None)
        clearance = min(clearance, c)
        collisions |= {idx.nodes[i].id for i in hits}
        duration += seg.duration_s
    return {"duration_s": duration, **figs, "collision_bodies": sorted(collisions), "min_clearance_m": clearance,
            "violations": comfort_violations(figs, duration, profile)}


def last_pose(track: CameraTrack, scene: Scene) -> Pose:
    """The recording's last pose at the scene's time."""
    off = track.anchor_offsets(scene)[-1]
    return Pose(scene.position(track.anchor[-1]) + off, rotation_from_wxyz(track.rotation_wxyz[-1]), track.anchor[-1])


def recording_end_anchor(path: str | FilePath) -> str:
    """Read a recording without a scene (so a show is checked as it loads) and return the node
    it ends at; FormatError naming the file and line when it cannot be flown."""
    kind = recording_kind(path)
    if kind == "openspace":
        keyframes = read_recording_file(path).keyframes
        if len(keyframes) < 2:
            raise FormatError(f"{path}: a recorded flight needs at least two camera entries, "
                              f"found {len(keyframes)}")
        return domepilot_node(keyframes[-1].anchor)
    if kind == "gaiasky":
        p, text = read_text_file(path)
        _fps, times, _state = parse_camera_path(text, str(p))
        if len(times) < 2:
            raise FormatError(f"{p}: a recorded flight needs at least two camera lines")
        return ORIGIN

    track = read_track(path)
    if len(track) < 2:
        raise FormatError(f"{path}: a recorded flight needs at least two samples")
    return track.anchor[-1]
