"""A planned camera path: segments on one timeline, closed-form poses, and a frame traversal.

Timeline: segment ``i`` moves during ``[start_time, start_time + duration]`` and then holds its end
state for its stop's ``duration_s`` (a ``wait`` stop takes no plan time: the show runner holds
there until the operator continues; :class:`Traversal` does that). ``pose(t)`` is a closed-form
function of ``t``: ``pose(0)`` is the start state and ``pose(path.duration)`` the end state exactly.
"""

from __future__ import annotations

from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation

from domepilot.engine.camera import Pose, forward_of, quat_wxyz, rotation_from_unit_xyzw, up_of
from domepilot.engine.frozen import freeze_arrays
from domepilot.engine.path.debug import DebugGeometry, debug_geometry
from domepilot.engine.path.jump import JumpSegment
from domepilot.engine.path.segment import Segment

if TYPE_CHECKING:  # traversal imports this module; recorded flights import the path engine
    from domepilot.engine.formats.recorded_flight import RecordedSegment
    from domepilot.engine.path.traversal import Traversal
    from domepilot.engine.scene import Scene


@dataclass(frozen=True, eq=False)
class PathPose(Pose):
    """A :class:`Pose` on a path, with the precise node-relative form for camera-relative rendering.

    ``offset_m`` is the camera position relative to the centre of node ``anchor`` (world axes, m),
    kept in float64 without the world coordinate's round-off; ``position`` is the world position.
    """

    offset_m: np.ndarray = field(default_factory=lambda: np.zeros(3))
    t_s: float = 0.0
    segment: int = 0
    distance_m: float = 0.0


@dataclass(frozen=True, eq=False)
class PathSamples:
    """Vectorised poses at ``t_s`` (n,): positions (n, 3) world m, unit vectors, quaternions (n, 4)
    ``(w, x, y, z)``, anchors (node ids), node-relative ``offset_m`` (n, 3), segment index (n,),
    travelled distance along the segment (n,), m."""

    t_s: np.ndarray
    position: np.ndarray
    forward: np.ndarray
    up: np.ndarray
    rotation: np.ndarray
    anchor: list[str]
    offset_m: np.ndarray
    segment: np.ndarray
    distance_m: np.ndarray
    rotations: Rotation

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def __len__(self) -> int:
        return len(self.t_s)


class Path:
    """Segments in order; see the module docstring for the timeline."""

    def __init__(self, segments: Sequence[Segment | JumpSegment | RecordedSegment], scene: Scene,
                 profile_name: str, start_jump: bool = False) -> None:
        if not segments:
            raise ValueError("a path needs at least one segment")
        self.segments = segments
        self.scene = scene
        self.profile = profile_name
        self.start_jump = start_jump   # True when the spec's StartState moved the camera first
        t = 0.0
        for seg in segments:
            seg.start_time_s = t
            t = seg.end_time_s + seg.stop_s
        self.duration = t
        self._starts = np.array([s.start_time_s for s in segments])
        self._starts_l = self._starts.tolist()

    # -- poses ------------------------------------------------------------------------------

    @property
    def duration_s(self) -> float:
        """Total plan time (s), including timed stops."""
        return self.duration

    @property
    def length_m(self) -> float:
        """Total path length (m)."""
        return float(sum(s.length_m for s in self.segments))

    @property
    def start_pose(self) -> Pose:
        return self.segments[0].start.pose()

    @property
    def end_pose(self) -> Pose:
        return self.segments[-1].end.pose()

    def segment_at(self, t_s: float) -> int:
        """Index of the segment whose time range contains ``t_s`` (the later one at a boundary)."""
        return int(np.clip(np.searchsorted(self._starts, t_s, side="right") - 1, 0, len(self.segments) - 1))

    def pose(self, t_s: float, segment: int | None = None) -> PathPose:
        """The camera pose at path time ``t_s`` (s, clamped to [0, duration]); ``segment``
        optionally forces the segment (as in :meth:`sample`).

        The same bits as ``sample([t_s])``: one instant is evaluated in Python floats through
        the same operations (Segment.evaluate_one), which takes a fraction of the time numpy
        needs for one-element arrays (the show runner calls this every frame).
        """
        t = min(max(float(t_s), 0.0), self.duration)
        if segment is None:
            k = min(max(bisect_right(self._starts_l, t) - 1, 0), len(self.segments) - 1)
        else:
            k = int(segment)
        seg = self.segments[k]
        frame, offset, quat, distance, _f = seg.evaluate_one(t - seg.start_time_s)
        offset_m = np.array(offset)
        node = seg.start if frame == 0 else seg.end
        return PathPose(node.node_position_m + offset_m, rotation_from_unit_xyzw(quat), node.node_id, offset_m,
                        t, k, distance)

    def pose_relative(self, t_s: float) -> tuple[str, np.ndarray, Rotation]:
        """(anchor node id, camera offset from its centre in m, rotation) at ``t_s``."""
        p = self.pose(t_s)
        assert p.anchor is not None     # a path pose is always anchored at a segment's node
        return p.anchor, p.offset_m, p.rotation

    def sample(self, times_s: npt.ArrayLike, segments: np.ndarray | None = None) -> PathSamples:
        """Poses at many times at once (vectorised per segment).

        ``segments`` optionally forces the segment of each instant (for boundary instants that
        should count as the end of the earlier segment).
        """
        t = np.clip(np.atleast_1d(np.asarray(times_s, dtype=float)), 0.0, self.duration)
        n = len(t)
        seg_idx = (np.clip(np.searchsorted(self._starts, t, side="right") - 1, 0, len(self.segments) - 1)
                   if segments is None else np.asarray(segments, dtype=int))
        position = np.empty((n, 3))
        offset = np.empty((n, 3))
        quat = np.empty((n, 4))
        distance = np.empty(n)
        anchor = [""] * n
        for k in np.unique(seg_idx):
            seg = self.segments[int(k)]
            sel = np.flatnonzero(seg_idx == k)
            state = seg.evaluate(t[sel] - seg.start_time_s)
            position[sel] = seg.world_position_m(state)
            offset[sel] = state.offset_m
            quat[sel] = state.rotation.as_quat()
            distance[sel] = state.distance_m
            ids = (seg.start.node_id, seg.end.node_id)
            for j, fr in zip(sel, state.frame):
                anchor[j] = ids[fr]
        # Unit quaternions already (from the orientation models): kept as they are, so that
        # pose(t) can return the same bits without renormalising.
        rot = Rotation(quat, normalize=False, copy=False)
        return PathSamples(t, position, forward_of(rot), up_of(rot), np.atleast_2d(quat_wxyz(rot)),
                           anchor, offset, seg_idx, distance, rot)

    # -- reports ----------------------------------------------------------------------------

    def quality(self, fps: float = 60.0) -> dict[str, Any]:
        """The path report (see engine.path.quality)."""
        from domepilot.engine.path.quality import quality_report  # here: cycle, quality -> build -> path

        return quality_report(self, fps)

    def debug_geometry(self, n: int = 200) -> DebugGeometry:
        """Samples, view-direction lines and control points for drawing (engine.path.debug)."""
        return debug_geometry(self, n)

    def plan_times(self, fps: float) -> tuple[np.ndarray, np.ndarray]:
        """(times, segment) for ``plan --json`` samples: every 1/fps, plus the first and last
        instant of every segment (the last one counted in its own segment)."""
        times: list[npt.NDArray[np.float64]] = []
        segs: list[npt.NDArray[np.int_]] = []
        for seg in self.segments:
            t0, t1 = seg.start_time_s, seg.end_time_s + seg.stop_s
            n = max(int(np.floor((t1 - t0) * fps + 1e-9)), 1)
            ts = t0 + np.arange(n) / fps
            ts = np.append(ts[ts < t1], t1)
            times.append(ts)
            segs.append(np.full(len(ts), seg.index))
        return np.concatenate(times), np.concatenate(segs)

    def to_json(self, fps: float = 30.0) -> dict[str, Any]:
        """The full ``plan --json`` document."""
        times, segs = self.plan_times(fps)
        s = self.sample(times, segs)
        samples = [{"t": float(s.t_s[i]), "segment": int(s.segment[i]),
                    "position": [float(x) for x in s.position[i]],
                    "forward": [float(x) for x in s.forward[i]],
                    "up": [float(x) for x in s.up[i]],
                    "rotation": [float(x) for x in s.rotation[i]],
                    "anchor": s.anchor[i]} for i in range(len(times))]
        idx = self.scene.relevant
        bodies = [{"id": node.id, "position": [float(x) for x in idx.positions_m[i]],
                   "radius": float(idx.radii_m[i])} for i, node in enumerate(idx.nodes)]
        return {"frame": "ICRF", "units": "m", "time": self.scene.time_iso, "profile": self.profile,
                "duration": self.duration, "segments": [seg.to_json() for seg in self.segments],
                "samples": samples, "bodies": bodies, "quality": self.quality()}

    def traversal(self) -> Traversal:
        """A frame-stepping traversal of this path (for the show runner)."""
        from domepilot.engine.path.traversal import Traversal  # here: cycle, traversal -> path

        return Traversal(self)
