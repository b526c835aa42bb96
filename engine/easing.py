"""Easing ramps 0 -> 1 on [0, 1], shared by the path engine, the traversal and the stop behaviours.

``smootherstep`` ``S(x) = 6x^5 - 15x^4 + 10x^3`` (C2: zero first and second derivatives at both
ends) is domepilot's ease everywhere: the speed's ramps (:mod:`engine.path.speed`), the
orientation's turns (:mod:`engine.path.orientation`), ZoomPan's end blends, PAUSE / RESUME and the
behaviours' envelopes. ``cubic_ease_in_out`` (C1) is the thesis's ease (Broman & Rossing 2020: the
speed accelerates with it over the first half of the time and decelerates with its mirror image
over the second half), offered for ``"Easing": "thesis"``.

The polynomials are written exactly as each caller had them before they were gathered here (the
stop behaviours' integral and ZoomPan's derivative group their products differently from the
speed's; the results differ in the last bit, and a shown flight must not change), so every
function below gives its callers the same bits as before (``tests/path/test_easing.py``).
Scalar functions take and return Python floats; ``*_array`` and the polynomial forms work on
numpy arrays element by element.
"""

from __future__ import annotations

from typing import TypeVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
# The polynomials run on arrays (a speed profile) and on Python floats (one frame's worth).
_X = TypeVar("_X", float, FloatArray)

# The easing shapes a path can ask for ("Easing" in a path spec, ``easing`` in a profile):
# domepilot's C2 shapes, or the thesis's (docs/path_engine.md, "Where the easing differs").
EASINGS = ("domepilot", "thesis")

# Peak of d/dx smootherstep(x) (at x = 1/2): the ramp's rate of change peaks at 15/8 of its mean.
SMOOTHERSTEP_PEAK_SLOPE = 15.0 / 8.0


def smootherstep(x: float) -> float:
    """C2 ramp 0 -> 1 on [0, 1] of one value, clamped outside."""
    x = min(max(x, 0.0), 1.0)
    return x * x * x * (x * (6.0 * x - 15.0) + 10.0)


def smootherstep_array(x: ArrayLike) -> FloatArray:
    """:func:`smootherstep` of an array (clamped to [0, 1] first)."""
    c: FloatArray = np.clip(np.asarray(x, dtype=np.float64), 0.0, 1.0)
    return smootherstep_poly(c)


def smootherstep_poly(x: _X) -> _X:
    """The smootherstep polynomial itself (no clamping: for values already in [0, 1])."""
    return x * x * x * (x * (6.0 * x - 15.0) + 10.0)


def smootherstep_poly_integral(x: _X) -> _X:
    """Integral of :func:`smootherstep_poly` from 0 to ``x``: ``x^6 - 3x^5 + 5/2 x^4``."""
    x2 = x * x
    return x2 * x2 * (x * (x - 3.0) + 2.5)


def smootherstep_poly_derivative(x: _X) -> _X:
    """Derivative of :func:`smootherstep_poly`: ``30 x^2 (x - 1)^2``."""
    return 30.0 * x * x * (x - 1.0) * (x - 1.0)


def smootherstep_integral(x: float) -> float:
    """Integral of :func:`smootherstep` from 0 to ``x`` of one value (clamped to [0, 1]; 0.5 at 1),
    grouped as the stop behaviours' envelopes have always computed it."""
    x = min(max(x, 0.0), 1.0)
    return x ** 4 * (x * x - 3.0 * x + 2.5)


def smootherstep_with_slope(x: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """(smootherstep, its derivative) of an array on [0, 1], clamped outside (ZoomPan's blends)."""
    c: FloatArray = np.clip(np.asarray(x, dtype=np.float64), 0.0, 1.0)
    return c * c * c * (c * (6.0 * c - 15.0) + 10.0), 30.0 * c * c * (1.0 - c) ** 2


def cubic_ease_in_out(x: FloatArray) -> FloatArray:
    """The thesis's ease (C1): ``4x^3`` below 1/2, ``1 + 4 (x - 1)^3`` above, for x in [0, 1]."""
    y = x - 1.0
    return np.where(x < 0.5, 4.0 * x * x * x, 1.0 + 4.0 * y * y * y)


def cubic_ease_in_out_integral(x: FloatArray) -> FloatArray:
    """Integral of :func:`cubic_ease_in_out` from 0 to ``x`` (x in [0, 1]; 1/2 at 1)."""
    y = x - 1.0
    return np.where(x < 0.5, x * x * x * x, x - 0.5 + (y * y * y * y))


def cubic_ease_in_out_integral_one(x: float) -> float:
    """:func:`cubic_ease_in_out_integral` of one value in [0, 1] in Python floats."""
    if x < 0.5:
        return x * x * x * x
    y = x - 1.0
    return x - 0.5 + (y * y * y * y)


def cubic_ease_in_out_derivative(x: FloatArray) -> FloatArray:
    """Derivative of :func:`cubic_ease_in_out` (x in [0, 1])."""
    y = x - 1.0
    return np.where(x < 0.5, 12.0 * x * x, 12.0 * y * y)
