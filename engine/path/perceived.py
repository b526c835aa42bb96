"""Perceived speed: the camera moves at a speed proportional to the distance to what it sees.

Mackinlay, Card & Robertson (1990, "Rapid controlled movement through a virtual 3D workspace")
move the viewpoint towards a target by a fixed fraction of the remaining distance per frame, so the
*apparent* motion is even while the metric speed spans orders of magnitude; Celestia's "goto" and
OpenSpace's path speed do a version of it. Here the rule is applied to the whole curve:

    ds/dt = k(t) * h(s),      h = effective distance to the nearest visible surface (m)

Define the perceived distance ``P(s) = integral ds / h``. Moving uniformly in ``P`` is moving at a
speed proportional to ``h``. The time warp ``P(t) = P_total * F(phi(t / T))`` (``F`` the C2
ease-in/cruise/ease-out fraction of :mod:`engine.path.speed`, ``phi`` the identity or a monotone
warp through waypoint times) meets the duration ``T`` exactly: ``P(0) = 0``, ``P(T) = P_total``,
whatever ``T`` is, so a requested duration is met by construction, never by clamping.

``h`` is a soft minimum over bodies of ``surface distance * (1 + THETA0 / angular radius)``: a body
counts fully while it looks large and fades out once it shrinks below about ``THETA0`` (a rock
seen as a dot does not slow the flight; Mackinlay's target distance is a surface the viewer sees),
but at most ``FADE_CAP`` times the surface distance, so that deep space is crossed fast but in
many frames, not in one. Between two points low over one body (``SAME_BODY_FACTOR``) the level
stretch, where ``h`` hardly changes and nothing looms, counts less (``LEVEL_WEIGHT``).
On a single ``Comfort`` flight ``h`` is also held to at most ``BEARING_RATE x d / sin a`` for
each point the view looks at (:func:`looked_at_m`; d its distance, a the angle between the travel
and the line to it), so a point passed sideways far beyond every surface (a bend round JWST 1e9 m
out, at ``FADE_CAP`` x the Earth's distance) does not sweep its bearing across the view faster
than a body seen large would (:func:`bearing_limited_m`).

Numerics: ``P`` is tabulated on a grid of arc lengths (geometric towards both ends, even in the
middle), the first half from the start and the second half *from the end* (remaining distance),
so that both ends keep full precision. ``y = ln(s + h(0))`` is nearly linear in ``P`` near an end
(``h ~ h(0) + s``); a monotone cubic Hermite (C1, exact slopes) of ``y(P)`` is the warp, so the speed is
continuous and the travelled distance never decreases.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
from scipy.interpolate import CubicHermiteSpline, PchipInterpolator
from scipy.special import logsumexp

from domepilot.engine import easing
from domepilot.engine.path.speed import TransferFunction
from domepilot.engine.path.waypoints import PROXIMITY_FACTOR, Waypoint

if TYPE_CHECKING:  # segment imports this module
    from domepilot.engine.path.segment import Segment
    from domepilot.engine.scene import Scene

FloatArray = npt.NDArray[np.float64]

THETA0_RAD = 0.002         # bodies smaller than ~0.1 degrees in angular radius fade out of h
EASE = 0.15                # time fraction of each ease ramp (in perceived distance the ramps are short)
LOW_EASE = 0.08            # ... between two points low over one body: the climb off the surface and the
                           # descent bind the size change all the way, and a long ramp only adds time
                           # (measured: Perseverance -> Curiosity 1.58 -> 1.48 x thesis; a global 0.08
                           # lengthens ISS -> Moon, which the view's angular speed binds, 1.38 -> 1.53 x)
FADE_CAP = 10.0            # ... but h never exceeds this x the nearest surface distance (no teleport)
SOFTMIN_POWER = 8.0        # soft minimum over bodies: smooth where the nearest body changes
GRID_GEOMETRIC = 90        # grid points per half, log-spaced from the end
GRID_EVEN = 40             # grid points per half, evenly spaced
_MIN_SURFACE_FRACTION = 1e-6
LEVEL_WEIGHT = 0.5         # over one big body: level flight (h barely changing) counts this much of its
                           # perceived distance, so the time goes to the climb and descent (size change)
SAME_BODY_FACTOR = 1.5     # "both ends over one body": each end within this many of its radii


def effective_distance_m(points_m: np.ndarray, centres_m: np.ndarray, radii_m: np.ndarray) -> np.ndarray:
    """h (n,) at points (n, 3): soft minimum of each body's size-weighted surface distance (m)."""
    p = np.asarray(points_m, float).reshape(-1, 3)
    if len(centres_m) == 0:
        return np.full(len(p), np.inf)
    d = np.linalg.norm(p[:, None, :] - centres_m[None, :, :], axis=2)          # (n, k)
    r = radii_m[None, :]
    surface = np.maximum(d - r, np.maximum(_MIN_SURFACE_FRACTION * r, 1e-3))
    theta = r / np.maximum(d, r)
    log_eff = np.log(surface) + np.minimum(np.log1p(THETA0_RAD / theta), np.log(FADE_CAP))
    h: FloatArray = np.exp(-logsumexp(-SOFTMIN_POWER * log_eff, axis=1) / SOFTMIN_POWER)
    return h


def _perceived_increments(s: np.ndarray, h: np.ndarray) -> np.ndarray:
    """Integral of ds / h over each grid interval with h linear in s (exact for that model)."""
    ds = np.diff(s)
    h0, h1 = h[:-1], h[1:]
    dh = h1 - h0
    ratio = np.divide(dh, h0, out=np.zeros_like(dh), where=h0 > 0)
    small = np.abs(ratio) < 1e-6
    safe = np.where(small, 1.0, dh)
    exact = ds * np.log(np.where(small, 1.0, h1 / h0)) / safe
    series = ds / h0 * (1.0 - 0.5 * ratio)
    return np.where(small, series, exact)


class _HalfTable:
    """One half of the warp: arc length from one end ``x`` (m) as a function of perceived distance."""

    def __init__(self, x: np.ndarray, h: np.ndarray) -> None:
        self.offset_m = float(h[0])
        p = np.concatenate([[0.0], np.cumsum(_perceived_increments(x, h))])
        # Cubic Hermite with the exact slopes dy/dP = h / (x + h0) (dP/ds = 1/h), so the speed
        # is the tabulated h at every grid point: PCHIP's estimated slopes differed by ~1 % on
        # the two sides of two grid points a few hundred metres apart, a step in the speed that
        # showed as an angular-acceleration peak growing with the sampling rate (Perseverance ->
        # Curiosity: 13 deg/s^2 at 30 fps, 30 at 480 fps). Each slope is capped at 3 x the
        # neighbouring secants (Fritsch-Carlson), so s(P) never runs backwards whatever h does
        # between grid points (a body fading out makes h grow like d^2).
        # Grid points that add no perceived distance are dropped (the spline needs rising knots).
        keep = np.concatenate([[True], np.diff(p) > 0.0])
        self.p, self.x, h = p[keep], x[keep], np.asarray(h, float)[keep]
        shifted_m = self.x + self.offset_m
        y = np.log(shifted_m)
        slope = h / shifted_m
        secant = np.diff(y) / np.diff(self.p)
        cap = 3.0 * np.minimum(np.concatenate([secant[:1], secant]), np.concatenate([secant, secant[-1:]]))
        self.spline = CubicHermiteSpline(self.p, y, np.minimum(slope, cap))
        self.dspline = self.spline.derivative()
        self.total = float(self.p[-1])

    def distance(self, p: np.ndarray) -> np.ndarray:
        """Arc length (m) from this end at perceived distance(s) ``p``; exactly 0 at 0."""
        x = np.exp(self.spline(p)) - self.offset_m
        return np.where(p <= 0.0, 0.0, np.maximum(x, 0.0))

    def rate(self, p: np.ndarray) -> np.ndarray:
        """d(arc length)/dP (m): the effective distance h the warp actually uses."""
        rate: FloatArray = np.exp(self.spline(p)) * self.dspline(p)
        return rate


class PerceivedDistance:
    """Perceived-distance tables of one segment (independent of its duration)."""

    def __init__(self, segment: Segment, bodies: tuple[np.ndarray, np.ndarray],
                 extra_s: np.ndarray | None = None) -> None:
        centres, radii = bodies
        length = segment.length_m
        self.length_m = length
        half = 0.5 * length
        def pos_s(s: FloatArray) -> FloatArray:
            return segment.position_at_distance_m(s, from_end=False)

        def pos_e(r: FloatArray) -> FloatArray:
            return segment.position_at_distance_m(r, from_end=True)

        h_start = float(effective_distance_m(pos_s(np.array([0.0])), centres, radii)[0])
        h_end = float(effective_distance_m(pos_e(np.array([0.0])), centres, radii)[0])
        extra = np.asarray(extra_s if extra_s is not None else [], float)
        self.level_weight = LEVEL_WEIGHT if _over_one_body(segment, centres, radii) else None
        self.ease = EASE if self.level_weight is None else LOW_EASE
        # Low over one body the view looks at its centre and the site rises over the horizon as
        # the camera comes down, which the size change paces already: only the centre counts.
        self.looks = (looked_at_m(segment.end, centres, radii, site=self.level_weight is None)
                      if segment.geometry.bearing_paced else [])
        self._forward = _HalfTable(*self._grid(pos_s, half, h_start, extra[extra <= half], centres, radii))
        self._back = _HalfTable(*self._grid(pos_e, length - half, h_end, (length - extra)[extra > half],
                                            centres, radii))
        self.total = self._forward.total + self._back.total
        self.half_p = self._forward.total

    def _grid(self, position: Callable[[FloatArray], FloatArray], span: float, h0: float, extra: FloatArray,
              centres: FloatArray, radii: FloatArray) -> tuple[FloatArray, FloatArray]:
        lo = min(max(h0, 1e-3) * 1e-3, 1e-3 * span)
        parts: list[npt.ArrayLike] = [[0.0], np.geomspace(lo, span, GRID_GEOMETRIC), np.linspace(0.0, span, GRID_EVEN), extra]
        # Waypoints sit near bodies too: the grid is geometric on both sides of each of them.
        around = np.geomspace(max(lo, 1e-9 * span), span, GRID_GEOMETRIC)
        for e in extra:
            parts += [e - around, e + around]
        x: FloatArray = np.unique(np.clip(np.concatenate(parts), 0.0, span))
        # A body passed close on the way (Earth at 8,000 km on a flight to the Moon from
        # Ganymede) is a dip in h far narrower than the grid's spacing there (1.6e8 m): the
        # warp never saw it, and the surface rushed past at 0.86 per s for 0.7 allowed. The grid
        # is geometric on both sides of every close approach too.
        flybys = _close_approaches(position, x, centres, radii)
        for e, gap in flybys:
            near = np.geomspace(max(1e-3 * gap, 1e-9 * span), span, GRID_GEOMETRIC)
            parts += [e - near, e + near]
        if flybys:
            x = np.unique(np.clip(np.concatenate(parts), 0.0, span))
        points = position(x)
        h = np.maximum(effective_distance_m(points, centres, radii), 1e-300)
        h = bearing_limited_m(h, points, x, self.looks)
        if self.level_weight is not None and len(x) > 2:
            # d ln h / dP = dh/ds: climbing or descending it is ~1 and the size change is the
            # perceived rate; flying level it is ~0 and nothing looms, so the level stretch is
            # flown faster, at most sqrt(1 + a^2) / a x; blended smoothly with the slope (a hard
            # switch left a peak of the view's angular acceleration over the top of the arc).
            slope = np.abs(np.gradient(h, x))
            a = self.level_weight
            h = h * np.sqrt(1.0 + a * a) / np.sqrt(np.minimum(slope, 1.0) ** 2 + a * a)
        return x, h

    def distances(self, p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(travelled m, remaining m, first-half mask) at perceived distance ``p`` (= total - q)."""
        first = p <= self.half_p
        s = np.empty_like(p)
        r = np.empty_like(p)
        if np.any(first):
            s[first] = self._forward.distance(p[first])
            r[first] = self.length_m - s[first]
        if np.any(~first):
            r[~first] = self._back.distance(q[~first])
            s[~first] = self.length_m - r[~first]
        return s, r, first

    def rate_m(self, p: np.ndarray, q: np.ndarray) -> np.ndarray:
        """ds/dP (m) at perceived distance ``p`` (= total - q)."""
        first = p <= self.half_p
        return np.where(first, self._forward.rate(np.minimum(p, self.half_p)),
                        self._back.rate(np.minimum(q, self._back.total)))

    def at_distance(self, s_m: np.ndarray) -> np.ndarray:
        """Perceived distance at arc lengths (m) on the grid (interpolated linearly in between)."""
        s = np.asarray(s_m, float)
        fwd = np.interp(s, self._forward.x, self._forward.p)
        back = self.total - np.interp(self.length_m - s, self._back.x, self._back.p)
        out: FloatArray = np.where(s <= 0.5 * self.length_m, fwd, back)
        return out


def looked_at_m(end: Waypoint, centres: FloatArray, radii: FloatArray,
                site: bool = True) -> list[tuple[FloatArray, FloatArray | None]]:
    """What the view looks at over the flight: (point, world m; the outward normal of the horizon
    it is seen above, or None where it is always in sight). The end node's centre; where the end
    node lies within ``PROXIMITY_FACTOR`` radii of a larger body of ``centres``, ``radii`` (a site
    on its planet, a moon by its planet) also that body's centre, which the ``Comfort`` view looks
    at over the middle of the flight, and the end node counts only while it is above the horizon
    of its tangent plane facing away from that body (hidden behind the planet, it is not seen),
    and not at all without ``site``."""
    node = np.asarray(end.node_position_m, float)
    if len(radii) == 0:
        return [(node, None)]
    d = np.linalg.norm(centres - node, axis=1)
    ok = (radii > end.node_radius_m) & (d < PROXIMITY_FACTOR * radii) & (d > 1e-6 * np.maximum(radii, 1.0))
    if not np.any(ok):
        return [(node, None)]
    k = int(np.argmax(np.where(ok, radii, -np.inf)))
    centre = np.asarray(centres[k], float)
    return [(centre, None), (node, (node - centre) / d[k])] if site else [(centre, None)]


def bearing_limited_m(h: FloatArray, points_m: FloatArray, x_m: FloatArray,
                      looks: list[tuple[FloatArray, FloatArray | None]]) -> FloatArray:
    """``h`` (m) at the curve points ``points_m`` (world m, at arc lengths ``x_m``), held by a soft
    minimum to at most ``BEARING_RATE`` x d / sin(a) for each looked-at point of ``looks``
    (:func:`looked_at_m`; d its distance, a the angle between the travel and the line to it):
    one unit of perceived distance turns its bearing by at most ``BEARING_RATE`` radians. A point
    with a horizon counts in full once the camera is ``HORIZON_SIN`` (a sine) above it, not at
    all below it, smoothly between."""
    if len(x_m) < 3:
        return h
    tangent = np.gradient(points_m, x_m, axis=0)
    tangent = tangent / np.maximum(np.linalg.norm(tangent, axis=1, keepdims=True), 1e-300)
    total = np.zeros(len(h))
    for look, normal in looks:
        to = look[None, :] - points_m
        d = np.maximum(np.linalg.norm(to, axis=1), 1e-300)
        side = np.linalg.norm(np.cross(tangent, to), axis=1)          # d sin(a)
        ratio = np.minimum(h * side / (BEARING_RATE * d * d), 1e30)
        if normal is not None:
            above = -(to @ normal) / d                                  # sine of the camera's elevation
            ratio = ratio * easing.smootherstep_array(above / HORIZON_SIN)
        total += ratio ** SOFTMIN_POWER
    out: FloatArray = h / (1.0 + total) ** (1.0 / SOFTMIN_POWER)
    return out


HORIZON_SIN = 0.1          # a looked-at site counts in full this far (a sine) above its horizon
BEARING_RATE = 0.5         # rad of a looked-at point's bearing per unit of perceived distance, at most: a
                           # body's centre passed sideways one radius above its surface (1 left three of
                           # five flights to JWST capped at 6 x; bench/flight_properties.py seed 2026, 99)
FLYBY_FACTOR = 30.0        # a body passed within this x the grid's spacing there gets its own grid
                           # (a dip in h wider than that is resolved already)
_REFINE_STEPS = 3
_REFINE_POINTS = 33


def _close_approaches(position: Callable[[FloatArray], FloatArray], x: FloatArray, centres: FloatArray,
                      radii: FloatArray) -> list[tuple[float, float]]:
    """(arc length m, surface distance m) of each interior closest approach to a body that the
    grid ``x`` (arc lengths from one end, m) resolves too coarsely: a local minimum of the
    distance to the body's centre whose surface distance is under ``FLYBY_FACTOR`` times the
    grid's spacing there, located to a thousandth of that spacing by repeated local sampling."""
    if len(radii) == 0 or len(x) < 3:
        return []
    d = np.linalg.norm(np.asarray(position(x), float)[:, None, :] - centres[None], axis=2)   # (n, k)
    out: list[tuple[float, float]] = []
    for k in range(len(radii)):
        dk = d[:, k]
        i = int(np.argmin(dk))
        if i == 0 or i == len(x) - 1:
            continue                        # nearest at the half's ends: the end grids cover it
        gap = float(dk[i] - radii[k])
        spacing = float(x[i + 1] - x[i - 1])
        if gap <= 0.0 or gap > FLYBY_FACTOR * spacing:
            continue
        lo, hi = float(x[i - 1]), float(x[i + 1])
        best = float(x[i])
        for _ in range(_REFINE_STEPS):
            xs = np.linspace(lo, hi, _REFINE_POINTS)
            dist = np.linalg.norm(np.asarray(position(xs), float) - centres[k], axis=1)
            j = int(np.argmin(dist))
            best, gap = float(xs[j]), float(dist[j] - radii[k])
            step = (hi - lo) / (_REFINE_POINTS - 1)
            lo, hi = best - step, best + step
        if gap > 0.0:
            out.append((best, gap))
    return out


def _over_one_body(segment: Segment, centres: np.ndarray, radii: np.ndarray) -> bool:
    """Both ends of ``segment`` within ``SAME_BODY_FACTOR`` radii of one body larger than both end
    nodes (two sites on a planet, a site and a low orbit)."""
    if len(radii) == 0:
        return False
    a = segment.start.node_position_m + segment.start.offset_m
    b = segment.end.node_position_m + segment.end.offset_m
    r = np.asarray(radii, float)
    big = r > max(segment.start.node_radius_m, segment.end.node_radius_m)
    near_a = np.linalg.norm(centres - a, axis=1) < SAME_BODY_FACTOR * r
    near_b = np.linalg.norm(centres - b, axis=1) < SAME_BODY_FACTOR * r
    return bool(np.any(big & near_a & near_b))


class PerceivedSpeedProfile:
    """Travelled distance along a segment at segment time t, with ds/dt proportional to h.

    Same interface as :class:`engine.path.speed.SpeedProfile`. ``warp`` (optional) maps the time
    fraction monotonically onto [0, 1] (waypoint times); the identity by default.
    """

    def __init__(self, table: PerceivedDistance, duration_s: float,
                 transfer: TransferFunction | None = None, warp: PchipInterpolator | None = None) -> None:
        self.table = table
        self.length_m = table.length_m
        self.duration_s = float(duration_s)
        self.transfer = transfer if transfer is not None else TransferFunction(table.ease)
        self.warp = warp

    def _phase(self, t_s: npt.ArrayLike) -> FloatArray:
        tau = np.clip(np.atleast_1d(np.asarray(t_s, float)) / self.duration_s, 0.0, 1.0)
        return tau if self.warp is None else np.clip(self.warp(tau), 0.0, 1.0)

    def progress(self, t_s: npt.ArrayLike) -> FloatArray:
        """Perceived progress P / P_total in [0, 1] at segment time(s) ``t_s``."""
        return self.transfer.fraction(self._phase(t_s))

    def _pq(self, t_s: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        phase = self._phase(t_s)
        tot = self.table.total
        return tot * self.transfer.fraction(phase), tot * self.transfer.remaining(phase)

    def distances_m(self, t_s: npt.ArrayLike) -> tuple[FloatArray, FloatArray, npt.NDArray[np.bool_]]:
        """(travelled, remaining, first-half mask) at segment time(s) ``t_s``."""
        p, q = self._pq(t_s)
        return self.table.distances(p, q)

    def distance_m(self, t_s: npt.ArrayLike) -> FloatArray:
        return self.distances_m(t_s)[0]

    def fraction(self, t_s: npt.ArrayLike) -> FloatArray:
        return self.distances_m(t_s)[0] / self.length_m

    def remaining_fraction(self, t_s: npt.ArrayLike) -> FloatArray:
        return self.distances_m(t_s)[1] / self.length_m

    def speed_m_s(self, t_s: npt.ArrayLike) -> FloatArray:
        """ds/dt (m/s) = ds/dP * dP/dt (dP/dt from the closed-form transfer function)."""
        t = np.atleast_1d(np.asarray(t_s, float))
        p, q = self._pq(t)
        tau = np.clip(t / self.duration_s, 0.0, 1.0)
        dphase = 1.0
        if self.warp is not None:
            dphase = self.warp.derivative()(tau)
        dp_dt: FloatArray = self.table.total * self.transfer.g(self._phase(t)) / self.transfer.total * dphase / self.duration_s
        return self.table.rate_m(p, q) * dp_dt

    @property
    def max_speed_m_s(self) -> float:
        t = np.linspace(0.0, self.duration_s, 2049)
        return float(np.max(self.speed_m_s(t)))

    def time_at_fraction(self, f: float) -> float:
        """Inverse of :meth:`fraction` (s) by bisection on the monotone warp."""
        f = min(max(float(f), 0.0), 1.0)
        lo, hi = 0.0, self.duration_s
        for _ in range(80):
            mid = 0.5 * (lo + hi)
            if float(self.fraction(np.array([mid]))[0]) < f:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)


def nearby_bodies(scene: Scene, seg_points_m: FloatArray, start: Waypoint,
                  end: Waypoint) -> tuple[FloatArray, FloatArray, list[str]]:
    """Bodies that can be the nearest visible surface along a curve: (centres, radii, ids).

    ``seg_points_m`` (k, 3): the curve's control points (world m; the curve lies in their hull).
    The start and end nodes always count (Andromeda or the ISS need not be collision bodies).
    """
    idx = scene.relevant
    chosen: set[int] = set()
    pts = np.asarray(seg_points_m, float).reshape(-1, 3)
    if len(idx):
        probe = np.vstack([pts, 0.5 * (pts[:-1] + pts[1:])]) if len(pts) > 1 else pts
        for p in probe[:48]:
            try:
                i, _ = idx.nearest_surface(p)
            except IndexError:      # far outside every tree's float range: nothing near there
                continue
            if i >= 0:
                chosen.add(int(i))
        chosen.update(int(i) for i in idx.near_polyline(pts, radius_factor=1.0 / THETA0_RAD))
    ids = [idx.nodes[i].id for i in sorted(chosen)]
    centres = [idx.positions_m[i] for i in sorted(chosen)]
    radii = [float(idx.radii_m[i]) for i in sorted(chosen)]
    for wp in (start, end):
        if wp.node_id not in ids:
            ids.append(wp.node_id)
            centres.append(wp.node_position_m)
            radii.append(float(wp.node_radius_m))
    return np.array(centres, float).reshape(-1, 3), np.array(radii, float), ids
