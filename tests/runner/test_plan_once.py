"""A cue through several waypoints with a flight duration is planned once: the segments keep the
geometry of that plan and their motions are retimed to their shares of the duration, the same
path, bit for bit, as planning the spec a second time with the shares written into it, wherever
the second plan builds the same construction."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import domepilot.engine.path as engine_path
from domepilot.console.show import load_show
from domepilot.console.show.planning import plan_cue, start_pose
from domepilot.engine.path import create_path
from tests.runner.conftest import write_show

SHOW = """
title = "Shares"
profile = "{profile}"
time = "2026-12-14T20:00:00Z"
start = "Earth"
{curve}
[[cue]]
name = "Moon, Mars, Jupiter"
[cue.flight]
duration_s = 90.0
waypoints = [{{ target = "Moon", height_m = 2.0e7{own} }}, {{ target = "Mars" }}, {{ target = "Jupiter" }}]
"""

CASES = {
    "AvoidCollision": ("monitor", 'curve = "AvoidCollision"', ""),
    "Linear": ("monitor", 'curve = "Linear"', ""),
    "ZoomPan (solved durations)": ("dome-unidirectional", 'curve = "ZoomPan"', ""),
    "Comfort with one waypoint's own curve": ("dome-unidirectional", "", ', curve = "Linear"'),
}


def _two_plans(cue, scene, start, profile, curve):
    """The planning before it was made once: plan, share the duration in proportion to the
    segments' planned durations, and plan again with the shares as each instruction's Duration."""
    spec = cue.path_spec()
    first = create_path(spec, scene, start=start, profile=profile, curve=curve, allow_collision=True)
    total = sum(s.duration_s for s in first.segments)
    shares = tuple(dataclasses.replace(ins, duration_s=cue.duration_s * seg.duration_s / total)
                   for ins, seg in zip(spec.instructions, first.segments))
    return create_path(dataclasses.replace(spec, instructions=shares), scene, start=start, profile=profile,
                       curve=curve, allow_collision=True)


def _bits(path, times):
    s = path.sample(times)
    return [s.position.tobytes(), s.offset_m.tobytes(), s.rotation.tobytes(), s.segment.tobytes(),
            s.distance_m.tobytes(), list(s.anchor)]


@pytest.mark.parametrize("case", list(CASES))
def test_a_timed_cue_through_waypoints_is_planned_once_with_the_same_bits(tmp_path, scene, monkeypatch, case):
    profile_name, curve, own = CASES[case]
    show = load_show(write_show(tmp_path, SHOW.format(profile=profile_name, curve=curve, own=own)))
    cue = show.cues[0]
    assert not cue.one_motion and cue.duration_s == 90.0
    scene = scene.at(show.time)
    start = start_pose(show, scene)
    from domepilot.engine.profile import load_profile

    profile = load_profile(show.profile)
    before = _two_plans(cue, scene, start, profile, show.curve)

    calls = []

    def counting(*args, **kw):
        calls.append(args[0])
        return create_path(*args, **kw)

    monkeypatch.setattr(engine_path, "create_path", counting)
    path = plan_cue(cue, scene, start, profile, show.curve)
    assert len(calls) == 1

    assert len(path.segments) == 3
    assert path.duration == pytest.approx(90.0, rel=1e-12)
    assert [s.duration_s for s in path.segments] == [s.duration_s for s in before.segments]
    assert path.duration == before.duration
    assert [s.comfort for s in path.segments] == [s.comfort for s in before.segments] == [{}, {}, {}]
    assert all(s.explicit_duration for s in path.segments)
    # Each segment keeps the geometry of the one plan. Where a curve builds two constructions
    # beside a tiny end (Comfort) and keeps the one that meets the limits sooner, the choice is
    # made at the planned pace, and may differ from a second plan made at the share's pace.
    unshared = create_path(cue.path_spec(), scene, start=start, profile=profile, curve=show.curve,
                           allow_collision=True)
    for seg, first in zip(path.segments, unshared.segments):
        assert seg.controls_start.tobytes() == first.controls_start.tobytes()
    same = [a.controls_start.tobytes() == b.controls_start.tobytes()
            for a, b in zip(path.segments, before.segments)]
    # The first segment's construction does not depend on its pace (the Comfort cases' first
    # waypoint has its own Linear curve); a later one may (above), and once one differs, the
    # ones after it start elsewhere. Where the geometry is the same, the bits must be.
    assert same[0]
    for seg, other, alike in zip(path.segments, before.segments, same):
        if not alike:
            continue
        t = seg.start_time_s + np.linspace(0.0, seg.duration_s, 401)
        assert _bits(path, t) == _bits(before, t)
        for u in (0.0, 0.37, 0.999):
            a, b = path.pose(seg.start_time_s + u * seg.duration_s), before.pose(other.start_time_s + u * other.duration_s)
            assert a.position.tobytes() == b.position.tobytes()
            assert a.rotation.as_quat().tobytes() == b.rotation.as_quat().tobytes()
    if all(same):
        assert path.to_json() == before.to_json()


def test_the_shares_follow_the_planned_durations(tmp_path, scene):
    show = load_show(write_show(tmp_path, SHOW.format(profile="monitor", curve='curve = "AvoidCollision"',
                                                      own="")))
    scene = scene.at(show.time)
    start = start_pose(show, scene)
    cue = show.cues[0]
    unshared = create_path(cue.path_spec(), scene, start=start, profile="monitor", curve=show.curve)
    planned = [s.duration_s for s in unshared.segments]
    path = plan_cue(cue, scene, start, "monitor", show.curve)
    shares = [s.duration_s / 90.0 for s in path.segments]
    assert shares == pytest.approx([d / sum(planned) for d in planned], rel=1e-12)
    # The geometry is the one planned: lengths unchanged, only the timing differs.
    assert [s.length_m for s in path.segments] == [s.length_m for s in unshared.segments]
