"""A flight's end falls on the same frame whatever the clock's start: frame times are summed
from a clock's differences, which come within about 1e-12 s of the exact multiple, above or
below it depending on the start (engine.path.traversal.TIME_EPS_S). Before, a 10 s flight at
10 fps arrived at frame 100 on a clock started near 15,000 s (live `play`) and at frame 101 on
one started at 0 (`render`): every frame after the arrival was one apart."""

from __future__ import annotations

import pytest

from domepilot.console.runner import ShowRunner
from domepilot.console.runner.clock import VirtualClock
from domepilot.console.show import load_show
from domepilot.engine.scene import Scene
from tests.runner.conftest import write_show

SHOW = """
title = "Two cues"
profile = "monitor"
time = "2026-12-14T20:00:00Z"
go_lockout_s = 0.0
[[cue]]
name = "Moon"
flight = { target = "Moon", duration_s = 10.0 }
stop = { duration_s = 0.0 }
auto_follow = true
[[cue]]
name = "Mars"
flight = { target = "Mars", duration_s = 5.0 }
stop = { duration_s = 3.0 }
auto_follow = true
"""


def _arrivals(tmp_path, start_s: float, fps: float) -> list[int]:
    show = load_show(write_show(tmp_path, SHOW))
    clock = VirtualClock(start_s)
    runner = ShowRunner(show, Scene.default(at=show.time), clock=clock)
    runner.command("go")
    for _ in range(int(25 * fps)):
        runner.tick()
        clock.advance(1.0 / fps)
    arrived = [r for r in runner.events.records if r["event"] in ("arrived", "stop-ended")]
    runner.close()
    return [round((r["t_mono_s"] - start_s) * fps) for r in arrived]


@pytest.mark.parametrize("fps", [10.0, 30.0, 60.0])
def test_a_flight_ends_on_the_same_frame_whatever_the_clock_started_at(tmp_path, fps):
    # The Moon reached at 10 s, its 0 s stop over at once, Mars at 15 s, its 3 s stop over at
    # 18 s: those frame numbers, from every start.
    want = [round(10 * fps), round(10 * fps), round(15 * fps), round(18 * fps)]
    for start_s in (0.0, 14951.451281, 1e6 + 0.3):
        assert _arrivals(tmp_path, start_s, fps) == want, start_s
