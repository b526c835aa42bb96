"""An instant jump: a path instruction with ``Duration = 0`` (OpenSpace's ``createPath`` reads a
zero duration as infinite speed and puts the camera at the end state on its first step).

:class:`JumpSegment` takes the place of a :class:`~engine.path.segment.Segment` on the path's
timeline with no motion: at every segment time, the first instant included, it gives the end
state exactly (relative to the end node), so the runner shows the new view on the next frame and
the traversal is done at once. It has no curve, no length and no rates; the path report marks it
``"jump": true`` and the preflight warns that the dome cuts to the new view.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from domepilot.engine.path.bezier import END
from domepilot.engine.path.segment import SegmentState
from domepilot.engine.path.spec import Stop
from domepilot.engine.path.waypoints import Waypoint


class _NoGeometry:
    """What the path report asks of a segment's geometry and arc length: a jump has none."""

    repairs: tuple[str, ...] = ()
    clearance: dict[str, Any] | None = None
    # The two states of control_points_world_m, both passed through (debug drawings read it).
    knot_mask = np.ones(2, dtype=bool)

    @staticmethod
    def max_inversion_error_m(_n: int) -> float:
        return 0.0


class _NoSpeed:
    """A jump does not move through space: no speed along it (m/s)."""

    @staticmethod
    def speed_m_s(t_s: Any) -> np.ndarray:
        return np.zeros(len(np.atleast_1d(t_s)))


class JumpSegment:
    """Cuts from ``start`` to ``end`` in no time (duck-types the Segment API the path, its
    traversal, its report and the runner use)."""

    curve = "Jump"
    jump = True
    explicit_duration = True
    duration_s = 0.0
    thesis_duration_s = 0.0
    length_m = 0.0
    geometry = _NoGeometry()
    arclength = _NoGeometry()
    speed = _NoSpeed()

    def __init__(self, index: int, target: str, start: Waypoint, end: Waypoint, stop: Stop) -> None:
        self.index = index
        self.target = target
        self.start = start
        self.end = end
        self.stop = stop
        self.start_time_s = 0.0            # set by the path
        self.comfort: dict[str, Any] = {}
        self.bodies = (np.zeros((0, 3)), np.zeros(0), None)
        self._offset = tuple(float(x) for x in end.offset_m)
        self._quat = tuple(float(x) for x in end.rotation.as_quat())

    @property
    def end_time_s(self) -> float:
        """Path time (s) of the jump (its motion takes none)."""
        return self.start_time_s

    @property
    def stop_s(self) -> float:
        """Time (s) the path holds at the end state (0 for 'none' and 'wait' stops)."""
        return self.stop.duration_s if self.stop.kind.value == "duration" else 0.0

    def node_position_m(self, frame: int) -> np.ndarray:
        return self.start.node_position_m if frame != END else self.end.node_position_m

    def node_id(self, frame: int) -> str:
        return self.start.node_id if frame != END else self.end.node_id

    def evaluate_one(self, t_local_s: float) -> tuple[int, tuple[float, ...], tuple[float, ...], float, float]:
        """(frame, offset m, quaternion (x, y, z, w), distance m, fraction): the end state."""
        return END, self._offset, self._quat, 0.0, 1.0

    def evaluate(self, t_local_s: Any) -> SegmentState:
        """The end state at every one of the times ``t_local_s`` (s)."""
        n = len(np.atleast_1d(t_local_s))
        rot = Rotation.from_quat(np.tile(self.end.rotation.as_quat(), (n, 1)))
        return SegmentState(np.full(n, END, dtype=int), np.tile(self.end.offset_m, (n, 1)), rot,
                            np.zeros(n), np.ones(n))

    def world_position_m(self, state: SegmentState) -> np.ndarray:
        """World positions (m) of evaluated states (all at the end node)."""
        return np.asarray(self.end.node_position_m + state.offset_m)

    def control_points_world_m(self) -> np.ndarray:
        """The two states a jump joins, world m (for drawing)."""
        return np.array([self.start.position_m, self.end.position_m])

    def to_json(self) -> dict[str, Any]:
        """The segment as in ``plan --json``."""
        return {"index": self.index, "curve": self.curve, "target": self.target,
                "start_time": self.start_time_s, "duration": 0.0, "length": 0.0,
                "stop": self.stop.to_json(), "jump": True}
