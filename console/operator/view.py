"""The operator's view in the terminal where ``play`` runs.

On a terminal: a rich ``Live`` panel redrawn about 10 times a second (log lines scroll above it).
Otherwise (a log file, a pipe, a systemd journal): one plain status line every ``plain_every_s``.
The show's loop calls :meth:`OperatorView.frame` once per frame; the snapshot is rebuilt there,
in the loop's own thread, at most ``refresh_per_second`` times a second, and the display shows
the latest one. A fault in the view is logged once and the view turns itself off: it never
stops the show.
"""

from __future__ import annotations

import logging
import sys
import threading
import time
from collections.abc import Callable, Sequence
from typing import Any

from domepilot.console.operator.escape import GUARDED_INPUTS
from domepilot.console.operator.panel import plain_line, render_panel
from domepilot.console.operator.snapshot import OperatorSnapshot, OperatorState, comfort_warnings

log = logging.getLogger("console.operator")

REFRESH_PER_SECOND = 10.0
PLAIN_EVERY_S = 10.0
WORKER_JOIN_S = 30.0       # a worker stops after its current cue's report (about a second)


class OperatorView:
    """Shows an :class:`OperatorState`. ``live``: None picks rich Live when ``stream`` (default
    stderr) is a terminal; ``say``: where plain lines go (default: ``stream``)."""

    def __init__(self, state: OperatorState, *, live: bool | None = None, stream: Any = None,
                 refresh_per_second: float = REFRESH_PER_SECOND, plain_every_s: float = PLAIN_EVERY_S,
                 say: Callable[[str], None] | None = None,
                 wall_clock: Callable[[], float] = time.monotonic) -> None:
        self.state = state
        self.stream = stream if stream is not None else sys.stderr
        self.live = _is_terminal(self.stream) if live is None else bool(live)
        self.refresh_s = 1.0 / refresh_per_second
        self.plain_every_s = plain_every_s
        self.say = say or (lambda text: print(text, file=self.stream, flush=True))
        self.wall_clock = wall_clock
        self.latest: OperatorSnapshot | None = None
        self._live: Any = None
        self._workers: list[tuple[threading.Thread, threading.Event]] = []
        self._next_build_s = 0.0
        self._next_plain_s = 0.0
        self._failed = False

    def start(self) -> OperatorView:
        """Begin showing (the first snapshot at once)."""
        try:
            self.latest = self.state.snapshot()
            if self.live:
                from rich.console import Console
                from rich.live import Live

                console = Console(file=self.stream)
                self._live = Live(render_panel(self.latest), console=console,
                                  refresh_per_second=1.0 / self.refresh_s, transient=False,
                                  redirect_stdout=True, redirect_stderr=True)
                self._live.start()
            else:
                self.say(f"status: {plain_line(self.latest)}")
                self._next_plain_s = self.wall_clock() + self.plain_every_s
        except Exception:  # noqa: BLE001 - the view must never stop the show
            self._fail()
        return self

    def frame(self, index: int | None = None, frame: Any = None) -> None:
        """One frame shown (``play_loop``'s ``on_frame(index, frame)`` signature)."""
        if self._failed:
            return
        try:
            self.state.frame_shown()
            now = self.wall_clock()
            if now < self._next_build_s:
                return
            self._next_build_s = now + self.refresh_s
            self.latest = self.state.snapshot()
            if self._live is not None:
                self._live.update(render_panel(self.latest), refresh=False)
            elif not self.live and now >= self._next_plain_s:
                self._next_plain_s = now + self.plain_every_s
                self.say(f"status: {plain_line(self.latest)}")
        except Exception:  # noqa: BLE001 - the view must never stop the show
            self._fail()

    def chain(self, on_frame: Callable[[int, Any], None] | None) -> Callable[[int, Any], None]:
        """An ``on_frame(index, frame)`` that calls ``on_frame`` (if any), then :meth:`frame`."""
        if on_frame is None:
            return self.frame

        def both(index: int, frame: Any) -> None:
            on_frame(index, frame)
            self.frame(index, frame)
        return both

    def background(self, thread: threading.Thread, stop: threading.Event) -> None:
        """A worker of this view that :meth:`close` stops (``stop`` set) and joins."""
        self._workers.append((thread, stop))

    def close(self) -> None:
        """Stop the view's workers, show the last state and stop the display (safe to call twice)."""
        workers, self._workers = self._workers, []
        for _thread, stop in workers:
            stop.set()
        for thread, _stop in workers:
            thread.join(timeout=WORKER_JOIN_S)
        live, self._live = self._live, None
        try:
            if not self._failed:
                self.latest = self.state.snapshot()
            if live is not None:
                if self.latest is not None:
                    live.update(render_panel(self.latest), refresh=True)
                live.stop()
        except Exception:  # noqa: BLE001
            log.exception("operator view: closing failed")

    def _fail(self) -> None:
        self._failed = True
        log.exception("operator view failed; the show goes on without it")
        live, self._live = self._live, None
        if live is not None:
            try:
                live.stop()
            except Exception:  # noqa: BLE001
                pass

    def __enter__(self) -> OperatorView:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.close()


def _is_terminal(stream: Any) -> bool:
    try:
        return bool(stream.isatty())
    except (AttributeError, ValueError, OSError):
        return False


def keys_legend(controllers: Sequence[Any]) -> str:
    """``Space GO, P PAUSE-TOGGLE, ...`` from the mapping of a ``keyboard://`` controller (the
    keys that really work in this terminal), or ``""`` without one. A STOP key that needs a
    second press (Esc, console.operator.escape) is shown as ``Escape (twice)``."""
    for c in controllers:
        if getattr(c, "url", "").startswith("keyboard://"):
            by_command: dict[str, list[str]] = {}
            for name, kind in c.mapping.inputs.items():
                if name.startswith("key:"):
                    twice = " (twice)" if name in GUARDED_INPUTS and kind.value == "stop" else ""
                    by_command.setdefault(kind.value.upper(), []).append(name[4:].capitalize() + twice)
            return ", ".join(f"{'/'.join(keys)} {command}" for command, keys in by_command.items())
    return ""


def start_operator_view(show: Any, runner: Any, stream: Any, events: Any, *, plans: Sequence[Any],
                        profile: Any, fps: float, virtual: bool = False,
                        say: Callable[[str], None] | None = None, live: bool | None = None,
                        output: Any = None, guard: Any = None) -> OperatorView:
    """The operator's view of a ``play`` run, started: subscribed to ``events``, the controllers
    of the command ``stream`` listed, the preflight's comfort warnings worked out in a
    background thread (they appear when ready). ``output``: where the panel goes (stderr);
    ``guard``: the run's EscapeGuard (its prompt is shown after a first Esc)."""
    controllers = stream.controllers
    state = OperatorState(show, runner, [c.url for c in controllers], plans=plans, fps=fps,
                          clock=runner.clock, keys=keys_legend(controllers), virtual=virtual,
                          status=getattr(stream, "status", None), guard=guard)
    events.subscribe(state.on_event)

    stop = threading.Event()

    def warnings() -> None:
        try:
            found = comfort_warnings(show, plans, profile, cancelled=stop.is_set)
            if not stop.is_set():
                state.set_warnings(found)
        except Exception:  # noqa: BLE001 - a report failure only costs the warnings
            log.exception("operator view: the comfort report failed")

    # Joined by OperatorView.close(): a thread still inside SciPy's compiled code when the
    # interpreter exits is killed there, and the C++ runtime aborts the process (exit -6, not
    # the 130 of a Ctrl-C).
    thread = threading.Thread(target=warnings, name="operator-warnings", daemon=True)
    thread.start()
    view = OperatorView(state, live=live, stream=output, say=say)
    view.background(thread, stop)
    return view.start()
