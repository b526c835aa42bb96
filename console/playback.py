"""The frame loop that plays a show: commands in, one runner tick per frame, frames out.

Used by ``domepilot play`` and ``domepilot demo`` (and any front end that has a command stream):
each frame it feeds the stream's commands to the runner, ticks it, pushes the lamp state back to
the controllers, hands the frame to ``on_frame`` and paces itself — in real time, or on a virtual
clock as fast as the machine allows (waiting in real time only where the show waits for GO).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass

from domepilot.console.output.pacing import LivePacer
from domepilot.console.runner import State
from domepilot.console.runner.events import write_notice


class LampState:
    """Pushes the runner's state to the controllers' lamps when it changes.

    Whenever the runner waits for GO (standby, or a stop that holds until GO) the lamps show
    ``standby``: the GO lamp lights, and a ``virtual://NAME?auto=standby`` box presses GO.
    """

    def __init__(self, stream) -> None:
        self.stream = stream
        self.last: tuple[str, int | None] | None = None
        self._changes = 0

    def update(self, runner) -> None:
        state = "standby" if runner.awaiting_go else runner.state.value
        key = (state, runner.cue_index)
        changes = getattr(runner, "state_changes", 0)
        if key == self.last and changes != self._changes:
            # The runner left this state and came back within one frame (a flight shorter than a
            # frame: standby -> flying -> holding until GO): the boxes must see it leave, or a
            # box that presses GO on entering standby never presses again.
            self.stream.set_state("flying", runner.cue_index)
            self.last = None
        self._changes = changes
        if key != self.last:
            self.last = key
            self.stream.set_state(state, runner.cue_index)


class FramePacer:
    """Holds a loop to one frame every ``dt_s`` of real time; a late frame is not caught up in a
    burst (the next deadline restarts from now)."""

    def __init__(self, dt_s: float, start_s: float | None = None) -> None:
        self.dt_s = dt_s
        self.deadline = time.monotonic() if start_s is None else start_s

    def wait(self) -> None:
        """Sleep until the next frame is due."""
        self.deadline += self.dt_s
        wait = self.deadline - time.monotonic()
        if wait > 0:
            time.sleep(wait)
        else:
            self.deadline = time.monotonic()


@dataclass
class PlaybackResult:
    """How a playback ended: ``status`` 0 = finished, 1 = stopped by ``max_seconds``.
    ``late`` and ``dropped``: frames shown late and frame slots skipped (real-time clock)."""

    status: int
    frames: int
    show_time_s: float
    final_state: str
    late: int = 0
    dropped: int = 0


def play_loop(runner, stream, clock, *, fps: float, virtual: bool, events=None,
              on_frame: Callable[[int, object], None] | None = None, output=None,
              max_seconds: float | None = None, pacer=None, guard=None) -> PlaybackResult:
    """Run ``runner`` until the show is finished (and its last behaviour at rest).

    ``clock`` is ``time.monotonic`` for real time or a ``VirtualClock`` when ``virtual``.
    ``output`` (``draw(index, frame)`` then ``present()``, e.g. console.output.RunnerOutput)
    gets every frame; in real time each frame is ticked for the instant it will be shown
    (console.output.pacing.LivePacer, or ``pacer``), drawn, held until that instant and shown.
    ``on_frame(index, frame)`` is called after the draw. ``guard`` (console.operator.EscapeGuard)
    holds back a first Esc: STOP from Esc needs a second press within 2 s.
    """
    lamps = LampState(stream)
    lamps.update(runner)
    if virtual:
        return _virtual_loop(runner, stream, clock, lamps, 1.0 / fps, events=events,
                             on_frame=on_frame, output=output, max_seconds=max_seconds, guard=guard)
    if pacer is None:
        pacer = LivePacer(fps, clock=clock, events=events,
                          vsync=bool(getattr(output, "vsync", False)),
                          quality=getattr(output, "quality", None))
    return _live_loop(runner, stream, clock, lamps, pacer, events=events, on_frame=on_frame,
                      output=output, max_seconds=max_seconds, guard=guard)


def _take_commands(runner, stream, clock, events, guard) -> None:
    """Feed the stream's commands to the runner and log the controllers' notices."""
    for command in stream.poll():
        if guard is None or guard.admit(command):
            runner.command(command)
    if events is not None:
        for notice in stream.notices():
            write_notice(events, clock(), notice)


def _ends(runner, frame, started: float, max_seconds: float | None) -> int | None:
    """The playback's status if it ends with ``frame`` (0 finished, 1 ``max_seconds``), else None."""
    behavior = runner.behavior
    if frame.state is State.FINISHED and (behavior is None or behavior.at_rest):
        return 0
    if max_seconds is not None and frame.t_mono_s - started >= max_seconds:
        return 1
    return None


def _live_loop(runner, stream, clock, lamps: LampState, pacer, *, events, on_frame, output,
               max_seconds: float | None, guard) -> PlaybackResult:
    """Real time, one frame ahead: while the GL driver still rasterises a frame (a software
    rasteriser does so on its own threads until the swap), the next frame is ticked and its
    view computed (console.output.RunnerOutput.prepare), so that the CPU's two kinds of work
    overlap instead of taking turns. Commands reach the runner before each tick, as before."""
    started = clock()
    prepare = getattr(output, "prepare", None)
    finish = getattr(output, "finish_drawing", None)
    instant = pacer.next_instant()
    _take_commands(runner, stream, clock, events, guard)
    frame = runner.tick(instant)
    lamps.update(runner)
    view = prepare(frame) if prepare is not None else None
    frame_no = 0
    while True:
        if output is not None:
            if prepare is not None:
                output.draw(frame_no, frame, view)
            else:
                output.draw(frame_no, frame)
        if on_frame is not None:
            on_frame(frame_no, frame)
        status = _ends(runner, frame, started, max_seconds)
        if status is None:
            # The next frame, picked and ticked before this one is shown (see the docstring).
            next_instant = pacer.next_instant(ahead_of=instant)
            _take_commands(runner, stream, clock, events, guard)
            next_frame = runner.tick(next_instant)
            lamps.update(runner)
            next_view = prepare(next_frame) if prepare is not None else None
        if finish is not None:
            finish()          # the rasterising left (without vsync) counts as the frame's work
        pacer.wait_until(instant)
        if output is not None:
            output.present()
        pacer.shown(instant)
        frame_no += 1
        if status is not None:
            pacer.flush()
            stats = pacer.stats
            return PlaybackResult(status, frame_no, frame.t_mono_s - started, frame.state.value,
                                  stats.late, stats.dropped)
        instant, frame, view = next_instant, next_frame, next_view


def _virtual_loop(runner, stream, clock, lamps: LampState, dt_s: float, *, events, on_frame,
                  output, max_seconds: float | None, guard) -> PlaybackResult:
    """On a virtual clock, as fast as the machine allows; in real time only where the show
    waits for GO."""
    started = clock()
    frame_no = 0
    while True:
        _take_commands(runner, stream, clock, events, guard)
        frame = runner.tick(None)
        lamps.update(runner)
        if output is not None:
            output.draw(frame_no, frame)
        if on_frame is not None:
            on_frame(frame_no, frame)
        if output is not None:
            output.present()
        frame_no += 1
        status = _ends(runner, frame, started, max_seconds)
        if status is not None:
            return PlaybackResult(status, frame_no, frame.t_mono_s - started, frame.state.value)
        if runner.awaiting_go:
            # Only the operator moves the show on: wait for a command, one frame in real time.
            command = stream.get(timeout_s=dt_s)
            if command is not None and (guard is None or guard.admit(command)):
                runner.command(command)
        clock.advance(dt_s)
