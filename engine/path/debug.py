"""Debug geometry of a path (thesis sec. 6.4): data a renderer can draw, nothing drawn here.

``debug_geometry(path, n)`` samples ``n`` instants evenly in time and returns the camera positions,
short view-direction lines (a tenth of the distance to the anchor node, so they scale with the
view) and every segment's control points (knots and Bezier handles), all in world metres, plus the
anchor-relative offsets for camera-relative drawing.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from domepilot.engine.frozen import freeze_arrays

if TYPE_CHECKING:  # the path module draws itself with this one
    from domepilot.engine.path.path import Path

VIEW_LINE_FRACTION = 0.1


@dataclass(frozen=True, eq=False)
class DebugGeometry:
    """Arrays in world coordinates (m): positions (n, 3), view lines (n, 2, 3), control points."""

    t_s: np.ndarray
    positions_m: np.ndarray
    view_lines_m: np.ndarray
    anchors: list[str]
    offsets_m: np.ndarray
    control_points_m: list[np.ndarray]     # per segment, (k, 3)
    knot_masks: list[np.ndarray]           # per segment, which control points the curve passes

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def to_json(self) -> dict[str, Any]:
        return {"frame": "ICRF", "units": "m", "t": self.t_s.tolist(),
                "positions": self.positions_m.tolist(), "view_lines": self.view_lines_m.tolist(),
                "anchors": self.anchors, "offsets": self.offsets_m.tolist(),
                "control_points": [c.tolist() for c in self.control_points_m],
                "knots": [k.tolist() for k in self.knot_masks]}


def debug_geometry(path: Path, n: int = 200) -> DebugGeometry:
    """See the module docstring."""
    if n < 2:
        raise ValueError(f"debug geometry needs at least 2 samples, got {n}")
    t = np.linspace(0.0, path.duration, n)
    s = path.sample(t)
    length = VIEW_LINE_FRACTION * np.linalg.norm(s.offset_m, axis=1)
    lines = np.stack([s.position, s.position + s.forward * length[:, None]], axis=1)
    return DebugGeometry(t, s.position, lines, list(s.anchor), s.offset_m,
                         [seg.control_points_world_m() for seg in path.segments],
                         [np.asarray(seg.geometry.knot_mask) for seg in path.segments])
