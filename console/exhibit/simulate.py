"""A timeline-only show player: plays cues for their nominal durations, renders nothing.

For dry runs of a schedule (``domepilot exhibit --dry-run``), tests and the soak benchmark. A show
is ``cues`` flights of ``cue_s`` seconds, each followed (when ``wait_for_go``) by a stop that
waits for GO. Faults can be injected: ``fail_next`` makes the next call raise
:class:`SimulatedFault`, ``hang`` (a threading.Event that is set) blocks ``tick``.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from domepilot.console.exhibit.player import PlayerStatus
from domepilot.console.exhibit.schedule import IdleBehaviour
from domepilot.devices.commands import CommandKind


class SimulatedFault(RuntimeError):
    """An injected renderer/runner failure."""


@dataclass(frozen=True)
class SimShow:
    """A show's timeline: ``cues`` flights of ``cue_s`` s, with GO-stops when ``wait_for_go``."""

    cues: int = 4
    cue_s: float = 60.0
    wait_for_go: bool = True


@dataclass
class SimulatedPlayer:
    """Plays :class:`SimShow` timelines; ``shows`` maps a show file name to its timeline."""

    shows: dict[str, SimShow] = field(default_factory=dict)
    default: SimShow = SimShow()
    fail_next: str | None = None          # method name ("tick", "start_show", ...) or None
    hang: threading.Event | None = None
    log: list[tuple[float, str, str]] = field(default_factory=list)
    closed: bool = False
    _show: SimShow | None = None
    _cue: int = 0
    _cue_start_s: float = 0.0
    _waiting: bool = False
    _activity: str = "dark"
    _paused: bool = False
    _last_tick_s: float = 0.0

    def _maybe_fail(self, method: str) -> None:
        if self.closed:
            raise SimulatedFault("player is closed")
        if self.fail_next == method:
            self.fail_next = None
            raise SimulatedFault(f"injected fault in {method}")

    def start_show(self, show: Path, now_s: float, *, from_cue: int = 0) -> None:
        self._maybe_fail("start_show")
        self._show = self.shows.get(Path(show).name, self.default)
        self._cue = min(from_cue, self._show.cues - 1)
        self._cue_start_s = now_s
        self._last_tick_s = now_s
        self._waiting = False
        self._paused = False
        self._activity = "show"
        self.log.append((now_s, "start", f"{Path(show).name}@{self._cue}"))

    def start_idle(self, idle: IdleBehaviour, now_s: float) -> None:
        self._maybe_fail("start_idle")
        self._show = None
        self._activity = "idle"
        self.log.append((now_s, "idle", idle.label))

    def go_dark(self, now_s: float, *, still: Any = None) -> None:
        self._maybe_fail("go_dark")
        self._show = None
        self._activity = "dark"
        self.log.append((now_s, "dark", "" if still is None else "still"))

    def command(self, kind: CommandKind, now_s: float) -> None:
        self._maybe_fail("command")
        self.log.append((now_s, "command", kind.value))
        if self._show is None:
            return
        if kind is CommandKind.GO and self._waiting:
            self._next_cue(now_s)
        elif kind is CommandKind.SKIP:
            self._next_cue(now_s)
        elif kind is CommandKind.STOP:
            self._show = None
            self._activity = "idle"
        elif kind in (CommandKind.PAUSE, CommandKind.PAUSE_TOGGLE, CommandKind.CONTINUE):
            self._paused = kind is CommandKind.PAUSE or (kind is CommandKind.PAUSE_TOGGLE
                                                         and not self._paused)

    def _next_cue(self, now_s: float) -> None:
        assert self._show is not None
        self._waiting = False
        self._cue += 1
        self._cue_start_s = now_s
        if self._cue >= self._show.cues:
            self._show = None
            self._activity = "finished"

    def tick(self, now_s: float) -> PlayerStatus:
        if self._show is None:
            self._last_tick_s = now_s
        if self.hang is not None and self.hang.is_set():
            while self.hang.is_set():
                threading.Event().wait(0.01)
        self._maybe_fail("tick")
        if self._activity == "finished":
            self._activity = "idle"
            return PlayerStatus(activity="show", state="finished", finished=True)
        if self._show is None:
            return PlayerStatus(activity=self._activity, state=self._activity)
        if self._paused:  # a paused flight does not advance
            self._cue_start_s += now_s - self._last_tick_s
        self._last_tick_s = now_s
        if not self._waiting and now_s - self._cue_start_s >= self._show.cue_s:
            if self._show.wait_for_go and self._cue < self._show.cues - 1:
                self._waiting = True
            else:
                self._next_cue(now_s)
                if self._show is None:
                    self._activity = "idle"
                    return PlayerStatus(activity="show", state="finished", finished=True)
        state = "standby" if self._waiting else ("paused" if self._paused else "playing")
        return PlayerStatus(activity="show", state=state, cue_index=self._cue,
                            waiting_for_go=self._waiting)

    def close(self) -> None:
        self.closed = True
