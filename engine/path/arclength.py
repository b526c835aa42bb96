"""Arc length of a Bezier spline and its inverse (distance -> piece and parameter).

Arc length: Gauss-Legendre quadrature (8 nodes) on ``SUBDIVISIONS`` equal parameter intervals per
piece, refined adaptively where halving an interval changes its integral (the speed |p'(u)| is the
square root of a quartic, not a polynomial, and nearly non-smooth where it almost vanishes),
tabulated once. Inverse: a cubic Hermite in distance on each interval (slopes du/ds = 1/|p'|
at both ends) gives a start value that is polished by vectorised Newton steps on the same
quadrature, with bisection as the fallback where a Newton step leaves its bracket (Eberly,
"Moving Along a Curve with Specified Speed"). The residual is measured, not assumed:
:meth:`ArcLengthTable.max_inversion_error_m`.
"""

from __future__ import annotations

import math
from bisect import bisect_left

import numpy as np

from domepilot.engine.path.bezier import BezierSpline

SUBDIVISIONS = 16
REFINE_TOLERANCE = 1e-15      # per interval, relative to the whole length
MAX_REFINE_LEVELS = 12
GAUSS_NODES = 8
_NEWTON_MAX_STEPS = 64      # Newton converges in 2-4; bisection needs more where the start is poor
_GL_X, _GL_W = np.polynomial.legendre.leggauss(GAUSS_NODES)
_GL_XS, _GL_WS = tuple(float(x) for x in _GL_X), tuple(float(w) for w in _GL_W)


def _weighted_sum(sp: np.ndarray) -> np.ndarray:
    """Sum of ``sp[..., i] * w_i`` over the Gauss nodes, added in node order.

    Written out (not ``sp @ w``) so that one instant gives the same bits as a stack of them: the
    BLAS kernel's summation order depends on the array shape, and :meth:`ArcLengthTable.invert_one`
    repeats this order in Python floats.
    """
    acc = sp[..., 0] * _GL_WS[0]
    for i in range(1, GAUSS_NODES):
        acc = acc + sp[..., i] * _GL_WS[i]
    return acc


def _speed_squared_coefficients(controls_m: np.ndarray) -> np.ndarray:
    """|dp/du|^2 of each cubic Bezier piece as a quartic in u: coefficients (k, 5), low first."""
    c = np.asarray(controls_m, dtype=float)
    d0, d1, d2 = c[:, 1] - c[:, 0], c[:, 2] - c[:, 1], c[:, 3] - c[:, 2]
    a = 3.0 * d0
    b = 6.0 * (d1 - d0)
    q = 3.0 * (d0 - 2.0 * d1 + d2)
    def dot(x: np.ndarray, y: np.ndarray) -> np.ndarray:
        products: np.ndarray = np.sum(x * y, axis=1)
        return products

    return np.stack([dot(a, a), 2.0 * dot(a, b), dot(b, b) + 2.0 * dot(a, q), 2.0 * dot(b, q),
                     dot(q, q)], axis=1)


class ArcLengthTable:
    """Tabulated arc length of ``spline`` (m) with a fast, vectorised inverse."""

    def __init__(self, spline: BezierSpline, subdivisions: int = SUBDIVISIONS) -> None:
        self.spline = spline
        k = spline.n_pieces
        self._speed2 = _speed_squared_coefficients(spline.controls_m)
        grid = np.linspace(0.0, 1.0, subdivisions + 1)
        piece = np.repeat(np.arange(k), subdivisions)
        u0 = np.tile(grid[:-1], k)
        u1 = np.tile(grid[1:], k)
        inc = self._integral(piece, u0, u1)
        # Adaptive refinement: split intervals where halving changes the integral (near-cusps,
        # where |p'| nearly vanishes and is not smooth enough for one Gauss-Legendre rule).
        tol = REFINE_TOLERANCE * max(float(inc.sum()), 1e-300)
        for _ in range(MAX_REFINE_LEVELS):
            mid = 0.5 * (u0 + u1)
            left = self._integral(piece, u0, mid)
            right = self._integral(piece, mid, u1)
            bad = np.abs(left + right - inc) > tol
            inc = np.where(bad, left, left + right)
            if not np.any(bad):
                break
            order = np.argsort(np.concatenate([piece * 2.0 + u0, piece[bad] * 2.0 + mid[bad]]), kind="stable")
            piece = np.concatenate([piece, piece[bad]])[order]
            new_u1 = np.where(bad, mid, u1)
            u1 = np.concatenate([new_u1, u1[bad]])[order]
            u0 = np.concatenate([u0, mid[bad]])[order]
            inc = np.concatenate([inc, right[bad]])[order]
        self.piece, self.u0, self.u1 = piece, u0, u1
        self._key0 = piece * 2.0 + u0
        self.s1 = np.cumsum(inc)
        self.s0 = np.concatenate([[0.0], self.s1[:-1]])
        self.length_m = float(self.s1[-1]) if len(self.s1) else 0.0
        self.v0 = self.speed(self.piece, self.u0)
        self.v1 = self.speed(self.piece, self.u1)
        first = np.searchsorted(self._key0, np.arange(k) * 2.0)
        # Knot distances: arc length at the start of each piece, and the end.
        self.piece_start_m = np.concatenate([self.s0[first], [self.length_m]])
        # Python-float copies for the per-frame inverse (indexing numpy arrays costs more than
        # the arithmetic on one instant).
        self._s0l, self._s1l = self.s0.tolist(), self.s1.tolist()
        self._u0l, self._u1l = self.u0.tolist(), self.u1.tolist()
        self._v0l, self._v1l = self.v0.tolist(), self.v1.tolist()
        self._piecel = [int(x) for x in self.piece]
        self._speed2l = [tuple(row) for row in self._speed2.tolist()]

    def speed(self, piece: np.ndarray, u: np.ndarray) -> np.ndarray:
        """|dp/du| (m per unit parameter); ``piece`` broadcasts against ``u``."""
        q = self._speed2[np.asarray(piece)]
        u = np.asarray(u, dtype=float)
        if q.ndim - 1 < u.ndim:
            q = q.reshape(q.shape[:-1] + (1,) * (u.ndim - q.ndim + 1) + q.shape[-1:])
        v2 = (((q[..., 4] * u + q[..., 3]) * u + q[..., 2]) * u + q[..., 1]) * u + q[..., 0]
        result: np.ndarray = np.sqrt(np.maximum(v2, 0.0))
        return result

    def _integral(self, piece: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Gauss-Legendre integral of the speed over [a, b] on ``piece`` (all arrays (n,))."""
        half = 0.5 * (b - a)
        mid = 0.5 * (b + a)
        u = mid[:, None] + half[:, None] * _GL_X[None, :]
        sp = self.speed(piece, u)
        result: np.ndarray = half * _weighted_sum(sp)
        return result

    def _speed_one(self, piece: int, u: float) -> float:
        """:meth:`speed` at one instant in Python floats (same operations, same bits)."""
        q0, q1, q2, q3, q4 = self._speed2l[piece]
        v2 = (((q4 * u + q3) * u + q2) * u + q1) * u + q0
        return math.sqrt(v2 if v2 > 0.0 else 0.0)

    def _integral_one(self, piece: int, a: float, b: float) -> float:
        """:meth:`_integral` at one instant in Python floats (same operations, same bits)."""
        half = 0.5 * (b - a)
        mid = 0.5 * (b + a)
        acc = 0.0
        for i in range(GAUSS_NODES):
            term = self._speed_one(piece, mid + half * _GL_XS[i]) * _GL_WS[i]
            acc = term if i == 0 else acc + term
        return half * acc

    def distance_at(self, piece: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Arc length (m) from the spline start to (piece, u)."""
        piece = np.asarray(piece, dtype=int)
        u = np.asarray(u, dtype=float)
        j = np.searchsorted(self._key0, piece * 2.0 + u, side="right") - 1
        j = np.clip(j, 0, len(self.u0) - 1)
        result: np.ndarray = self.s0[j] + self._integral(piece, self.u0[j], u)
        return result

    def invert(self, s_m: np.ndarray, tol_m: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(piece, u) at arc length(s) ``s_m``; exact at 0 and at the full length."""
        s = np.clip(np.asarray(s_m, dtype=float), 0.0, self.length_m)
        # Relative to the distance itself by default: a curve whose handle is 20 m long at a 1e13 m
        # piece must still put 5 m at 5 m (the far end is walked by the reversed table).
        tol = np.broadcast_to(np.maximum(1e-13 * s, 1e-300) if tol_m is None else np.asarray(tol_m, dtype=float),
                              s.shape)
        j = np.searchsorted(self.s1, s, side="left")
        j = np.minimum(j, len(self.s1) - 1)
        s0, s1, u0, u1 = self.s0[j], self.s1[j], self.u0[j], self.u1[j]
        hs = s1 - s0
        hu = u1 - u0
        x = np.divide(s - s0, hs, out=np.zeros_like(s), where=hs > 0)
        # Hermite start value; where the speed nearly vanishes fall back to the secant slope.
        secant = np.divide(hu, hs, out=np.zeros_like(hs), where=hs > 0)
        m0 = np.where(self.v0[j] * secant > 0.05, 1.0 / np.maximum(self.v0[j], 1e-300), secant)
        m1 = np.where(self.v1[j] * secant > 0.05, 1.0 / np.maximum(self.v1[j], 1e-300), secant)
        x2, x3 = x * x, x * x * x
        u = ((2 * x3 - 3 * x2 + 1) * u0 + (x3 - 2 * x2 + x) * hs * m0
             + (-2 * x3 + 3 * x2) * u1 + (x3 - x2) * hs * m1)
        lo, hi = u0.copy(), u1.copy()
        u = np.clip(u, lo, hi)
        piece = self.piece[j]
        active = np.arange(len(s))
        for _ in range(_NEWTON_MAX_STEPS):
            if active.size == 0:
                break
            ua = u[active]
            f = s0[active] + self._integral(piece[active], u0[active], ua) - s[active]
            done = np.abs(f) <= tol[active]
            pos = f > 0
            hi[active] = np.where(pos, ua, hi[active])
            lo[active] = np.where(pos, lo[active], ua)
            sp = self.speed(piece[active], ua)
            step = np.divide(f, sp, out=np.full_like(f, np.inf), where=sp > 0)
            un = ua - step
            outside = ~((un > lo[active]) & (un < hi[active]))
            un = np.where(outside, 0.5 * (lo[active] + hi[active]), un)
            u[active] = np.where(done, ua, un)
            active = active[~done]
        # Exact ends: the first and the last instant of the spline.
        u = np.where(s <= 0.0, 0.0, u)
        last = s >= self.length_m
        piece = np.where(last, self.spline.n_pieces - 1, piece)
        u = np.where(last, 1.0, u)
        return piece, u

    def invert_one(self, s_m: float) -> tuple[int, float]:
        """:meth:`invert` of one distance (default tolerance), in Python floats.

        The same operations in the same order as the vectorised inverse, so the result is the
        same to the bit (tests/path check it on thousands of distances); about 20 times faster
        for the one pose a frame needs.
        """
        length = self.length_m
        s = min(max(float(s_m), 0.0), length)
        tol = max(1e-13 * s, 1e-300)
        j = min(bisect_left(self._s1l, s), len(self._s1l) - 1)
        s0, s1, u0, u1 = self._s0l[j], self._s1l[j], self._u0l[j], self._u1l[j]
        hs = s1 - s0
        hu = u1 - u0
        x = (s - s0) / hs if hs > 0 else 0.0
        secant = hu / hs if hs > 0 else 0.0
        v0, v1 = self._v0l[j], self._v1l[j]
        m0 = 1.0 / max(v0, 1e-300) if v0 * secant > 0.05 else secant
        m1 = 1.0 / max(v1, 1e-300) if v1 * secant > 0.05 else secant
        x2, x3 = x * x, x * x * x
        u = ((2 * x3 - 3 * x2 + 1) * u0 + (x3 - 2 * x2 + x) * hs * m0
             + (-2 * x3 + 3 * x2) * u1 + (x3 - x2) * hs * m1)
        lo, hi = u0, u1
        u = min(max(u, lo), hi)
        piece = self._piecel[j]
        for _ in range(_NEWTON_MAX_STEPS):
            f = s0 + self._integral_one(piece, u0, u) - s
            if f > 0:
                hi = u
            else:
                lo = u
            if abs(f) <= tol:
                break
            sp = self._speed_one(piece, u)
            un = u - (f / sp if sp > 0 else math.inf)
            u = un if (un > lo and un < hi) else 0.5 * (lo + hi)
        if s <= 0.0:
            u = 0.0
        if s >= length:
            piece, u = self.spline.n_pieces - 1, 1.0
        return piece, u

    def max_inversion_error_m(self, n: int = 4097) -> float:
        """Largest |s(u(s)) - s| (m) over ``n`` evenly spaced distances, by the tabulated quadrature."""
        s = np.linspace(0.0, self.length_m, n)
        piece, u = self.invert(s)
        return float(np.max(np.abs(self.distance_at(piece, u) - s)))
