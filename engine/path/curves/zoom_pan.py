"""``ZoomPan``: the optimal zoom-and-pan path of van Wijk & Nuij, embedded in 3D.

The model (van Wijk & Nuij, "Smooth and efficient zooming and panning", InfoVis 2003; TVCG 2004).
A view is a pan position ``u`` (m) and a zoom ``w`` (m, the size of what is seen). The perceived
distance of a change of view is

    dS = sqrt(rho^2 du^2 + dw^2 / rho^2) / w          (rho = sqrt 2: the zoom / pan trade-off)

In the coordinates ``(rho^2 u, w)`` this is the hyperbolic half-plane (scaled by 1 / rho), so the
shortest path between two views is a geodesic with the closed form (``u0 = 0``, ``u1`` the pan):

    b_i = (w1^2 - w0^2 + (-1)^i rho^4 u1^2) / (2 w_i rho^2 u1),   r_i = -asinh(b_i),   S = (r1 - r0) / rho
    w(s) = w0 cosh r0 / cosh(rho s + r0),   u(s) = w(s) sinh(rho s) / (rho^2 cosh r0)

(the last form equals ``w0/rho^2 (cosh r0 tanh(rho s + r0) - sinh r0)`` and keeps its digits when
``cosh r0`` is 1e20); the pan still to go is ``w(s) sinh(rho (S - s)) / (rho^2 cosh r1)`` by the
same formula from the end. Without a pan (``u1 ~ 0``) the geodesic is a pure zoom,
``w = w0 exp(+-rho s)``, ``S = |ln(w1 / w0)| / rho``. ``s`` is the perceived distance travelled.

The 3D embedding (as OptFlowCam, Piotrowski et al., CGF 2024, does for camera paths: the zoom is
the distance to what is looked at). The *focus* moves along the line from the start node's centre
to the end node's centre (``u`` along it); the camera stands back from the focus by ``w`` along a
direction ``m(s)``: the *lift* direction ``n`` (perpendicular to the line, see
:func:`lift_direction`) in the middle of the flight; over the first and last ``BLEND_S`` of ``s``
(at most ``BLEND_MAX_FRACTION`` of ``S`` each) ``m`` turns (smootherstep, great circle) from the
given start camera's direction to ``n`` and from ``n`` to the end camera's direction. The
distance to the focus is ``w(s)`` all the way, so the zoom is the optimal one; ``w0`` and ``w1``
are the given cameras' distances from their node centres, so the curve starts and ends exactly
on the waypoints.

Geometry: cubic Hermite pieces (as Bezier controls) with the analytic derivative ``dP/ds``, on
knots evenly spaced in ``s`` (``MAX_STEP_S`` at most): even in ``s`` is geometric in space near
both ends, where ``w`` grows as ``exp(rho s)``. C1 at every knot. Knots and their handles are
defined in the frame of the nearer end node (exact offsets near small nodes). The continuous curve
is checked against every relevant body (:mod:`engine.path.certify`); where it fails, the lift is
turned about the line (``LIFT_TURNS_DEG``, the body's other side) and the first clear one is
flown; violations left are reported in ``clearance["unrepaired"]``.

Speed: the engine's perceived speed (``ds/dt`` proportional to the distance to the nearest
visible surface). Orientation: :class:`ZoomPanOrientation`, the view on the focus, roll removed,
blended from / to the given end views over the same parts of ``s`` as the position.

Start and end on one node (no pan, the same zoom), or an instruction with waypoints, is not a
zoom-and-pan: the first is flown as ``Comfort``, the second is refused.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import numpy.typing as npt
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation

from domepilot.engine.camera import any_perpendicular, forward_of, look_at_rotation, normalize, slerp, up_of
from domepilot.engine.easing import smootherstep_with_slope
from domepilot.engine.frozen import freeze_arrays
from domepilot.engine.motion import ECLIPTIC_TO_ICRF
from domepilot.engine.path.bezier import END, START, TaggedPoints, pieces_from_bezier_points
from domepilot.engine.path.certify import Violation, ends_inside, required_clearance_m, spline_check
from domepilot.engine.path.curves.base import Curve, CurveContext, CurveGeometry, register_curve
from domepilot.engine.path.curves.comfort import Comfort
from domepilot.engine.path.orientation import (
    TWIST_SAMPLES,
    OrientationModel,
    PoleUp,
    ReferenceUp,
    great_circle,
    pole_up,
)
from domepilot.engine.path.waypoints import Waypoint
from domepilot.engine.rotation_models import ROTATION_MODELS

RHO = math.sqrt(2.0)          # zoom / pan trade-off (van Wijk & Nuij's user study: ~1.4)
PURE_ZOOM_RATIO = 1e-9        # a pan below this x the zoom is none (the closed form divides by u1)
BLEND_S = 2.0                 # perceived distance over which each end blends into the optimal path
BLEND_MAX_FRACTION = 0.3      # ... at most this share of S per end (short flights)
MAX_STEP_S = 0.1              # knot spacing in s (w changes by e^(0.14) = 1.15 x per piece at most)
MIN_PIECES = 24
SOLAR_SYSTEM_RADIUS_M = 1e15  # both end nodes within this of the Sun (6,700 au): a solar-system trip
SYSTEM_FACTOR = 10.0          # a node within this many radii of a planet belongs to its system
MIN_LIFT_SIN = math.sin(math.radians(10.0))  # a pole within 10 deg of the line gives no lift
ROLL_MARGIN_DEG = 20.0        # the lift keeps this far from the roll reference (looking straight
                              # along it leaves the roll-removed up vector undefined)
LIFT_TURNS_DEG = (0.0, 30.0, -30.0, 60.0, -60.0, 90.0, -90.0, 135.0, -135.0, 180.0)


# -- the model in (u, w) ------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class OptimalZoomPan:
    """The geodesic from view (0, ``w0_m``) to (``pan_m``, ``w1_m``) (m), parameter ``s`` in [0, S]."""

    pan_m: float
    w0_m: float
    w1_m: float
    rho: float = RHO

    def __post_init__(self) -> None:
        if not (self.w0_m > 0.0 and self.w1_m > 0.0 and self.pan_m >= 0.0):
            raise ValueError(f"zoom-pan needs w0, w1 > 0 and a pan >= 0, got "
                             f"w0={self.w0_m}, w1={self.w1_m}, pan={self.pan_m}")

    @property
    def pure_zoom(self) -> bool:
        return self.pan_m <= PURE_ZOOM_RATIO * max(self.w0_m, self.w1_m)

    @cached_property
    def r(self) -> tuple[float, float]:
        """(r0, r1) of the closed form (0, 0 for a pure zoom)."""
        if self.pure_zoom:
            return 0.0, 0.0
        rho2, u1 = self.rho ** 2, self.pan_m
        w0, w1 = self.w0_m, self.w1_m
        # Written in ratios: 1e22 m squared stays far from overflow, and no digits are lost.
        q0, q1 = w1 / w0, w0 / w1
        b0 = (q0 * q0 - 1.0 + rho2 * rho2 * (u1 / w0) ** 2) / (2.0 * rho2 * (u1 / w0))
        b1 = (1.0 - q1 * q1 - rho2 * rho2 * (u1 / w1) ** 2) / (2.0 * rho2 * (u1 / w1))
        # ln(-b + sqrt(b^2 + 1)) = -asinh(b), exact for both signs of b.
        return float(-np.arcsinh(b0)), float(-np.arcsinh(b1))

    @cached_property
    def length(self) -> float:
        """S: the perceived distance of the whole change of view."""
        if self.pure_zoom:
            return abs(math.log(self.w1_m / self.w0_m)) / self.rho
        r0, r1 = self.r
        return (r1 - r0) / self.rho

    def _sigma(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(rho s + r0 from the start, r1 - rho (S - s) from the end): the same angle, each exact
        on its own half."""
        r0, r1 = self.r
        s = np.asarray(s, float)
        return self.rho * s + r0, r1 - self.rho * (self.length - s)

    def w(self, s: np.ndarray) -> np.ndarray:
        """Zoom w(s) (m)."""
        s = np.asarray(s, float)
        if self.pure_zoom:
            k = math.copysign(1.0, math.log(self.w1_m / self.w0_m)) if self.w1_m != self.w0_m else 0.0
            return np.where(s <= 0.5 * self.length, self.w0_m * np.exp(k * self.rho * s),
                            self.w1_m * np.exp(-k * self.rho * (self.length - s)))
        a, b = self._sigma(s)
        r0, r1 = self.r
        width: np.ndarray = np.where(s <= 0.5 * self.length, self.w0_m * np.cosh(r0) / np.cosh(a),
                                     self.w1_m * np.cosh(r1) / np.cosh(b))
        return width

    def pan(self, s: np.ndarray) -> np.ndarray:
        """Pan u(s) from the start (m)."""
        s = np.asarray(s, float)
        if self.pure_zoom:
            return self.pan_m * s / self.length if self.length > 0 else np.zeros_like(s)
        result: np.ndarray = self.w(s) * np.sinh(self.rho * s) / (self.rho ** 2 * np.cosh(self.r[0]))
        return result

    def remaining(self, s: np.ndarray) -> np.ndarray:
        """Pan still to go, u1 - u(s) (m), computed from the end (exact near it)."""
        s = np.asarray(s, float)
        if self.pure_zoom:
            return self.pan_m * (self.length - s) / self.length if self.length > 0 else np.zeros_like(s)
        result: np.ndarray = self.w(s) * np.sinh(self.rho * (self.length - s)) / (self.rho ** 2 * np.cosh(self.r[1]))
        return result

    def dw_ds(self, s: np.ndarray) -> np.ndarray:
        s = np.asarray(s, float)
        if self.pure_zoom:
            k = math.copysign(1.0, math.log(self.w1_m / self.w0_m)) if self.w1_m != self.w0_m else 0.0
            return k * self.rho * self.w(s)
        a, b = self._sigma(s)
        return -self.rho * self.w(s) * np.tanh(np.where(s <= 0.5 * self.length, a, b))

    def du_ds(self, s: np.ndarray) -> np.ndarray:
        s = np.asarray(s, float)
        if self.pure_zoom:
            return np.full_like(s, self.pan_m / self.length if self.length > 0 else 0.0)
        a, b = self._sigma(s)
        return self.w(s) / (self.rho * np.cosh(np.where(s <= 0.5 * self.length, a, b)))


def perceived_length(u_m: np.ndarray, w_m: np.ndarray, rho: float = RHO) -> float:
    """The van Wijk distance of a sampled path (u, w) (m): sum of sqrt(rho^2 du^2 + dw^2/rho^2) / w,
    each step with the geometric mean of its two zooms (exact for a pure zoom)."""
    du, dw = np.diff(u_m), np.diff(w_m)
    w_mid = np.sqrt(w_m[:-1] * w_m[1:])
    return float(np.sum(np.sqrt(rho * rho * du * du + dw * dw / (rho * rho)) / w_mid))


# -- blending at the ends -----------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class EndBlend:
    """Weights of the optimal path near the ends: 0 at the end, 1 from ``span_s`` in (smootherstep)."""

    length_s: float
    span_s: float

    @classmethod
    def for_length(cls, length_s: float) -> EndBlend:
        return cls(length_s, max(min(BLEND_S, BLEND_MAX_FRACTION * length_s), 1e-12))

    def start(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(weight, d weight / ds) of the optimal path over the given start direction."""
        v, dv = smootherstep_with_slope(np.asarray(s, float) / self.span_s)
        return v, dv / self.span_s

    def end(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(weight, d weight / ds) of the optimal path over the given end direction."""
        v, dv = smootherstep_with_slope((self.length_s - np.asarray(s, float)) / self.span_s)
        return v, -dv / self.span_s


def _turn_axis(a: np.ndarray, b: np.ndarray, fallback: np.ndarray) -> tuple[np.ndarray, float]:
    """(unit axis, angle rad) of the shortest rotation taking unit ``a`` to unit ``b``; about
    ``fallback`` (made perpendicular to ``a``) where they are opposite."""
    c = np.cross(a, b)
    sin, cos = float(np.linalg.norm(c)), float(np.dot(a, b))
    angle = math.atan2(sin, cos)
    if sin > 1e-9:
        return c / sin, angle
    axis = fallback - np.dot(fallback, a) * a
    if np.linalg.norm(axis) < 1e-9:
        axis = any_perpendicular(a)
    return normalize(axis), angle


def _swing(d_from: np.ndarray, d_to: np.ndarray, weight: np.ndarray, dweight: np.ndarray,
           fallback: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Directions turned ``weight`` of the way from ``d_from`` to ``d_to`` (great circle), and
    their derivative for ``dweight``."""
    axis, angle = _turn_axis(d_from, d_to, fallback)
    m = Rotation.from_rotvec(np.outer(weight * angle, axis)).apply(d_from)
    m = np.atleast_2d(m)
    return m, angle * dweight[:, None] * np.cross(axis, m)


# -- the lift direction -------------------------------------------------------------------------

def _ecliptic_north() -> np.ndarray:
    result: np.ndarray = ECLIPTIC_TO_ICRF.apply([0.0, 0.0, 1.0])
    return result


def _pole(body_id: str) -> np.ndarray | None:
    """The body's IAU north pole (ICRF, unit) at J2000; None without a rotation model. The poles
    drift by less than 0.01 deg per year: the epoch does not matter for an overview."""
    model = ROTATION_MODELS.get(body_id)
    if model is None:
        return None
    a_deg, d_deg, _ = model.angles_deg(np.array(0.0))
    a, d = math.radians(float(a_deg)), math.radians(float(d_deg))
    return np.array([math.cos(d) * math.cos(a), math.cos(d) * math.sin(a), math.sin(d)])


def _system(ctx: CurveContext, wp: Waypoint) -> str | None:
    """The planet (or 'Sun') a waypoint's node belongs to: a planet itself, a moon's parent, or the
    planet a spacecraft / site lies within ``SYSTEM_FACTOR`` radii of; None elsewhere."""
    idx = ctx.relevant
    by_id = {n.id: i for i, n in enumerate(idx.nodes)}
    i = by_id.get(wp.node_id)
    if i is None and len(idx):
        d = np.linalg.norm(idx.positions_m - wp.node_position_m, axis=1)
        near = np.flatnonzero(d < SYSTEM_FACTOR * idx.radii_m)
        if len(near):
            i = int(near[np.argmax(idx.radii_m[near])])
    if i is None:
        return None
    node = idx.nodes[i]
    kind = getattr(node, "kind", "")
    if kind == "moon":
        return getattr(node, "parent", None)
    if kind in ("planet", "dwarf_planet") or node.id == "Sun":
        return node.id
    return None


def _in_solar_system(ctx: CurveContext) -> bool:
    idx = ctx.relevant
    sun = [i for i, n in enumerate(idx.nodes) if n.id == "Sun"]
    if not sun:
        return False
    c = idx.positions_m[sun[0]]
    return all(float(np.linalg.norm(wp.node_position_m - c)) < SOLAR_SYSTEM_RADIUS_M
               for wp in (ctx.start, ctx.end))


def lift_direction(ctx: CurveContext) -> tuple[np.ndarray, str]:
    """(unit lift direction perpendicular to the node line (world), the rule that chose it).

    Overviews from above the orbital plane (thesis sec. 4.3): two nodes of one planet's system
    (its moons, the planet itself, a site or spacecraft by it): that planet's north pole; two
    nodes of the solar system: the ecliptic north; else, or where that pole lies within 10 deg of
    the line, the side of the line the start camera is on. The lift is then turned about the line
    until it is ``ROLL_MARGIN_DEG`` away from the start's roll reference (looking straight along
    the reference leaves the roll undefined), towards the start camera's side.
    """
    delta = ctx.node_delta_m
    e = normalize(delta)
    sys_a, sys_b = _system(ctx, ctx.start), _system(ctx, ctx.end)
    pole, rule = None, "start side"
    if sys_a is not None and sys_a == sys_b and sys_a != "Sun":
        pole = _pole(sys_a)
        rule = f"{sys_a} north pole"
    if pole is None and _in_solar_system(ctx):
        pole, rule = _ecliptic_north(), "ecliptic north"
    side = ctx.start.offset_m - np.dot(ctx.start.offset_m, e) * e
    if np.linalg.norm(side) < 1e-9 * max(float(np.linalg.norm(ctx.start.offset_m)), 1e-300):
        side = ctx.start.up - np.dot(ctx.start.up, e) * e
    if np.linalg.norm(side) < 1e-9:
        side = any_perpendicular(e)
    side = normalize(side)
    if pole is not None:
        perp = pole - np.dot(pole, e) * e
        if np.linalg.norm(perp) >= MIN_LIFT_SIN:
            lift = normalize(perp)
        else:
            lift, rule = side, "start side (pole along the line)"
    else:
        lift = side
    return _away_from_reference(lift, e, ctx.start.roll_reference, side), rule


def _away_from_reference(lift: np.ndarray, e: np.ndarray, ref: np.ndarray, side: np.ndarray) -> np.ndarray:
    """``lift`` turned about ``e`` by the least angle that puts it ``ROLL_MARGIN_DEG`` from the
    line of ``ref`` (either way along it), turning towards ``side``."""
    ref = normalize(ref)
    limit = math.cos(math.radians(ROLL_MARGIN_DEG))
    if abs(float(np.dot(lift, ref))) <= limit:
        return lift
    other = np.cross(e, lift)
    sign = 1.0 if np.dot(other, side) >= 0 else -1.0
    for deg in np.arange(1.0, 181.0, 1.0):
        a = math.radians(sign * deg)
        cand = math.cos(a) * lift + math.sin(a) * other
        if abs(float(np.dot(cand, ref))) <= limit:
            return cand
    return lift


# -- orientation --------------------------------------------------------------------------------

class ZoomPanOrientation(OrientationModel):
    """Look at the focus ``u(s)`` on the node line, roll removed; blended from the start view and
    into the end view with the position's end weights. ``s`` is found from the camera's position
    itself (nearest knot, then Newton on its Hermite piece, whose parameter is linear in ``s``),
    so the view is on the focus of exactly the point flown, in the frame of the nearer node; a
    table of ``s`` over time (257 instants) put the focus 1e-3 of the zoom off where the
    perceived speed rushes the middle, a view jitter of 20 deg/s^2 (Sun -> Pluto). Positions are
    a function of t / T, so the view's rates still scale as 1/T and the duration can be solved
    for the profile's limits; the roll reference turns with the time fraction (``by_time``)."""

    by_time = True
    prepare_samples = TWIST_SAMPLES

    def __init__(self, model: OptimalZoomPan, line: np.ndarray, blend: EndBlend, knots_s: np.ndarray,
                 controls: tuple[np.ndarray, np.ndarray], r_start: Rotation, r_end: Rotation,
                 roll_removal: bool = True, start_up: np.ndarray | None = None,
                 end_up: np.ndarray | None = None) -> None:
        self.model, self.line, self.blend = model, np.asarray(line, float), blend
        self.knots_s = np.asarray(knots_s, float)
        self.controls = controls          # Bezier controls (k, 4, 3) in the start and end frames
        self._knots = tuple(np.vstack([c[:, 0], c[-1:, 3]]) for c in controls)   # (k + 1, 3) each
        self._steps_s = np.diff(self.knots_s)
        self.r_start, self.r_end = r_start, r_end
        self.f0, self.f1 = forward_of(r_start), forward_of(r_end)
        self.roll_removal = roll_removal
        self.reference = ReferenceUp.between(r_start, r_end, 0.0, start_up, end_up)
        self._pole_up: PoleUp | None = None      # the up near the poles, from prepare

    @cached_property
    def _trees(self) -> tuple[cKDTree, ...]:
        return tuple(cKDTree(k) for k in self._knots)

    def s_from_positions(self, offsets_m: np.ndarray, frames: np.ndarray) -> np.ndarray:
        """s of camera positions on the curve (offsets (n, 3) from the node of ``frames``)."""
        p = np.asarray(offsets_m, float).reshape(-1, 3)
        frames = np.broadcast_to(np.asarray(frames, int), (len(p),))
        out = np.empty(len(p))
        h = self._steps_s
        for f in (START, END):
            sel = np.flatnonzero(frames == f)
            if not len(sel):
                continue
            c, knots = self.controls[f], self._knots[f]
            q = p[sel]
            _, k = self._trees[f].query(q)
            # The piece on the side of the nearest knot the point lies on, then Newton on |B(t) - p|^2.
            after = np.einsum("ij,ij->i", q - knots[k], c[np.minimum(k, len(c) - 1), 1] - knots[k]) > 0
            piece = np.clip(np.where(after, k, k - 1), 0, len(c) - 1)
            t = np.where(piece == k, 0.0, 1.0)
            cc_all = c[piece]
            # Newton per point until its step is below 1e-15 of the piece (it then only toggles
            # the last bits; 4-5 steps instead of 8). Each point's iterations depend on that
            # point alone, so one instant gives the same bits as a batch.
            live = np.arange(len(q))
            for _ in range(8):
                tl, cc, ql = t[live], cc_all[live], q[live]
                v = 1.0 - tl
                b = (v ** 3)[:, None] * cc[:, 0] + (3 * tl * v * v)[:, None] * cc[:, 1] \
                    + (3 * tl * tl * v)[:, None] * cc[:, 2] + (tl ** 3)[:, None] * cc[:, 3]
                d1 = 3 * ((v * v)[:, None] * (cc[:, 1] - cc[:, 0]) + (2 * tl * v)[:, None] * (cc[:, 2] - cc[:, 1])
                          + (tl * tl)[:, None] * (cc[:, 3] - cc[:, 2]))
                d2 = 6 * (v[:, None] * (cc[:, 2] - 2 * cc[:, 1] + cc[:, 0])
                          + tl[:, None] * (cc[:, 3] - 2 * cc[:, 2] + cc[:, 1]))
                r = b - ql
                num = np.einsum("ij,ij->i", r, d1)
                den = np.einsum("ij,ij->i", d1, d1) + np.einsum("ij,ij->i", r, d2)
                tn = np.clip(tl - num / np.where(np.abs(den) > 0, den, 1.0), 0.0, 1.0)
                t[live] = tn
                live = live[np.abs(tn - tl) > 1e-15]
                if not len(live):
                    break
            out[sel] = self.knots_s[piece] + t * h[piece]
        return out

    def focus(self, s: np.ndarray, frame: np.ndarray) -> np.ndarray:
        """The focus (n, 3) as an offset from the node of ``frame`` (world axes, m)."""
        frame = np.asarray(frame, int)
        along = np.where(frame == START, self.model.pan(s), -self.model.remaining(s))
        result: np.ndarray = along[:, None] * self.line[None, :]
        return result

    def forward(self, tau: np.ndarray, offsets_m: np.ndarray, frame: np.ndarray) -> np.ndarray:
        tau = np.atleast_1d(np.asarray(tau, float))
        frame = np.broadcast_to(np.asarray(frame, int), tau.shape)
        p = np.asarray(offsets_m, float).reshape(-1, 3)
        s = self.s_from_positions(p, frame)
        look = normalize(self.focus(s, frame) - p)
        w0, _ = self.blend.start(s)
        w1, _ = self.blend.end(s)
        fwd = great_circle(np.broadcast_to(self.f0, look.shape), look, w0)
        return great_circle(np.broadcast_to(self.f1, look.shape), fwd, w1)

    def prepare(self, taus: np.ndarray, offsets_m: np.ndarray, frames: np.ndarray) -> None:
        """Tabulate the up near the poles along the flight (orientation.pole_up), so the image
        does not spin where the view passes near the roll reference's pole."""
        self._pole_up = None
        if self.roll_removal:
            taus = np.asarray(taus, float)
            fwd = self.forward(taus, offsets_m, frames)
            self._pole_up = pole_up(taus, fwd, np.broadcast_to(self.reference.at(taus), fwd.shape))

    def rotation(self, f: npt.ArrayLike, offsets_m: np.ndarray, frame: np.ndarray) -> Rotation:
        tau = np.atleast_1d(np.asarray(f, float))
        fwd = self.forward(tau, offsets_m, frame)
        if not self.roll_removal:
            return look_at_rotation(fwd, up_of(slerp(self.r_start, self.r_end, np.clip(tau, 0.0, 1.0))))
        up = np.broadcast_to(self.reference.at(tau), fwd.shape)
        if self._pole_up is not None:
            up = self._pole_up.at(tau, fwd, up)
        return look_at_rotation(fwd, up)


# -- the curve ----------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class _Flight:
    """One candidate geometry: knots s, Bezier chain points (tag, offset), controls per frame."""

    knots_s: np.ndarray
    points: TaggedPoints
    knot_mask: np.ndarray
    controls: tuple[np.ndarray, np.ndarray]

    def __post_init__(self) -> None:
        freeze_arrays(self)


def _flight(ctx: CurveContext, model: OptimalZoomPan, blend: EndBlend, lift: np.ndarray) -> _Flight:
    e = normalize(ctx.node_delta_m)
    S = model.length
    n_pieces = max(MIN_PIECES, int(math.ceil(S / MAX_STEP_S)))
    s = np.linspace(0.0, S, n_pieces + 1)
    d0, d1 = normalize(ctx.start.offset_m), normalize(ctx.end.offset_m)
    m = np.broadcast_to(lift, (len(s), 3)).copy()
    dm = np.zeros((len(s), 3))
    b0, db0 = blend.start(s)
    b1, db1 = blend.end(s)
    first, last = b0 < 1.0, b1 < 1.0
    # Where the given end direction is opposite the lift, swing round the line's side (about e).
    if np.any(first):
        m[first], dm[first] = _swing(d0, lift, b0[first], db0[first], e)
    if np.any(last):
        m[last], dm[last] = _swing(d1, lift, b1[last], db1[last], e)
    w, dw, du = model.w(s), model.dw_ds(s), model.du_ds(s)
    off_s = model.pan(s)[:, None] * e + w[:, None] * m
    off_e = -model.remaining(s)[:, None] * e + w[:, None] * m
    off_s[0], off_e[-1] = ctx.start.offset_m, ctx.end.offset_m
    off_e[0], off_s[-1] = ctx.start.offset_m - ctx.node_delta_m, ctx.end.offset_m + ctx.node_delta_m
    tangent = du[:, None] * e + dw[:, None] * m + w[:, None] * dm        # dP/ds (m)
    h = S / n_pieces
    tags = np.where(np.linalg.norm(off_e, axis=1) < np.linalg.norm(off_s, axis=1), END, START)
    tags[0], tags[-1] = START, END
    own = np.where(tags[:, None] == START, off_s, off_e)
    items: list[tuple[int, np.ndarray]] = [(START, own[0])]
    for k in range(n_pieces):
        items.append((int(tags[k]), own[k] + tangent[k] * h / 3.0))
        items.append((int(tags[k + 1]), own[k + 1] - tangent[k + 1] * h / 3.0))
        items.append((int(tags[k + 1]), own[k + 1]))
    pts = TaggedPoints.build(items, ctx.node_delta_m)
    mask = np.zeros(len(items), dtype=bool)
    mask[::3] = True
    controls = (pieces_from_bezier_points(pts.in_frame(START)), pieces_from_bezier_points(pts.in_frame(END)))
    return _Flight(s, pts, mask, controls)


def zoom_pan_model(ctx: CurveContext, rho: float = RHO) -> OptimalZoomPan:
    """The (u, w) geodesic of a segment: pan = node distance, zooms = the cameras' distances from
    their node centres (m)."""
    return OptimalZoomPan(float(np.linalg.norm(ctx.node_delta_m)), float(np.linalg.norm(ctx.start.offset_m)),
                          float(np.linalg.norm(ctx.end.offset_m)), rho)


@register_curve
class ZoomPan(Curve):
    """van Wijk & Nuij's optimal zoom and pan between the two nodes, lifted above the orbital plane."""

    name = "ZoomPan"
    solve_duration = True
    proves_clearance = True

    def build(self, ctx: CurveContext) -> CurveGeometry:
        delta = ctx.node_delta_m
        w0, w1 = float(np.linalg.norm(ctx.start.offset_m)), float(np.linalg.norm(ctx.end.offset_m))
        same_node = (ctx.start.node_id == ctx.end.node_id
                     or float(np.linalg.norm(delta)) <= PURE_ZOOM_RATIO * max(w0, w1, 1e-300))
        if same_node or w0 <= 0.0 or w1 <= 0.0:
            # One node (or a camera at a node's centre): no line to pan along, nothing to zoom from.
            return Comfort().build(ctx)
        model = zoom_pan_model(ctx)
        blend = EndBlend.for_length(model.length)
        e = normalize(delta)
        base, rule = lift_direction(ctx)
        idx = ctx.relevant
        start_w, end_w = ctx.start.position_m, ctx.end.position_m
        required = required_clearance_m(idx, ctx.clearance_factor, start_w, end_w)
        inside = ends_inside(idx, start_w, end_w)
        repairs: list[str] = []
        best: tuple[float, _Flight, list[Violation], float, int, float] | None = None
        for turn in LIFT_TURNS_DEG:
            lift = Rotation.from_rotvec(math.radians(turn) * e).apply(base)
            flight = _flight(ctx, model, blend, lift)
            violations, lower, body = spline_check(idx, flight.controls[START] + ctx.start.node_position_m,
                                                   required, inside)
            worst = min((v.clearance_m - v.required_m for v in violations), default=0.0)
            if best is None or worst > best[0]:
                best = (worst, flight, violations, lower, body, turn)
            if not violations:
                break
            v = min(violations, key=lambda x: x.clearance_m - x.required_m)
            repairs.append(f"lift turned {turn:+.0f} deg about the line entered {idx.nodes[v.body].id} "
                           f"(clearance {v.clearance_m:.4g} m < {v.required_m:.4g} m on piece {v.piece})")
        assert best is not None     # LIFT_TURNS_DEG is not empty
        _, flight, violations, lower, body, turn = best
        if turn != 0.0 or repairs:
            repairs.append(f"flown with the lift turned {turn:+.0f} deg about the line ({rule})")
        orientation = ZoomPanOrientation(model, e, blend, flight.knots_s, flight.controls,
                                         ctx.start.rotation, ctx.end.rotation, ctx.roll_removal,
                                         ctx.start.roll_reference, ctx.end.roll_reference)
        clearance = {"proved_min_clearance_m": float(lower),
                     "proved_min_clearance_body": idx.nodes[body].id if body >= 0 else None,
                     "unrepaired": [f"{idx.nodes[v.body].id}: {v.clearance_m:.4g} m < {v.required_m:.4g} m"
                                    for v in violations],
                     "clearance_factor": ctx.clearance_factor,
                     "lift_rule": rule, "lift_turn_deg": float(turn),
                     "perceived_length_s": model.length}
        return CurveGeometry(flight.points, pieces_from_bezier_points, orientation, flight.knot_mask,
                             perceived_speed=True, repairs=tuple(repairs), clearance=clearance)
