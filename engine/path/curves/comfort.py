"""``Comfort`` (the default): collision-free by proof, perceived speed, bounded view rotation.

Position. Knots: the start, the end, and any avoidance points the repair inserts (for a
multi-waypoint instruction also the waypoints, passed exactly). Between knots the curve is a
chain of cubic Bezier pieces:
- single flights: a clamped C2 cubic spline on chord-length knots through start, avoidance knots
  and end, with geometrically graded points on every chord (no bulge next to a short chord) and
  the end handles capped at the knot's *local scale* (its distance to its node), so a short
  chord next to a huge one cannot swing the curve out (the chordal spline's overshoot through the
  Moon, thesis fig. 8.5). The camera leaves straight out from its start node and arrives straight
  in (radial ends); the curvature is continuous at every knot;
- through waypoints: a clamped C2 cubic spline on chord-length knots (``scipy CubicSpline``),
  with the same radial ends.
Every piece is then checked against every relevant body on the *continuous* curve
(:mod:`engine.path.certify`: convex-hull bounds with subdivision, candidates from the spatial
index): the clearance must stay above ``clearance_factor`` radii (at most half of what the ends
have). A piece that fails gets a knot beside the body, on the side the curve passed, one
``AVOID_HEIGHT_FACTOR`` of a radius above its surface, and is checked again (up to
``MAX_REPAIRS`` times); the geometry records every repair and the proved clearance.

Speed: perceived speed (:mod:`engine.path.perceived`). Orientation: :class:`ComfortOrientation`
or, through waypoints, :class:`SplineOrientation`, both functions of the time fraction so that
the view's angular rates scale as 1/T (the duration solve relies on it).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.linalg import solve_banded
from scipy.spatial.transform import Rotation

from domepilot.engine.camera import any_perpendicular, normalize
from domepilot.engine.path.bezier import END, START, TaggedPoints, bernstein
from domepilot.engine.path.certify import Violation, ends_inside, required_clearance_m, spline_check
from domepilot.engine.path.curves.base import Curve, CurveContext, CurveGeometry, register_curve
from domepilot.engine.path.orientation import ComfortOrientation, OrientationModel, SplineOrientation
from domepilot.engine.path.waypoints import PROXIMITY_FACTOR, Waypoint
from domepilot.engine.spatial import RelevantIndex

# A knot: (frame tag, offset m, local scale m, is a waypoint to pass exactly).
Knot = tuple[int, np.ndarray, float, bool]

RADIAL_FACTOR = 5.0           # within this many radii of its node a knot leaves / arrives radially (farther
                              # out, e.g. from 10 radii, a radial leg then a bend sweeps the view: Earth -> ISS)
HANDLE_SCALE = 1.0            # handle length <= this x the knot's distance to its node
AVOID_HEIGHT_FACTOR = 0.5     # avoidance knots sit this many radii above the surface (+ clearance)
LOW_AVOID_HEIGHT_FACTOR = 0.25  # ... or this many when both ends are within SAME_BODY_FACTOR radii of the body
SAME_BODY_FACTOR = 1.5        # (two sites on a planet: fewer e-folds of surface distance to climb)
MAX_REPAIRS = 16
RADIAL_GRADING_RATIO = 1e-4  # graded points lie on the radial line next to ends this small against the chord
TURN_CLIMB_DEG = 15.0         # a leave / arrive direction turned away from a body climbs this steeply
GRADE = 3.0                   # graded knots: neighbouring chords differ by at most about this factor


def _graded(items: list[Knot], node_delta_m: np.ndarray, d_start: np.ndarray | None = None,
            d_end: np.ndarray | None = None,
            runs_m: tuple[float, float] = (math.inf, math.inf)) -> tuple[list[Knot], np.ndarray]:
    """Knots with extra points on each chord, spaced geometrically away from both of its knots.

    ``items``: knots (tag, offset m, local scale m, is a waypoint). A C2 spline through knots
    whose chords differ by orders of magnitude (6 m next to 1 au) bulges: continuity of the second
    derivative carries the short chord's bend far into the long piece. With the spacing graded by
    at most ``GRADE`` from one chord to the next, each bend stays within a few local scales of its
    knot and the long chord is flown straight. Each extra point is defined in the frame of the
    knot it is near (offsets stay exact near small nodes). Next to a radial end (``d_start``,
    ``d_end``) the points lie on the radial line instead: the camera leaves straight out and
    arrives straight in along its final view over many local scales, so the view does not swing
    round a small target in the last seconds; ``runs_m`` (start, end) end those radial runs (m
    from the knot) where the body beside the end stops mattering (:func:`_radial_run_m`).
    Returns (knots with the extra points, index of the original chord each new chord lies on).
    """
    pts = TaggedPoints.build([(k[0], k[1]) for k in items], node_delta_m).in_frame(START)
    chords = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    local = np.array([k[2] for k in items], float)
    local[1:] = np.minimum(local[1:], chords)
    local[:-1] = np.minimum(local[:-1], chords)
    out, owner = [items[0]], []
    powers = GRADE ** np.arange(1, 120)
    for j, chord in enumerate(chords):
        if chord <= 0.0:
            out.append(items[j + 1])
            owner.append(j)
            continue
        u = (pts[j + 1] - pts[j]) / chord
        limit = 0.5 * chord / GRADE
        near_a = local[j] * powers
        near_b = local[j + 1] * powers
        # Radial only next to a small end (surface sites, spacecraft): next to a planet the
        # radial line would lead far off the chord (measured: Earth -> Curiosity breaks).
        ua = d_start if (j == 0 and d_start is not None and local[0] < RADIAL_GRADING_RATIO * chord) else u
        ub = -d_end if (j == len(chords) - 1 and d_end is not None
                        and local[-1] < RADIAL_GRADING_RATIO * chord) else u
        for x in near_a[near_a < limit]:
            out.append((items[j][0], items[j][1] + (ua if x <= runs_m[0] else u) * x, x, False))
            owner.append(j)
        for x in near_b[near_b < limit][::-1]:
            out.append((items[j + 1][0], items[j + 1][1] - (ub if x <= runs_m[1] else u) * x, x, False))
            owner.append(j)
        out.append(items[j + 1])
        owner.append(j)
    return out, np.array(owner, dtype=int)


def _c2_scipy(points: np.ndarray, d_start: np.ndarray | None, d_end: np.ndarray | None) -> np.ndarray:
    """Clamped C2 cubic spline through waypoints on chord-length knots (scipy), as Bezier pieces."""
    p = np.asarray(points, float)
    chords = np.linalg.norm(np.diff(p, axis=0), axis=1)
    x = np.concatenate([[0.0], np.cumsum(chords)])
    bc0 = (1, d_start) if d_start is not None else "not-a-knot"
    bc1 = (1, -d_end) if d_end is not None else "not-a-knot"
    if len(p) < 4 and (bc0 == "not-a-knot" or bc1 == "not-a-knot"):
        bc0 = (1, d_start if d_start is not None else (p[1] - p[0]) / chords[0])
        bc1 = (1, -d_end if d_end is not None else (p[-1] - p[-2]) / chords[-1])
    spline = CubicSpline(x, p, bc_type=(bc0, bc1))
    der = spline(x, 1)
    h = np.diff(x)[:, None]
    controls = np.empty((len(p) - 1, 4, 3))
    controls[:, 0] = p[:-1]
    controls[:, 1] = p[:-1] + der[:-1] * h / 3.0
    controls[:, 2] = p[1:] - der[1:] * h / 3.0
    controls[:, 3] = p[1:]
    return controls


def _c2_controls(points: np.ndarray, d_start: np.ndarray | None, d_end: np.ndarray | None,
                 end_scales_m: tuple[float, float]) -> np.ndarray:
    """Clamped C2 cubic spline through ``points`` on chord-length knots, as Bezier pieces (k, 4, 3).

    ``d_start``/``d_end``: unit leave/arrive directions (radial ends) or None (along the chord).
    ``end_scales_m``: (start, end) local scales; each end's handle is at most that long (the end
    derivative is shortened), so a short first chord next to a huge one cannot swing the curve
    out (fig. 8.5). Interior knots are C2: the curvature is continuous, so the view's angular
    speed has no step where the path bends through a knot.
    """
    p = np.asarray(points, float)
    # The tridiagonal system for the knot derivatives is written in chord lengths and point
    # differences (never cumulative parameters): a 1e22 m flight keeps metres at its ends.
    diff = np.diff(p, axis=0)
    h = np.maximum(np.linalg.norm(diff, axis=1), 1e-300)
    n = len(p)
    m0 = min(1.0, 3.0 * HANDLE_SCALE * end_scales_m[0] / h[0])
    m1 = min(1.0, 3.0 * HANDLE_SCALE * end_scales_m[1] / h[-1])
    t0 = m0 * (d_start if d_start is not None else diff[0] / h[0])
    t1 = m1 * (-d_end if d_end is not None else diff[-1] / h[-1])
    if n == 2:
        der = np.array([t0, t1])
    else:
        # Row i (knot i + 1): h_{i+1} m_i + 2 (h_i + h_{i+1}) m_{i+1} + h_i m_{i+2} = rhs_i.
        k = n - 2
        diag = 2.0 * (h[:-1] + h[1:])
        rhs = 3.0 * (h[1:, None] * diff[:-1] / h[:-1, None] + h[:-1, None] * diff[1:] / h[1:, None])
        rhs[0] -= h[1] * t0
        rhs[-1] -= h[-2] * t1
        # Each row divided by its diagonal: coefficients spanning 1e0 .. 1e22 m stay conditioned.
        ab = np.zeros((3, k))
        ab[1] = 1.0
        ab[0, 1:] = h[:-2][:k - 1] / diag[:-1]      # super-diagonal: row i, coefficient h_i of m_{i+2}
        ab[2, :-1] = h[2:][:k - 1] / diag[1:]       # sub-diagonal: row i + 1, coefficient h_{i+2} of m_i
        inner = solve_banded((1, 1), ab, rhs / diag[:, None])
        der = np.vstack([t0, inner, t1])
    controls = np.empty((n - 1, 4, 3))
    controls[:, 0] = p[:-1]
    controls[:, 1] = p[:-1] + der[:-1] * h[:, None] / 3.0
    controls[:, 2] = p[1:] - der[1:] * h[:, None] / 3.0
    controls[:, 3] = p[1:]
    return controls


@register_curve
class Comfort(Curve):
    """Proved clearance, perceived speed, comfort-bounded rotation (see the module docstring)."""

    name = "Comfort"
    solve_duration = True
    proves_clearance = True
    accepts_waypoints = True
    end_on_approach_side = True   # default end states near a big body: on the side flown in from

    @staticmethod
    def has_variant(ctx: CurveContext) -> bool:
        """Whether ``graded_small_ends`` builds a different curve for ``ctx`` (a tiny radial end)."""
        return has_small_radial_end(ctx)

    def build(self, ctx: CurveContext) -> CurveGeometry:
        s, e = ctx.start.offset_m, ctx.end.offset_m
        rs, re = ctx.start.node_radius_m, ctx.end.node_radius_m
        d_start = normalize(s) if 0.0 < np.linalg.norm(s) < RADIAL_FACTOR * rs else None
        d_end = normalize(e) if 0.0 < np.linalg.norm(e) < RADIAL_FACTOR * re else None
        reach = float(np.linalg.norm(ctx.end.position_m - ctx.start.position_m))
        if ctx.graded_small_ends and has_small_radial_end(ctx):
            # The graded variant also climbs off a body it would only graze (climb_away), a
            # radial end or a chord (grazing_chord_end).
            d_start = grazing_chord_end(ctx, True) if d_start is None else \
                climb_away(ctx.relevant, ctx.start.position_m, d_start)
            d_end = grazing_chord_end(ctx, False) if d_end is None else \
                climb_away(ctx.relevant, ctx.end.position_m, d_end)
        # Radial from a small node can point into the body beside it (a probe's Moon-facing side):
        # leaving (arriving) turns away from every body that ray would enter.
        if d_start is not None:
            d_start = turn_away(ctx.relevant, ctx.start.position_m, d_start, reach)
        if d_end is not None:
            d_end = turn_away(ctx.relevant, ctx.end.position_m, d_end, reach)
        # Knots: (tag, offset, local scale m, is a waypoint to pass exactly).
        knots: list[Knot] = [(START, s, max(float(np.linalg.norm(s)), rs), True)]
        for wp in ctx.waypoints:
            tag, off = ctx.local(wp.position_m)
            knots.append((tag, off, max(float(np.linalg.norm(wp.offset_m)), wp.node_radius_m), True))
        knots.append((END, e, max(float(np.linalg.norm(e)), re), True))
        smooth = len(ctx.waypoints) > 0
        idx = ctx.relevant
        # Variant (``graded_small_ends``): a radial end at a tiny node (a probe, a surface site)
        # graded even without interior knots. One cubic piece from a 5 m handle to a 1e12 m chord
        # bends within metres, which can take the camera back through the node (a 3 m probe left
        # towards Pluto: the camera passed 0.8 m inside it, the probe's size changing at 270 per
        # s); the build tries both and keeps the one whose solved duration is shorter.
        tiny = ctx.graded_small_ends and has_small_radial_end(ctx)
        # ... and the radial leave and arrival then bend onto the chord within the scale of the
        # body beside each end (see _radial_run_m).
        runs = ((_radial_run_m(idx, ctx.start.position_m), _radial_run_m(idx, ctx.end.position_m)) if tiny
                else (math.inf, math.inf))
        start_w, end_w = ctx.start.position_m, ctx.end.position_m
        required = required_clearance_m(idx, ctx.clearance_factor, start_w, end_w)
        if ctx.rise and not smooth:
            # Fallback: climb straight up from the body beside each end before going anywhere.
            up_s = _rise_knot(ctx, start_w, required)
            up_e = _rise_knot(ctx, end_w, required)
            if up_s is not None:
                knots.insert(1, up_s[0])
                d_start = up_s[1] if d_start is not None else None
            if up_e is not None:
                knots.insert(len(knots) - 1, up_e[0])
                d_end = up_e[1] if d_end is not None else None
        if ctx.around and not smooth:
            # Fallback: knots on an arc around the body the straight way passes deepest into.
            knots[1:1] = _around_knots(ctx, required)
        inside = ends_inside(idx, start_w, end_w)

        def make(items: list[Knot]) -> Callable[[np.ndarray], np.ndarray]:
            scales = np.array([k[2] for k in items])
            if smooth:
                return lambda pts: _c2_scipy(pts, d_start, d_end)
            return lambda pts: _c2_controls(pts, d_start, d_end, (scales[0], scales[-1]))

        repairs: list[str] = []
        violations: list[Violation] = []
        lower, body = np.inf, -1
        for attempt in range(MAX_REPAIRS + 1):
            if smooth or (len(knots) == 2 and not tiny):
                # Two knots: one Hermite piece, C2 trivially (no interior knot to bend through).
                flown, owner = knots, np.arange(len(knots) - 1)
            else:
                flown, owner = _graded(knots, ctx.node_delta_m, d_start, d_end, runs)
            to_controls = make(flown)
            pts = TaggedPoints.build([(k[0], k[1]) for k in flown], ctx.node_delta_m)
            controls_w = to_controls(pts.in_frame(START)) + ctx.start.node_position_m
            violations, lower, body = spline_check(idx, controls_w, required, inside)
            if not violations or attempt == MAX_REPAIRS:
                break
            v = min(violations, key=lambda x: x.clearance_m - x.required_m)
            knots.insert(int(owner[v.piece]) + 1, self._avoid_knot(ctx, controls_w[v.piece], v, required))
            repairs.append(f"knot beside {idx.nodes[v.body].id} "
                           f"(clearance {v.clearance_m:.4g} m < {v.required_m:.4g} m on piece {v.piece})")
        waypoint_mask = np.array([k[3] for k in flown])
        orientation: OrientationModel
        if smooth:
            orientation = SplineOrientation(ctx.start.rotation, ctx.end.rotation,
                                            tuple(wp.rotation for wp in ctx.waypoints),
                                            ctx.roll_removal, ctx.start.roll_reference, ctx.end.roll_reference)
        else:
            orientation = ComfortOrientation(ctx.node_delta_m, ctx.start.rotation, ctx.end.rotation,
                                             ctx.roll_removal, ctx.start.roll_reference,
                                             ctx.end.roll_reference, _big_body_offset(ctx))
        clearance = {"proved_min_clearance_m": float(lower),
                     "proved_min_clearance_body": idx.nodes[body].id if body >= 0 else None,
                     "unrepaired": [f"{idx.nodes[v.body].id}: {v.clearance_m:.4g} m < {v.required_m:.4g} m"
                                    for v in violations],
                     "clearance_factor": ctx.clearance_factor}
        return CurveGeometry(pts, to_controls, orientation, np.ones(len(pts), dtype=bool),
                             perceived_speed=True, repairs=tuple(repairs), clearance=clearance,
                             waypoint_mask=waypoint_mask, bearing_paced=not smooth)

    @staticmethod
    def _avoid_knot(ctx: CurveContext, ctrl: np.ndarray, v: Violation, required: np.ndarray) -> Knot:
        idx = ctx.relevant
        c = idx.positions_m[v.body]
        r = float(idx.radii_m[v.body])
        w = bernstein(np.array([v.u]))[0]
        x = w @ ctrl
        tangent = normalize(3.0 * ((1 - v.u) ** 2 * (ctrl[1] - ctrl[0]) + 2 * v.u * (1 - v.u) * (ctrl[2] - ctrl[1])
                                   + v.u ** 2 * (ctrl[3] - ctrl[2])))
        away = x - c
        away = away - np.dot(away, tangent) * tangent
        if np.linalg.norm(away) < 1e-6 * r:
            # Straight at the centre: go round sideways (level with the roll reference), not over
            # the pole, so the camera does not roll over the top.
            away = np.cross(tangent, ctx.start.roll_reference)
            if np.linalg.norm(away) < 1e-9:
                away = any_perpendicular(tangent)
        ends = np.array([ctx.start.position_m, ctx.end.position_m])
        over = bool(np.all(np.linalg.norm(ends - c, axis=1) < SAME_BODY_FACTOR * r))
        factor = LOW_AVOID_HEIGHT_FACTOR if over else AVOID_HEIGHT_FACTOR
        height = r * (1.0 + factor) + 2.0 * float(required[v.body])
        point = c + normalize(away) * height
        tag, off = ctx.local(point)
        return (tag, off, height, False)


def has_small_radial_end(ctx: CurveContext) -> bool:
    """Whether a single flight (no waypoints) leaves or arrives radially at a node tiny against
    the flight (local scale under ``RADIAL_GRADING_RATIO`` of the distance), or radially on the
    side of its node that faces away from the other end, or leaves or arrives along a chord that
    grazes the body beside it (:func:`grazing_chord_end`): then the ``graded_small_ends`` variant
    differs from the plain construction.

    The second case, at a node that is not a collision body (a spacecraft, a probe, a surface
    site: no clearance check sees it): one cubic piece from a radial handle a node's size long to
    a chord the other way bends back through the node (a 4.7 m probe 18 km over Phobos, the camera
    on its far side from Phobos, flew to Phobos's default view: the camera passed 0.92 m inside
    the probe, its size changing at 68 per s for 0.6 allowed; the graded leave: 3.03 x the
    default duration).
    """
    if ctx.waypoints:
        return False
    chord = ctx.end.position_m - ctx.start.position_m
    reach = float(np.linalg.norm(chord))
    for wp, outward in ((ctx.start, 1.0), (ctx.end, -1.0)):
        off = float(np.linalg.norm(wp.offset_m))
        if not 0.0 < off < RADIAL_FACTOR * wp.node_radius_m:
            continue
        if max(off, wp.node_radius_m) < RADIAL_GRADING_RATIO * reach:
            return True
        if outward * float(np.dot(wp.offset_m, chord)) < 0.0 and not _is_body(ctx.relevant, wp):
            return True
    return grazing_chord_end(ctx, True) is not None or grazing_chord_end(ctx, False) is not None


def grazing_chord_end(ctx: CurveContext, start: bool) -> np.ndarray | None:
    """For a single flight's end that does not leave (arrive) radially, is tiny against the flight
    and lies low over a body (within ``SAME_BODY_FACTOR`` of its radii) along a chord that climbs
    less than ``TURN_CLIMB_DEG`` off that body's horizon: the chord's direction turned to climb
    (:func:`climb_away`; outward from the end, unit). Else None.

    Along the chord, a target near the horizon, the camera skimmed the surface: a 2.9 m probe
    95 m over the Moon, the camera 47 m from it, to Callisto flew 100 km at 100-1,000 m (the height
    growing as the square of the distance), the perceived distance of that skim took 80 % of the
    flight, and the climb that followed broke the size-change limit at the 6 x cap."""
    if ctx.waypoints:
        return None
    wp = ctx.start if start else ctx.end
    chord = ctx.end.position_m - ctx.start.position_m
    reach = float(np.linalg.norm(chord))
    off = float(np.linalg.norm(wp.offset_m))
    if reach <= 0.0 or off < RADIAL_FACTOR * wp.node_radius_m or off >= RADIAL_GRADING_RATIO * reach:
        return None
    d = (chord if start else -chord) / reach
    climbed = climb_away(ctx.relevant, wp.position_m, d)
    return None if climbed is d else climbed


def _is_body(idx: RelevantIndex, wp: Waypoint) -> bool:
    """Whether the node of ``wp`` is one of the collision bodies of ``idx``."""
    near = idx.near_point(wp.node_position_m, 0.0) if len(idx) else np.empty(0, dtype=int)
    return any(idx.nodes[int(i)].id == wp.node_id for i in near)


def _radial_run_m(idx: RelevantIndex, point_m: np.ndarray) -> float:
    """How far (m) a radial leave from (arrival at) ``point_m`` runs before it bends onto the
    chord: the distance to the centre of the body whose surface is nearest (inf with none).

    Running farther (a sixth of a 1e12 m chord) bent the curve out in deep space, where the
    perceived speed is high, and the far target's bearing swept the view at up to 50 deg/s;
    bending within the body's own scale happens where the camera is slow and the far target's
    bearing hardly moves.
    """
    if not len(idx):
        return math.inf
    i, _ = idx.nearest_surface(point_m)
    if i < 0:
        return math.inf
    return float(np.linalg.norm(np.asarray(point_m, float) - idx.positions_m[i]))


AROUND_STEP_DEG = 30.0       # the arc of the "waypoints around the body" fallback: a knot every this many degrees


def _around_knots(ctx: CurveContext, required: np.ndarray) -> list[Knot]:
    """Knots on an arc around the body the straight way from start to end passes deepest into
    (relative to its radius; ends inside a body excluded), at ``AVOID_HEIGHT_FACTOR`` radii (plus
    twice the required clearance) above its surface, one every ``AROUND_STEP_DEG`` of the arc
    from the start's direction to the end's as seen from the body's centre (round the side of
    the roll reference when they are opposite). Empty when the way passes no body."""
    idx = ctx.relevant
    a, b = ctx.start.position_m, ctx.end.position_m
    ab = b - a
    span = float(np.dot(ab, ab))
    best, best_i = math.inf, -1
    for i in idx.near_segment(a, b, radius_factor=1.0 + AVOID_HEIGHT_FACTOR):
        c, r = idx.positions_m[i], float(idx.radii_m[i])
        if min(float(np.linalg.norm(a - c)), float(np.linalg.norm(b - c))) <= r:
            continue
        u = min(max(float(np.dot(c - a, ab)) / span, 0.0), 1.0) if span > 0.0 else 0.0
        depth = float(np.linalg.norm(a + u * ab - c)) / r
        if depth < best:
            best, best_i = depth, int(i)
    if best_i < 0:
        return []
    c, r = idx.positions_m[best_i], float(idx.radii_m[best_i])
    height = r * (1.0 + AVOID_HEIGHT_FACTOR) + 2.0 * float(required[best_i])
    us, ue = normalize(a - c), normalize(b - c)
    axis = np.cross(us, ue)
    angle = math.atan2(float(np.linalg.norm(axis)), float(np.dot(us, ue)))
    if np.linalg.norm(axis) < 1e-9:
        axis = np.cross(us, ctx.start.roll_reference)
        if np.linalg.norm(axis) < 1e-9:
            axis = any_perpendicular(us)
    axis = normalize(axis)
    steps = max(2, math.ceil(math.degrees(angle) / AROUND_STEP_DEG))
    out: list[Knot] = []
    for j in range(1, steps):
        turn = Rotation.from_rotvec(axis * (angle * j / steps))
        tag, off = ctx.local(c + height * turn.apply(us))
        out.append((tag, off, height, False))
    return out


def _rise_knot(ctx: CurveContext, point_m: np.ndarray, required: np.ndarray) -> tuple[Knot, np.ndarray] | None:
    """(knot straight above ``point_m`` over the body whose surface is nearest, the outward
    normal there) when that body is within ``SAME_BODY_FACTOR`` radii; else None. The knot sits
    ``AVOID_HEIGHT_FACTOR`` radii (plus twice the required clearance) above the surface, or at the
    point's own height if that is higher."""
    idx = ctx.relevant
    if not len(idx):
        return None
    i, surface_m = idx.nearest_surface(point_m)
    if i < 0:
        return None
    c, r = idx.positions_m[i], float(idx.radii_m[i])
    dist = float(np.linalg.norm(point_m - c))
    if surface_m <= 0.0 or dist >= SAME_BODY_FACTOR * r:
        return None
    n = (point_m - c) / dist
    height = r + max(AVOID_HEIGHT_FACTOR * r + 2.0 * float(required[i]), surface_m)
    tag, off = ctx.local(c + n * height)
    return (tag, off, height, False), n


def climb_away(idx: RelevantIndex, point_m: np.ndarray, d: np.ndarray) -> np.ndarray:
    """``d`` (unit) from ``point_m`` turned to climb at least ``TURN_CLIMB_DEG`` above the horizon
    of the body whose surface is nearest, when ``point_m`` lies within ``SAME_BODY_FACTOR`` of its
    radii (azimuth kept). A leave direction that only grazes the body (it does not enter it, so
    :func:`turn_away` keeps it) skimmed the surface: a probe 100 m over Titan left level, the
    camera flew 25 km at 90 m, and the perceived distance of that skim took most of the flight,
    leaving the climb a tenth of the time (the surface receding at 2.7 per s for 0.7 allowed)."""
    d = np.asarray(d, float)
    p = np.asarray(point_m, float)
    if not len(idx):
        return d
    i, surface_m = idx.nearest_surface(p)
    if i < 0 or surface_m <= 0.0:
        return d
    rel = p - idx.positions_m[i]
    dist = float(np.linalg.norm(rel))
    if dist >= SAME_BODY_FACTOR * float(idx.radii_m[i]):
        return d
    n = rel / dist
    if float(np.dot(d, n)) >= math.sin(math.radians(TURN_CLIMB_DEG)):
        return d
    level = d - float(np.dot(d, n)) * n
    if np.linalg.norm(level) < 1e-6:
        level = any_perpendicular(n)
    return normalize(normalize(level) + math.tan(math.radians(TURN_CLIMB_DEG)) * n)


def turn_away(idx: RelevantIndex, point_m: np.ndarray, d: np.ndarray, reach_m: float, passes: int = 4) -> np.ndarray:
    """The leave (or arrive) direction ``d`` (unit) from ``point_m`` (world m), turned away from
    each body the ray ``point + x d`` (0 < x < ``reach_m``) would enter: along the body's
    horizon (``d`` with its downward part removed), climbing at ``TURN_CLIMB_DEG``.

    Its component along the body's outward normal at ``point_m`` is then positive, so a ray from
    outside the sphere never enters it (its distance to the centre only grows); and it keeps away
    from the small node ``d`` pointed away from (a mirror image of ``d`` would fly back through
    it). A body ``point_m`` lies inside, or one the ray only passes beside, leaves ``d`` as it
    is. A few passes cover a point between two bodies (the nearer is handled first).
    """
    d = np.asarray(d, float)
    p = np.asarray(point_m, float)
    if not len(idx):
        return d
    for _ in range(passes):
        cand = idx.near_segment(p, p + reach_m * d)
        best, best_n = np.inf, None
        for i in cand:
            c, r = idx.positions_m[i], float(idx.radii_m[i])
            rel = p - c
            dist = float(np.linalg.norm(rel))
            if dist <= r:
                continue                    # inside it: nothing a direction can do
            n = rel / dist
            along = float(np.dot(d, n))
            if along >= 0.0:
                continue                    # moving away from its centre: never enters
            # The ray's closest approach to the centre, and whether it lies within the reach.
            x = -float(np.dot(rel, d))
            closest = float(np.linalg.norm(rel + x * d))
            if closest > r or x <= 0.0:
                continue
            if dist - r < best:
                best, best_n = dist - r, n
        if best_n is None:
            return d
        level = d - float(np.dot(d, best_n)) * best_n
        if np.linalg.norm(level) < 1e-6:
            level = any_perpendicular(best_n)    # straight at the centre: any horizontal way
        d = normalize(normalize(level) + math.tan(math.radians(TURN_CLIMB_DEG)) * best_n)
    return d


def _big_body_offset(ctx: CurveContext) -> np.ndarray | None:
    """Centre of the largest relevant body the end node lies within ``PROXIMITY_FACTOR`` radii of
    (a surface site's planet, a moon's planet), as an offset from the end node (m); None if none."""
    idx = ctx.relevant
    centre = ctx.end.node_position_m
    i = idx.largest_near(centre, PROXIMITY_FACTOR, ctx.end.node_radius_m)
    return None if i is None else idx.positions_m[i] - centre
