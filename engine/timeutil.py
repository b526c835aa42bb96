"""Simulation time: parse user input into seconds since J2000 (TDB) and format it back.

Accepted inputs (interfaces document): ISO-8601 UTC strings (``2026-12-14T20:00:00Z``; a date
alone means midnight UTC; an explicit ``+00:00`` offset is accepted, other offsets are converted)
and J2000 TDB seconds (a number, or a string holding one). UTC <-> TDB goes through Skyfield's
built-in leap-second and delta-T tables, so nothing is downloaded.
"""

from __future__ import annotations

import math
import re
from datetime import UTC, datetime
from functools import lru_cache
from typing import Any, TypeVar

import numpy as np

from domepilot.engine.errors import TimeFormatError

J2000_JD = 2451545.0
SECONDS_PER_DAY = 86400.0
DEFAULT_EPOCH_ISO = "2026-12-14T20:00:00Z"

_T = TypeVar("_T", float, np.ndarray)   # a time or an array of times

_NUMBER = re.compile(r"^[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?$")


@lru_cache(maxsize=1)
def timescale() -> Any:   # skyfield.timelib.Timescale (skyfield has no type hints)
    """Skyfield's timescale from its built-in tables (no network)."""
    from skyfield.api import load

    return load.timescale(builtin=True)


def parse_time(value: str | float | int | None, where: str = "time") -> float:
    """Seconds since J2000 TDB for ``value``; ``None`` gives the default epoch.

    Raises TimeFormatError naming ``where`` when the value is neither ISO-8601 nor a number.
    """
    if value is None:
        value = DEFAULT_EPOCH_ISO
    if isinstance(value, bool):
        raise TimeFormatError(where, f"expected an ISO-8601 UTC time or J2000 seconds, got {value!r}")
    if isinstance(value, (int, float)):
        if not math.isfinite(value):
            raise TimeFormatError(where, f"time must be finite, got {value!r}")
        return float(value)
    if not isinstance(value, str):
        raise TimeFormatError(where, f"expected an ISO-8601 UTC time or J2000 seconds, got {value!r}")
    text = value.strip()
    if _NUMBER.match(text):
        return parse_time(float(text), where)
    return _iso_to_tdb_s(text, where)


def _iso_to_tdb_s(text: str, where: str) -> float:
    iso = text[:-1] + "+00:00" if text.endswith(("Z", "z")) else text
    try:
        dt = datetime.fromisoformat(iso)
    except ValueError:
        raise TimeFormatError(
            where, f"cannot read {text!r} as a time; use ISO-8601 UTC like "
            f"'2026-12-14T20:00:00Z' or J2000 TDB seconds like 851000000"
        ) from None
    if dt.tzinfo is None:
        dt = dt.replace(tzinfo=UTC)
    dt = dt.astimezone(UTC)
    ts = timescale()
    t = ts.utc(dt.year, dt.month, dt.day, dt.hour, dt.minute, dt.second + dt.microsecond * 1e-6)
    return tdb_jd_to_s(t.whole, t.tdb_fraction)


def tdb_jd_to_s(whole: float, fraction: float = 0.0) -> float:
    """J2000 TDB seconds from a two-part TDB Julian date (keeps sub-millisecond precision)."""
    return ((whole - J2000_JD) + fraction) * SECONDS_PER_DAY


def tdb_s_to_jd(t_tdb_s: _T) -> tuple[float, _T]:
    """Two-part TDB Julian date ``(whole, fraction)`` for J2000 seconds (scalars or arrays)."""
    days = t_tdb_s / SECONDS_PER_DAY
    return J2000_JD, days


def to_iso(t_tdb_s: float) -> str:
    """ISO-8601 UTC string, to the millisecond (fraction omitted when zero), for J2000 TDB seconds."""
    from datetime import timedelta

    ts = timescale()
    whole, days = tdb_s_to_jd(t_tdb_s)
    dt = ts.tdb_jd(whole, days).utc_datetime()
    # Round to the millisecond so a parse/format round trip is stable.
    micro = dt.microsecond
    dt = dt.replace(microsecond=0) + timedelta(milliseconds=round(micro / 1000.0))
    text = dt.strftime("%Y-%m-%dT%H:%M:%S")
    if dt.microsecond:
        text += f".{dt.microsecond // 1000:03d}"
    return str(text + "Z")
