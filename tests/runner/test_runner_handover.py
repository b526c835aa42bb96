"""The runner flies the preflight's path when a cue starts where it was planned from, plans the
next flight ahead while the camera rests, and neither changes a single frame."""

from __future__ import annotations

import threading
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from domepilot.console.runner import EventLog, ShowRunner, State, VirtualClock
from domepilot.console.runner.ahead import THREAD_NAME, PlanAhead
from domepilot.console.runner.handover import EXACT, StartTolerance, same_start
from domepilot.console.show import load_show, planning, preflight
from domepilot.console.timeline import show_frames
from domepilot.engine.camera import Pose
from domepilot.engine.errors import PathError
from tests.runner.conftest import write_show

ROOT = Path(__file__).resolve().parents[2]
DT_S = 1.0 / 30.0

HANDOVER_SHOW = """
title = "Hand-over test"
profile = "monitor"
time = "2026-12-14T20:00:00Z"
start = "Earth"
go_lockout_s = 0.0

[[cue]]
name = "Moon"
flight = { target = "Moon", duration_s = 2.0 }
stop = { until = "go" }

[[cue]]
name = "Mars"
flight = { target = "Mars", duration_s = 2.0 }
stop = { until = "go", behavior = "orbit", period_s = 20.0, ease_s = 0.3 }

[[cue]]
name = "Jupiter"
flight = { target = "Jupiter", duration_s = 2.0 }
stop = { until = "go" }

[[cue]]
name = "Saturn"
flight = { target = "Saturn", duration_s = 2.0 }
stop = { until = "go" }
"""


@pytest.fixture
def show(tmp_path):
    return load_show(write_show(tmp_path, HANDOVER_SHOW))


@pytest.fixture
def planner_calls(monkeypatch):
    """Every call of the path planner (preflight, at GO, in the worker): (cue, start position)."""
    calls: list[tuple[int, np.ndarray]] = []
    real = planning.plan_cue

    def counting(cue, scene, start, profile, default_curve=None, last_only=False):
        calls.append((cue.index, np.array(start.position)))
        return real(cue, scene, start, profile, default_curve, last_only)

    monkeypatch.setattr(planning, "plan_cue", counting)
    return calls


def ahead_threads() -> list[threading.Thread]:
    return [t for t in threading.enumerate() if t.name.startswith(THREAD_NAME)]


def tick(runner, clock, seconds: float = DT_S, *, settle: bool = False):
    """Tick at 30 fps for ``seconds``; ``settle``: after each tick, let a plan-ahead job finish
    (as the frame's idle time does in real time)."""
    frames = []
    for _ in range(max(1, round(seconds / DT_S))):
        clock.advance(DT_S)
        frames.append(runner.tick())
        if settle and runner.ahead is not None:
            runner.ahead.wait(30.0)
    return frames


def until_holding(runner, clock, cue: int, *, settle: bool = False, limit_s: float = 30.0):
    frames = []
    while not (runner.state is State.HOLDING and runner.cue_index == cue):
        frames += tick(runner, clock, settle=settle)
        assert len(frames) * DT_S < limit_s, f"no arrival at cue {cue} (state {runner.state})"
    return frames


def plan_sources(runner) -> list[str]:
    return [r["plan"] for r in runner.events.of("cue")]


def moved(pose: Pose, scene, rel: float = 0.0, angle_rad: float = 0.0) -> Pose:
    """``pose`` moved by ``rel`` of its distance from its anchor (sideways) and turned by
    ``angle_rad`` about its up axis."""
    centre = scene.position(pose.anchor)
    offset = np.asarray(pose.position) - centre
    side = np.cross(offset, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)
    position = np.asarray(pose.position) + rel * np.linalg.norm(offset) * side
    rotation = Rotation.from_rotvec(angle_rad * pose.up) * pose.rotation
    return Pose(position, rotation, pose.anchor)


# -- the start-pose check ---------------------------------------------------------------------

def test_same_start_is_relative_to_the_anchor_node_and_angle(scene):
    p = Pose(scene.position("Moon") + np.array([3.0e6, 4.0e6, 0.0]),
             Rotation.from_euler("xyz", [0.3, -0.2, 1.1]), "Moon")
    t = scene.t_tdb_s
    assert same_start(p, p, scene, t, EXACT)
    # 5e6 m from the Moon: 1e-9 of it is 5 mm, whatever the world coordinates (1.5e11 m) are.
    assert same_start(p, moved(p, scene, rel=0.5e-9), scene, t)
    assert not same_start(p, moved(p, scene, rel=2e-9), scene, t)
    assert same_start(p, moved(p, scene, angle_rad=0.5e-9), scene, t)
    assert not same_start(p, moved(p, scene, angle_rad=2e-9), scene, t)
    assert not same_start(p, Pose(p.position, p.rotation, "Earth"), scene, t)
    one_ulp = Pose(np.nextafter(p.position, np.inf), p.rotation, "Moon")
    assert same_start(p, one_ulp, scene, t) and not same_start(p, one_ulp, scene, t, EXACT)
    assert same_start(p, moved(p, scene, rel=5e-9), scene, t, StartTolerance(1e-8, 1e-9))


# -- hand-over of the preflight's paths -------------------------------------------------------

def test_preflight_path_is_flown_when_the_camera_is_where_it_was_planned(show, scene, planner_calls):
    plans = preflight(show, scene, "monitor")
    assert len(planner_calls) == 4
    clock = VirtualClock(0.0)
    runner = ShowRunner(show, scene, clock=clock, plans=plans)
    tick(runner, clock, 0.2)
    runner.command("go")
    assert runner.flight is plans[0].flight.path          # the very object, not a new plan
    until_holding(runner, clock, 0)
    tick(runner, clock, 0.5)
    runner.command("go")
    assert runner.flight is plans[1].flight.path
    until_holding(runner, clock, 1)
    tick(runner, clock, 1.5)                               # the orbit moves the camera
    at_go = runner.pose
    runner.command("go")
    frames = tick(runner, clock, 1.0)                      # eases out, then the flight begins
    assert runner.flight is not None and runner.flight is not plans[2].flight.path
    assert plan_sources(runner) == ["preflight", "preflight", "go"]
    assert runner.plan_counts == {"preflight": 2, "ahead": 0, "go": 1}
    # Only that flight was planned at GO, from where the orbit left the camera.
    assert [c for c, _ in planner_calls[4:]] == [2]
    assert not np.array_equal(planner_calls[4][1], at_go.position)   # the ease-out moved on
    assert any(
        np.array_equal(planner_calls[4][1], f.pose.position) for f in frames)


@pytest.mark.parametrize("rel, angle_rad, expected", [
    (0.0, 0.0, "preflight"), (1e-12, 0.0, "preflight"), (0.0, 1e-12, "preflight"),
    (1e-6, 0.0, "go"), (0.0, 1e-6, "go")])
def test_navigation_in_a_hold_decides_the_hand_over(show, scene, planner_calls, rel, angle_rad,
                                                    expected):
    plans = preflight(show, scene, "monitor")
    clock = VirtualClock(0.0)
    runner = ShowRunner(show, scene, clock=clock, plans=plans)
    runner.command("go")
    until_holding(runner, clock, 0)
    tick(runner, clock, 0.3)
    target = moved(runner.pose, scene, rel, angle_rad)
    assert runner.navigate(target)
    tick(runner, clock, 0.3)
    runner.command("go")
    assert plan_sources(runner) == ["preflight", expected]
    if expected == "go":
        assert runner.flight is not plans[1].flight.path
        cue, start = planner_calls[-1]
        assert cue == 1 and np.array_equal(start, target.position)   # from where the camera is
        start_pose = runner.flight.pose(0.0)
        distance_m = np.linalg.norm(target.position - scene.position("Moon"))
        assert np.linalg.norm(start_pose.position - target.position) < 1e-12 * distance_m


def test_resumed_exhibit_show_flies_the_preflight_paths(planner_calls):
    from domepilot.console.exhibit.showcache import ShowCache

    loaded = ShowCache().get(ROOT / "shows" / "thesis_example.toml")
    n = len(planner_calls)
    show = loaded.from_cue(1)                     # where cue 0 ends: from the preflight's path
    assert len(planner_calls) == n
    runner = ShowRunner(show, loaded.scene, loaded.profile, clock=VirtualClock(0.0),
                        plans=loaded.plans_from(1))
    runner.command("go")
    # The start went through a navigation state (not the same bits), within the tolerance.
    assert runner.flight is loaded.plans[1].flight.path
    assert len(planner_calls) == n


# -- plan-ahead --------------------------------------------------------------------------------

def test_plan_ahead_while_the_camera_rests_is_used_at_go(show, scene, planner_calls):
    clock = VirtualClock(0.0)
    with ShowRunner(show, scene, clock=clock, plan_ahead=True) as runner:
        tick(runner, clock)
        assert runner.ahead.submitted == 0                # one tick: not known to be still yet
        tick(runner, clock)
        assert runner.ahead.submitted == 1 and runner.ahead.wait(30.0)
        assert [c for c, _ in planner_calls] == [0]
        runner.command("go")
        assert plan_sources(runner) == ["ahead"] and len(planner_calls) == 1   # nothing at GO
        until_holding(runner, clock, 0, settle=True)
        tick(runner, clock, 0.2, settle=True)
        assert runner.ahead.submitted == 2                 # cue 1, from the hold's pose
        runner.command("go")
        assert plan_sources(runner) == ["ahead", "ahead"]
        assert [c for c, _ in planner_calls] == [0, 1]
        until_holding(runner, clock, 1, settle=True)
        tick(runner, clock, 1.0, settle=True)
        assert runner.ahead.submitted == 2                 # the orbit moves: nothing planned ahead
        runner.command("go")
        tick(runner, clock, 1.0)
        # GO in the orbit: the worker plans from the pose the orbit eases out to, while the main
        # thread ends the ease-out; which finishes first is the threads' race (a virtual second
        # passes in one tick), so the flight is planned ahead or at GO, and nothing else.
        sources = plan_sources(runner)
        assert sources[:2] == ["ahead", "ahead"] and sources[2] in ("ahead", "go") and len(sources) == 3


def test_plan_ahead_result_is_used_only_for_its_start_pose(show, scene, planner_calls):
    clock = VirtualClock(0.0)
    with ShowRunner(show, scene, clock=clock, plan_ahead=True) as runner:
        runner.command("go")
        until_holding(runner, clock, 0, settle=True)
        tick(runner, clock, 0.2, settle=True)
        assert runner.ahead.submitted == 1
        planned_from = planner_calls[-1][1]
        # The operator moves the camera and presses GO before the next tick: planned at GO.
        target = moved(runner.pose, scene, rel=1e-3)
        assert runner.navigate(target)
        runner.command("go")
        assert plan_sources(runner) == ["go", "go"]
        assert np.array_equal(planner_calls[-1][1], target.position)
        assert not np.array_equal(planned_from, target.position)
        # Moved in the hold and left still for a tick: planned ahead from the new pose.
        until_holding(runner, clock, 1, settle=True)
    ahead = PlanAhead()
    cue = show.cues[0]
    start = runner.start_pose
    ahead.submit(0, cue, scene, start, runner.profile, None)
    assert ahead.wait(30.0)
    assert ahead.take(0, moved(start, scene, rel=1e-12), scene.t_tdb_s) is None   # exact only
    ahead.submit(0, cue, scene, start, runner.profile, None)
    assert ahead.take(0, start, scene.t_tdb_s + 1.0) is None                     # other time
    ahead.submit(0, cue, scene, start, runner.profile, None)
    assert ahead.take(1, start, scene.t_tdb_s) is None                           # other cue
    ahead.submit(0, cue, scene, start, runner.profile, None)
    assert ahead.wait(30.0)
    flight = ahead.take(0, Pose(np.array(start.position), start.rotation, start.anchor), scene.t_tdb_s)
    assert flight is not None and flight.cue == 0
    ahead.close()


def test_navigated_hold_is_planned_ahead_from_the_new_pose(show, scene, planner_calls):
    clock = VirtualClock(0.0)
    with ShowRunner(show, scene, clock=clock, plan_ahead=True) as runner:
        runner.command("go")
        until_holding(runner, clock, 0, settle=True)
        tick(runner, clock, 0.2, settle=True)
        target = moved(runner.pose, scene, rel=1e-3, angle_rad=0.01)
        assert runner.navigate(target)
        tick(runner, clock, 0.2, settle=True)
        assert runner.ahead.submitted == 2
        assert np.array_equal(planner_calls[-1][1], target.position)
        runner.command("go")
        assert plan_sources(runner)[-1] == "ahead"


# -- the frames do not change -------------------------------------------------------------------

def _same_frames(a, b) -> bool:
    return len(a) == len(b) and all(
        np.array_equal(x.pose.position, y.pose.position)
        and np.array_equal(x.pose.rotation.as_quat(), y.pose.rotation.as_quat())
        and x.pose.anchor == y.pose.anchor and x.t_tdb_s == y.t_tdb_s and x.fade == y.fade
        and x.state is y.state and x.cue_index == y.cue_index for x, y in zip(a, b))


def test_timeline_of_the_thesis_example_is_bit_identical_with_the_hand_over(scene):
    show = load_show(ROOT / "shows" / "thesis_example.toml")
    plans = preflight(show, scene, show.profile)
    with_log, without_log = EventLog(), EventLog()
    without = show_frames(show, scene, show.profile, 30.0, events=without_log)
    handed = show_frames(show, scene, show.profile, 30.0, events=with_log, plans=plans)
    assert [r["plan"] for r in without_log.of("cue")] == ["go", "go", "go"]
    assert [r["plan"] for r in with_log.of("cue")] == ["preflight", "preflight", "preflight"]
    assert len(without) > 2000 and _same_frames(without, handed)


def _scripted(show, scene, **kw):
    """A scripted show: GO, hold, navigate, GO, orbit, GO, hold, GO; the frames."""
    clock = VirtualClock(0.0)
    with ShowRunner(show, scene, clock=clock, **kw) as runner:
        frames = tick(runner, clock, 0.2, settle=True)
        runner.command("go")
        frames += until_holding(runner, clock, 0, settle=True)
        frames += tick(runner, clock, 0.3, settle=True)
        runner.navigate(moved(runner.pose, scene, rel=2e-3, angle_rad=0.02))
        frames += tick(runner, clock, 0.3, settle=True)
        runner.command("go")
        frames += until_holding(runner, clock, 1, settle=True)
        frames += tick(runner, clock, 1.0, settle=True)
        runner.command("go")
        frames += until_holding(runner, clock, 2, settle=True)
        frames += tick(runner, clock, 0.3, settle=True)
        runner.command("go")
        frames += until_holding(runner, clock, 3, settle=True)
        return frames, dict(runner.plan_counts)


def test_plan_ahead_and_hand_over_leave_every_frame_as_it_was(show, scene):
    plain, counts = _scripted(show, scene)
    assert counts == {"preflight": 0, "ahead": 0, "go": 4}
    ahead, counts = _scripted(show, scene, plan_ahead=True)
    # Every flight planned ahead: the holds while the camera rests, the one after the orbit while
    # the orbit eases out (its resting pose is known from the release on).
    assert counts["ahead"] == 4 and _same_frames(plain, ahead)
    plans = preflight(show, scene, "monitor")
    both, counts = _scripted(show, scene, plan_ahead=True, plans=plans)
    assert counts["preflight"] == 1 and counts["ahead"] == 3 and _same_frames(plain, both)


# -- the worker thread ---------------------------------------------------------------------------

def test_worker_thread_ends_with_the_runner(show, scene):
    assert ahead_threads() == []
    clock = VirtualClock(0.0)
    plain = ShowRunner(show, scene, clock=clock)
    tick(plain, clock, 0.3)
    assert plain.ahead is None and ahead_threads() == []
    runner = ShowRunner(show, scene, clock=clock, plan_ahead=True)
    tick(runner, clock, 0.1)
    assert len(ahead_threads()) == 1
    runner.close()
    assert ahead_threads() == []
    runner.close()                                           # twice: fine
    runner.command("go")                                     # and it still plays, planning at GO
    assert plan_sources(runner) == ["go"]
    with ShowRunner(show, scene, clock=clock, plan_ahead=True) as other:
        tick(other, clock, 0.1)
        assert len(ahead_threads()) == 1
    assert ahead_threads() == []


def test_exhibit_player_closes_the_runners_it_lets_go(tmp_path):
    from domepilot.console.exhibit.runner_player import RunnerPlayer
    from domepilot.devices.commands import CommandKind

    path = write_show(tmp_path, HANDOVER_SHOW)
    player = RunnerPlayer()
    now = 0.0
    player.start_show(path, now)
    runner = player.runner
    for cue in (0, 1, 2):                  # hold, orbit (the camera moves), hold
        limit = now + 30.0
        while not (runner.state is State.HOLDING and runner.cue_index == cue) and now < limit:
            now += 0.1
            player.tick(now)
        assert runner.state is State.HOLDING and runner.cue_index == cue
        if cue < 2:
            for _ in range(15):
                now += 0.1
                player.tick(now)
            player.command(CommandKind.GO, now)
    for _ in range(3):
        now += 0.1
        player.tick(now)
        runner.ahead.wait(30.0)
    # The flight after the orbit is planned while the orbit eases out.
    assert runner.plan_counts == {"preflight": 2, "ahead": 1, "go": 0}
    assert runner.ahead.thread_started and len(ahead_threads()) == 1
    player.command(CommandKind.STOP, now)                    # the exhibit ends the show
    assert ahead_threads() == []
    player.start_show(path, now)
    for _ in range(3):
        now += 0.1
        player.tick(now)
    player.close()
    assert ahead_threads() == []


# -- planning errors ---------------------------------------------------------------------------------

def _failing_planner(monkeypatch):
    real = planning.plan_cue

    def plan(cue, scene, start, profile, default_curve=None, last_only=False):
        if cue.index == 1:
            raise PathError("cue 1: no collision-free path from here (test)")
        return real(cue, scene, start, profile, default_curve, last_only)

    monkeypatch.setattr(planning, "plan_cue", plan)


def _error_at_go(show, scene, **kw):
    clock = VirtualClock(0.0)
    with ShowRunner(show, scene, clock=clock, **kw) as runner:
        runner.command("go")
        until_holding(runner, clock, 0, settle=True)
        tick(runner, clock, 0.3, settle=True)                 # a failed job raises nothing here
        with pytest.raises(PathError) as info:
            runner.command("go")
        return (type(info.value), str(info.value), runner.state, runner.cue_index,
                [r["event"] for r in runner.events.records][-3:])


def test_planning_error_in_the_background_surfaces_at_go_as_before(show, scene, monkeypatch):
    _failing_planner(monkeypatch)
    at_go = _error_at_go(show, scene)
    ahead = _error_at_go(show, scene, plan_ahead=True)
    assert at_go == ahead
    assert ahead[0] is PathError and "no collision-free path" in ahead[1]
    assert ahead[2] is State.FLYING and ahead[3] == 1
