"""Speed along a segment: a C2 transfer function and its exact integral (thesis eq. 6.4-6.5).

The transfer function ``g(tau)`` (``tau = t / T`` in [0, 1]) eases in over the first ``ease``
fraction of the time with the smootherstep polynomial ``S(x) = 6x^5 - 15x^4 + 10x^3``, cruises at 1,
and eases out with the mirror image. ``S`` has zero first and second derivatives at both ends, so
the speed is C2 (the acceleration is continuous and starts and ends at zero). It is scaled so that
its integral over the duration is the segment length:

    v(t) = L / T * g(t / T) / G(1),     s(t) = L * G(t / T) / G(1),     G(1) = 1 - ease

where ``G`` is the closed-form antiderivative ``x^6 - 3x^5 + 5/2 x^4`` of ``S`` pieced together.
So the travelled distance is an exact function of time: ``s(0) = 0``, ``s(T) = L`` bit for bit,
``ds/dt >= 0`` everywhere, and no minimal speed is needed to make the camera arrive.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from domepilot.engine.easing import (
    cubic_ease_in_out,
    cubic_ease_in_out_derivative,
    cubic_ease_in_out_integral,
    cubic_ease_in_out_integral_one,
    smootherstep_poly,
    smootherstep_poly_derivative,
    smootherstep_poly_integral,
)

DEFAULT_EASE = 0.25  # fraction of the duration spent accelerating (and the same decelerating)

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class TransferFunction:
    """Ease-in / cruise / ease-out speed profile; ``ease`` in (0, 0.5] is the fraction per ramp.

    ``ramp``: ``"smootherstep"`` (C2, domepilot) or ``"cubic"``: the thesis's cubic ease-in /
    ease-out (:func:`engine.easing.cubic_ease_in_out`); :meth:`thesis` is the thesis's speed,
    accelerating over the first half of the time and decelerating over the second, no cruise.
    """

    ease: float = DEFAULT_EASE
    ramp: str = "smootherstep"

    def __post_init__(self) -> None:
        if not 0.0 < self.ease <= 0.5:
            raise ValueError(f"ease fraction must lie in (0, 0.5], got {self.ease}")
        if self.ramp not in ("smootherstep", "cubic"):
            raise ValueError(f"ramp must be 'smootherstep' or 'cubic', got {self.ramp!r}")

    @classmethod
    def thesis(cls) -> TransferFunction:
        """The thesis's speed: two cubic easings meeting at the middle of the time (its peak)."""
        return cls(0.5, "cubic")

    def _ramp(self, x: FloatArray) -> FloatArray:
        return cubic_ease_in_out(x) if self.ramp == "cubic" else smootherstep_poly(x)

    def _ramp_slope(self, x: FloatArray) -> FloatArray:
        return cubic_ease_in_out_derivative(x) if self.ramp == "cubic" else smootherstep_poly_derivative(x)

    def _ramp_integral(self, x: FloatArray) -> FloatArray:
        return cubic_ease_in_out_integral(x) if self.ramp == "cubic" else smootherstep_poly_integral(x)

    def _ramp_integral_one(self, x: float) -> float:
        return cubic_ease_in_out_integral_one(x) if self.ramp == "cubic" else smootherstep_poly_integral(x)

    @property
    def total(self) -> float:
        """``G(1)``: the integral of ``g`` over [0, 1]."""
        return 1.0 - self.ease

    def g(self, tau: npt.ArrayLike) -> FloatArray:
        """Relative speed at time fraction(s) ``tau`` (1 on the cruise plateau)."""
        tau = np.clip(np.asarray(tau, dtype=np.float64), 0.0, 1.0)
        a = self.ease
        out = np.ones_like(tau)
        lo = tau < a
        hi = tau > 1.0 - a
        out[lo] = self._ramp(tau[lo] / a)
        out[hi] = self._ramp((1.0 - tau[hi]) / a)
        return out

    def dg(self, tau: npt.ArrayLike) -> FloatArray:
        """Derivative of :meth:`g` with respect to ``tau``."""
        tau = np.clip(np.asarray(tau, dtype=np.float64), 0.0, 1.0)
        a = self.ease
        out = np.zeros_like(tau)
        lo = tau < a
        hi = tau > 1.0 - a
        out[lo] = self._ramp_slope(tau[lo] / a) / a
        out[hi] = -self._ramp_slope((1.0 - tau[hi]) / a) / a
        return out

    def _phases(self, tau: npt.ArrayLike) -> tuple[FloatArray, float, npt.NDArray[np.bool_],
                                                   npt.NDArray[np.bool_], npt.NDArray[np.bool_]]:
        """(tau clamped to [0, 1], ease, masks of the ease-in, cruise and ease-out instants)."""
        tau = np.clip(np.asarray(tau, dtype=np.float64), 0.0, 1.0)
        a = self.ease
        lo = tau < a
        hi = tau > 1.0 - a
        return tau, a, lo, ~(lo | hi), hi

    def G(self, tau: npt.ArrayLike) -> FloatArray:
        """Integral of ``g`` from 0 to ``tau`` (closed form); ``G(1) == total`` exactly."""
        tau, a, lo, mid, hi = self._phases(tau)
        out = np.empty_like(tau)
        out[lo] = a * self._ramp_integral(tau[lo] / a)
        out[mid] = 0.5 * a + (tau[mid] - a)
        # Written from the far end so that tau = 1 gives exactly ``total``.
        out[hi] = self.total - a * self._ramp_integral((1.0 - tau[hi]) / a)
        return out

    def fraction(self, tau: npt.ArrayLike) -> FloatArray:
        """Travelled fraction of the length at time fraction(s) ``tau``: 0 at 0, exactly 1 at 1."""
        return self.G(tau) / self.total

    def fraction_one(self, tau: float) -> float:
        """:meth:`fraction` of one time fraction in Python floats (the same bits, a frame's worth
        of work without array overhead)."""
        tau = min(max(float(tau), 0.0), 1.0)
        a = self.ease
        if tau < a:
            g = a * self._ramp_integral_one(tau / a)
        elif tau > 1.0 - a:
            g = self.total - a * self._ramp_integral_one((1.0 - tau) / a)
        else:
            g = 0.5 * a + (tau - a)
        return g / self.total

    def remaining_one(self, tau: float) -> float:
        """:meth:`remaining` of one time fraction in Python floats (the same bits)."""
        tau = min(max(float(tau), 0.0), 1.0)
        a = self.ease
        if tau < a:
            r = self.total - a * self._ramp_integral_one(tau / a)
        elif tau > 1.0 - a:
            r = a * self._ramp_integral_one((1.0 - tau) / a)
        else:
            r = (1.0 - 0.5 * a) - tau
        return r / self.total

    def remaining(self, tau: npt.ArrayLike) -> FloatArray:
        """``1 - fraction(tau)`` computed from the far end, so it keeps full relative precision
        near the end (a 1e22 m path still resolves the last metres)."""
        tau, a, lo, mid, hi = self._phases(tau)
        out = np.empty_like(tau)
        out[lo] = self.total - a * self._ramp_integral(tau[lo] / a)
        out[mid] = (1.0 - 0.5 * a) - tau[mid]
        out[hi] = a * self._ramp_integral((1.0 - tau[hi]) / a)
        return out / self.total


@dataclass(frozen=True, eq=False)
class SpeedProfile:
    """Distance along a segment of ``length_m`` travelled in ``duration_s`` (all closed form)."""

    length_m: float
    duration_s: float
    transfer: TransferFunction = TransferFunction()

    def distance_m(self, t_s: npt.ArrayLike) -> FloatArray:
        """Travelled distance (m) at segment time(s) ``t_s``; clamped to [0, length]."""
        tau = np.asarray(t_s, dtype=float) / self.duration_s
        return self.length_m * self.transfer.fraction(tau)

    def fraction(self, t_s: npt.ArrayLike) -> FloatArray:
        """Travelled fraction in [0, 1] at segment time(s) ``t_s``."""
        return self.transfer.fraction(np.asarray(t_s, dtype=float) / self.duration_s)

    def remaining_fraction(self, t_s: npt.ArrayLike) -> FloatArray:
        """Fraction of the length still ahead at segment time(s) ``t_s`` (precise near the end)."""
        return self.transfer.remaining(np.asarray(t_s, dtype=float) / self.duration_s)

    def speed_m_s(self, t_s: npt.ArrayLike) -> FloatArray:
        """Speed (m/s) at segment time(s) ``t_s``."""
        tau = np.asarray(t_s, dtype=float) / self.duration_s
        return self.length_m / self.duration_s * self.transfer.g(tau) / self.transfer.total

    def acceleration_m_s2(self, t_s: npt.ArrayLike) -> FloatArray:
        """Tangential acceleration (m/s^2) at segment time(s) ``t_s``."""
        tau = np.asarray(t_s, dtype=float) / self.duration_s
        return self.length_m / self.duration_s**2 * self.transfer.dg(tau) / self.transfer.total

    @property
    def max_speed_m_s(self) -> float:
        """Cruise speed (m/s): the maximum of :meth:`speed_m_s`."""
        return self.length_m / self.duration_s / self.transfer.total

    def time_at_fraction(self, f: float) -> float:
        """Inverse of :meth:`fraction` (s) by bisection on the monotone closed form."""
        f = min(max(float(f), 0.0), 1.0)
        lo, hi = 0.0, 1.0
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if float(self.transfer.fraction(np.array([mid]))[0]) < f:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi) * self.duration_s
