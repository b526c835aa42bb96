"""The operator's view: the snapshot from a real runner, event log and command stream, and its
rendering (rich, as text) and plain lines, without a terminal."""

from __future__ import annotations

import io
import textwrap

import pytest

from domepilot.console.operator import (
    FrameMeter,
    OperatorState,
    OperatorView,
    keys_legend,
    plain_line,
    render_text,
)
from domepilot.console.runner import EventLog, ShowRunner, VirtualClock
from domepilot.console.show import load_show, preflight
from domepilot.devices.commands import Command, CommandKind

SHOW = """
title = "View test"
profile = "monitor"
time = "2026-12-14T20:00:00Z"
start = "Earth"
go_lockout_s = 0.3

[[cue]]
name = "Moon"
flight = { target = "Moon", duration_s = 6.0 }
stop = { duration_s = 2.0 }

[[cue]]
name = "Mars"
flight = { target = "Mars", duration_s = 5.0 }
stop = { until = "go", behavior = "orbit", period_s = 30.0 }

[[cue]]
name = "Jupiter"
flight = { target = "Jupiter", duration_s = 5.0 }
stop = { until = "go" }
"""
BOX = "virtual://box"
PEDAL = "hid-replay://pedal.txt"


@pytest.fixture
def run(tmp_path, scene):
    path = tmp_path / "show.toml"
    path.write_text(textwrap.dedent(SHOW))
    show = load_show(path)
    plans = preflight(show, scene, show.profile)
    clock = VirtualClock(100.0)
    events = EventLog()
    runner = ShowRunner(show, scene, clock=clock, events=events, plans=plans)
    state = OperatorState(show, runner, [BOX, PEDAL], plans=plans, fps=30.0, clock=clock,
                          meter=FrameMeter(30.0, clock=clock), keys="Space GO")
    events.subscribe(state.on_event)
    runner.tick()
    yield show, plans, clock, events, runner, state
    runner.close()


def advance(runner, clock, state, seconds, dt_s=1 / 30):
    for _ in range(int(round(seconds / dt_s))):
        clock.advance(dt_s)
        runner.tick()
        state.frame_shown()


def test_standby_then_flying_then_holding(run):
    show, plans, clock, events, runner, state = run
    snap = state.snapshot()
    assert (snap.state, snap.cue_number, snap.cue_count) == ("standby", 1, 3)
    assert [c.mark for c in snap.cues] == ["standby", "", ""]
    assert snap.next_name == "Moon" and snap.next_flight_s == pytest.approx(plans[0].duration_s)
    assert snap.in_cue_s is None and snap.left_s is None and snap.then_go
    assert [c.stop for c in snap.cues] == ["2 s, hold", "until GO, orbit", "until GO, hold"]

    runner.command(Command(CommandKind.GO, BOX, "button:1", clock()))
    advance(runner, clock, state, 2.0)
    snap = state.snapshot()
    assert snap.state == "flying" and [c.mark for c in snap.cues] == ["current", "standby", ""]
    assert snap.in_cue_s == pytest.approx(2.0, abs=0.05)
    # The flight's planned time left plus the timed stop after it.
    assert snap.left_s == pytest.approx(plans[0].duration_s - 2.0 + 2.0, abs=0.05) and not snap.then_go
    assert snap.next_name == "Mars" and snap.next_flight_s == pytest.approx(plans[1].duration_s)
    box = snap.controllers[0]
    assert (box.url, box.status, box.last_input) == (BOX, "connected", "GO (button:1)")
    assert box.last_input_ago_s == pytest.approx(2.0, abs=0.05)
    assert snap.controllers[1].last_input == "" and snap.controllers[1].last_input_ago_s is None

    advance(runner, clock, state, plans[0].duration_s - 2.0 + 0.5)
    snap = state.snapshot()
    assert snap.state == "holding" and snap.left_s == pytest.approx(1.5, abs=0.1)
    advance(runner, clock, state, 2.0)              # the timed stop ended: standby for Mars
    snap = state.snapshot()
    assert snap.state == "standby" and [c.mark for c in snap.cues] == ["done", "standby", ""]
    assert snap.in_cue_s is None


def test_a_stop_until_go_and_the_last_cue(run):
    show, plans, clock, events, runner, state = run
    runner.command("go", source=BOX)
    advance(runner, clock, state, plans[0].duration_s + 2.5)
    runner.command(Command(CommandKind.GO, PEDAL, "key:b", clock()))
    advance(runner, clock, state, plans[1].duration_s + 0.5)
    snap = state.snapshot()
    assert snap.state == "holding" and snap.cue_name == "Mars"
    assert snap.left_s is None and snap.then_go                   # orbit until GO
    assert snap.next_name == "Jupiter"
    assert snap.controllers[1].last_input == "GO (key:b)"
    runner.command(Command(CommandKind.PAUSE, PEDAL, "key:p", clock()))   # not in this state
    assert state.snapshot().controllers[1].last_input == "PAUSE (key:p), ignored"


def test_controller_lost_reconnecting_and_back(run):
    show, plans, clock, events, runner, state = run
    events.write("notice", clock(), source=PEDAL, kind="lost", reason="unplugged")
    assert state.snapshot().controllers[1].status == "lost"
    clock.advance(1.0)
    line = state.snapshot().controllers[1]
    assert line.status == "reconnecting" and line.since_s == pytest.approx(1.0)
    assert state.snapshot().controllers[0].status == "connected"
    events.write("notice", clock(), source=PEDAL, kind="reopened", reason="back")
    assert state.snapshot().controllers[1].status == "connected"


def test_output_rate_from_the_meter_and_counts_from_the_pacer(run):
    show, plans, clock, events, runner, state = run
    advance(runner, clock, state, 1.0)
    clock.advance(0.2)                                 # one frame shown 7 intervals late
    state.frame_shown()
    out = state.snapshot().output
    assert out.frames == 31 and out.target_fps == 30.0 and (out.late, out.dropped) == (0, 0)
    assert out.fps == pytest.approx(30 / 1.2, rel=0.05)     # the last second holds the gap
    # The live pacer's events (console.output.pacing) carry its totals.
    events.write("frames", clock(), late=3, dropped=2, max_late_ms=40.0, late_total=3, dropped_total=2,
                 shown_total=31)
    events.write("frames", clock(), late=1, dropped=0, max_late_ms=20.0, late_total=4, dropped_total=2,
                 shown_total=61)
    out = state.snapshot().output
    assert (out.late, out.dropped) == (4, 2)


def test_frame_meter_measures_the_rate():
    t = [0.0]
    meter = FrameMeter(60.0, clock=lambda: t[0])
    assert meter.fps is None
    for _ in range(121):
        meter.tick()
        t[0] += 1 / 50.0
    assert meter.fps == pytest.approx(50.0, rel=1e-6) and meter.frames == 121


def test_render_text_shows_everything(run):
    show, plans, clock, events, runner, state = run
    state.set_warnings(["cue 2 'Mars': segment 0: duration lengthened from 3.0 s to 5.0 s"])
    runner.command(Command(CommandKind.GO, BOX, "button:1", clock()))
    advance(runner, clock, state, 1.0)
    events.write("notice", clock(), source=PEDAL, kind="lost", reason="unplugged")
    clock.advance(0.6)
    text = render_text(state.snapshot(), width=120)
    for words in ("domepilot play: View test", "FLYING", "cue 1/3 Moon", "in cue 1.6 s",
                  "> RUNNING", "> STANDBY", "Mars", "until GO, orbit", BOX, "GO (button:1)",
                  PEDAL, "reconnecting", "comfort warnings:", "duration lengthened",
                  "/ 30 fps, 0 late, 0 dropped", "keys: Space GO"):
        assert words in text, (words, text)
    running = next(line for line in text.splitlines() if "> RUNNING" in line)
    standby = next(line for line in text.splitlines() if "> STANDBY" in line)
    assert "Moon" in running and "Mars" in standby
    line = plain_line(state.snapshot())
    assert line.startswith("flying cue 1/3 'Moon'") and "standby 'Mars'" in line
    assert f"{PEDAL} reconnecting" in line


def test_view_plain_lines_when_not_a_terminal(run):
    show, plans, clock, events, runner, state = run
    said = []
    t = [0.0]
    view = OperatorView(state, stream=io.StringIO(), say=said.append, plain_every_s=10.0,
                        wall_clock=lambda: t[0]).start()
    assert not view.live and said[0].startswith("status: standby cue 1/3")
    for _ in range(30 * 25):                 # 25 s of frames at 30 fps
        t[0] += 1 / 30
        view.frame()
    view.close()
    assert len(said) == 3                    # at the start, then every 10 s


def test_view_live_panel_and_a_fault_never_stops_the_show(run):
    show, plans, clock, events, runner, state = run
    out = io.StringIO()
    view = OperatorView(state, live=True, stream=out).start()
    view.frame()
    view.close()
    assert "View test" in out.getvalue() and "STANDBY" in out.getvalue()

    class Broken(OperatorState):
        def snapshot(self, now_s=None):
            raise RuntimeError("boom")

    broken = Broken(show, runner, [BOX], plans=plans, clock=clock)
    view = OperatorView(broken, live=False, say=lambda s: None).start()
    view.frame()                             # logged, not raised
    view.close()


def test_keys_legend_from_the_keyboard_mapping():
    from domepilot.devices.mapping import load_mapping

    class Keyboard:
        url = "keyboard://"
        mapping = load_mapping("keyboard")

    legend = keys_legend([Keyboard()])
    assert "Space/Pagedown/Right/Enter GO" in legend and "P/F5 PAUSE-TOGGLE" in legend
    assert "X/Escape (twice) STOP" in legend
    assert keys_legend([]) == ""



def test_status_from_the_command_stream_and_unmapped_inputs(run):
    """The stream's own status decides (a box that is unplugged and comes back, read by the
    stream's real reader thread); an input its mapping does not name shows as the last input."""
    import threading
    import time

    from domepilot.devices import CommandStream
    from domepilot.devices.controller import Controller
    from domepilot.devices.errors import DeviceLostError, DeviceNotFoundError
    from domepilot.devices.urls import ControllerURL

    class Unpluggable(Controller):
        """A box at the hardware boundary: ``plugged`` says whether it answers."""

        scheme = "test"

        def __init__(self):
            self.plugged = threading.Event()
            self.plugged.set()
            super().__init__(ControllerURL.parse("test://box"))

        def _open_internal(self):
            if not self.plugged.is_set():
                raise DeviceNotFoundError("test://box: not plugged in")

        def _close_internal(self):
            pass

        def _read_internal(self, timeout_s):
            if not self.plugged.is_set():
                raise DeviceLostError("test://box: unplugged")
            time.sleep(min(timeout_s, 0.01))
            return []

    def wait_for(predicate, limit_s=10.0):
        end = time.monotonic() + limit_s
        while not predicate():
            assert time.monotonic() < end, "not reached"
            time.sleep(0.01)

    show, plans, clock, events, runner, _ = run
    box = Unpluggable()
    with CommandStream([box], reconnect_initial_s=0.02, reconnect_max_s=0.05) as stream:
        state = OperatorState(show, runner, ["test://box"], plans=plans, clock=clock, status=stream.status)
        events.subscribe(state.on_event)
        assert state.snapshot().controllers[0].status == "connected"
        events.write("unmapped", clock(), source="test://box", input="key:q", reason="not mapped")
        assert state.snapshot().controllers[0].last_input == "key:q (not mapped)"
        box.plugged.clear()
        wait_for(lambda: state.snapshot().controllers[0].status == "reconnecting")
        box.plugged.set()
        wait_for(lambda: state.snapshot().controllers[0].status == "connected")
    assert state.snapshot().controllers[0].status == "closed"


def test_closing_the_view_stops_and_joins_its_comfort_report_thread():
    """Ctrl-C during standby: the comfort report's thread must be done before the interpreter
    exits (one killed inside SciPy's compiled code aborts the process with SIGABRT)."""
    import threading

    from domepilot.console.operator.snapshot import comfort_warnings
    from domepilot.console.operator.view import OperatorView

    asked = []

    class Plan:
        flight = None

    class Show:
        cues = [object()] * 3

    assert comfort_warnings(Show(), [Plan()] * 3, None, cancelled=lambda: asked.append(1) or True) == []
    assert asked == [1]          # asked before the first cue, and it stopped there

    started, release = threading.Event(), threading.Event()

    def worker():
        started.set()
        release.wait(5)

    stop = threading.Event()
    t = threading.Thread(target=worker, daemon=True)
    t.start()
    view = OperatorView.__new__(OperatorView)
    view._workers, view._live, view._failed, view.latest = [], None, True, None
    view.background(t, stop)
    started.wait(5)
    threading.Timer(0.2, release.set).start()
    view.close()
    assert stop.is_set() and not t.is_alive()
