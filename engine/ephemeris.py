"""JPL DE421 planetary ephemeris, read offline from the file the skyfield-data package ships.

DE421 (Folkner et al. 2008, JPL IOM 343R-08-003) covers 1899-07-29 .. 2053-10-09. Positions are in
ICRF axes, in metres, evaluated with jplephem's Chebyshev segments (vectorised over time).
Outside the covered range :class:`EphemerisRangeError` is raised rather than extrapolating.
"""

from __future__ import annotations

import os
from functools import lru_cache
from typing import Any

import numpy as np

from domepilot.engine.errors import EphemerisRangeError
from domepilot.engine.timeutil import J2000_JD, SECONDS_PER_DAY, to_iso

EPHEMERIS_NAME = "de421.bsp"
KM = 1000.0


@lru_cache(maxsize=1)
def kernel() -> Any:   # jplephem.spk.SPK (jplephem has no type hints)
    """The opened DE421 SPK kernel (jplephem), loaded once per process."""
    import warnings

    from jplephem.spk import SPK

    with warnings.catch_warnings():
        # skyfield-data warns about its Earth-orientation file, which domepilot does not use.
        warnings.simplefilter("ignore", RuntimeWarning)
        from skyfield_data import get_skyfield_data_path

        path = os.path.join(get_skyfield_data_path(), EPHEMERIS_NAME)
    if not os.path.exists(path):  # pragma: no cover - packaging error
        raise FileNotFoundError(f"{path} is missing; reinstall the skyfield-data package")
    return SPK.open(path)


@lru_cache(maxsize=1)
def valid_range_tdb_s() -> tuple[float, float]:
    """First and last instant (J2000 TDB seconds) covered by every segment used."""
    k = kernel()
    start = max(s.start_jd for s in k.segments)
    end = min(s.end_jd for s in k.segments)
    return (start - J2000_JD) * SECONDS_PER_DAY, (end - J2000_JD) * SECONDS_PER_DAY


def clamp_to_range(t_tdb_s: float) -> float:
    """``t_tdb_s`` held inside DE421's range: a show whose time runs fast stops its clock at the
    last instant the ephemeris covers instead of failing in front of the audience."""
    lo, hi = valid_range_tdb_s()
    return min(max(float(t_tdb_s), lo), hi)


def _readable_time(t_tdb_s: float) -> str:
    """ISO-8601 where the calendar can show it; seconds past J2000 TDB otherwise (1e300, nan)."""
    try:
        return to_iso(t_tdb_s)
    except (ValueError, OverflowError):
        return f"{t_tdb_s:g} s past J2000 TDB"


def _outside_range() -> str:
    lo, hi = valid_range_tdb_s()
    return (f"outside the DE421 ephemeris range {to_iso(lo)} .. {to_iso(hi)} (years 1900-2053); "
            "choose a time inside it")


def range_problem(t_tdb_s: float) -> str | None:
    """Why the J2000 TDB time ``t_tdb_s`` (s) cannot be shown, or None when DE421 covers it
    (for an error message that names the file key or option the time came from)."""
    lo, hi = valid_range_tdb_s()
    return None if lo <= t_tdb_s <= hi else _outside_range()


def check_range(t_tdb_s: np.ndarray | float, what: str = "time") -> None:
    """Raise EphemerisRangeError unless every time lies inside DE421's range."""
    lo, hi = valid_range_tdb_s()
    t = np.asarray(t_tdb_s, dtype=float)
    if t.size and (np.nanmin(t) < lo or np.nanmax(t) > hi or np.isnan(t).any()):
        bad = float(np.nanmin(t)) if t.size and np.nanmin(t) < lo else float(np.nanmax(t))
        raise EphemerisRangeError(f"{what} {_readable_time(bad)} is {_outside_range()}")


def segment_position_m(center: int, target: int, t_tdb_s: np.ndarray | float) -> np.ndarray:
    """Position of NAIF body ``target`` relative to ``center`` in metres, shape (3,) or (n, 3)."""
    t = np.asarray(t_tdb_s, dtype=float)
    check_range(t)
    # Two-part Julian date: whole day constant, fraction in days keeps millisecond precision.
    pos_km = kernel()[center, target].compute(J2000_JD, t / SECONDS_PER_DAY)
    return np.moveaxis(np.asarray(pos_km) * KM, 0, -1)
