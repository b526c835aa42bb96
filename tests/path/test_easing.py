"""engine.easing: the one home of the easing ramps gives every caller the bits it had before.

The reference expressions below are the copies that lived in engine/behaviors/base.py,
engine/path/speed.py, engine/path/orientation.py and engine/path/curves/zoom_pan.py, written out
as they were; the grid covers [-0.5, 1.5] (the clamps) with every float near 0, 1/2 and 1.
"""

from __future__ import annotations

import numpy as np

from domepilot.engine import easing

GRID = np.unique(np.concatenate([
    np.linspace(-0.5, 1.5, 4001),
    np.linspace(0.0, 1.0, 8193),
    np.nextafter(np.array([0.0, 0.5, 1.0]), -1.0), np.nextafter(np.array([0.0, 0.5, 1.0]), 2.0),
    np.array([0.0, 0.5, 1.0, 1e-300, 1e-12, 1.0 - 1e-12])]))
UNIT = GRID[(GRID >= 0.0) & (GRID <= 1.0)]


def same_bits(a, b) -> bool:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all(a.view(np.int64) == b.view(np.int64)))


def test_scalar_smootherstep_is_the_behaviours_and_the_orientations_one():
    for x in map(float, GRID):
        c = min(max(x, 0.0), 1.0)
        old = c * c * c * (c * (6.0 * c - 15.0) + 10.0)          # behaviors/base.py, orientation._one
        assert same_bits(easing.smootherstep(x), old), x


def test_array_smootherstep_is_the_orientations_one():
    x = np.clip(GRID, 0.0, 1.0)
    old = x * x * x * (x * (6.0 * x - 15.0) + 10.0)                # orientation.smootherstep
    assert same_bits(easing.smootherstep_array(GRID), old)
    # The traversal and the runner took one value through the array function: the same bits.
    assert same_bits(np.array([easing.smootherstep(float(v)) for v in GRID]), old)


def test_speed_polynomials():
    x = UNIT
    assert same_bits(easing.smootherstep_poly(x), x * x * x * (x * (6.0 * x - 15.0) + 10.0))
    x2 = x * x
    assert same_bits(easing.smootherstep_poly_integral(x), x2 * x2 * (x * (x - 3.0) + 2.5))
    assert same_bits(easing.smootherstep_poly_derivative(x), 30.0 * x * x * (x - 1.0) * (x - 1.0))


def test_behaviour_integral_keeps_its_grouping():
    for x in map(float, GRID):
        c = min(max(x, 0.0), 1.0)
        assert same_bits(easing.smootherstep_integral(x), c ** 4 * (c * c - 3.0 * c + 2.5)), x
    # The grouping matters: the speed's form differs from it in the last bit somewhere on [0, 1]
    # (which is why both are kept), but never by more than a few units in the last place.
    beh = np.array([easing.smootherstep_integral(float(v)) for v in UNIT])
    spd = easing.smootherstep_poly_integral(UNIT)
    assert not same_bits(beh, spd)
    assert np.max(np.abs(beh - spd)) < 1e-15


def test_zoom_pan_value_and_slope():
    x = np.clip(GRID, 0.0, 1.0)
    v, dv = easing.smootherstep_with_slope(GRID)
    assert same_bits(v, x * x * x * (x * (6.0 * x - 15.0) + 10.0))
    assert same_bits(dv, 30.0 * x * x * (1.0 - x) ** 2)


def test_cubic_ease_is_the_thesis_shape():
    x = UNIT
    y = easing.cubic_ease_in_out(x)
    assert y[0] == 0.0 and y[-1] == 1.0
    assert np.allclose(easing.cubic_ease_in_out(np.array([0.25, 0.5, 0.75])), [0.0625, 0.5, 0.9375], rtol=0, atol=1e-15)
    # Integral and derivative against the trapezoid rule and central differences of the ease.
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (y[1:] + y[:-1]) * np.diff(x))])
    assert np.max(np.abs(easing.cubic_ease_in_out_integral(x) - integral)) < 1e-8
    assert easing.cubic_ease_in_out_integral(np.array([1.0]))[0] == 0.5
    inner = x[1:-1]
    fd = (easing.cubic_ease_in_out(inner + 1e-7) - easing.cubic_ease_in_out(inner - 1e-7)) / 2e-7
    assert np.max(np.abs(easing.cubic_ease_in_out_derivative(inner) - fd)) < 1e-5
    # C1 only: the second derivative jumps from +12 to -12 at 1/2 (the smootherstep's is 0 at both ends).
    assert easing.cubic_ease_in_out_derivative(np.array([0.0, 1.0])).tolist() == [0.0, 0.0]
