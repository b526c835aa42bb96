"""Show files (TOML) -> :class:`~console.show.model.Show`, validated key by key.

Every error is a :class:`~console.errors.ShowFileError` naming the file, the cue, the key and,
where it can be found, the line. Unknown keys are errors (a typo must not be silently ignored).
Scene-dependent checks (do the targets exist, can each flight be planned) are in
:mod:`console.show.preflight`. See docs/shows.md for the format.
"""

from __future__ import annotations

import difflib
import unicodedata
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from domepilot import shows
from domepilot.console.errors import ShowFileError
from domepilot.console.show.lines import LineIndex
from domepilot.console.show.model import Cue, Show, StopSpec, Until, Waypoint
from domepilot.engine.behaviors import BEHAVIORS, BehaviorParamError, check_behavior
from domepilot.engine.ephemeris import range_problem
from domepilot.engine.errors import EngineError, NavigationStateError, SpecError, TimeFormatError
from domepilot.engine.formats.errors import ExtentError
from domepilot.engine.formats.navigation import check_extent
from domepilot.engine.formats.recorded_flight import recording_end_anchor
from domepilot.engine.formats.text import read_utf8
from domepilot.engine.navstate import MAX_DISTANCE_M, NavigationState
from domepilot.engine.path.curves import DEFAULT_CURVE, get_curve
from domepilot.engine.path.spec import MAX_FLIGHT_S, MAX_STOP_S, Instruction
from domepilot.engine.profile import ProfileError, load_profile
from domepilot.engine.timeutil import parse_time
from domepilot.limits import MAX_EASE_S, MAX_TIME_RATE, MIN_OFFSET_M, MIN_TIME_STEP_S
from domepilot.userfile import load_toml
from domepilot.values import is_real, is_vec3

SHOW_KEYS = ("title", "description", "profile", "curve", "time", "time_rate", "start", "start_state",
             "default_stop", "go_lockout_s", "pause_ease_s", "blackout_fade_s", "cue")
CUE_KEYS = ("name", "notes", "flight", "stop", "auto_follow")
TARGET_KEYS = ("target", "height_m", "position_m", "navigation_state", "duration_s", "curve",
               "use_target_up")
FLIGHT_KEYS = TARGET_KEYS + ("waypoints", "recording")
WAYPOINT_KEYS = TARGET_KEYS + ("time_s",)
STOP_KEYS = ("until", "duration_s", "behavior")

# Upper bounds that catch a slipped exponent before it reaches the planner: the path engine's
# (engine.path.spec, engine.navstate) for flights, timed stops and distances.


def resolve_show(name_or_path: str | Path) -> Path:
    """A show file by path, or a shipped show by name (``thesis_example``)."""
    p = Path(name_or_path)
    if p.is_dir():
        raise ShowFileError(str(p), "is a folder, not a show file (give the .toml file in it)")
    if p.exists():
        return p   # a FIFO or a device too: the reader refuses it, saying what it is
    found = shows.resolve(str(name_or_path))
    if found is not None:
        return found
    shipped = sorted(f.stem for f in shows.data_dir().glob("*.toml"))
    raise ShowFileError(str(name_or_path), f"no such show file, and no shipped show of that name "
                                           f"(shipped: {', '.join(shipped)})")


def load_show(name_or_path: str | Path) -> Show:
    """Read and validate a show file (no scene checks; see :func:`console.show.preflight`)."""
    path = resolve_show(name_or_path)
    return parse_show(read_utf8(path, "a show file", error=_show_file_error), path)


def _show_file_error(path: Path, message: str) -> ShowFileError:
    return ShowFileError(str(path), message)


def parse_show(text: str, path: str | Path = "show.toml") -> Show:
    """Validate show ``text`` (TOML) from file ``path``."""
    return _Parser(text, Path(path)).show()


def _has_control(text: str) -> bool:
    return any(unicodedata.category(c) == "Cc" for c in text)


def _printable(text: str) -> str:
    """``text`` with control characters escaped (for labels in messages)."""
    return repr(text)[1:-1] if _has_control(text) else text


class _Parser:
    def __init__(self, text: str, path: Path) -> None:
        self.path = path
        self.file = str(path)
        self.default_curve: str | None = None   # the show's curve, once read (cues need it)

        def error(_source: Any, message: str, line: int | None = None) -> ShowFileError:
            return ShowFileError(self.file, message, line=line)

        text = text[1:] if text.startswith("\ufeff") else text   # a byte-order mark, as from a file
        self.data = load_toml(text, self.path, error, syntax_error=error)
        self.lines = LineIndex(text)
        self.cue_names: list[str] = []
        self._seen_names: dict[str, int] = {}

    # -- errors -------------------------------------------------------------------------------

    def error(self, message: str, cue: int | None = None, key: str | None = None) -> ShowFileError:
        table, _, last = (key or "").rpartition(".")
        line = self.lines.line(cue, table, last or None)
        label = None
        if cue is not None:
            label = self.cue_names[cue] if cue < len(self.cue_names) and self.cue_names[cue] else f"#{cue + 1}"
        return ShowFileError(self.file, message, cue=label, key=key, line=line)

    def unknown(self, table: dict, known: tuple[str, ...], cue: int | None, prefix: str,
                extra: tuple[str, ...] = ()) -> None:
        for key in table:
            if key not in known and key not in extra:
                close = difflib.get_close_matches(str(key), known + extra, n=1, cutoff=0.6)
                hint = f"did you mean {close[0]!r}? " if close else ""
                raise self.error(f"unknown key; {hint}known keys here: {', '.join(known + extra)}",
                                 cue, f"{prefix}{key}")

    def number(self, value: Any, cue: int | None, key: str, what: str, *, positive: bool = False,
               non_negative: bool = False, maximum: float | None = None, minimum: float | None = None) -> float:
        ok = is_real(value) and not (positive and value <= 0) and not (non_negative and value < 0)
        if not ok:
            raise self.error(f"must be {what}, got {value!r}", cue, key)
        if minimum is not None and value < minimum:
            raise self.error(f"must be {what} and at least {minimum:g}, got {value!r}", cue, key)
        if maximum is not None and value > maximum:
            raise self.error(f"must be {what} and at most {maximum:g}, got {value!r}", cue, key)
        return float(value)

    def text(self, value: Any, cue: int | None, key: str, what: str, one_line: bool = False) -> str:
        if not isinstance(value, str) or not value.strip():
            raise self.error(f"must be {what}, got {value!r}", cue, key)
        if one_line and _has_control(value):
            # A newline or an ANSI escape in a name would be printed raw by every report and log.
            raise self.error(f"must be {what} on one line, without control characters "
                             f"(newlines, escapes), got {value!r}", cue, key)
        return value

    def table(self, value: Any, cue: int | None, key: str, what: str) -> dict:
        if not isinstance(value, dict):
            raise self.error(f"must be a table ({what}), got {value!r}", cue, key)
        return value

    # -- show level ---------------------------------------------------------------------------

    def show(self) -> Show:
        d = self.data
        self.unknown(d, SHOW_KEYS, None, "")
        # Cue names first, so that errors anywhere can name their cue.
        raw_cues = d.get("cue")
        if raw_cues is None:
            raise self.error("missing: a show needs at least one [[cue]] table", None, "cue")
        if not isinstance(raw_cues, list) or not raw_cues or not all(isinstance(c, dict) for c in raw_cues):
            raise self.error("must be one or more [[cue]] tables", None, "cue")
        self.cue_names = [_printable(c["name"]) if isinstance(c.get("name"), str) else "" for c in raw_cues]
        if "title" not in d:
            raise self.error("missing: give the show a title", None, "title")
        kw: dict[str, Any] = {"title": self.text(d["title"], None, "title", "a non-empty string",
                                                 one_line=True)}
        if "profile" in d:
            kw["profile"] = self.profile(d["profile"])
        if "curve" in d:
            kw["curve"] = self.curve(d["curve"], None, "curve")
        self.default_curve = kw.get("curve")
        if "time" in d:
            kw["time"] = self.time(d["time"])
        if "time_rate" in d:
            kw["time_rate"] = self.number(d["time_rate"], None, "time_rate",
                                          "a number of simulation seconds per second (0: fixed time)",
                                          minimum=-MAX_TIME_RATE, maximum=MAX_TIME_RATE)
        for key, what in (("go_lockout_s", "seconds >= 0"), ("pause_ease_s", "seconds >= 0"),
                          ("blackout_fade_s", "seconds >= 0")):
            if key in d:
                kw[key] = self.number(d[key], None, key, what, non_negative=True, maximum=MAX_EASE_S)
        if "start" in d and "start_state" in d:
            raise self.error("give either start (a node) or [start_state] (a navigation state), "
                             "not both", None, "start_state")
        if "start" in d:
            kw["start"] = self.text(d["start"], None, "start", "a node identifier")
        if "start_state" in d:
            kw["start"] = self.navigation_state(d["start_state"], None, "start_state")
        default_stop = StopSpec()
        if "default_stop" in d:
            default_stop = self.stop(self.table(d["default_stop"], None, "default_stop", "until, behavior"),
                                     None, "default_stop.", StopSpec())
        kw["default_stop"] = default_stop
        cues = tuple(self.cue(c, i, default_stop, len(raw_cues)) for i, c in enumerate(raw_cues))
        return Show(file=self.path, cues=cues, **kw)

    def profile(self, value: Any) -> str:
        name = self.text(value, None, "profile", "a display profile name or file")
        try:
            load_profile(name)
        except ProfileError as exc:
            raise self.error(str(exc), None, "profile") from None
        return name

    def curve(self, value: Any, cue: int | None, key: str) -> str:
        try:
            get_curve(value, "curve")
        except SpecError as exc:
            raise self.error(exc.detail, cue, key) from exc
        return value

    def time(self, value: Any) -> str | float:
        if isinstance(value, bool) or not isinstance(value, (str, int, float)):
            raise self.error("must be ISO-8601 UTC text or J2000 TDB seconds", None, "time")
        try:
            t_tdb_s = parse_time(value, "time")
        except TimeFormatError as exc:
            raise self.error(exc.detail, None, "time") from exc
        problem = range_problem(t_tdb_s)
        if problem:
            raise self.error(problem, None, "time")
        return value

    def navigation_state(self, value: Any, cue: int | None, key: str):
        self.table(value, cue, key, "a navigation state: Anchor, Position, ...")
        try:
            state = NavigationState.from_dict(value, "navigation state")
        except NavigationStateError as exc:
            raise self.error(exc.detail, cue, f"{key}.{exc.key}" if exc.key else key) from exc
        try:
            return check_extent(state, "navigation state")
        except ExtentError as exc:
            raise self.error(exc.detail, cue, f"{key}.{exc.key}") from exc

    # -- cues ---------------------------------------------------------------------------------

    def cue(self, c: dict, i: int, default_stop: StopSpec, n_cues: int) -> Cue:
        self.unknown(c, CUE_KEYS, i, "")
        if "name" not in c:
            raise self.error("missing: every cue needs a name", i, "name")
        name = self.text(c["name"], i, "name", "a non-empty string", one_line=True)
        if name in self._seen_names:
            raise self.error(f"another cue has this name (cue #{self._seen_names[name] + 1}); cue names "
                             "must differ, reports and jumps go by name", i, "name")
        self._seen_names[name] = i
        if "flight" not in c:
            raise self.error("missing: every cue needs a [cue.flight] with a target", i, "flight")
        flight = self.table(c["flight"], i, "flight", "target, duration_s, ... or waypoints")
        self.unknown(flight, FLIGHT_KEYS, i, "flight.")
        duration = None
        if "duration_s" in flight:
            duration = self.number(flight["duration_s"], i, "flight.duration_s",
                                   "a positive number of seconds", positive=True, maximum=MAX_FLIGHT_S,
                                   minimum=MIN_TIME_STEP_S)
        curve = self.curve(flight["curve"], i, "flight.curve") if "curve" in flight else None
        recording = None
        if "recording" in flight:
            for key in ("target", "navigation_state", "height_m", "position_m", "waypoints", "duration_s",
                        "use_target_up"):
                if key in flight:
                    raise self.error("not allowed together with recording (the recording gives the whole "
                                     "flight; curve applies to the flight that joins it)", i, f"flight.{key}")
            recording, last_anchor = self.recording(flight["recording"], i)
            waypoints: tuple[Waypoint, ...] = (Waypoint(Instruction(0, "flight", "Node", last_anchor)),)
            one_motion = False
        elif "waypoints" in flight:
            for key in ("target", "navigation_state", "height_m", "position_m"):
                if key in flight:
                    raise self.error("not allowed together with waypoints (each waypoint names its own "
                                     "target)", i, f"flight.{key}")
            items = flight["waypoints"]
            if not isinstance(items, list) or not items or not all(isinstance(w, dict) for w in items):
                raise self.error("must be a non-empty list of tables (target, height_m, ...)", i,
                                 "flight.waypoints")
            waypoints = tuple(self.waypoint(w, i, f"flight.waypoints[{k}].") for k, w in enumerate(items))
            if duration is not None and any(w.instruction.duration_s is not None for w in waypoints):
                raise self.error("give the flight's duration_s or each waypoint's, not both", i,
                                 "flight.duration_s")
            one_motion = self.one_motion(waypoints, curve or self.default_curve)
            waypoints = self.waypoint_times(items, waypoints, one_motion, duration, i)
        else:
            one_motion = False
            waypoints = (self.waypoint({k: v for k, v in flight.items() if k not in ("duration_s", "curve")},
                                       i, "flight."),)
        stop_table = c.get("stop", {})
        self.table(stop_table, i, "stop", "until or duration_s, behavior and its parameters")
        stop = self.stop(stop_table, i, "stop.", default_stop)
        auto = c.get("auto_follow", False)
        if not isinstance(auto, bool):
            raise self.error(f"must be true or false, got {auto!r}", i, "auto_follow")
        if auto and stop.until is Until.GO:
            raise self.error("auto_follow needs a timed stop (stop.duration_s); a stop until GO "
                             "waits for the operator", i, "auto_follow")
        return Cue(i, name, waypoints, stop, auto, duration, curve, one_motion, recording)

    def recording(self, value: Any, i: int) -> tuple[Path, str]:
        """A recorded flight's file (relative to the show file) and the node it ends at; the file
        is read here, so a show with a bad recording is refused before anything plays."""
        text = self.text(value, i, "flight.recording", "the name of a recording file (.osrectxt, .osrec, "
                                                         ".gsc, .csv or .json)")
        p = Path(text)
        if not p.is_absolute():
            p = self.path.parent / p
        try:
            return p, recording_end_anchor(p)
        except EngineError as exc:
            raise self.error(f"cannot use the recording: {exc}", i, "flight.recording") from None

    @staticmethod
    def one_motion(waypoints: tuple[Waypoint, ...], curve: str | None) -> bool:
        """Several waypoints pass in one motion when the curve can (the default Comfort) and no
        waypoint asks for a segment of its own (its own duration_s or curve)."""
        if len(waypoints) < 2 or any(w.own_segment for w in waypoints):
            return False
        return bool(get_curve(curve or DEFAULT_CURVE).accepts_waypoints)

    def waypoint_times(self, items: list, waypoints: tuple[Waypoint, ...], one_motion: bool,
                       duration: float | None, i: int) -> tuple[Waypoint, ...]:
        """Check each waypoint's ``time_s`` (passed in one motion, increasing, inside the flight)."""
        last = 0.0
        out = []
        for k, (item, wp) in enumerate(zip(items, waypoints)):
            out.append(wp)
            if "time_s" not in item:
                continue
            key = f"flight.waypoints[{k}].time_s"
            t = self.number(item["time_s"], i, key, "a positive number of seconds after the flight starts",
                            positive=True, minimum=MIN_TIME_STEP_S, maximum=MAX_FLIGHT_S)
            if k == len(items) - 1:
                raise self.error("the last waypoint is the flight's end: give the flight a duration_s "
                                 "instead", i, key)
            if not one_motion:
                raise self.error("times apply to waypoints passed in one motion (the Comfort curve, no "
                                 "waypoint with its own duration_s or curve)", i, key)
            if duration is None:
                raise self.error("needs the flight's duration_s (a time is measured within a motion of "
                                 "known length)", i, key)
            if t <= last or t >= duration:
                raise self.error(f"must lie after the previous waypoint's time and before the flight's "
                                 f"duration_s ({duration:g} s), got {t:g}", i, key)
            last = t
            out[-1] = replace(wp, time_s=t)
        return tuple(out)

    def waypoint(self, w: dict, i: int, prefix: str) -> Waypoint:
        """One waypoint's keys, checked, as the path engine's typed instruction (its ``where`` is
        set when the cue's flight is put together: ``Cue.path_spec``)."""
        self.unknown(w, WAYPOINT_KEYS if prefix != "flight." else FLIGHT_KEYS, i, prefix)
        kw: dict[str, Any] = {}
        if "navigation_state" in w:
            for key in ("target", "height_m", "position_m"):
                if key in w:
                    raise self.error("not allowed with navigation_state (the navigation state gives "
                                     "the whole end state)", i, f"{prefix}{key}")
            target_type = "NavigationState"
            kw["navigation_state"] = self.navigation_state(w["navigation_state"], i, f"{prefix}navigation_state")
        else:
            if "target" not in w:
                raise self.error("missing: give a target node (or a navigation_state)", i, f"{prefix}target")
            target_type = "Node"
            kw["target"] = self.text(w["target"], i, f"{prefix}target", "a node identifier")
            if "height_m" in w and "position_m" in w:
                raise self.error("give either height_m or position_m, not both", i, f"{prefix}position_m")
            if "height_m" in w:
                kw["height_m"] = self.number(w["height_m"], i, f"{prefix}height_m",
                                             "metres >= 0 above the target's bounding sphere", non_negative=True,
                                             maximum=MAX_DISTANCE_M)
            if "position_m" in w:
                pos = w["position_m"]
                if (not isinstance(pos, list) or not is_vec3(pos)
                        or max(abs(x) for x in pos) < MIN_OFFSET_M or max(abs(x) for x in pos) > MAX_DISTANCE_M):
                    raise self.error(f"must be three numbers (m from the target's centre, world axes), "
                                     f"not all zero (at least {MIN_OFFSET_M:g} m), each at most "
                                     f"{MAX_DISTANCE_M:g} in size, got {pos!r}",
                                     i, f"{prefix}position_m")
                kw["position_m"] = np.array([float(x) for x in pos], dtype=float)
        if "duration_s" in w:
            kw["duration_s"] = self.number(w["duration_s"], i, f"{prefix}duration_s",
                                           "a positive number of seconds", positive=True,
                                           maximum=MAX_FLIGHT_S, minimum=MIN_TIME_STEP_S)
        if "curve" in w:
            kw["path_type"] = self.curve(w["curve"], i, f"{prefix}curve")
        if "use_target_up" in w:
            if not isinstance(w["use_target_up"], bool):
                raise self.error(f"must be true or false, got {w['use_target_up']!r}", i, f"{prefix}use_target_up")
            kw["use_target_up"] = w["use_target_up"]
        # Every key is checked above with the engine's bounds; the instruction is used as it is.
        return Waypoint(Instruction(0, prefix.rstrip("."), target_type, **kw))

    def stop(self, s: dict, cue: int | None, prefix: str, default: StopSpec) -> StopSpec:
        behavior = s.get("behavior", default.behavior)
        if not isinstance(behavior, str) or behavior not in BEHAVIORS:
            close = difflib.get_close_matches(str(behavior), list(BEHAVIORS), n=1)
            hint = f"did you mean {close[0]!r}? " if close else ""
            raise self.error(f"unknown behavior {behavior!r}; {hint}known: {', '.join(sorted(BEHAVIORS))}",
                             cue, f"{prefix}behavior")
        param_keys = tuple(BEHAVIORS[behavior].PARAMS)
        self.unknown(s, STOP_KEYS, cue, prefix, param_keys)
        if "until" in s and "duration_s" in s:
            raise self.error('give either until = "go" or duration_s, not both', cue, f"{prefix}duration_s")
        if "until" in s:
            if s["until"] != "go":
                raise self.error(f'must be "go" (for a timed stop use duration_s), got {s["until"]!r}',
                                 cue, f"{prefix}until")
            until, duration = Until.GO, 0.0
        elif "duration_s" in s:
            until = Until.DURATION
            duration = self.number(s["duration_s"], cue, f"{prefix}duration_s", "seconds >= 0",
                                   non_negative=True, maximum=MAX_STOP_S)
        else:
            until, duration = default.until, default.duration_s
        params = {k: v for k, v in s.items() if k not in STOP_KEYS}
        if "behavior" not in s:
            params = {**default.params, **params}
        try:
            checked = check_behavior(behavior, params, "stop")
        except BehaviorParamError as exc:
            raise self.error(exc.detail, cue, f"{prefix}{exc.key or 'behavior'}") from exc
        return StopSpec(until, duration, behavior, {k: checked[k] for k in params})
