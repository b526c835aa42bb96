"""``ZoomOutOverview`` (thesis sec. 8.2): rise above both targets so both are in view, then descend.

Two cubic Bezier pieces meeting at a middle knot ``M``, placed ``MIDDLE_HEIGHT_FACTOR`` times the
target-to-target distance ``d`` from the point between the targets, perpendicular to the line
between them (on the side both cameras are on), so that at t = 0.5 the targets are 18 degrees off
the view axis, both in the frustum. The handles at ``M`` are parallel to the target line and
``MIDDLE_TANGENT_FACTOR * d`` long on both sides (C1 at ``M``); the start and end handles point
straight away from the start and end nodes, so the camera leaves and arrives outward, a quarter of
the way to ``M`` long. Where the piece would then enter a body (leaving Earth's day side for
Andromeda aims 1e22 m straight at the Sun) its handle is turned towards ``M``, or as the last
resort shortened until the piece is clear.

Orientation: the look-at aim interpolation of fig. 7.3 in three phases: over the first 20 % of the
distance the aim moves from the start view point to the start node, over the middle 60 % to the end
node, over the last 20 % to the end view point.

Where start and end share a node there is no overview to give; the segment falls back to
``AvoidCollision``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from domepilot.engine.camera import any_perpendicular, normalize
from domepilot.engine.path.bezier import END, START, TaggedPoints, bernstein, pieces_from_bezier_points
from domepilot.engine.path.curves.base import Curve, CurveContext, CurveGeometry, register_curve
from domepilot.engine.path.orientation import AimOrientation

MIDDLE_HEIGHT_FACTOR = 1.5
MIDDLE_TANGENT_FACTOR = 0.2
END_TANGENT_FACTOR = 0.25          # end handles: this fraction of the distance to the middle knot
PHASE_BREAKS = np.array([0.0, 0.2, 0.8, 1.0])


def _perpendicular_part(v: np.ndarray, axis: np.ndarray) -> np.ndarray:
    result: np.ndarray = v - np.dot(v, axis) * axis
    return result


# Check points on a piece: even in u, plus log-spaced towards both ends, because a piece that
# spans 1e22 m passes its first body (the Sun, 1.5e11 m out) at u ~ 1e-11.
_ENDS = np.geomspace(1e-18, 0.5, 64)
_CHECK_U = np.unique(np.concatenate([[0.0], _ENDS, np.linspace(0.0, 1.0, 65), 1.0 - _ENDS, [1.0]]))
_MAX_SHORTENINGS = 12


def _piece_collides(ctx: CurveContext, controls_world: np.ndarray) -> bool:
    """Whether the cubic Bezier piece (4, 3) (world, m) enters any relevant body."""
    from domepilot.engine.path.quality import polyline_clearance  # here: cycle, quality -> build -> curves

    idx = ctx.relevant
    if not len(idx):
        return False
    pts = bernstein(_CHECK_U) @ controls_world
    return bool(polyline_clearance(pts, idx.positions_m, idx.radii_m, idx, hits_only=True)[2])


def _clear_handle(ctx: CurveContext, piece_world: Callable[[np.ndarray], np.ndarray], handle: np.ndarray, towards: np.ndarray) -> np.ndarray:
    """The outward handle if its piece misses every body; else the first of: the handle turned
    towards the middle knot (half way, then fully), the handle halved again and again."""
    if not _piece_collides(ctx, piece_world(handle)):
        return handle
    length = float(np.linalg.norm(handle))
    out = normalize(handle)
    for w in (0.5, 1.0):
        turned = normalize((1.0 - w) * out + w * normalize(towards)) * length
        if not _piece_collides(ctx, piece_world(turned)):
            return turned
    for _ in range(_MAX_SHORTENINGS):
        handle = 0.5 * handle
        if not _piece_collides(ctx, piece_world(handle)):
            break
    return handle


@register_curve
class ZoomOutOverview(Curve):
    """Two Bezier pieces over the middle knot; aim interpolation start view -> nodes -> end view."""

    name = "ZoomOutOverview"

    def build(self, ctx: CurveContext) -> CurveGeometry:
        delta = ctx.node_delta_m
        d = float(np.linalg.norm(delta))
        if d <= 1e-9 * max(ctx.start.node_radius_m, ctx.end.node_radius_m):
            from domepilot.engine.path.curves.avoid_collision import AvoidCollision  # here: cycle
            return AvoidCollision().build(ctx)
        line = delta / d
        s, e = ctx.start.offset_m, ctx.end.offset_m
        n_s, n_e = normalize(s), normalize(e)
        side = _perpendicular_part(n_s + n_e, line)
        if np.linalg.norm(side) < 1e-6:
            side = _perpendicular_part(ctx.start.up, line)
        if np.linalg.norm(side) < 1e-6:
            side = any_perpendicular(line)
        side = normalize(side)
        middle = 0.5 * delta + MIDDLE_HEIGHT_FACTOR * d * side          # start frame
        handle = MIDDLE_TANGENT_FACTOR * d * line
        h_s = END_TANGENT_FACTOR * float(np.linalg.norm(middle - s)) * n_s
        h_e = END_TANGENT_FACTOR * float(np.linalg.norm(middle - delta - e)) * n_e
        o_s = ctx.start.node_position_m
        h_s = _clear_handle(ctx, lambda h: o_s + np.array([s, s + h, middle - handle, middle]),
                            h_s, middle - s)
        h_e = _clear_handle(ctx, lambda h: o_s + np.array([middle, middle + handle, delta + e + h, delta + e]),
                            h_e, middle - delta - e)
        pts = TaggedPoints.build([
            (START, s), (START, s + h_s),
            (START, middle - handle), (START, middle), (START, middle + handle),
            (END, e + h_e), (END, e)], delta)
        # Aim points: start view point, start node, end node, end view point.
        view_s = s + ctx.start.forward * float(np.linalg.norm(s))
        view_e = e + ctx.end.forward * float(np.linalg.norm(e))
        aims = TaggedPoints.build([(START, view_s), (START, np.zeros(3)), (END, np.zeros(3)),
                                   (END, view_e)], delta)
        orientation = AimOrientation((aims.in_frame(START), aims.in_frame(END)), PHASE_BREAKS,
                                     ctx.start.rotation, ctx.end.rotation, ctx.roll_removal,
                                     ctx.start.roll_reference, ctx.end.roll_reference,
                                     linear=ctx.thesis_easing)
        knots = np.array([True, False, False, True, False, False, True])
        return CurveGeometry(pts, pieces_from_bezier_points, orientation, knots)
