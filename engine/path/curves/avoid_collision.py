"""``AvoidCollision`` (thesis sec. 8.3): a chordal Catmull-Rom spline that steers around bodies.

Control points: the start, a point ``radius`` straight out along the start node's normal when the
start is within ``CLOSE_TO_NODE_FACTOR`` radii of its node (so the camera backs straight out),
likewise a point straight above the end (so it comes straight in), and the end. Then, recursively
up to ``MAX_AVOID_STEPS`` insertions: where a control segment passes through the bounding sphere
of a relevant body, grown by ``BUFFER_FACTOR`` radii (unless an end of the segment is inside that
buffer already), a point is inserted ``AVOID_DISTANCE_FACTOR`` radii beside the first contact
point, away from the body's centre (fig. 7.2). The spline is chordal Catmull-Rom (alpha = 1)
through the points, C1 at every knot.

Orientation: slerp from the start to the end rotation, held still for the first and last
``HOLD_FRACTION`` of the distance.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from domepilot.engine.camera import any_perpendicular, normalize
from domepilot.engine.path.bezier import END, START, TaggedPoints, bernstein, chordal_catmull_rom
from domepilot.engine.path.certify import ends_inside, required_clearance_m, spline_check
from domepilot.engine.path.curves.base import Curve, CurveContext, CurveGeometry, register_curve
from domepilot.engine.path.curves.zoom_out_overview import PHASE_BREAKS
from domepilot.engine.path.orientation import AimOrientation, SlerpOrientation
from domepilot.engine.spatial import RelevantIndex

CLOSE_TO_NODE_FACTOR = 5.0
BUFFER_FACTOR = 1.0
AVOID_DISTANCE_FACTOR = 3.0
MAX_AVOID_STEPS = 10
HOLD_FRACTION = 0.1


def first_contact(a: np.ndarray, b: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray | None:
    """First point where segment a-b enters the sphere (centre, radius), or None."""
    ab = b - a
    length = float(np.linalg.norm(ab))
    if length == 0.0:
        return None
    u = ab / length
    oc = a - centre
    half_b = float(np.dot(oc, u))
    disc = half_b * half_b - (float(np.dot(oc, oc)) - radius * radius)
    if disc < 0.0:
        return None
    x = -half_b - np.sqrt(disc)
    if x < 0.0 or x > length:
        return None
    contact: np.ndarray = a + x * u
    return contact


class _Avoider:
    """The recursive insertion of fig. 7.2 on world positions (decisions only; see build)."""

    def __init__(self, relevant: RelevantIndex, up: np.ndarray) -> None:
        self.idx = relevant
        self.up = up
        self.max_radius = float(np.max(relevant.radii_m)) if len(relevant) else 0.0

    def collision(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, int, float] | None:
        """(contact point, body index, grown radius) of the first body segment a-b hits, or None."""
        if not len(self.idx):
            return None
        cand = self.idx.near_segment(a, b, buffer_m=BUFFER_FACTOR * self.max_radius)
        best: tuple[float, np.ndarray, int, float] | None = None
        for i in cand:
            c = self.idx.positions_m[i]
            r = float(self.idx.radii_m[i])
            grown = r * (1.0 + BUFFER_FACTOR)
            if np.linalg.norm(a - c) < grown or np.linalg.norm(b - c) < grown:
                grown = r
            if np.linalg.norm(a - c) < r or np.linalg.norm(b - c) < r:
                continue  # an end inside the body itself: nothing sensible to insert
            hit = first_contact(a, b, c, grown)
            if hit is not None:
                x = float(np.linalg.norm(hit - a))
                if best is None or x < best[0]:
                    best = (x, hit, int(i), grown)
        return None if best is None else best[1:]

    def insert(self, items: list[tuple[int, np.ndarray]], ctx: CurveContext) -> list[tuple[int, np.ndarray]]:
        """``items`` (frame tag, offset) with avoidance points inserted (each in its nearer frame)."""
        items = list(items)
        world = [ctx.world(tag, off) for tag, off in items]
        for _ in range(MAX_AVOID_STEPS):
            for k in range(len(world) - 1):
                found = self.collision(world[k], world[k + 1])
                if found is None:
                    continue
                hit, i, grown = found
                direction = normalize(world[k + 1] - world[k])
                to_centre = self.idx.positions_m[i] - hit
                orthogonal = to_centre - np.dot(to_centre, direction) * direction
                if np.linalg.norm(orthogonal) < 1e-9 * grown:
                    # Straight through the centre: step aside along the camera's up.
                    orthogonal = -(self.up - np.dot(self.up, direction) * direction)
                    if np.linalg.norm(orthogonal) < 1e-9:
                        orthogonal = any_perpendicular(direction)
                extra = hit - AVOID_DISTANCE_FACTOR * grown * normalize(orthogonal)
                world.insert(k + 1, extra)
                items.insert(k + 1, ctx.local(extra))
                break
            else:
                return items
        return items


@register_curve
class AvoidCollision(Curve):
    """Chordal Catmull-Rom around relevant bodies; slerp held at both ends."""

    name = "AvoidCollision"

    def build(self, ctx: CurveContext) -> CurveGeometry:
        s, e = ctx.start.offset_m, ctx.end.offset_m
        items: list[tuple[int, np.ndarray]] = [(START, s)]
        rs, re = ctx.start.node_radius_m, ctx.end.node_radius_m
        if 0.0 < np.linalg.norm(s) < CLOSE_TO_NODE_FACTOR * rs:
            items.append((START, s + rs * normalize(s)))
        tail: list[tuple[int, np.ndarray]] = []
        if 0.0 < np.linalg.norm(e) < CLOSE_TO_NODE_FACTOR * re:
            tail.append((END, e + re * normalize(e)))
        tail.append((END, e))
        items += tail
        final = _Avoider(ctx.relevant, ctx.start.up).insert(items, ctx)
        final, repairs, clearance = _clear_continuous(final, ctx)
        pts = TaggedPoints.build(final, ctx.node_delta_m)
        return CurveGeometry(pts, chordal_catmull_rom,
                             SlerpOrientation(ctx.start.rotation, ctx.end.rotation, HOLD_FRACTION,
                                              ctx.roll_removal, ctx.start.roll_reference,
                                              ctx.end.roll_reference, linear=ctx.thesis_easing),
                             np.ones(len(pts), dtype=bool), repairs=tuple(repairs), clearance=clearance)


@register_curve
class AvoidCollisionWithLookAt(AvoidCollision):
    """``AvoidCollision``'s path with the view turned by look-at targets, as OpenSpace's
    ``Path::lookAtTargetsRotation`` (``src/navigation/path.cpp``): from a point ahead of the start
    view to the start node over the first 20 % of the way, on to the end node by 80 %, then to a
    point ahead of the end view (the aim of ``ZoomOutOverview``)."""

    name = "AvoidCollisionWithLookAt"

    def build(self, ctx: CurveContext) -> CurveGeometry:
        geometry = super().build(ctx)
        s, e = ctx.start.offset_m, ctx.end.offset_m
        view_s = s + ctx.start.forward * float(np.linalg.norm(s))
        view_e = e + ctx.end.forward * float(np.linalg.norm(e))
        aims = TaggedPoints.build([(START, view_s), (START, np.zeros(3)), (END, np.zeros(3)),
                                   (END, view_e)], ctx.node_delta_m)
        orientation = AimOrientation((aims.in_frame(START), aims.in_frame(END)), PHASE_BREAKS,
                                     ctx.start.rotation, ctx.end.rotation, ctx.roll_removal,
                                     ctx.start.roll_reference, ctx.end.roll_reference,
                                     linear=ctx.thesis_easing)
        return dataclasses.replace(geometry, orientation=orientation)


def _clear_continuous(items: list[tuple[int, np.ndarray]],
                      ctx: CurveContext) -> tuple[list[tuple[int, np.ndarray]], list[str], dict[str, Any]]:
    """The thesis checks the straight control segments; the Catmull-Rom curve between the points
    can still cut through a body (ISS -> Moon dipped 26 km into the Earth). Check the continuous
    curve with the hull bound of :mod:`engine.path.certify` (the default curve's proof) and insert
    a point beside each body a piece still comes too close to, ``AVOID_DISTANCE_FACTOR`` grown
    radii from the body's centre, at most ``MAX_AVOID_STEPS`` more times (the thesis's depth).
    Returns (points, repairs, clearance figures: the proved bound and what stayed unrepaired)."""
    idx = ctx.relevant
    start_w, end_w = ctx.start.position_m, ctx.end.position_m
    required = required_clearance_m(idx, ctx.clearance_factor, start_w, end_w)
    inside = ends_inside(idx, start_w, end_w)
    items = list(items)
    repairs: list[str] = []
    for attempt in range(MAX_AVOID_STEPS + 1):
        pts = TaggedPoints.build(items, ctx.node_delta_m)
        controls_w = chordal_catmull_rom(pts.in_frame(START)) + ctx.start.node_position_m
        violations, lower, body = spline_check(idx, controls_w, required, inside)
        if not violations or attempt == MAX_AVOID_STEPS:
            break
        v = min(violations, key=lambda x: x.clearance_m - x.required_m)
        c, r = idx.positions_m[v.body], float(idx.radii_m[v.body])
        ctrl = controls_w[v.piece]
        x = bernstein(np.array([v.u]))[0] @ ctrl
        chord = ctrl[3] - ctrl[0]
        away = x - c
        if np.linalg.norm(chord) > 0:
            t = normalize(chord)
            away = away - np.dot(away, t) * t
        if np.linalg.norm(away) < 1e-9 * r:
            away = any_perpendicular(chord if np.linalg.norm(chord) > 0 else np.array([0.0, 0.0, 1.0]))
        point = c + normalize(away) * (AVOID_DISTANCE_FACTOR * (1.0 + BUFFER_FACTOR) * r
                                       + float(required[v.body]))
        items.insert(v.piece + 1, ctx.local(point))
        repairs.append(f"point beside {idx.nodes[v.body].id} (curve clearance {v.clearance_m:.4g} m "
                       f"< {v.required_m:.4g} m on piece {v.piece})")
    clearance = {"proved_min_clearance_m": float(lower),
                 "proved_min_clearance_body": idx.nodes[body].id if body >= 0 else None,
                 "unrepaired": [f"{idx.nodes[v.body].id}: {v.clearance_m:.4g} m < {v.required_m:.4g} m"
                                for v in violations],
                 "clearance_factor": ctx.clearance_factor}
    return items, repairs, clearance
