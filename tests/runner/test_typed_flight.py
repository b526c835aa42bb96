"""A cue's flight crosses from show to engine once, typed: the show file's keys become the path
engine's instructions when the file is read, and planning takes them as they are (no dict form,
no second validation pass)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import domepilot.engine.path.spec as spec_module
from domepilot.console.runner import ShowRunner, VirtualClock
from domepilot.console.show import load_show, preflight
from domepilot.console.show.planning import plan_cue, start_pose
from domepilot.engine.navstate import NavigationState
from domepilot.engine.path import Instruction, PathSpec, create_path
from tests.runner.conftest import write_show

SHOW = """
title = "Typed"
profile = "monitor"
time = "2026-12-14T20:00:00Z"
start = "Earth"

[[cue]]
name = "Moon"
flight = { target = "Moon", height_m = 4.0e6, duration_s = 12.0, use_target_up = true }

[[cue]]
name = "Mars offset"
flight = { target = "Mars", position_m = [1.0e7, -2.0e7, 3.0e6], curve = "Linear" }

[[cue]]
name = "Earth state"
flight = { navigation_state = { Anchor = "Earth", Position = [1.2e7, 3.0e6, 4.0e6], Yaw = 0.1 } }

[[cue]]
name = "Through the Moon"
[cue.flight]
duration_s = 50.0
waypoints = [{ target = "Moon", height_m = 2.0e7, time_s = 20.0 }, { target = "Jupiter" }]
"""


@pytest.fixture
def show(tmp_path):
    return load_show(write_show(tmp_path, SHOW))


def test_the_show_holds_the_engines_instructions(show):
    moon, mars, state, through = show.cues
    ins = moon.waypoints[0].instruction
    assert isinstance(ins, Instruction)
    assert (ins.target_type, ins.target, ins.height_m, ins.use_target_up) == ("Node", "Moon", 4.0e6, True)
    assert ins.duration_s is None and moon.duration_s == 12.0        # the cue's, put in by path_spec
    m = mars.waypoints[0].instruction
    assert m.position_m.dtype == float and m.position_m.tolist() == [1.0e7, -2.0e7, 3.0e6]
    assert m.path_type is None and mars.curve == "Linear"             # the cue's, as the duration
    s = state.waypoints[0].instruction
    assert isinstance(s.navigation_state, NavigationState) and s.target is None
    assert s.navigation_state.yaw_rad == 0.1 and state.target == "Earth"
    assert through.one_motion and through.waypoints[0].time_s == 20.0


def test_a_cues_flight_is_a_path_spec_put_together_without_checks(show, scene, monkeypatch):
    def refuse(*args, **kw):
        raise AssertionError("the instructions were checked again")

    monkeypatch.setattr(spec_module, "parse_instruction", refuse)
    monkeypatch.setattr(spec_module, "parse_spec", refuse)
    moon, mars, _state, through = show.cues
    spec = moon.path_spec()
    assert isinstance(spec, PathSpec)
    (ins,) = spec.instructions
    assert (ins.index, ins.where, ins.duration_s) == (0, "spec: Instructions[0]", 12.0)
    assert mars.path_spec().instructions[0].path_type == "Linear"
    (motion,) = through.path_spec().instructions
    assert (motion.target, motion.duration_s) == ("Jupiter", 50.0)
    assert [(w.where, w.target, w.time_s) for w in motion.waypoints] == [
        ("spec: Instructions[0].Waypoints[0]", "Moon", 20.0)]
    # BACK flies to the last waypoint only, with the default duration.
    (back,) = through.path_spec(last_only=True).instructions
    assert (back.target, back.duration_s, back.waypoints) == ("Jupiter", None, ())
    # Planned as they are: create_path takes the PathSpec, and one Instruction too.
    scene = scene.at(show.time)
    start = start_pose(show, scene)
    path = plan_cue(moon, scene, start, show.profile, show.curve)
    assert path.duration == 12.0
    single = create_path(ins, scene, start=start, profile=show.profile)
    assert single.pose(7.0).position.tobytes() == path.pose(7.0).position.tobytes()


def test_the_same_show_read_twice_gives_equal_flights(tmp_path, show, scene):
    again = load_show(write_show(tmp_path, SHOW, "again.toml"))
    for a, b in zip(show.cues, again.cues):
        assert a.path_spec() == b.path_spec() and a.path_spec(True) == b.path_spec(True)
        assert a.waypoints[0].instruction is not b.waypoints[0].instruction
    assert show.cues[0].path_spec() != show.cues[1].path_spec()
    # So the preflight's plans of one reading fly the other's cues.
    scene = scene.at(show.time)
    plans = preflight(show, scene, show.profile)
    with ShowRunner(again, scene, clock=VirtualClock(0.0), plans=plans) as runner:
        runner.tick()
        runner.command("go")
        assert runner.flight is plans[0].flight.path
        assert runner.plan_counts["preflight"] == 1


def test_an_instruction_differs_by_any_bit_of_its_vectors(show):
    ins = show.cues[1].waypoints[0].instruction
    moved = dataclasses.replace(ins, position_m=ins.position_m + np.array([0.0, 0.0, 1e-9]))
    assert moved != ins and dataclasses.replace(ins) == ins
    assert hash(dataclasses.replace(ins)) == hash(ins)
