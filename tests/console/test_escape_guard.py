"""Esc as a guarded STOP (console.operator.escape): the first Esc arms, a second within 2 s stops.

Unit tests on a FakeClock, the operator's view with the prompt, and `domepilot play` on a real
pseudo-terminal with the keyboard:// controller.
"""

from __future__ import annotations

import json
import os
import pty
import select
import subprocess
import sys
import time

import pytest
from testsupport import FakeClock

from domepilot.console.operator import EscapeGuard, OperatorState, render_text
from domepilot.console.operator.panel import plain_line
from domepilot.console.runner import EventLog, ShowRunner, VirtualClock
from domepilot.devices.commands import Command, CommandKind

PROMPT = "press Esc again within 2 s to stop"


def _cmd(kind: CommandKind, key: str, clock: FakeClock, source: str = "keyboard://") -> Command:
    return Command(kind, source, key, clock())


def test_the_first_esc_is_held_and_logged_the_second_within_2_s_stops():
    clock = FakeClock()
    events = EventLog()
    guard = EscapeGuard(clock, events)
    esc = lambda: _cmd(CommandKind.STOP, "key:escape", clock)  # noqa: E731
    assert guard.prompt is None and not guard.armed
    assert guard.admit(esc()) is False
    assert guard.prompt == PROMPT and guard.armed
    [record] = [r for r in events.records if r["event"] == "confirm"]
    assert record["input"] == "key:escape" and record["source"] == "keyboard://"
    assert record["command"] == "stop" and record["within_s"] == 2.0 and record["reason"] == PROMPT
    assert record["t_mono_s"] == pytest.approx(clock())
    clock.advance(1.9)
    assert guard.prompt == PROMPT
    assert guard.admit(esc()) is True             # the second, 1.9 s later: STOP goes through
    assert guard.prompt is None and not guard.armed
    # A third Esc starts over: held again.
    assert guard.admit(esc()) is False
    assert len([r for r in events.records if r["event"] == "confirm"]) == 2


def test_an_esc_after_more_than_2_s_arms_again_and_the_prompt_expires():
    clock = FakeClock()
    events = EventLog()
    guard = EscapeGuard(clock, events)
    assert guard.admit(_cmd(CommandKind.STOP, "key:escape", clock)) is False
    clock.advance(2.01)
    assert guard.prompt is None                   # the prompt is gone after 2 s
    assert guard.admit(_cmd(CommandKind.STOP, "key:escape", clock)) is False
    assert guard.prompt == PROMPT
    assert len([r for r in events.records if r["event"] == "confirm"]) == 2


def test_other_stop_inputs_and_other_commands_pass_at_once():
    clock = FakeClock()
    guard = EscapeGuard(clock, EventLog())
    x_stop = _cmd(CommandKind.STOP, "key:x", clock)
    box_stop = _cmd(CommandKind.STOP, "button:3", clock, source="hid://1d57:ad03")
    go = _cmd(CommandKind.GO, "key:space", clock)
    pause_by_esc = _cmd(CommandKind.PAUSE_TOGGLE, "key:escape", clock)   # a clicker's mapping
    assert guard.filter([go, x_stop, box_stop, pause_by_esc]) == [go, x_stop, box_stop, pause_by_esc]
    assert not guard.armed
    # An armed Esc is not confirmed by another key: only by Esc.
    esc = _cmd(CommandKind.STOP, "key:escape", clock)
    assert guard.filter([esc, go]) == [go]
    assert guard.armed


def test_the_operator_view_shows_the_prompt_while_armed(tmp_path):
    from domepilot.console.show import load_show, preflight
    from domepilot.engine.scene import Scene

    show = load_show("thesis_example")
    scene = Scene.default(at=show.time)
    clock = VirtualClock(100.0)
    events = EventLog()
    runner = ShowRunner(show, scene, clock=clock, events=events, plans=preflight(show, scene, show.profile))
    guard = EscapeGuard(clock, events)
    state = OperatorState(show, runner, ["keyboard://"], clock=clock, guard=guard)
    events.subscribe(state.on_event)
    assert PROMPT not in render_text(state.snapshot())
    assert guard.admit(Command(CommandKind.STOP, "keyboard://", "key:escape", clock())) is False
    snap = state.snapshot()
    assert snap.prompt == PROMPT
    assert PROMPT in render_text(snap) and PROMPT in plain_line(snap)
    assert snap.controllers[0].last_input == "STOP (key:escape), press again to confirm"
    clock.advance(2.5)
    assert state.snapshot().prompt is None and PROMPT not in render_text(state.snapshot())


def _read_for(master: int, seconds: float) -> bytes:
    out = b""
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        ready, _, _ = select.select([master], [], [], 0.05)
        if ready:
            try:
                chunk = os.read(master, 65536)
            except OSError:
                break
            if not chunk:
                break
            out += chunk
    return out


def _wait_for(master: int, needle: bytes, seconds: float) -> bytes:
    out = b""
    end = time.monotonic() + seconds
    while needle not in out and time.monotonic() < end:
        out += _read_for(master, 0.1)
    return out


@pytest.mark.slow
@pytest.mark.timeout(180)
def test_play_on_a_terminal_esc_once_warns_esc_twice_stops(tmp_path):
    events_path = tmp_path / "events.jsonl"
    master, slave = pty.openpty()
    env = dict(os.environ, COLUMNS="140", LINES="50", TERM="xterm-256color")
    proc = subprocess.Popen([sys.executable, "-m", "domepilot", "play", "thesis_example", "--headless",
                             "--max-seconds", "14", "--events", str(events_path)],
                            stdin=slave, stdout=slave, stderr=slave, env=env, cwd=tmp_path)
    os.close(slave)
    try:
        text = _wait_for(master, b"STANDBY", 120)          # the panel is up (planning done)
        assert b"STANDBY" in text, text[-2000:]
        os.write(master, b" ")                             # GO
        text += _wait_for(master, b"FLYING", 20)
        os.write(master, b"\x1b")                          # Esc once: a warning, no stop
        text += _wait_for(master, PROMPT.encode(), 10)
        assert PROMPT.encode() in text, text[-3000:]
        text += _read_for(master, 3.0)                     # the 2 s pass
        os.write(master, b"\x1b")                          # a new first Esc ...
        text += _read_for(master, 0.5)
        os.write(master, b"\x1b")                          # ... and its second: stop
        text += _read_for(master, 1.5)
        end = time.monotonic() + 60
        while proc.poll() is None and time.monotonic() < end:   # to --max-seconds, read all
            text += _read_for(master, 0.2)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait(timeout=30)
        os.close(master)
    assert proc.returncode == 1, text[-3000:]             # ended by --max-seconds
    records = [json.loads(line) for line in events_path.read_text().splitlines()]
    confirm = [r for r in records if r["event"] == "confirm"]
    stops = [r for r in records if r["event"] == "command" and r["command"] == "stop"]
    assert len(confirm) == 2 and all(r["input"] == "key:escape" for r in confirm)
    assert len(stops) == 1 and stops[0]["input"] == "key:escape"
    # The stop came from the second Esc of the pair: within 2 s of the second confirm event,
    # more than 2 s after the first (which did not stop the flight).
    assert 0.0 < stops[0]["t_mono_s"] - confirm[1]["t_mono_s"] < 2.0
    assert confirm[1]["t_mono_s"] - confirm[0]["t_mono_s"] > 2.0
    flying = [r for r in records if r["event"] == "state" and r["to"] == "flying"]
    assert flying and flying[0]["t_mono_s"] < confirm[0]["t_mono_s"]
    after = [r for r in records if r["event"] == "state" and r["t_mono_s"] >= stops[0]["t_mono_s"]]
    assert after and after[0]["to"] == "standby"
    assert not [r for r in records if r["event"] == "state"
                and confirm[0]["t_mono_s"] <= r["t_mono_s"] < stops[0]["t_mono_s"]]
