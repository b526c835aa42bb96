"""The exhibit's controllers: Esc (the keyboard mapping's STOP) needs a second press within 2 s,
as in play and rehearse; X stops at once. A real command stream with a virtual box that types
through the shipped keyboard mapping; the supervisor on a fake clock with simulated players."""

from __future__ import annotations

import datetime as dt
import time

from exhelpers import drive, make

from domepilot.console.exhibit.controls import Controls
from domepilot.devices import CommandStream, open_controller
from domepilot.devices.mapping import load_mapping

SCHED = """
timezone = "UTC"
auto_go_s = 5
[idle]
behavior = "orbit"
[[show]]
name = "a"
show = "a.toml"
at = ["12:00"]
"""


def _press(sup, clock, box, key: str) -> None:
    time.sleep(0.06)                       # past the stream's 50 ms debounce
    box.press(key)
    deadline = time.monotonic() + 1.5
    seen = sup.counts["take_overs"], sup.current, sup.esc_guard.armed
    while time.monotonic() < deadline:     # until the supervisor has taken the press
        drive(sup, clock, 0.25, step_s=0.25)
        if (sup.counts["take_overs"], sup.current, sup.esc_guard.armed) != seen:
            return
        time.sleep(0.01)


def test_esc_once_does_not_end_the_show_esc_twice_does(write_schedule, tmp_path):
    box = open_controller("virtual://keys", load_mapping("keyboard"))
    stream = CommandStream([box], go_lockout_s=0.0)
    controls = Controls([], stream=stream)
    start = dt.datetime(2026, 6, 1, 11, 59, 58, tzinfo=dt.UTC)
    sup, clock, _ = make(write_schedule(SCHED), start, tmp_path / "s", controls=controls)
    try:
        drive(sup, clock, 5)
        assert sup.current is not None                       # the 12:00 show plays
        _press(sup, clock, box, "key:escape")
        assert sup.esc_guard.armed and sup.current is not None and sup.mode == "schedule"
        time.sleep(2.1)                                      # the prompt expires (real time)
        drive(sup, clock, 1)
        assert not sup.esc_guard.armed and sup.current is not None
        _press(sup, clock, box, "key:escape")
        _press(sup, clock, box, "key:escape")                # the second within 2 s: STOP
        assert sup.current is None and sup.mode == "operator"
        assert sup.history[-1]["how"] == "stopped by the operator"
    finally:
        controls.close()


def test_x_stops_at_once(write_schedule, tmp_path):
    box = open_controller("virtual://keys", load_mapping("keyboard"))
    controls = Controls([], stream=CommandStream([box], go_lockout_s=0.0))
    start = dt.datetime(2026, 6, 1, 11, 59, 58, tzinfo=dt.UTC)
    sup, clock, _ = make(write_schedule(SCHED), start, tmp_path / "s", controls=controls)
    try:
        drive(sup, clock, 5)
        assert sup.current is not None
        _press(sup, clock, box, "key:x")
        assert sup.current is None and sup.history[-1]["how"] == "stopped by the operator"
        assert not sup.esc_guard.armed
    finally:
        controls.close()
