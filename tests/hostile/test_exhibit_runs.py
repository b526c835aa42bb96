"""The exhibit run end to end, in-process: the virtual clock at high speed, file modes under the
umask, and ``--dry-run`` refusing what the real run would refuse.

Each case runs ``domepilot exhibit`` with the show runner (not the timeline player) unless it is
about ``--dry-run``; the counts come from the ``state.json`` it leaves. The clock cases run it in
a new process, so that its start-up takes the real time it takes.
"""

from __future__ import annotations

import datetime as dt
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.hostile.conftest import run_cli

ROOT = Path(__file__).resolve().parents[2]
MUSEUM_DAY = ROOT / "shows" / "schedules" / "museum_day.toml"

# One 1 s flight and a stop of 0 s: the show is over a second after it starts, whatever the speed.
SHORT_SHOW = ('title = "short"\nstart = "Earth"\n[[cue]]\nname = "Moon"\n'
              'flight = { target = "Moon", duration_s = 1.0 }\nstop = { duration_s = 0 }\n')


def _short_day(tmp_path: Path, at: list[str], late_start_s: float = 60) -> Path:
    (tmp_path / "short.toml").write_text(SHORT_SHOW, encoding="utf-8")
    f = tmp_path / "day.toml"
    f.write_text(f'timezone = "UTC"\nlate_start_s = {late_start_s}\nauto_go_s = 5\n'
                 '[idle]\nbehavior = "orbit"\noptions = { target = "Earth", period_s = 600 }\n'
                 f'[[show]]\nname = "short"\nshow = "short.toml"\nat = {json.dumps(at)}\n', encoding="utf-8")
    return f


def _expected(schedule_path: Path, start: str, until: str) -> int:
    """Shows the schedule has due in [start, until) (its own calendar, not the supervisor)."""
    from domepilot.console.exhibit.calendar import occurrences
    from domepilot.console.exhibit.schedule import load_schedule

    schedule = load_schedule(schedule_path)
    return len(occurrences(schedule, schedule_time(schedule, start), schedule_time(schedule, until)))


def schedule_time(schedule, text: str) -> dt.datetime:
    from domepilot.console.exhibit.calendar import local_to_utc

    return local_to_utc(dt.datetime.fromisoformat(text), schedule.timezone)


def _exhibit_counts(tmp_path: Path, schedule: Path, speed: float, start: str, until: str) -> dict[str, int]:
    """The counts of ``domepilot exhibit`` run in a new process: its start-up is a real one
    (imports, the first scene and player built cold), as under systemd."""
    state = tmp_path / f"state-{speed:g}"
    done = subprocess.run([sys.executable, "-m", "domepilot", "exhibit", str(schedule), "--clock", "virtual",
                           "--speed", str(speed), "--start", start, "--until", until, "--state-dir", str(state)],
                          capture_output=True, text=True, timeout=180)
    assert done.returncode == 0 and "Traceback" not in done.stderr, done.stderr
    return json.loads((state / "state.json").read_text(encoding="utf-8"))["counts"]


@pytest.mark.slow
@pytest.mark.timeout(120)
@pytest.mark.parametrize("speed", [60.0, 3600.0])
def test_the_virtual_clock_stands_still_while_the_exhibit_starts(tmp_path, speed):
    # The same day in real seconds at both speeds: a show every real second of the run (every
    # minute at 60x, every hour at 3600x), the first 5 s of schedule after --start, each allowed
    # to start 1/6 of a real second late. Start-up (the supervisor, the first player, the idle
    # sky) takes tens of ms of real time: at 3600x a clock that ran during it would pass the
    # first show before the supervisor looked, and only 2 of the 3 would run.
    step = dt.timedelta(seconds=speed)
    first = dt.datetime(2026, 12, 19, 10, 0)
    schedule = _short_day(tmp_path, [(first + i * step).strftime("%H:%M") for i in range(3)],
                          late_start_s=speed / 6)
    start = (first - dt.timedelta(seconds=5)).isoformat()
    until = (first + 2.5 * step).isoformat()
    counts = _exhibit_counts(tmp_path, schedule, speed, start, until)
    assert _expected(schedule, start, until) == 3
    assert (counts.get("shows_run", 0), counts.get("missed", 0)) == (3, 0), counts


@pytest.mark.slow
@pytest.mark.timeout(240)
def test_a_museum_day_at_3600x_runs_every_show_the_schedule_has(tmp_path):
    # Saturday 2026-12-19: the tour at 10, 12, 14, 16 and the afternoon loop every 45 min from
    # 10:45 to 15:15; from 30 s before the first show to midnight: 14.5 s of real time.
    start, until = "2026-12-19T09:59:30", "2026-12-20T00:00:00"
    expected = _expected(MUSEUM_DAY, start, until)
    assert expected == 11
    counts = _exhibit_counts(tmp_path, MUSEUM_DAY, 3600.0, start, until)
    assert (counts.get("shows_run", 0), counts.get("missed", 0)) == (expected, 0), counts


# -- files under the umask ----------------------------------------------------------------------

@pytest.mark.timeout(120)
@pytest.mark.parametrize("umask, file_mode, folder_mode", [(0o022, 0o644, 0o755), (0o077, 0o600, 0o700)])
def test_state_health_exports_and_event_logs_honour_the_umask(capsys, tmp_path, umask, file_mode, folder_mode):
    schedule = _short_day(tmp_path, ["10:00"])
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"Instructions": [{"TargetType": "Node", "Target": "Moon", "Duration": 5}]}))
    old = os.umask(umask)
    try:
        state = tmp_path / "new" / "state"             # folders the exhibit makes itself
        status, _, err = run_cli(capsys, ["exhibit", schedule, "--dry-run", "--clock", "virtual", "--speed", "600",
                                          "--start", "2026-12-19T09:59:58", "--until", "2026-12-19T10:00:20",
                                          "--state-dir", state])
        assert status == 0, err
        # a second run replaces both files: the replacement keeps the mode too
        status, _, err = run_cli(capsys, ["exhibit", schedule, "--dry-run", "--clock", "virtual", "--speed", "600",
                                          "--start", "2026-12-19T10:00:20", "--until", "2026-12-19T10:00:40",
                                          "--state-dir", state])
        assert status == 0, err
        track = tmp_path / "track.csv"
        status, _, err = run_cli(capsys, ["export", spec, "--format", "csv", "--out", track])
        assert status == 0, err
        events = tmp_path / "events.jsonl"
        status, _, err = run_cli(capsys, ["play", tmp_path / "short.toml", "--headless", "--fast", "--fps", "10",
                                          "--controller", "virtual://x?auto=standby&after_s=0.05",
                                          "--events", events, "--max-seconds", "20"])
        assert status == 0, err
    finally:
        os.umask(old)
    modes = {p.name: p.stat().st_mode & 0o777 for p in (state / "state.json", state / "health.json", track, events)}
    assert modes == dict.fromkeys(modes, file_mode)
    assert {p.stat().st_mode & 0o777 for p in (state, state.parent)} == {folder_mode}


# -- --dry-run refuses what the real run refuses ---------------------------------------------------

def _dry_run(capsys, tmp_path: Path, schedule: Path, *extra: str) -> tuple[int, str]:
    status, _, err = run_cli(capsys, ["exhibit", schedule, "--dry-run", "--state-dir", tmp_path / "st", *extra])
    return status, err


@pytest.mark.timeout(60)
def test_dry_run_refuses_an_unknown_idle_target_naming_the_schedule_and_key(capsys, tmp_path):
    schedule = _short_day(tmp_path, ["10:00"])
    schedule.write_text(schedule.read_text().replace('target = "Earth"', 'target = "Earthh"'))
    for argv in ([], ["--profile", "dome-omnidirectional"]):
        status, err = _dry_run(capsys, tmp_path, schedule, *argv)
        assert status == 2, err
        assert str(schedule) in err and "idle.options.target" in err and "'Earthh'" in err, err
        assert "did you mean 'Earth'" in err and err.count("\n") == 1
    assert not (tmp_path / "st").exists()        # refused before anything was written


@pytest.mark.timeout(60)
@pytest.mark.parametrize("where", ["show", "idle show", "operator show"])
def test_dry_run_refuses_a_show_with_an_unknown_profile_naming_the_schedule_and_key(capsys, tmp_path, where):
    schedule = _short_day(tmp_path, ["10:00"])
    bad = tmp_path / "bad_profile.toml"
    bad.write_text(SHORT_SHOW.replace('start = "Earth"', 'start = "Earth"\nprofile = "dome-nonesuch"'))
    text = schedule.read_text()
    key = {"show": "show[0].show", "idle show": "idle.show", "operator show": "operator.show"}[where]
    if where == "show":
        text = text.replace('show = "short.toml"', 'show = "bad_profile.toml"')
    elif where == "idle show":
        text = text.replace('behavior = "orbit"\noptions = { target = "Earth", period_s = 600 }',
                            'show = "bad_profile.toml"')
    else:
        text += '[operator]\nshow = "bad_profile.toml"\n'
    schedule.write_text(text)
    status, err = _dry_run(capsys, tmp_path, schedule)
    assert status == 2, err
    assert str(schedule) in err and f"key {key!r}" in err, err
    assert str(bad) in err and "key 'profile'" in err and "unknown display profile 'dome-nonesuch'" in err, err


@pytest.mark.timeout(60)
def test_dry_run_refuses_an_unknown_profile_option_naming_the_option(capsys, tmp_path):
    schedule = _short_day(tmp_path, ["10:00"])
    status, err = _dry_run(capsys, tmp_path, schedule, "--profile", "dome-nonesuch")
    assert status == 2, err
    assert "--profile dome-nonesuch" in err and "unknown display profile" in err, err
    assert "show[0]" not in err                  # the option is wrong, not the schedule's show
    assert not (tmp_path / "st").exists()


# -- automatic boxes in the exhibit: every state the show passes through reaches them ------------

SUB_FRAME_SHOW = (
    'title = "sub-frame"\nstart = "Earth"\n'
    # the exhibit's own GO, a 1 ms flight: standby again before the next tick
    '[[cue]]\nname = "Blink"\nflight = { target = "Earth", height_m = 2e7, duration_s = 0.001 }\n'
    # a timed stop: standby for cue 2 when it ends ...
    '[[cue]]\nname = "Moon"\nflight = { target = "Moon", duration_s = 2.0 }\nstop = { duration_s = 1.0 }\n'
    # ... and GO, a 1 ms flight, a stop until GO: standby at cue 2 again within one tick
    '[[cue]]\nname = "Blink again"\nflight = { target = "Moon", height_m = 2e7, duration_s = 0.001 }\n'
    '[[cue]]\nname = "Home"\nflight = { target = "Earth", duration_s = 2.0 }\n')


@pytest.mark.slow
@pytest.mark.timeout(120)
@pytest.mark.parametrize("box", ["virtual://x?auto=standby", "script"])
def test_a_flight_shorter_than_a_tick_does_not_stall_an_automatic_box_in_the_exhibit(
        capsys, tmp_path, monkeypatch, box):
    from domepilot.console.exhibit import controls as controls_module

    (tmp_path / "sub.toml").write_text(SUB_FRAME_SHOW, encoding="utf-8")
    schedule = tmp_path / "day.toml"
    # no auto-GO in the time the test runs: only the box moves the show on
    schedule.write_text('timezone = "UTC"\nauto_go_s = 1000\n[[show]]\nname = "sub"\nshow = "sub.toml"\n'
                        'at = ["10:00"]\n', encoding="utf-8")
    if box == "script":
        script = tmp_path / "go.toml"
        script.write_text('[[press]]\non_state = "standby"\nafter_s = 0.5\ncommand = "go"\n', encoding="utf-8")
        box = f"script://{script}"
    opened = []
    real_open = controls_module.open_controller

    def keep(url, mapping=None):                 # the real box, kept to read what it was told
        opened.append(real_open(url, mapping))
        return opened[-1]

    monkeypatch.setattr(controls_module, "open_controller", keep)
    state = tmp_path / "st"
    # 4x: the box presses 0.5 s of real time (2 s of schedule) after each standby
    status, _, err = run_cli(capsys, ["exhibit", schedule, "--clock", "virtual", "--speed", "4",
                                      "--start", "2026-12-19T09:59:58", "--until", "2026-12-19T10:00:24",
                                      "--controller", box, "--state-dir", state])
    assert status == 0, err
    doc = json.loads((state / "state.json").read_text(encoding="utf-8"))
    assert doc["counts"].get("shows_run") == 1 and doc["current"] is None, doc
    told = [s for s in opened[0].states]
    assert told == [("idle", None), ("flying", 0), ("standby", 0), ("flying", 1), ("holding", 1),
                    ("standby", 2), ("flying", 2), ("standby", 2), ("flying", 3), ("standby", 3),
                    ("finished", 3), ("idle", None)], told
