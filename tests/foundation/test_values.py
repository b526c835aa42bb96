"""domepilot.values: the one set of number and vector checks, and a scan that keeps it the only one."""

from __future__ import annotations

import math
import re
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

from domepilot.limits import MAX_ABS_NUMBER
from domepilot.values import ValueProblem, is_real, is_vec3, real, real_problem, vec3, vec3_problem

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("value", [0, -3, 2.5, -0.0, 1e-300, MAX_ABS_NUMBER, -MAX_ABS_NUMBER, 10**300,
                                   np.float64(1.5)])
def test_real_numbers_are_accepted(value):
    assert is_real(value)
    assert real(value) == float(value)


@pytest.mark.parametrize("value", [True, False, math.nan, math.inf, -math.inf, 10**301, -(10**400), 1.1e300,
                                   "1", None, [1], Fraction(1, 2), complex(1, 0), np.int64(3)])
def test_everything_else_is_refused(value):
    # bool is no number (true is not 1 s); NaN, inf and magnitudes beyond MAX_ABS_NUMBER are
    # refused without an OverflowError (math.isfinite(10**400) would raise one).
    assert not is_real(value)
    with pytest.raises(ValueProblem) as info:
        real(value, "a number of seconds")
    assert info.value.detail == f"must be a number of seconds, got {value!r}"
    assert str(info.value) == info.value.detail


def test_the_int_bound_is_exact():
    # 10**300 is within 1e300 as a float comparison says, one more is not.
    assert is_real(int(MAX_ABS_NUMBER))
    assert not is_real(int(MAX_ABS_NUMBER) + 1)


@pytest.mark.parametrize(("value", "kw", "detail"), [
    (-3, {"positive": True}, "must be T, got -3"),
    (0, {"positive": True}, "must be T, got 0"),
    (0, {"non_negative": True}, None),
    (-1e-9, {"non_negative": True}, "must be T, got -1e-09"),
    (5, {"minimum": 5.0, "maximum": 5.0}, None),
    (4.999, {"minimum": 5.0}, "must be at least 5, got 4.999"),
    (3601, {"maximum": 3600.0}, "must be at most 3600, got 3601"),
    (1e-7, {"positive": True, "minimum": 1e-6}, "must be at least 1e-06, got 1e-07"),
])
def test_bounds_give_the_reason(value, kw, detail):
    assert real_problem(value, "T", **kw) == detail
    if detail is None:
        assert real(value, "T", **kw) == value
    else:
        with pytest.raises(ValueProblem, match=re.escape(detail)):
            real(value, "T", **kw)


@pytest.mark.parametrize("value", [[1, 2, 3], (0.0, -1e27, 2.5), [0, 0, 0]])
def test_vectors_of_three_real_numbers(value):
    assert is_vec3(value)
    assert vec3_problem(value) is None
    out = vec3(value)
    assert out == tuple(float(x) for x in value) and all(type(x) is float for x in out)


@pytest.mark.parametrize("value", [[1, 2], [1, 2, 3, 4], [1, True, 3], [1, math.nan, 3], [math.inf, 0, 0],
                                   "abc", {"x": 1, "y": 2, "z": 3}, np.array([1.0, 2.0, 3.0]), None, [1, "2", 3]])
def test_other_vectors_are_refused(value):
    assert not is_vec3(value)
    assert vec3_problem(value, "three numbers (m)") == f"must be three numbers (m), got {value!r}"
    with pytest.raises(ValueProblem):
        vec3(value)


# -- the scan: the copies this module replaced must not come back ---------------------------------

PACKAGES = ("engine", "console", "devices", "domepilot")
HOME = ROOT / "domepilot" / "values.py"
# A private copy of the predicate, under any of the names the old copies had, or written out
# inline (``isinstance(x, bool) or not isinstance(x, (int, float))`` and its mirror forms).
COPIES = (
    re.compile(r"^\s*def _(is_number|is_real|is_finite|finite|is_vec3)\b", re.M),
    re.compile(r"isinstance\((\w+(?:\[\d+\])?), bool\) or not isinstance\(\1, \(int, float\)\)"),
    re.compile(r"not isinstance\((\w+(?:\[\d+\])?), bool\) and isinstance\(\1, \(int, float\)\)"),
    re.compile(r"isinstance\((\w+(?:\[\d+\])?), \(int, float\)\) and not isinstance\(\1, bool\)"),
    re.compile(r"not isinstance\((\w+(?:\[\d+\])?), \(int, float\)\) or isinstance\(\1, bool\)"),
)


def copies_in(text: str) -> list[str]:
    return [m.group(0).strip() for pattern in COPIES for m in pattern.finditer(text)]


def test_the_scan_finds_each_kind_of_copy():
    samples = ["def _is_number(x):", "    def _finite(v) -> bool:",
               "if isinstance(v, bool) or not isinstance(v, (int, float)) or v != v:",
               "ok = not isinstance(x, bool) and isinstance(x, (int, float))",
               "if isinstance(p[0], (int, float)) and not isinstance(p[0], bool):",
               "if not isinstance(t, (int, float)) or isinstance(t, bool):"]
    for sample in samples:
        assert copies_in(sample), sample
    assert not copies_in("if not is_real(v):\n    isinstance(a, bool) or not isinstance(b, (int, float))")


def test_no_copy_of_the_value_checks_outside_domepilot_values():
    offenders = []
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            if path == HOME:
                continue
            for found in copies_in(path.read_text(encoding="utf-8")):
                offenders.append(f"{path.relative_to(ROOT)}: {found}")
    assert not offenders, "use domepilot.values instead:\n" + "\n".join(offenders)
