"""A cue's waypoints: one continuous motion with the Comfort curve (optionally timed), or one
segment per waypoint that comes to rest (a thesis curve, or a waypoint with its own duration)."""

from __future__ import annotations

import numpy as np
import pytest

from domepilot.console.errors import ShowFileError
from domepilot.console.show import load_show
from domepilot.console.show.planning import plan_cue, start_pose
from tests.runner.conftest import write_show

HEAD = """
title = "Waypoints"
profile = "dome-unidirectional"
time = "2026-12-14T20:00:00Z"
start = "Earth"
{curve}
[[cue]]
name = "Past the Moon to Mars"
[cue.flight]
{duration}
waypoints = [{{ target = "Moon", height_m = 2.0e7{time} }}, {{ target = "Mars"{own} }}]
"""


def _show(tmp_path, curve="", duration="", time="", own=""):
    text = HEAD.format(curve=curve, duration=duration, time=time, own=own)
    return load_show(write_show(tmp_path, text))


def _plan(show, scene):
    scene = scene.at(show.time)
    cue = show.cues[0]
    return plan_cue(cue, scene, start_pose(show, scene), show.profile, show.curve), scene


def test_default_curve_passes_the_waypoints_in_one_motion(tmp_path, scene):
    show = _show(tmp_path, duration="duration_s = 60.0", time=", time_s = 20.0")
    cue = show.cues[0]
    assert cue.one_motion
    spec = cue.path_spec()
    assert len(spec.instructions) == 1
    assert spec.instructions[0].waypoints[0].time_s == 20.0
    path, scene = _plan(show, scene)
    assert len(path.segments) == 1 and path.duration == pytest.approx(60.0)
    seg = path.segments[0]
    # Exactly through the Moon waypoint at its time, and still moving there.
    via = seg.geometry.waypoint_mask
    assert via is not None and int(via.sum()) == 3
    moon = scene.position("Moon")
    at = path.pose(20.0)
    distance_m = np.linalg.norm(at.position - moon)
    assert distance_m == pytest.approx(1737.4e3 + 2.0e7, rel=1e-6)
    speed = seg.speed.speed_m_s(np.array([19.0, 20.0, 21.0]))
    assert np.all(speed > 1e3)


def test_a_thesis_curve_flies_one_segment_per_waypoint_and_rests_between(tmp_path, scene):
    show = _show(tmp_path, curve='curve = "AvoidCollision"')
    cue = show.cues[0]
    assert not cue.one_motion
    path, _ = _plan(show, scene)
    assert len(path.segments) == 2
    first = path.segments[0]
    # Each segment eases to rest at its end: the camera stops at the Moon.
    assert first.speed.speed_m_s(np.array([first.duration_s]))[0] == pytest.approx(0.0, abs=1e-6)


def test_a_waypoint_with_its_own_duration_makes_segments(tmp_path):
    show = _show(tmp_path, own=", duration_s = 30.0")
    assert not show.cues[0].one_motion
    assert len(show.cues[0].path_spec().instructions) == 2


@pytest.mark.parametrize("kw, key, words", [
    ({"time": ", time_s = 20.0"}, "flight.waypoints[0].time_s", "needs the flight's duration_s"),
    ({"duration": "duration_s = 60.0", "time": ", time_s = 70.0"}, "flight.waypoints[0].time_s",
     "before the flight's duration_s"),
    ({"duration": "duration_s = 60.0", "own": ", time_s = 20.0"}, "flight.waypoints[1].time_s",
     "the last waypoint is the flight's end"),
    ({"curve": 'curve = "Linear"', "duration": "duration_s = 60.0", "time": ", time_s = 20.0"},
     "flight.waypoints[0].time_s", "one motion"),
])
def test_waypoint_time_errors_name_the_key(tmp_path, kw, key, words):
    with pytest.raises(ShowFileError) as info:
        _show(tmp_path, **kw)
    assert info.value.key == key and info.value.cue == "Past the Moon to Mars"
    assert words in str(info.value)


def test_zoom_pan_waypoints_fly_as_segments(tmp_path):
    # ZoomPan solves its duration like Comfort but flies to one target only.
    show = _show(tmp_path, curve='curve = "ZoomPan"')
    assert not show.cues[0].one_motion
    assert len(show.cues[0].path_spec().instructions) == 2
