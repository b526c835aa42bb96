"""The runner's motion is one tagged value: resting (a timed stop counting in it), leaving for a
requested flight (a behaviour easing out, or a flight braking), or flying; where each flight's
path came from is a PlanSource, the ``cue`` event's ``plan`` field."""

from __future__ import annotations

import pytest

from domepilot.console.runner.motion import Flight, FlightKind, Flying, Leaving, PlanSource, Resting
from domepilot.console.runner.states import State
from domepilot.console.show import preflight
from domepilot.engine.behaviors import Behavior
from tests.runner.conftest import Driver


def test_the_motion_through_a_show(show_file, make_runner):
    runner, clock = make_runner(show_file)
    d = Driver(runner, clock, seed=11)
    m = runner.motion
    assert isinstance(m, Resting) and m.stop_elapsed_s is None and runner.state is State.STANDBY
    runner.command("go")
    # The standby hold is at rest at once: the flight begins in the same command.
    m = runner.motion
    assert isinstance(m, Flying) and m.flight.kind is FlightKind.CUE and m.flight.cue == 0
    assert runner.flight is m.flight.path
    d.until(lambda f: f.state is State.HOLDING)
    m = runner.motion
    # Moon: a timed stop of 2 s; it counts from the frame after the arrival on.
    assert isinstance(m, Resting) and m.stop_elapsed_s == 0.0 and runner.stop_left_s == 2.0
    d.step()
    assert 0.0 < runner.motion.stop_elapsed_s == pytest.approx(2.0 - runner.stop_left_s)
    # auto_follow: the Mars flight begins when the stop ends.
    d.until(lambda f: f.state is State.FLYING)
    assert isinstance(runner.motion, Flying) and runner.motion.flight.cue == 1
    d.run(1.0)
    # BACK mid-flight: the flight brakes first, the request waits.
    runner.command("back")
    m = runner.motion
    assert isinstance(m, Leaving) and isinstance(m.easing, Flight) and m.easing.cue == 1
    assert (m.request.cue, m.request.kind) == (0, FlightKind.BACK)
    assert runner.flight is m.easing.path and runner.behavior is None
    d.until(lambda f: isinstance(runner.motion, Flying))
    assert runner.motion.flight.kind is FlightKind.BACK
    d.until(lambda f: f.state is State.HOLDING)
    # A stop reached by BACK does not count.
    assert isinstance(runner.motion, Resting) and runner.motion.stop_elapsed_s is None
    assert runner.awaiting_go


def test_a_behaviour_easing_out_leaves_before_the_flight(show_file, make_runner):
    runner, clock = make_runner(show_file)
    d = Driver(runner, clock, seed=3)
    runner.command("go")
    d.until(lambda f: f.state is State.STANDBY and f.cue_index == 2)
    d.run(0.4)
    runner.command("go")
    d.until(lambda f: f.state is State.HOLDING and f.cue_index == 2)     # Jupiter: orbit until GO
    d.run(0.5)
    runner.command("go")
    m = runner.motion
    # The orbit eases out (1 s) before the Saturn flight begins.
    assert isinstance(m, Leaving) and isinstance(m.easing, Behavior) and m.easing is runner.behavior
    assert (m.request.cue, m.request.kind) == (3, FlightKind.CUE) and runner.flight is None
    assert not runner.awaiting_go and runner.stop_left_s is None
    # PAUSE while leaving: the flight begins at rest.
    runner.command("pause")
    d.until(lambda f: isinstance(runner.motion, Flying))
    assert runner.motion.flight.traversal.speed_factor == 0.0 and runner.state is State.PAUSED


def test_plan_sources_are_the_cue_events_plan_field(show_file, make_runner, scene):
    from domepilot.console.show import load_show

    show = load_show(show_file)
    plans = preflight(show, scene.at(show.time), show.profile)
    runner, clock = make_runner(show_file, plans=plans)
    assert runner.plan_counts == {"preflight": 0, "ahead": 0, "go": 0}
    assert list(runner.plan_counts) == [s.value for s in PlanSource]
    d = Driver(runner, clock, seed=5)
    runner.command("go")
    d.until(lambda f: f.state is State.STANDBY and f.cue_index == 2)
    runner.command("back")
    d.until(lambda f: f.state is State.HOLDING)
    plans_used = [r["plan"] for r in runner.events.of("cue")]
    assert plans_used == ["preflight", "preflight", "go"]      # BACK is planned at GO
    assert all(PlanSource(p) for p in plans_used)
    assert [r["kind"] for r in runner.events.of("cue")] == ["cue", "cue", "back"]
    assert all(type(r["plan"]) is str and type(r["kind"]) is str for r in runner.events.of("cue"))
