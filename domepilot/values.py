"""The checks every reader makes on a user's numbers and vectors, in one place.

A real number here is an ``int`` or a ``float``, never a ``bool`` (``true`` is not 1 s), finite
(NaN and infinity are refused) and at most :data:`~domepilot.limits.MAX_ABS_NUMBER` in magnitude
(so ``float(value)`` cannot overflow, and a 400-digit integer is refused instead of raising
OverflowError in ``math.isfinite``). A 3-vector is a list or tuple of three such numbers.

The predicates (:func:`is_real`, :func:`is_vec3`) answer yes or no; the ``*_problem`` functions
return the reason a value is refused (``"must be a positive number of seconds, got -3"``) or None;
:func:`real` and :func:`vec3` return the value or raise :class:`ValueProblem` with that reason.
Each package wraps the reason in its own error with its file and key (``SpecError(source, detail,
key=...)``, ``ShowFileError(file, detail, key=...)``), so the words are the same everywhere and
nobody parses a message. Imports nothing of the project but :mod:`domepilot.limits`, so engine,
devices and console can all use it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TypeGuard

from domepilot.limits import MAX_ABS_NUMBER

Real = int | float
"""What :func:`is_real` accepts (after the checks in its docstring)."""


class ValueProblem(ValueError):
    """A value is refused; ``detail`` says why (``"must be at least 1e-06, got 0"``), for the
    caller to report under its own file and key."""

    def __init__(self, detail: str) -> None:
        self.detail = detail
        super().__init__(detail)


def is_real(value: object) -> TypeGuard[Real]:
    """True for an ``int`` or ``float`` that is not a ``bool``, is finite and is at most
    :data:`~domepilot.limits.MAX_ABS_NUMBER` in magnitude."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    if isinstance(value, int):
        return abs(value) <= MAX_ABS_NUMBER   # compared exactly: no float() of a huge int
    return math.isfinite(value) and abs(value) <= MAX_ABS_NUMBER


def real_problem(value: object, what: str = "a finite number", *, positive: bool = False,
                 non_negative: bool = False, minimum: float | None = None,
                 maximum: float | None = None) -> str | None:
    """None when ``value`` is a real number (:func:`is_real`) within the bounds; else the reason.

    ``what`` describes the expected value (``"a positive number of seconds"``) in the first
    reason: ``"must be {what}, got {value!r}"`` when it is no real number or fails ``positive``
    (> 0) or ``non_negative`` (>= 0); then ``"must be at least {minimum:g}, got ..."`` and
    ``"must be at most {maximum:g}, got ..."`` for the inclusive bounds."""
    if not is_real(value) or (positive and value <= 0) or (non_negative and value < 0):
        return f"must be {what}, got {value!r}"
    if minimum is not None and value < minimum:
        return f"must be at least {minimum:g}, got {value!r}"
    if maximum is not None and value > maximum:
        return f"must be at most {maximum:g}, got {value!r}"
    return None


def real(value: object, what: str = "a finite number", *, positive: bool = False,
         non_negative: bool = False, minimum: float | None = None, maximum: float | None = None) -> float:
    """``value`` as a float, or :class:`ValueProblem` with :func:`real_problem`'s reason."""
    problem = real_problem(value, what, positive=positive, non_negative=non_negative,
                           minimum=minimum, maximum=maximum)
    if problem is not None:
        raise ValueProblem(problem)
    assert is_real(value)
    return float(value)


def is_vec3(value: object) -> TypeGuard[Sequence[Real]]:
    """True for a list or tuple of exactly three real numbers (:func:`is_real`)."""
    return isinstance(value, (list, tuple)) and len(value) == 3 and all(is_real(x) for x in value)


def vec3_problem(value: object, what: str = "three finite numbers") -> str | None:
    """None when ``value`` is a 3-vector (:func:`is_vec3`); else ``"must be {what}, got {value!r}"``."""
    return None if is_vec3(value) else f"must be {what}, got {value!r}"


def vec3(value: object, what: str = "three finite numbers") -> tuple[float, float, float]:
    """``value`` as three floats, or :class:`ValueProblem` with :func:`vec3_problem`'s reason."""
    if not is_vec3(value):
        raise ValueProblem(f"must be {what}, got {value!r}")
    x, y, z = (float(c) for c in value)
    return x, y, z


__all__ = ["Real", "ValueProblem", "is_real", "is_vec3", "real", "real_problem", "vec3", "vec3_problem"]
