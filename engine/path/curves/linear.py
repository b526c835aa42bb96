"""``Linear``: a straight line from start to end with a slerp of the orientation (the test case)."""

from __future__ import annotations

import numpy as np

from domepilot.engine.path.bezier import END, START, TaggedPoints, pieces_from_bezier_points
from domepilot.engine.path.curves.base import Curve, CurveContext, CurveGeometry, register_curve
from domepilot.engine.path.orientation import SlerpOrientation


@register_curve
class Linear(Curve):
    """Straight line, uniform in distance; orientation slerps over the whole distance."""

    name = "Linear"

    def build(self, ctx: CurveContext) -> CurveGeometry:
        s, e = ctx.start.offset_m, ctx.end.offset_m
        d = ctx.node_delta_m
        # The thirds are handles of a degenerate cubic, defined against the nearer end.
        third = (e + d - s) / 3.0
        pts = TaggedPoints.build([(START, s), (START, s + third), (END, e - third), (END, e)], d)
        return CurveGeometry(pts, pieces_from_bezier_points,
                             SlerpOrientation(ctx.start.rotation, ctx.end.rotation, 0.0,
                                              ctx.roll_removal, ctx.start.roll_reference,
                                              ctx.end.roll_reference, linear=ctx.thesis_easing),
                             np.array([True, False, False, True]))
