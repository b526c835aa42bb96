"""The exhibit schedule file (TOML): which show when, what to do between shows, quiet hours.

    timezone = "Europe/Stockholm"      # IANA name; every time of day below is local wall time
    late_start_s = 600                 # a show may start this late (after another ran over)
    auto_go_s = 8                      # unattended: a stop that waits for GO gets one after 8 s

    [idle]                             # between shows: a show played in a loop ...
    show = "shows/idle_orbit.toml"
    # behavior = "orbit"               # ... or a behaviour the runner offers, with its options
    # options = { target = "Earth", period_s = 600 }

    [[quiet]]                          # nothing runs (the dome is dark); may span midnight
    from = "18:00"
    until = "09:30"
    # image = "closed.png"             # optional: this still instead of black (PNG or JPEG)

    [[show]]
    name = "morning"                   # optional; defaults to show[INDEX]
    show = "shows/solar_tour.toml"
    at = ["10:00", "13:30"]            # times of day ...
    days = ["mon", "tue", "wed", "thu", "fri"]   # optional, default every day

    [[show]]
    show = "shows/moon.toml"
    every_min = 45                     # ... or a loop every N minutes between two times ...
    from = "11:00"
    until = "16:00"

    [[show]]
    show = "shows/mars.toml"
    cron = "15 12 * * sat,sun"         # ... or a cron expression (croniter), in local time

Show paths are relative to the schedule file. Errors raise ShowFileError naming the file and
the key (``show[1].every_min``); the CLI turns them into exit status 2.
"""

from __future__ import annotations

import datetime as dt
import zoneinfo
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from domepilot.console.errors import ShowFileError
from domepilot.console.exhibit.quiet import load_still
from domepilot.engine.behaviors import BehaviorParamError, check_behavior, get_behavior
from domepilot.engine.formats.text import read_utf8
from domepilot.limits import CRON_HORIZON_DAYS, MAX_EVERY_MIN, MAX_SCHEDULE_DELAY_S
from domepilot.userfile import load_toml
from domepilot.values import is_real

DAY_NAMES: tuple[str, ...] = ("mon", "tue", "wed", "thu", "fri", "sat", "sun")
_TOP_KEYS = {"timezone", "late_start_s", "auto_go_s", "idle", "quiet", "show", "operator"}
_SHOW_KEYS = {"name", "show", "at", "days", "every_min", "from", "until", "cron"}
_IDLE_KEYS = {"show", "behavior", "options"}
_QUIET_KEYS = {"from", "until", "days", "image"}
_OPERATOR_KEYS = {"show", "hand_back_after_s"}
IDLE_TARGET_KEY = "target"       # [idle] options: the node the idle behaviour moves around
DEFAULT_IDLE_TARGET = "Earth"


@dataclass(frozen=True)
class TimeWindow:
    """Local wall-clock window [start, end); ``end <= start`` spans midnight. ``days`` are
    the days (0 = Monday) on which the window *starts*."""

    start: dt.time
    end: dt.time
    days: frozenset[int] = frozenset(range(7))

    def contains(self, local: dt.datetime) -> bool:
        """True when the naive local wall time ``local`` lies inside the window."""
        t = local.time()
        if self.start < self.end:
            return local.weekday() in self.days and self.start <= t < self.end
        # Spans midnight: the evening part belongs to today, the morning part to yesterday.
        if t >= self.start:
            return local.weekday() in self.days
        if t < self.end:
            return (local.weekday() - 1) % 7 in self.days
        return False


@dataclass(frozen=True, eq=False)
class QuietWindow(TimeWindow):
    """A ``[[quiet]]`` window; ``image`` the still shown during it (``image_path``, decoded at
    load: (H, W, 3) uint8, row 0 = top; console.exhibit.quiet), None for black."""

    image_path: Path | None = None
    image: np.ndarray | None = None


@dataclass(frozen=True)
class ShowEntry:
    """One ``[[show]]`` table: a show and the rule for when it plays.

    Exactly one rule: ``at`` (times of day), ``every_min`` with ``loop`` (from, until), or
    ``cron``. ``days`` restrict ``at`` and ``every_min`` (0 = Monday).
    """

    name: str
    show: Path
    at: tuple[dt.time, ...] = ()
    every_min: float | None = None
    loop: tuple[dt.time, dt.time] | None = None
    cron: str | None = None
    days: frozenset[int] = frozenset(range(7))


@dataclass(frozen=True)
class IdleBehaviour:
    """What the dome shows between shows: a show in a loop, or a runner behaviour by name."""

    show: Path | None = None
    behavior: str | None = None
    options: dict[str, Any] = field(default_factory=dict)

    @property
    def target(self) -> str:
        """The scene node a behaviour runs around (option ``target``, default Earth)."""
        return str(self.options.get(IDLE_TARGET_KEY, DEFAULT_IDLE_TARGET))

    @property
    def params(self) -> dict[str, Any]:
        """The behaviour's own parameters (the options without ``target``)."""
        return {k: v for k, v in self.options.items() if k != IDLE_TARGET_KEY}

    @property
    def label(self) -> str:
        """Short description for the health file."""
        if self.show is not None:
            return f"show {self.show.name}"
        return f"behavior {self.behavior}" if self.behavior else "dark"


@dataclass(frozen=True)
class Schedule:
    """A parsed, validated schedule file."""

    path: Path
    timezone: zoneinfo.ZoneInfo
    entries: tuple[ShowEntry, ...]
    idle: IdleBehaviour
    quiet: tuple[TimeWindow, ...] = ()
    late_start_s: float = 600.0
    auto_go_s: float | None = 8.0
    operator_show: Path | None = None
    hand_back_after_s: float = 600.0

    def entry(self, name: str) -> ShowEntry:
        """The entry called ``name`` (KeyError if none)."""
        for e in self.entries:
            if e.name == name:
                return e
        raise KeyError(name)

    def is_quiet(self, local: dt.datetime) -> bool:
        """True when the naive local wall time lies inside quiet hours."""
        return any(w.contains(local) for w in self.quiet)

    def quiet_image(self, local: dt.datetime) -> np.ndarray | None:
        """The still of the first quiet window holding ``local`` (naive local time), or None
        (black, or not quiet)."""
        for w in self.quiet:
            if w.contains(local):
                return getattr(w, "image", None)
        return None


# -- loading --------------------------------------------------------------------------------

def load_schedule(path: str | Path) -> Schedule:
    """Read and validate a schedule file; ShowFileError names the file and key on errors."""
    p = Path(path)
    where = str(p)
    text = read_utf8(p, "a schedule file", missing="schedule file not found",
                     error=lambda f, m: ShowFileError(str(f), m))

    def error(_source: Any, message: str, line: int | None = None) -> ShowFileError:
        return ShowFileError(where, message, line=line)

    return parse_schedule(load_toml(text, p, error, syntax_error=error), p)


def parse_schedule(raw: dict[str, Any], path: Path) -> Schedule:
    """Validate the TOML document ``raw`` read from ``path`` into a Schedule."""
    f = str(path)
    _unknown(raw, _TOP_KEYS, f, None)
    base = path.parent

    tz_name = raw.get("timezone")
    if not isinstance(tz_name, str) or not tz_name:
        raise ShowFileError(f, "required: an IANA time zone name such as 'Europe/Stockholm'",
                            key="timezone")
    try:
        tz = zoneinfo.ZoneInfo(tz_name)
    except (zoneinfo.ZoneInfoNotFoundError, ValueError):
        raise ShowFileError(f, f"unknown time zone {tz_name!r} (an IANA name such as "
                               "'Europe/Stockholm'; on minimal systems install the tzdata "
                               "package)", key="timezone") from None

    late_start_s = _number(raw, "late_start_s", f, None, default=600.0, minimum=0.0)
    auto_go = raw.get("auto_go_s", 8.0)
    if auto_go is False:
        auto_go_s: float | None = None
    else:
        auto_go_s = _number(raw, "auto_go_s", f, None, default=8.0, minimum=0.0)

    shows_raw = raw.get("show")
    if not isinstance(shows_raw, list) or not shows_raw:
        raise ShowFileError(f, "at least one [[show]] table is required", key="show")
    entries: list[ShowEntry] = []
    names: set[str] = set()
    for i, s in enumerate(shows_raw):
        e = _parse_entry(s, i, f, base)
        if e.name in names:
            raise ShowFileError(f, f"duplicate name {e.name!r}", key=f"show[{i}].name")
        names.add(e.name)
        entries.append(e)

    idle = _parse_idle(raw.get("idle", {}), f, base)

    quiet_raw = raw.get("quiet", [])
    if isinstance(quiet_raw, dict):
        quiet_raw = [quiet_raw]
    if not isinstance(quiet_raw, list):
        raise ShowFileError(f, "expected [[quiet]] tables", key="quiet")
    quiet = []
    for i, q in enumerate(quiet_raw):
        k = f"quiet[{i}]"
        if not isinstance(q, dict):
            raise ShowFileError(f, "expected a table with 'from' and 'until'", key=k)
        _unknown(q, _QUIET_KEYS, f, k)
        for req in ("from", "until"):
            if req not in q:
                raise ShowFileError(f, "required (a local time of day 'HH:MM')", key=f"{k}.{req}")
        start = _time(q["from"], f, f"{k}.from")
        end = _time(q["until"], f, f"{k}.until")
        if start == end:
            raise ShowFileError(f, "'from' and 'until' are equal: an empty window",
                                key=f"{k}.until")
        image_path = image = None
        if "image" in q:
            if not isinstance(q["image"], str) or not q["image"].strip():
                raise ShowFileError(f, "expected the file name of a PNG or JPEG image, relative "
                                       "to the schedule", key=f"{k}.image")
            image_path = base / Path(q["image"])
            image = load_still(image_path, f, f"{k}.image")
        quiet.append(QuietWindow(start, end, _days(q.get("days"), f, f"{k}.days"),
                                 image_path=image_path, image=image))

    op = raw.get("operator", {})
    if not isinstance(op, dict):
        raise ShowFileError(f, "expected a table", key="operator")
    _unknown(op, _OPERATOR_KEYS, f, "operator")
    operator_show = _show_path(op["show"], f, "operator.show", base) if "show" in op else None
    hand_back = _number(op, "hand_back_after_s", f, "operator", default=600.0, minimum=1.0)

    return Schedule(path=path, timezone=tz, entries=tuple(entries), idle=idle,
                    quiet=tuple(quiet), late_start_s=late_start_s, auto_go_s=auto_go_s,
                    operator_show=operator_show, hand_back_after_s=hand_back)


def _parse_entry(s: Any, i: int, f: str, base: Path) -> ShowEntry:
    k = f"show[{i}]"
    if not isinstance(s, dict):
        raise ShowFileError(f, "expected a table", key=k)
    _unknown(s, _SHOW_KEYS, f, k)
    if "show" not in s:
        raise ShowFileError(f, "required: the show file to play", key=f"{k}.show")
    show = _show_path(s["show"], f, f"{k}.show", base)
    name = s.get("name", k)
    if not isinstance(name, str) or not name.strip():
        raise ShowFileError(f, "expected a non-empty string", key=f"{k}.name")
    rules = [r for r in ("at", "every_min", "cron") if r in s]
    if len(rules) != 1:
        got = ", ".join(rules) if rules else "none"
        raise ShowFileError(f, f"give exactly one of 'at', 'every_min' or 'cron' (got {got})",
                            key=k)
    days = _days(s.get("days"), f, f"{k}.days")
    if "cron" in s:
        if "days" in s:
            raise ShowFileError(f, "'days' does not combine with 'cron' (put the days in the "
                                   "cron expression's fifth field)", key=f"{k}.days")
        for extra in ("from", "until"):
            if extra in s:
                raise ShowFileError(f, f"'{extra}' belongs to 'every_min'", key=f"{k}.{extra}")
        cron = s["cron"]
        from croniter import croniter  # type: ignore[import-untyped]  # croniter ships no type hints

        if not isinstance(cron, str) or not croniter.is_valid(cron) or len(cron.split()) != 5:
            raise ShowFileError(f, f"not a valid 5-field cron expression: {cron!r} (minute "
                                   "hour day-of-month month day-of-week)", key=f"{k}.cron")
        _check_cron_fires(cron, f, f"{k}.cron")
        return ShowEntry(name=name, show=show, cron=cron)
    if "at" in s:
        at_raw = s["at"]
        if isinstance(at_raw, str):
            at_raw = [at_raw]
        if not isinstance(at_raw, list) or not at_raw:
            raise ShowFileError(f, "expected a list of local times 'HH:MM'", key=f"{k}.at")
        for extra in ("from", "until"):
            if extra in s:
                raise ShowFileError(f, f"'{extra}' belongs to 'every_min'", key=f"{k}.{extra}")
        times = tuple(sorted({_time(t, f, f"{k}.at[{j}]") for j, t in enumerate(at_raw)}))
        return ShowEntry(name=name, show=show, at=times, days=days)
    every = _number(s, "every_min", f, k, default=None, minimum=1.0, maximum=MAX_EVERY_MIN)
    for req in ("from", "until"):
        if req not in s:
            raise ShowFileError(f, "required with 'every_min' (a local time 'HH:MM')",
                                key=f"{k}.{req}")
    start = _time(s["from"], f, f"{k}.from")
    end = _time(s["until"], f, f"{k}.until")
    if end <= start:
        raise ShowFileError(f, "must be later than 'from' (loops do not span midnight)",
                            key=f"{k}.until")
    return ShowEntry(name=name, show=show, every_min=every, loop=(start, end), days=days)


def _check_cron_fires(cron: str, f: str, key: str) -> None:
    """A cron expression that never fires (``0 10 30 2 *``: 30 February) is refused: the exhibit
    would wait for it for ever."""
    from croniter import croniter  # type: ignore[import-untyped]  # croniter ships no type hints

    start = dt.datetime.now().replace(second=0, microsecond=0)
    try:
        first = croniter(cron, start).get_next(dt.datetime)
    except (ValueError, OverflowError):  # croniter's errors are ValueErrors (2.0 does not export CroniterError)
        first = None
    if first is None or (first - start).days > CRON_HORIZON_DAYS:
        raise ShowFileError(f, f"the cron expression {cron!r} never fires (not within "
                               f"{CRON_HORIZON_DAYS} days); check the day of the month", key=key)


def _parse_idle(raw: Any, f: str, base: Path) -> IdleBehaviour:
    if not isinstance(raw, dict):
        raise ShowFileError(f, "expected a table", key="idle")
    _unknown(raw, _IDLE_KEYS, f, "idle")
    if "show" in raw and "behavior" in raw:
        raise ShowFileError(f, "give 'show' or 'behavior', not both", key="idle")
    options = raw.get("options", {})
    if not isinstance(options, dict):
        raise ShowFileError(f, "expected a table of behaviour options", key="idle.options")
    if "show" in raw:
        if options:
            raise ShowFileError(f, "options belong to 'behavior'", key="idle.options")
        return IdleBehaviour(show=_show_path(raw["show"], f, "idle.show", base))
    if "behavior" in raw:
        b = raw["behavior"]
        if not isinstance(b, str) or not b.strip():
            raise ShowFileError(f, "expected a behaviour name such as 'orbit'",
                                key="idle.behavior")
        _check_idle_behaviour(b, options, f)
        return IdleBehaviour(behavior=b, options=dict(options))
    return IdleBehaviour()


def _check_idle_behaviour(name: str, options: dict[str, Any], f: str) -> None:
    """The behaviour exists in engine.behaviors' registry and takes these options.

    ``target`` (a scene node id, default Earth) is the idle's own option; the rest belong to
    the behaviour. Whether the target exists is checked against the scene when the exhibit
    starts (:func:`console.exhibit.idle.check_idle_target`).
    """
    try:
        get_behavior(name, "idle.behavior")
    except BehaviorParamError as exc:
        raise ShowFileError(f, exc.detail, key="idle.behavior") from exc
    target = options.get(IDLE_TARGET_KEY, DEFAULT_IDLE_TARGET)
    if not isinstance(target, str) or not target.strip():
        raise ShowFileError(f, f"expected a scene node name such as 'Earth', got {target!r}",
                            key=f"idle.options.{IDLE_TARGET_KEY}")
    params = {k: v for k, v in options.items() if k != IDLE_TARGET_KEY}
    for key, value in params.items():  # one at a time, so the error names the key
        try:
            check_behavior(name, {key: value}, f"behavior {name!r}")
        except BehaviorParamError as exc:
            raise ShowFileError(f, exc.detail, key=f"idle.options.{exc.key or key}") from exc
    if "period_s" in params and "angular_speed_deg_s" in params:
        raise ShowFileError(f, "give either period_s or angular_speed_deg_s, not both",
                            key="idle.options.angular_speed_deg_s")


# -- small validators -----------------------------------------------------------------------

def _unknown(raw: dict[str, Any], known: set[str], f: str, where: str | None) -> None:
    extra = sorted(set(raw) - known)
    if extra:
        key = extra[0] if where is None else f"{where}.{extra[0]}"
        raise ShowFileError(f, f"unknown key (known: {', '.join(sorted(known))})", key=key)


def _time(value: Any, f: str, key: str) -> dt.time:
    if isinstance(value, dt.time):
        return value.replace(tzinfo=None)
    if isinstance(value, str):
        try:
            t = dt.time.fromisoformat(value.strip())
        except ValueError:
            pass
        else:
            if t.tzinfo is None:
                return t
    raise ShowFileError(f, f"expected a local time of day 'HH:MM' (24 h, no zone), got "
                           f"{value!r}", key=key)


def _days(value: Any, f: str, key: str) -> frozenset[int]:
    if value is None:
        return frozenset(range(7))
    if not isinstance(value, list) or not value:
        raise ShowFileError(f, f"expected a list of day names ({', '.join(DAY_NAMES)})", key=key)
    out = set()
    for d in value:
        name = str(d).strip().lower()[:3]
        if not isinstance(d, str) or name not in DAY_NAMES:
            raise ShowFileError(f, f"unknown day {d!r} (one of: {', '.join(DAY_NAMES)})",
                                key=key)
        out.add(DAY_NAMES.index(name))
    return frozenset(out)


def _number(raw: dict[str, Any], name: str, f: str, where: str | None, *,
            default: float | None, minimum: float, maximum: float = MAX_SCHEDULE_DELAY_S) -> float:
    key = name if where is None else f"{where}.{name}"
    if name not in raw:
        if default is None:
            raise ShowFileError(f, "required", key=key)
        return default
    v = raw[name]
    if not is_real(v):
        raise ShowFileError(f, f"expected a number, got {v!r}", key=key)
    if v < minimum:
        raise ShowFileError(f, f"must be at least {minimum:g}, got {v!r}", key=key)
    if v > maximum:
        raise ShowFileError(f, f"must be at most {maximum:g}, got {v!r}", key=key)
    return float(v)


def _show_path(value: Any, f: str, key: str, base: Path) -> Path:
    if not isinstance(value, str) or not value.strip():
        raise ShowFileError(f, "expected a show file path", key=key)
    p = Path(value)
    return p if p.is_absolute() else base / p


def verify_show_files(schedule: Schedule) -> None:
    """Raise ShowFileError naming the key of the first show file that does not exist."""
    f = str(schedule.path)
    for i, e in enumerate(schedule.entries):
        if not e.show.is_file():
            raise ShowFileError(f, f"show file not found: {e.show}", key=f"show[{i}].show")
    if schedule.idle.show is not None and not schedule.idle.show.is_file():
        raise ShowFileError(f, f"show file not found: {schedule.idle.show}", key="idle.show")
    if schedule.operator_show is not None and not schedule.operator_show.is_file():
        raise ShowFileError(f, f"show file not found: {schedule.operator_show}",
                            key="operator.show")
