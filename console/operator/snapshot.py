"""What the operator sees, as plain data: one :class:`OperatorSnapshot` built from the runner, the
event log (commands, controller notices, output events) and the frame meter.

:class:`OperatorState` subscribes to the run's :class:`~domepilot.console.runner.EventLog` and
keeps what the runner does not: when each cue began, each controller's status and last input,
the output's late and dropped frames. :meth:`OperatorState.snapshot` reads the runner once and
returns a frozen snapshot, so a display thread can show it while the show goes on. Times are
seconds of the runner's clock (monotonic, or the virtual clock).
"""

from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from domepilot.console.check_report import cue_report

#: A controller counts as "lost" until the stream's first reopen attempt, then "reconnecting".
LOST_BEFORE_RETRY_S = 0.5


@dataclass(frozen=True)
class CueLine:
    """One cue in the list: 1-based ``number``, planned ``flight_s`` (None: not planned), how the
    stop ends (``stop``: ``until GO`` or ``20 s``, with its behaviour) and ``mark``: ``current``,
    ``standby`` (what GO starts next), ``done`` or ``""``."""

    number: int
    name: str
    target: str
    flight_s: float | None
    stop: str
    mark: str = ""


@dataclass(frozen=True)
class ControllerLine:
    """One controller: ``status`` ``connected``, ``lost``, ``reconnecting`` (``since_s`` ago) or
    ``closed``, and its last input (``last_input``: command and input name, or an input its
    mapping does not name; ``last_input_ago_s`` s ago)."""

    url: str
    status: str = "connected"
    since_s: float | None = None
    last_input: str = ""
    last_input_ago_s: float | None = None


@dataclass(frozen=True)
class OutputLine:
    """The picture's pace: measured ``fps`` over the last second (None before two frames), the
    target ``target_fps``, ``late`` frames and ``dropped`` frame slots since the start (the live
    frame pacer's counts, console.output.pacing; none on a virtual clock)."""

    fps: float | None
    target_fps: float
    late: int = 0
    dropped: int = 0
    frames: int = 0


@dataclass(frozen=True)
class OperatorSnapshot:
    """The operator's view at one instant (see the module docstring)."""

    title: str
    state: str
    cue_number: int
    cue_count: int
    cue_name: str
    in_cue_s: float | None          # since the cue's flight began; None in standby
    left_s: float | None            # planned time left in the cue; None: it waits for GO
    then_go: bool                   # after ``left_s`` the cue holds until GO
    next_name: str | None           # the standby cue (what GO starts next)
    next_flight_s: float | None
    cues: tuple[CueLine, ...]
    controllers: tuple[ControllerLine, ...]
    warnings: tuple[str, ...]
    output: OutputLine
    keys: str = ""
    clock: str = "real"
    notes: tuple[str, ...] = field(default_factory=tuple)
    prompt: str | None = None       # the armed Esc: "press Esc again within 2 s to stop"


def stop_text(stop: Any) -> str:
    """``until GO, orbit`` or ``20 s, hold`` for a cue's StopSpec."""
    until = "until GO" if getattr(stop.until, "value", stop.until) == "go" else f"{stop.duration_s:g} s"
    return f"{until}, {stop.behavior}"


class FrameMeter:
    """Frame rate from the wall clock at each frame, over the last ``window_s``."""

    def __init__(self, fps: float, *, clock: Callable[[], float] = time.monotonic,
                 window_s: float = 1.0) -> None:
        self.dt_s = 1.0 / float(fps)
        self.clock = clock
        self.window_s = window_s
        self.frames = 0
        self._times: deque[float] = deque()

    def tick(self) -> None:
        """One frame shown now."""
        now = self.clock()
        self._times.append(now)
        self.frames += 1
        while len(self._times) > 2 and now - self._times[0] > self.window_s:
            self._times.popleft()

    @property
    def fps(self) -> float | None:
        """Frames per second over the window, None before two frames."""
        if len(self._times) < 2 or self._times[-1] <= self._times[0]:
            return None
        return (len(self._times) - 1) / (self._times[-1] - self._times[0])


class OperatorState:
    """Collects the operator's view of a run; ``subscribe`` it to the run's EventLog.

    ``show``: the Show; ``runner``: the ShowRunner; ``controllers``: the URLs (the command
    stream's); ``plans``: the preflight's CuePlans (planned flight durations); ``fps``: the target
    frame rate; ``clock``: the runner's clock; ``status``: the command stream's ``status()``
    (each controller's ``source`` and ``state``: ``open``, ``lost`` while it is reopened,
    ``closed``), which then decides the status; without it the LOST and REOPENED notices do.
    """

    def __init__(self, show: Any, runner: Any, controllers: Sequence[str], *,
                 plans: Sequence[Any] | None = None, fps: float = 30.0,
                 clock: Callable[[], float] = time.monotonic, keys: str = "",
                 virtual: bool = False, meter: FrameMeter | None = None,
                 status: Callable[[], Sequence[dict[str, Any]]] | None = None,
                 guard: Any = None) -> None:
        self.show = show
        self.guard = guard                # console.operator.escape.EscapeGuard, for its prompt
        self.runner = runner
        self.clock = clock
        self.fps = float(fps)
        self.keys = keys
        self.virtual = virtual
        self.meter = meter or FrameMeter(fps)
        self.status = status
        self.plans = list(plans) if plans is not None else []
        self.warnings: tuple[str, ...] = ()
        self._controllers: dict[str, dict[str, Any]] = {str(u): {} for u in controllers}
        self._cue_started: tuple[int, float] | None = None     # (cue, t) of the cue's flight start
        self._late = 0                    # from the frame pacer's ``frames`` events
        self._dropped = 0
        self._notes: deque[str] = deque(maxlen=3)

    # -- inputs ---------------------------------------------------------------------------------

    def on_event(self, record: dict[str, Any]) -> None:
        """An event-log record (EventLog.subscribe)."""
        event = record.get("event")
        t = float(record.get("t_mono_s", 0.0))
        if event == "cue" and record.get("kind") == "cue":
            self._cue_started = (int(record.get("cue", 0)), t)
        elif event == "state" and record.get("to") == "standby":
            self._cue_started = None
        elif event in ("command", "ignored", "rejected"):
            source = str(record.get("source", ""))
            if source in self._controllers:
                what = str(record.get("command", "")).upper()
                if record.get("input"):
                    what += f" ({record['input']})"
                if event != "command":
                    what += f", {event}"
                self._controllers[source].update(last_input=what, last_input_at=t)
        elif event == "confirm":
            source = str(record.get("source", ""))
            if source in self._controllers:
                self._controllers[source].update(last_input=f"STOP ({record.get('input', '?')}), "
                                                            "press again to confirm", last_input_at=t)
        elif event == "unmapped":
            source = str(record.get("source", ""))
            if source in self._controllers:
                self._controllers[source].update(last_input=f"{record.get('input', '?')} (not mapped)",
                                                 last_input_at=t)
        elif event == "notice":
            source = str(record.get("source", ""))
            kind = record.get("kind")
            if source in self._controllers:
                if kind == "lost":
                    self._controllers[source].update(lost_at=t)
                elif kind == "reopened":
                    self._controllers[source].pop("lost_at", None)
            if kind == "go-rejected":
                self._notes.append(str(record.get("reason", "")))
        elif event == "frames":
            # The pacer logs within a second of any late or dropped frame, with its totals.
            self._late = int(record.get("late_total", self._late + int(record.get("late", 0))))
            self._dropped = int(record.get("dropped_total",
                                           self._dropped + int(record.get("dropped", 0))))
        elif event in ("note", "output") and record.get("reason"):
            self._notes.append(str(record["reason"]))

    def frame_shown(self) -> None:
        """One frame went out (the frame meter)."""
        self.meter.tick()

    def set_warnings(self, warnings: Sequence[str]) -> None:
        """The preflight's comfort warnings (cue-prefixed lines)."""
        self.warnings = tuple(warnings)

    # -- the snapshot ---------------------------------------------------------------------------

    def snapshot(self, now_s: float | None = None) -> OperatorSnapshot:
        """The view now (reads the runner once; call from the thread that ticks it)."""
        now = self.clock() if now_s is None else float(now_s)
        r = self.runner
        state = r.state.value
        logical = getattr(r, "_logical_state", r.state).value
        index = int(r.cue_index)
        cues = self.show.cues
        current, standby = _marks(logical, index, len(cues))
        lines = tuple(CueLine(c.index + 1, c.name, c.target, self._planned_s(c.index), stop_text(c.stop),
                              "current" if c.index == current else "standby" if c.index == standby
                              else "done" if (current is not None and c.index < current)
                              or (current is None and c.index < index) or logical == "finished" else "")
                      for c in cues)
        in_cue = None
        if current is not None and self._cue_started is not None and self._cue_started[0] == current:
            in_cue = max(0.0, now - self._cue_started[1])
        left, then_go = self._left(r, logical, index)
        return OperatorSnapshot(
            title=self.show.title, state=state, cue_number=index + 1, cue_count=len(cues),
            cue_name=cues[index].name, in_cue_s=in_cue, left_s=left, then_go=then_go,
            next_name=None if standby is None else cues[standby].name,
            next_flight_s=None if standby is None else self._planned_s(standby),
            cues=lines, controllers=self._controller_lines(now), warnings=self.warnings,
            output=self._output_line(), keys=self.keys, clock="virtual" if self.virtual else "real",
            notes=tuple(self._notes), prompt=None if self.guard is None else self.guard.prompt)

    def _planned_s(self, index: int) -> float | None:
        if index < len(self.plans):
            return float(self.plans[index].duration_s)
        return None

    def _left(self, r: Any, logical: str, index: int) -> tuple[float | None, bool]:
        stop = self.show.cues[index].stop
        timed = getattr(stop.until, "value", stop.until) != "go"
        if logical in ("flying", "paused"):
            flight = r.flight_left_s
            if flight is None:
                return None, True
            return flight + (stop.duration_s if timed else 0.0), not timed
        if logical == "holding":
            left = r.stop_left_s
            return left, left is None
        return None, logical != "finished"

    def _controller_lines(self, now: float) -> tuple[ControllerLine, ...]:
        states: dict[str, str] = {}
        if self.status is not None:
            for line in self.status():
                source = str(line.get("source", ""))
                states[source] = str(line.get("state", "open"))
                self._controllers.setdefault(source, {})
        out = []
        for url, info in self._controllers.items():
            status, since = "connected", None
            lost = states.get(url) == "lost" if states else "lost_at" in info
            if lost:
                since = max(0.0, now - info["lost_at"]) if "lost_at" in info else None
                status = "lost" if since is not None and since < LOST_BEFORE_RETRY_S else "reconnecting"
            elif states.get(url) == "closed":
                status = "closed"
            ago = None if "last_input_at" not in info else max(0.0, now - info["last_input_at"])
            out.append(ControllerLine(url, status, since, info.get("last_input", ""), ago))
        return tuple(out)

    def _output_line(self) -> OutputLine:
        fps = self.meter.fps
        if fps is not None and not math.isfinite(fps):
            fps = None
        return OutputLine(fps, self.fps, self._late, self._dropped, self.meter.frames)


def _marks(logical: str, index: int, count: int) -> tuple[int | None, int | None]:
    """(current, standby) cue indices, QLab style: the cue running, and the one GO starts next."""
    if logical == "standby":
        return None, index
    if logical == "finished":
        return None, None
    return index, (index + 1 if index + 1 < count else None)


def comfort_warnings(show: Any, plans: Sequence[Any], profile: Any,
                     cancelled: Callable[[], bool] = lambda: False) -> list[str]:
    """The preflight's comfort findings per cue (limit violations first, then warnings), as
    ``cue N 'name': ...`` lines, from the same report as ``domepilot check``. ``cancelled`` is
    asked before each cue: when it says yes the lines so far are returned."""
    out: list[str] = []
    for cue, plan in zip(show.cues, plans):
        if cancelled():
            break
        flight = getattr(plan, "flight", None)
        if flight is None:
            continue
        report = cue_report(cue, flight.path, profile)
        where = f"cue {cue.index + 1} {cue.name!r}"
        for v in report["violations"]:
            out.append(f"{where}: {_violation_text(v)}")
        out.extend(f"{where}: {w}" for w in report["warnings"])
    return out


def _violation_text(v: dict[str, Any]) -> str:
    """One comfort-limit violation as a sentence (the keys of engine.path.build.comfort_violations)."""
    name = str(v.get("figure", v.get("limit", "limit"))).replace("_", " ")
    value, limit = v.get("value"), v.get("limit_value", v.get("max"))
    text = f"{name} over the profile's limit"
    if isinstance(value, (int, float)) and isinstance(limit, (int, float)):
        text = f"{name} {value:.3g}, limit {limit:.3g}"
    if isinstance(v.get("min_duration_s"), (int, float)):
        text += f" (needs at least {v['min_duration_s']:.1f} s)"
    return text
