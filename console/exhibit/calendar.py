"""When the schedule's shows are due: local wall-clock rules turned into UTC instants.

Every rule yields *local wall times* (naive datetimes in the schedule's time zone); one function,
:func:`local_to_utc`, maps them to instants, so all rules share the daylight-saving behaviour:

- a local time that a spring-forward skips (02:30 on 2026-03-29 in Europe/Stockholm) runs at
  the first valid instant after it, the moment of the change (03:00 local, 01:00 UTC);
- a local time that the fall-back repeats (02:30 on 2026-10-25) runs once, at its first
  occurrence (the summer-time one, ``fold=0``);
- if several wall times of one entry land on the same instant (a loop through a skipped hour),
  the entry runs once at that instant.

Cron rules use croniter over naive local times, then the same mapping.
"""

from __future__ import annotations

import datetime as dt
import zoneinfo
from collections.abc import Iterator
from dataclasses import dataclass

from domepilot.console.exhibit.schedule import Schedule, ShowEntry

UTC = dt.UTC


@dataclass(frozen=True, order=True)
class Occurrence:
    """One due show: ``due`` (aware UTC datetime), the entry name, and its local wall time."""

    due: dt.datetime
    entry: str
    local: dt.datetime

    @property
    def key(self) -> str:
        """Stable identity for persisted state: ``entry@ISO-UTC``."""
        return f"{self.entry}@{self.due.strftime('%Y-%m-%dT%H:%M:%SZ')}"


def local_to_utc(local: dt.datetime, tz: zoneinfo.ZoneInfo) -> dt.datetime:
    """The UTC instant for naive local wall time ``local`` under the DST rules above."""
    first = local.replace(tzinfo=tz, fold=0)
    utc0 = first.astimezone(UTC)
    if utc0.astimezone(tz).replace(tzinfo=None) == local:
        return utc0  # exists (and for a repeated time, fold=0 is the first occurrence)
    # Skipped by a forward change: the gap in UTC lies between the two readings; find the
    # instant where the offset changes (bisect on whole seconds; gaps are at most hours).
    lo = local.replace(tzinfo=tz, fold=1).astimezone(UTC)
    hi = utc0
    if lo > hi:
        lo, hi = hi, lo
    off_lo = lo.astimezone(tz).utcoffset()
    while (hi - lo) > dt.timedelta(seconds=1):
        mid = lo + (hi - lo) / 2
        mid = mid.replace(microsecond=0)
        if mid.astimezone(tz).utcoffset() == off_lo:
            lo = mid
        else:
            hi = mid
    return hi


def _local_days(start_local: dt.date, end_local: dt.date) -> Iterator[dt.date]:
    d = start_local
    while d <= end_local:
        yield d
        d += dt.timedelta(days=1)


def _entry_wall_times(entry: ShowEntry, first_day: dt.date,
                      last_day: dt.date) -> Iterator[dt.datetime]:
    """Naive local wall times of ``entry`` on the local days first_day..last_day."""
    if entry.cron is not None:
        from croniter import croniter  # type: ignore[import-untyped]  # croniter ships no type hints

        start = dt.datetime.combine(first_day, dt.time()) - dt.timedelta(seconds=1)
        stop = dt.datetime.combine(last_day + dt.timedelta(days=1), dt.time())
        it = croniter(entry.cron, start)  # naive: iterates wall-clock times, no DST shifts
        while True:
            t = it.get_next(dt.datetime)
            if t >= stop:
                return
            yield t
        return
    for day in _local_days(first_day, last_day):
        if day.weekday() not in entry.days:
            continue
        if entry.at:
            for t in entry.at:
                yield dt.datetime.combine(day, t)
        elif entry.every_min is not None and entry.loop is not None:
            start = dt.datetime.combine(day, entry.loop[0])
            end = dt.datetime.combine(day, entry.loop[1])
            step = dt.timedelta(minutes=entry.every_min)
            t = start
            while t <= end:  # 'until' is inclusive: a loop 10:00-16:00 every 60 plays at 16:00
                yield t
                t += step


def occurrences(schedule: Schedule, start: dt.datetime, end: dt.datetime) -> list[Occurrence]:
    """Every due show with ``start <= due < end`` (aware datetimes), sorted by due time.

    Shows whose local wall time falls inside quiet hours are left out.
    """
    tz = schedule.timezone
    first_day = start.astimezone(tz).date() - dt.timedelta(days=1)
    last_day = end.astimezone(tz).date() + dt.timedelta(days=1)
    out: set[Occurrence] = set()
    for entry in schedule.entries:
        seen: set[dt.datetime] = set()
        for wall in _entry_wall_times(entry, first_day, last_day):
            if schedule.is_quiet(wall):
                continue
            due = local_to_utc(wall, tz)
            if due in seen or not (start <= due < end):
                continue
            seen.add(due)
            out.add(Occurrence(due=due, entry=entry.name, local=wall))
    return sorted(out)


def next_occurrence(schedule: Schedule, after: dt.datetime,
                    horizon_days: int = 8) -> Occurrence | None:
    """The first occurrence strictly after ``after`` within ``horizon_days`` (None if none)."""
    found = occurrences(schedule, after + dt.timedelta(microseconds=1),
                        after + dt.timedelta(days=horizon_days))
    return found[0] if found else None
