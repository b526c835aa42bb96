"""console.playback's live loop, one frame ahead: the order of tick, draw and show."""

from __future__ import annotations

from types import SimpleNamespace

from domepilot.console.output import LivePacer
from domepilot.console.playback import play_loop
from domepilot.console.runner import State
from tests.testsupport import FakeClock


class Runner:
    """Flies for ``frames`` ticks, then is finished; records each tick's instant and the
    commands it had by then."""

    def __init__(self, clock: FakeClock, log: list, frames: int) -> None:
        self.clock, self.log, self.frames = clock, log, frames
        self.ticks = 0
        self.commands: list[str] = []
        self.behavior = None
        self.awaiting_go = False
        self.state = State.FLYING
        self.cue_index = 0

    def command(self, command) -> None:
        self.commands.append(command)

    def tick(self, instant):
        self.ticks += 1
        self.clock.advance(0.004)                       # the tick's own work
        if self.ticks >= self.frames:
            self.state = State.FINISHED
        self.log.append(("tick", self.ticks - 1, instant, tuple(self.commands)))
        return SimpleNamespace(index=self.ticks - 1, t_mono_s=instant, state=self.state)


class Stream:
    def __init__(self, clock: FakeClock, log: list) -> None:
        self.clock, self.log = clock, log
        self.pressed_at: float | None = None

    def poll(self):
        if self.pressed_at is not None and self.clock.now_s >= self.pressed_at:
            self.pressed_at = None
            return ["pause"]
        return []

    def notices(self):
        return []

    def set_state(self, state, cue) -> None:
        pass


class Output:
    def __init__(self, clock: FakeClock, log: list) -> None:
        self.clock, self.log = clock, log
        self.vsync = False
        self.quality = None

    def prepare(self, frame):
        self.log.append(("prepare", frame.index))
        self.clock.advance(0.005)
        return ("view", frame.index)

    def draw(self, index, frame, view):
        assert view == ("view", frame.index)           # the view prepared for this very frame
        self.log.append(("draw", index))
        self.clock.advance(0.010)

    def present(self) -> None:
        self.log.append(("present", self.clock.now_s))
        self.clock.advance(0.003)


def test_the_next_frame_is_ticked_while_this_one_is_finished_and_none_after_the_last():
    clock, log = FakeClock(50.0), []
    runner, stream, output = Runner(clock, log, 40), Stream(clock, log), Output(clock, log)
    stream.pressed_at = 50.5                           # a box pressed during the show
    pacer = LivePacer(30.0, clock=clock, sleep=clock.advance)
    result = play_loop(runner, stream, clock, fps=30.0, virtual=False, output=output, pacer=pacer)
    assert result.status == 0 and result.frames == 40 and runner.ticks == 40
    kinds = [entry[0] for entry in log]
    # Frame 0 is ticked and prepared, then each frame is drawn, the next one ticked and
    # prepared, and only then is this one shown; the last frame is shown with no tick after it.
    assert kinds[:2] == ["tick", "prepare"]
    body = kinds[2:]
    assert body == ["draw", "tick", "prepare", "present"] * 39 + ["draw", "present"]
    # Each tick is for a later instant than the frame shown before it, on the 30 fps grid.
    instants = [entry[2] for entry in log if entry[0] == "tick"]
    steps = [b - a for a, b in zip(instants, instants[1:])]
    assert all(abs(s - 1 / 30) < 1e-9 for s in steps[2:]), steps
    # Only the first two frames, picked before any frame's work was measured, are late.
    assert pacer.stats.late <= 2 and pacer.stats.shown == 40
    # Each frame is on the screen at its instant (the present follows its wait).
    shown = [entry[1] for entry in log if entry[0] == "present"]
    assert all(t <= i + 1e-9 for t, i in zip(shown[3:], instants[3:]))
    # The press reached the first tick after it: that frame, drawn ahead, is shown at most
    # about two frames after the press.
    first_with = next(entry for entry in log if entry[0] == "tick" and entry[3])
    assert first_with[3] == ("pause",)
    assert 50.5 <= first_with[2] < 50.5 + 2.5 / 30
