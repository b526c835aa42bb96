"""The real show runner as the exhibit player, driven by the supervisor on a fake clock.

The shipped thesis example (Moon 10 s with no stop, Jupiter with a 5 s stop, Mars with a stop
until GO) is played from a schedule: its timeline is checked against the preflight's planned
flight durations, a crash and an injected runner fault resume at the cue reached, a renderer
fault restarts only the renderer, and the idle behaviour runs between shows.
"""

from __future__ import annotations

import datetime as dt
import json
import math
import time
from pathlib import Path

import numpy as np
import pytest
from exhelpers import drive

from domepilot.console.cli import main
from domepilot.console.errors import OutputError, ShowFileError
from domepilot.console.exhibit.clock import FakeClock
from domepilot.console.exhibit.player import ShowUnavailable
from domepilot.console.exhibit.runner_player import RunnerPlayer
from domepilot.console.exhibit.schedule import load_schedule
from domepilot.console.exhibit.showcache import ShowCache
from domepilot.console.exhibit.supervisor import Supervisor

UTC = dt.UTC
ROOT = Path(__file__).resolve().parents[2]
THESIS = ROOT / "shows" / "thesis_example.toml"
DUE = dt.datetime(2026, 12, 19, 9, 0, tzinfo=UTC)       # 10:00 CET, a Saturday
AUTO_GO_S = 6.0
STEP_S = 0.25

SCHEDULE = f"""
timezone = "Europe/Stockholm"
late_start_s = 600
auto_go_s = {AUTO_GO_S}
[idle]
behavior = "omni-orbit"
options = {{ target = "Earth", period_s = 120, elevation_deg = 30 }}
[[show]]
name = "tour"
show = "{THESIS}"
at = ["10:00", "10:10"]
"""

_CACHE = ShowCache()   # one load and preflight of the thesis example for the whole module


@pytest.fixture(scope="module")
def plans():
    """The preflight's planned flight durations of the thesis example (s)."""
    return [p.duration_s for p in _CACHE.get(THESIS).plans]


class Rig:
    """A supervisor with real players on a fake clock; every status the players report."""

    def __init__(self, tmp_path: Path, start: dt.datetime, *, output_factory=None,
                 state_dir: Path | None = None, clock: FakeClock | None = None) -> None:
        path = tmp_path / "schedule.toml"
        if not path.exists():
            path.write_text(SCHEDULE, encoding="utf-8")
        self.schedule = load_schedule(path)
        self.clock = clock or FakeClock(start)
        self.players: list[RunnerPlayer] = []
        self.statuses: list[tuple[float, object]] = []
        self.output_factory = output_factory
        self.sup = Supervisor(self.schedule, self.factory, self.clock,
                              state_dir or tmp_path / "state", health_every_s=1e9)

    def factory(self) -> RunnerPlayer:
        p = RunnerPlayer(cache=_CACHE, output_factory=self.output_factory,
                         wall_clock=self.clock.now, idle_go_s=AUTO_GO_S)
        tick = p.tick

        def recording_tick(now_s: float):
            status = tick(now_s)
            self.statuses.append((now_s, status))
            return status

        p.tick = recording_tick  # type: ignore[method-assign]
        self.players.append(p)
        return p

    def run_until(self, predicate, limit_s: float) -> None:
        end = self.clock.t_s + limit_s
        while not predicate() and self.clock.t_s < end:
            self.sup.step()
            self.clock.advance(STEP_S)
        assert predicate(), f"condition not reached in {limit_s} s"


def _t(text: str) -> dt.datetime:
    return dt.datetime.fromisoformat(text.replace("Z", "+00:00"))


def test_shipped_show_runs_at_its_time_through_its_cues(tmp_path, plans):
    rig = Rig(tmp_path, DUE - dt.timedelta(seconds=30))
    rig.run_until(lambda: rig.sup.counts["shows_run"] == 1, 300)
    (h,) = rig.sup.history
    assert h["key"] == "tour@2026-12-19T09:00:00Z" and h["how"] == "finished"
    assert 0 <= (_t(h["started_utc"]) - DUE).total_seconds() <= STEP_S
    show_status = [(t, s) for t, s in rig.statuses if s.activity == "show" and s.cue_index is not None]
    # cues in order, each reached once
    cues = [s.cue_index for _, s in show_status]
    assert sorted(set(cues)) == [0, 1, 2] and cues == sorted(cues)
    t0 = show_status[0][0]
    first = {c: next(t for t, s in show_status if s.cue_index == c) - t0 for c in (1, 2)}
    # Moon (10 s, no stop) then Jupiter's flight; Mars after Jupiter's flight and its 5 s stop
    assert first[1] == pytest.approx(plans[0], abs=2 * STEP_S)
    assert first[2] == pytest.approx(plans[0] + plans[1] + 5.0, abs=3 * STEP_S)
    # one GO-stop (Mars, until GO): released by one auto-GO after auto_go_s
    assert rig.sup.counts["auto_go"] == 1
    waits = [t for t, s in show_status if s.waiting_for_go]
    assert waits[0] - t0 == pytest.approx(sum(plans) + 5.0, abs=4 * STEP_S)
    assert waits[-1] - waits[0] == pytest.approx(AUTO_GO_S, abs=2 * STEP_S)
    duration_s = (_t(h["ended_utc"]) - _t(h["started_utc"])).total_seconds()
    assert duration_s == pytest.approx(sum(plans) + 5.0 + AUTO_GO_S, abs=5 * STEP_S)
    # idle before and after, on the same player, which loaded the show only once
    rig.sup.step()
    activities = [s.activity for _, s in rig.statuses]
    first_show = activities.index("show")
    assert activities[0] == "dark"            # a new player, before the supervisor's first call
    assert set(activities[1:first_show]) == {"idle"} and activities[-1] == "idle"
    assert len(rig.players) == 1 and rig.players[0].mode == "idle"


def test_crash_mid_show_resumes_at_the_cue_reached(tmp_path, plans):
    rig = Rig(tmp_path, DUE - dt.timedelta(seconds=5))
    rig.run_until(lambda: rig.sup.current is not None and rig.sup.current.cue_index == 2, 200)
    rig.sup.step()  # the state file has cue 2
    assert json.loads((tmp_path / "state" / "state.json").read_text())["current"]["cue_index"] == 2
    # the process dies; 20 s later the service is back on the same state folder
    rig.clock.advance(20.0)
    again = Rig(tmp_path, DUE, clock=rig.clock)
    again.sup.step()
    player = again.players[0]
    assert player.mode == "show" and player.offset == 2
    # Mars is flown again, from where Jupiter's cue ends: the preflight's planned flight
    assert player.runner.flight.duration == pytest.approx(plans[2], rel=1e-6)
    again.run_until(lambda: again.sup.counts["shows_run"] == 1, 120)
    assert again.sup.counts["resumed"] == 1 and again.sup.counts["restarts"] == 1
    assert [h["key"] for h in again.sup.history] == ["tour@2026-12-19T09:00:00Z"]
    assert {s.cue_index for _, s in again.statuses if s.activity == "show"} <= {2, None}


def test_runner_fault_is_recovered_and_the_show_resumes(tmp_path, plans):
    rig = Rig(tmp_path, DUE - dt.timedelta(seconds=5))
    rig.run_until(lambda: rig.sup.current is not None and rig.sup.current.cue_index == 1, 60)
    runner = rig.players[0].runner
    boom = {"n": 0}

    def failing_tick(now_s=None):
        boom["n"] += 1
        raise ZeroDivisionError("injected runner fault")

    runner.tick = failing_tick
    rig.run_until(lambda: len(rig.players) == 2 and rig.players[1].mode == "show", 10)
    assert boom["n"] == 1 and rig.sup.faults["player"] == 1
    assert rig.sup.recovered["player"] == 1
    assert rig.players[0].closed and rig.players[1].offset == 1
    rig.run_until(lambda: rig.sup.counts["shows_run"] == 1, 200)
    assert rig.sup.history[-1]["how"] == "finished" and rig.sup.counts["resumed"] == 1
    assert rig.sup.health()["failed_parts"] == []


class FlakyOutput:
    """A frame output that fails on chosen writes (no GL)."""

    fps = 4.0

    def __init__(self, log: list, fail_at: set[int]) -> None:
        self.log, self.fail_at = log, fail_at
        self.closed = False

    def write(self, frame) -> None:
        n = len(self.log)
        self.log.append((frame.index, frame.t_mono_s, frame.fade))
        if n in self.fail_at:
            raise RuntimeError("injected renderer fault")

    def close(self) -> None:
        self.closed = True


def test_renderer_fault_restarts_the_renderer_while_the_show_goes_on(tmp_path):
    frames: list = []
    outputs: list[FlakyOutput] = []

    def factory():
        outputs.append(FlakyOutput(frames, fail_at={60}))
        return outputs[-1]

    rig = Rig(tmp_path, DUE - dt.timedelta(seconds=2), output_factory=factory)
    degraded = []
    rig.run_until(lambda: rig.sup.counts["shows_run"] == 1 or (
        degraded.append(rig.sup.health()["failed_parts"]) and False), 300)
    assert rig.sup.faults["renderer"] == 1 and rig.sup.recovered["renderer"] == 1
    assert ["renderer"] in degraded and rig.sup.health()["failed_parts"] == []
    assert "player" not in rig.sup.faults and len(rig.players) == 1   # the show went on
    assert len(outputs) == 2 and outputs[0].closed
    # the new renderer came back after the backoff's first delay (1 s), frames kept numbering
    t_fail = frames[60][1]
    assert frames[61][1] - t_fail == pytest.approx(1.0, abs=STEP_S)
    indices = [f[0] for f in frames]
    assert indices == sorted(indices) and len(set(indices)) == len(indices)
    # frames at the output's rate during the show (4 fps on a 0.25 s clock: every step)
    assert np.diff([f[1] for f in frames[:50]]) == pytest.approx(0.25)


class ReopeningOutput:
    """A frame output that loses one of its own outputs and reopens it itself, as the output
    layer does with a window whose X server went away: it raises nothing, ``down`` names it."""

    fps = 4.0

    def __init__(self) -> None:
        self.down: tuple[str, ...] = ()
        self.written = 0

    def write(self, frame) -> None:
        self.written += 1

    def close(self) -> None:
        pass


def test_an_output_the_layer_reopens_is_down_in_the_health_and_restarts_nothing(tmp_path):
    outputs: list[ReopeningOutput] = []

    def factory():
        outputs.append(ReopeningOutput())
        return outputs[-1]

    rig = Rig(tmp_path, DUE - dt.timedelta(seconds=2), output_factory=factory)
    rig.run_until(lambda: rig.sup.current is not None, 10)
    assert rig.sup.health()["status"] == "ok"
    (out,) = outputs
    out.down = ("window:0",)            # the X server gone: no picture, the show plays on
    written = out.written
    rig.run_until(lambda: out.written >= written + 8, 10)
    h = rig.sup.health()
    assert h["status"] == "degraded" and h["failed_parts"] == ["window:0"], h
    assert h["faults"] == {} and h["playing"]["entry"] == "tour"
    out.down = ()                       # reopened on the next server
    rig.run_until(lambda: out.written >= written + 12, 10)
    assert rig.sup.health()["status"] == "ok" and rig.sup.health()["failed_parts"] == []
    rig.run_until(lambda: rig.sup.counts["shows_run"] == 1, 300)
    # Nothing was restarted for it: one player, one output, no fault counted, no resume.
    assert len(rig.players) == 1 and len(outputs) == 1
    assert not rig.sup.faults and not rig.sup.counts["resumed"]
    assert rig.sup.history[-1]["how"] == "finished"


class StandInWindow:
    """The output layer's window without a display: its X server goes away while ``gone``
    holds True (events and opens fail, as LiveWindow's do)."""

    def __init__(self, spec, gone: dict, title: str = "", vsync: bool = True) -> None:
        self.spec, self.gone = spec, gone
        self.size_px, self.screen_px, self.gl_renderer, self.vsync = (64, 64), None, "stand-in", False
        self.ctx = None
        self.presented = 0

    def open(self):
        if self.gone["now"]:
            raise OutputError("--output window: cannot open the window (x11 not available)")
        self.ctx = object()
        return self.ctx

    def poll(self) -> list[str]:
        if self.gone["now"]:
            raise OutputError(f"{self.spec.label}: the X server went away")
        return []

    def present(self, fbo, image_px) -> None:
        self.presented += 1

    def close(self) -> None:
        self.ctx = None


def test_the_render_output_names_the_window_the_layer_is_reopening():
    from domepilot.console.exhibit.output import OutputFrame, RenderOutput

    gone = {"now": False}
    logged: list[tuple[str, dict]] = []
    out = RenderOutput("dome-unidirectional", fps=10.0, size_px=64, outputs=("window",),
                       log_event=lambda name, fields: logged.append((name, fields)),
                       window_factory=lambda spec, **kw: StandInWindow(spec, gone, **kw))
    try:
        def black(i: int) -> OutputFrame:
            return OutputFrame(i, 0.0, None, None, 0.0, 1.0)

        out.write(black(0))
        assert out.down == ()
        gone["now"] = True
        out.write(black(1))                  # the window's events: the server is gone
        assert out.down == ("window:0",)
        time.sleep(0.6)                      # past the first wait (0.5 s, real time)
        out.write(black(2))                  # a reopen, failing
        assert out.down == ("window:0",)
        gone["now"] = False
        time.sleep(1.1)                      # past the second wait (1 s)
        out.write(black(3))
        assert out.down == ()
    finally:
        out.close()
    assert out.down == ()
    statuses = [(f["status"], f.get("retry_in_s")) for _, f in logged if f["output"] == "window:0"]
    assert statuses == [("opened", None), ("lost", 0.5), ("reopen_failed", 1.0), ("reopened", None)]


def test_idle_behaviour_runs_between_shows(tmp_path):
    start = DUE + dt.timedelta(minutes=4)   # after the 10:00 show, before 10:10
    rig = Rig(tmp_path, start)
    rig.sup.step()
    player = rig.players[0]
    assert rig.sup.activity == "idle" and player.mode == "idle"
    motion = player.idle_motion
    assert motion.behavior.name == "omni-orbit"
    earth = motion.scene.position("Earth", motion.t_tdb_s)
    poses = []
    for _ in range(2):
        drive(rig.sup, rig.clock, 30.0, step_s=STEP_S)
        poses.append(motion.pose)
    # the camera stays put relative to Earth while the view turns about the dome's zenith
    d = [np.linalg.norm(p.position - earth) for p in poses]
    assert d[0] == pytest.approx(d[1], rel=1e-9)
    turn_deg = math.degrees((poses[0].rotation.inv() * poses[1].rotation).magnitude())
    assert turn_deg == pytest.approx(360.0 * 30.0 / 120.0, rel=1e-3)   # eased in: full rate
    # at 10:10 the show starts; afterwards the idle comes back
    rig.run_until(lambda: rig.sup.counts["shows_run"] == 1, 600)
    assert rig.sup.history[0]["key"] == "tour@2026-12-19T09:10:00Z"
    rig.sup.step()
    assert player.mode == "idle" and rig.sup.activity == "idle"


def test_unknown_idle_behaviour_and_option_name_the_key(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(SCHEDULE.replace('"omni-orbit"', '"omni-orbt"'), encoding="utf-8")
    with pytest.raises(ShowFileError) as e:
        load_schedule(path)
    assert e.value.key == "idle.behavior" and "did you mean 'omni-orbit'" in str(e.value)
    assert str(path) in str(e.value)
    path.write_text(SCHEDULE.replace("period_s = 120", "period_s = -3"), encoding="utf-8")
    with pytest.raises(ShowFileError) as e:
        load_schedule(path)
    assert e.value.key == "idle.options.period_s" and "positive" in str(e.value)


def test_show_that_cannot_load_is_skipped_with_its_message(tmp_path, capsys):
    broken = tmp_path / "broken.toml"
    broken.write_text(THESIS.read_text().replace('target = "Moon"', 'target = "Mooon"'))
    with pytest.raises(ShowUnavailable, match="Mooon"):
        ShowCache().get(broken)
    path = tmp_path / "schedule.toml"
    path.write_text(SCHEDULE.replace(str(THESIS), str(broken)), encoding="utf-8")
    # the CLI refuses it before anything plays, naming the schedule key and the show's cue
    assert main(["exhibit", str(path), "--state-dir", str(tmp_path / "st")]) == 2
    err = capsys.readouterr().err
    assert "key 'show[0].show'" in err and "cue 'Moon'" in err and "Mooon" in err
    # broken while the exhibit runs: that occurrence is skipped, the exhibit goes on
    rig = Rig(tmp_path, DUE - dt.timedelta(seconds=2))
    drive(rig.sup, rig.clock, 5.0, step_s=STEP_S)
    assert rig.sup.counts["show_failed"] == 1 and "player" not in rig.sup.faults
    assert rig.sup.history[0]["how"].startswith("failed:") and rig.sup.activity == "idle"


def test_cli_plays_the_shipped_schedule_with_the_runner(tmp_path):
    state = tmp_path / "st"
    assert main(["exhibit", str(ROOT / "shows" / "schedules" / "museum_day.toml"),
                 "--clock", "virtual", "--speed", "400", "--start", "2026-12-19T09:59:55",
                 "--until", "2026-12-19T10:01:25", "--state-dir", str(state)]) == 0
    doc = json.loads((state / "state.json").read_text())
    # The virtual clock stands still while the exhibit starts up, so only the 85 s of schedule
    # after --start count; the tour has left its first cue by then.
    assert doc["current"]["entry"] == "tour" and doc["current"]["cue_index"] >= 1


def test_idle_show_plays_in_a_loop(plans):
    from domepilot.console.exhibit.schedule import IdleBehaviour

    p = RunnerPlayer(cache=_CACHE, idle_go_s=2.0)
    p.start_idle(IdleBehaviour(show=THESIS), 0.0)
    one_loop_s = sum(plans) + 5.0 + 2.0          # flights, Jupiter's stop, the GO at Mars
    runners, now = [p.runner], 0.0
    while now < 2.5 * one_loop_s:
        now += STEP_S
        assert p.tick(now).activity == "idle"
        if p.runner is not runners[-1]:
            runners.append(p.runner)
            if len(runners) == 2:
                assert now == pytest.approx(one_loop_s, abs=4 * STEP_S)   # + ticks to see each change
    assert len(runners) == 3 and p.mode == "idle-show"
