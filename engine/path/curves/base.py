"""The curve strategy interface and the registry of curve types by ``PathType`` name.

A curve type turns the two end waypoints of a segment into geometry: control points (tagged with
the frame of the node they are defined against, see :mod:`engine.path.bezier`), a function that
makes cubic Bezier pieces from those points in either frame, and an orientation model. New types
register with :func:`register_curve` and are then accepted as ``PathType`` and ``--curve``.
"""

from __future__ import annotations

import difflib
from abc import ABC, abstractmethod
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from domepilot.engine.errors import SpecError
from domepilot.engine.frozen import freeze_arrays
from domepilot.engine.path.bezier import END, START, TaggedPoints
from domepilot.engine.path.orientation import OrientationModel
from domepilot.engine.path.waypoints import Waypoint

if TYPE_CHECKING:
    from domepilot.engine.spatial import RelevantIndex

DEFAULT_CURVE = "Comfort"


@dataclass(frozen=True, eq=False)
class CurveContext:
    """Everything a curve type may use: the end waypoints and the collision index."""

    start: Waypoint
    end: Waypoint
    relevant: RelevantIndex   # the collision index at the scene time
    roll_removal: bool = True
    clearance_factor: float = 0.1          # required clearance in radii (curves that prove it)
    waypoints: tuple[Waypoint, ...] = ()                  # intermediate Waypoints passed in one motion
    rise: bool = False                     # fallback: rise above the body at each end first
    around: bool = False                   # fallback: knots on an arc around the body in the way
    graded_small_ends: bool = False        # variant: a radial end at a tiny node graded (Comfort)
    easing: str = "domepilot"              # "thesis": the thesis's easing shapes (thesis curves)

    @property
    def node_delta_m(self) -> np.ndarray:
        """End node centre minus start node centre (world axes, m)."""
        result: np.ndarray = self.end.node_position_m - self.start.node_position_m
        return result

    def world(self, tag: int, offset_m: np.ndarray) -> np.ndarray:
        """World position of an offset in frame ``tag``."""
        base = self.start.node_position_m if tag == START else self.end.node_position_m
        result: np.ndarray = base + offset_m
        return result

    @property
    def thesis_easing(self) -> bool:
        """Whether the thesis curves ease as the thesis does (plain slerp and aim weights)."""
        return self.easing == "thesis"

    def local(self, world_m: np.ndarray) -> tuple[int, np.ndarray]:
        """(tag, offset) for a world point: the frame of the nearer end node."""
        ds = np.linalg.norm(world_m - self.start.node_position_m)
        de = np.linalg.norm(world_m - self.end.node_position_m)
        if ds <= de:
            return START, world_m - self.start.node_position_m
        return END, world_m - self.end.node_position_m


@dataclass(frozen=True, eq=False)
class CurveGeometry:
    """What a curve type produces for one segment."""

    points: TaggedPoints                                 # control points (knots and handles)
    to_controls: Callable[[np.ndarray], np.ndarray]      # frame points (n, 3) -> controls (k, 4, 3)
    orientation: OrientationModel
    knot_mask: np.ndarray                                # which points the curve passes through
    perceived_speed: bool = False                        # speed proportional to the distance to surfaces
    bearing_paced: bool = False                          # ... and held so the looked-at end's bearing turns
                                                         # at most BEARING_RATE per unit (engine.path.perceived)
    repairs: tuple[str, ...] = ()                                  # what the collision repair changed (report)
    clearance: dict[str, Any] | None = None                        # proved clearance figures (report)
    waypoint_mask: np.ndarray | None = None              # knots that are start / waypoints / end

    def __post_init__(self) -> None:
        freeze_arrays(self)


class Curve(ABC):
    """A curve type: position spline + orientation (the speed is common to all types)."""

    name: ClassVar[str]
    solve_duration: ClassVar[bool] = False   # default duration lengthened to meet comfort limits
    accepts_waypoints: ClassVar[bool] = False  # several waypoints in one motion (CurveContext.waypoints)
    proves_clearance: ClassVar[bool] = False   # geometry.clearance is a proved bound on the curve

    @abstractmethod
    def build(self, ctx: CurveContext) -> CurveGeometry:
        """Geometry for the segment from ``ctx.start`` to ``ctx.end``."""


CURVES: dict[str, type[Curve]] = {}


def register_curve(cls: type[Curve]) -> type[Curve]:
    """Class decorator: make ``cls`` available under ``cls.name``."""
    CURVES[cls.name] = cls
    return cls


def get_curve(name: str, where: str = "PathType", *, key: str = "") -> Curve:
    """An instance of the curve type ``name``; SpecError naming ``where`` (and ``key`` in it) if
    unknown."""
    cls = CURVES.get(name) if isinstance(name, str) else None
    if cls is None:
        close = difflib.get_close_matches(str(name), list(CURVES), n=2, cutoff=0.4)
        hint = f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else ""
        raise SpecError(where, f"unknown path type {name!r}{hint} (known: {', '.join(sorted(CURVES))})", key=key)
    return cls()
