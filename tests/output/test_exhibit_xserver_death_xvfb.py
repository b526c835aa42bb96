"""The X server dying under the unattended exhibit (Xvfb killed), and coming back, or not.

`domepilot exhibit` of the museum day (virtual clock at twice real time, from a few seconds
before the 10:00 tour) to a fullscreen window on a private Xvfb; the test kills the server with
SIGKILL while the idle orbit is on the window. Once a reopen has failed and the tour has come
due (so that it starts while no X server is there), a new server is started on the same
display number. Checked from the outside, in the exhibit's log file, its state folder and the X
screen: the process goes on and ends with status 0 at --until; the window is lost, reopened
with backoff and back, showing a lit picture; the tour started at its time as in a run without
the fault; no part was restarted (the output's fault restarts the output, never the player or
the show); health.json said `degraded` (failed part `window:0`) during the outage and `ok`
after it. With the server gone for good the exhibit plays on without a picture to --until, the
window retried with waits that double up to 10 s, its health `degraded`. Under CI=true a missing Xvfb, pygame or
OpenGL fails instead of skipping.
"""

from __future__ import annotations

import datetime as dt
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from tests.output.xhelpers import (
    kill_server,
    profile_file,
    quiet_display_number,
    start_xvfb,
    stop_server,
    wait_for,
)

pytestmark = pytest.mark.slow

SIZE_PX = 128
ROOT = Path(__file__).resolve().parents[2]
SCHEDULE = ROOT / "shows" / "schedules" / "museum_day.toml"
# Saturday 19 December 2026, local time (Europe/Stockholm): the tour is due at 10:00:00, 6 s of
# schedule (3 s real) after the start; at --until it has flown 24 s, inside its second cue
# (the Moon flight takes 10 s, the Jupiter flight far longer).
START, UNTIL = "2026-12-19T09:59:54", "2026-12-19T10:00:24"
GONE_UNTIL = "2026-12-19T10:00:40"
TOUR_UTC = "2026-12-19T09:00:00Z"
SPEED = 2.0
# 10 fps: frames cheap enough for llvmpipe on two cores next to the test's screen grabs.
FPS = 10
LINE = re.compile(r"^(\d{4}-\d\d-\d\d \d\d:\d\d:\d\d,\d{3}) (\w+)\s+(\S+): (.*)$")
RETRY = re.compile(r"\(retry in ([0-9.]+) s\)$")
# What the supervisor and the player say about the schedule (not the output's own lines).
SCHEDULE_LINE = re.compile(r"^(due: |starting |resuming |finished |missed |dome |player: |"
                           r"restarting |player restarted|renderer restarted|handed back)")


@pytest.fixture(scope="module")
def profile(tmp_path_factory) -> Path:
    pytest.importorskip("pygame")
    from PIL import ImageGrab  # noqa: F401 - the screen is read with it

    return profile_file(tmp_path_factory.mktemp("profile"), SIZE_PX, FPS, outlives_x=True)


def _exhibit(profile: Path, where: Path, env: dict | None, *outputs: str, until: str = UNTIL) -> subprocess.Popen:
    where.mkdir()
    return subprocess.Popen([sys.executable, "-m", "domepilot", "exhibit", str(SCHEDULE),
                             "--profile", str(profile), "--clock", "virtual", "--speed", f"{SPEED:g}",
                             "--start", START, "--until", until, "--state-dir", str(where / "state"),
                             "--log", str(where / "exhibit.log"),
                             *[a for o in outputs for a in ("--output", o)]],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _lines(where: Path) -> list[tuple[float, str]]:
    """The log's lines as (wall time in s, message)."""
    path = where / "exhibit.log"
    out = []
    for text in path.read_text().splitlines() if path.exists() else []:
        m = LINE.match(text)
        if m:
            stamp = dt.datetime.strptime(m.group(1), "%Y-%m-%d %H:%M:%S,%f").timestamp()
            out.append((stamp, m.group(4)))
    return out


def _has(where: Path, prefix: str) -> bool:
    return any(msg.startswith(prefix) for _, msg in _lines(where))


def _window(where: Path) -> list[tuple[float, str]]:
    """The window's life in the log: opened, lost, reopen_failed, reopened."""
    return [(t, msg.split(" ", 2)[2]) for t, msg in _lines(where) if msg.startswith("output window:0 ")]


def _schedule(where: Path) -> list[str]:
    return [msg for _, msg in _lines(where) if SCHEDULE_LINE.match(msg)]


def _state(where: Path) -> dict:
    return json.loads((where / "state" / "state.json").read_text())


def _health(where: Path) -> tuple[str, tuple[str, ...]]:
    """health.json's status and failed parts (written every 5 s of schedule, atomically)."""
    path = where / "state" / "health.json"
    if not path.exists():
        return "not written yet", ()
    doc = json.loads(path.read_text())
    return doc["status"], tuple(doc["failed_parts"])


def _lit(display: str) -> float:
    """The mean of the X screen's pixels (0 black ... 255), 0 where it cannot be read."""
    from PIL import ImageGrab

    try:
        return float(np.asarray(ImageGrab.grab(xdisplay=display)).mean())
    except OSError:
        return 0.0


def _headless_env() -> dict:
    env = dict(os.environ)
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    return env


def _no_restart(where: Path, err: str) -> None:
    """Nothing was restarted: no player or renderer fault, no show resumed, no process restart."""
    assert "faults none" in err, err
    state = _state(where)
    assert state["faults"] == {} and state["recovered"] == {}, state
    assert not {"resumed", "restarts", "interrupted", "missed"} & set(state["counts"]), state
    for _, msg in _lines(where):
        assert not msg.startswith(("restarting the player", "resuming", "player fault",
                                   "renderer fault")), msg
    assert "Traceback" not in err and "Traceback" not in (where / "exhibit.log").read_text()


def test_the_x_server_dying_under_the_exhibit_and_coming_back(profile, tmp_path):
    # The run without the fault, headless (no display, no GL), alongside: the same schedule on
    # the same virtual clock.
    reference = _exhibit(profile, tmp_path / "reference", _headless_env())
    number = quiet_display_number()      # a number of its own: no other test's server takes it
    server, display = start_xvfb(SIZE_PX, SIZE_PX, number)
    env = dict(os.environ, DISPLAY=display)
    env.pop("WAYLAND_DISPLAY", None)
    run = tmp_path / "run"
    proc = _exhibit(profile, run, env, "window")
    lit_before = lit_after = 0.0
    try:
        wait_for(lambda: _has(run, "output window:0 opened") and _has(run, "dome idle"), "the idle", proc)
        wait_for(lambda: _lit(display) > 1.0, "the idle orbit on the screen", proc, 20)
        lit_before = _lit(display)
        kill_server(server)
        wait_for(lambda: _has(run, "output window:0 lost"), "the loss", proc)
        # Each health.json written while the window is down (at least one: the outage lasts
        # longer than the 2.5 s of real time between two).
        seen: set = set()
        watch = lambda: seen.add(_health(run))  # noqa: E731
        wait_for(lambda: _has(run, "output window:0 reopen_failed"), "a failed reopen", proc, each=watch)
        # The tour comes due with no X server: it must start on time all the same.
        wait_for(lambda: _has(run, "starting tour"), "the tour", proc, each=watch)
        assert not _has(run, "output window:0 reopened")
        server, again = start_xvfb(SIZE_PX, SIZE_PX, number)
        assert again == display
        wait_for(lambda: _has(run, "output window:0 reopened"), "the reopen", proc, each=watch)
        assert proc.poll() is None
        deadline = time.monotonic() + 10
        while lit_after <= 1.0 and time.monotonic() < deadline and proc.poll() is None:
            lit_after = max(lit_after, _lit(display))
            time.sleep(0.1)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
        stop_server(server, number)
    _, ref_err = reference.communicate(timeout=120)
    assert reference.returncode == 0, ref_err
    assert proc.returncode == 0, err                 # on to --until, ended as --until ends it
    assert lit_before > 1.0 and lit_after > 1.0, (lit_before, lit_after)   # the picture is back
    # The window's life: opened, lost (the X server gone), reopens failed with backoff, reopened.
    window = _window(run)
    statuses = [what.split(":", 1)[0].split(" ")[0] for _, what in window]
    assert statuses[:2] == ["opened", "lost"] and statuses[-1] == "reopened", window
    assert set(statuses[2:-1]) == {"reopen_failed"}, window
    assert "the X server went away" in window[1][1]
    waits = [float(RETRY.search(what).group(1)) for _, what in window[1:-1]]
    assert waits == [0.5 * 2 ** i for i in range(len(waits))], waits      # 0.5, 1, 2 ... s
    gaps = np.diff([t for t, _ in window[1:]])
    assert all(w - 0.25 <= g for g, w in zip(gaps, waits)), (gaps, waits)
    lost_at, back_at = window[1][0], window[-1][0]
    starts = [t for t, msg in _lines(run) if msg.startswith("starting tour")]
    assert len(starts) == 1 and lost_at < starts[0] < back_at, (lost_at, starts, back_at)
    # The schedule went as without the fault: the same lines in the same order, the tour
    # started in the same second of its day, and played on in the same cue at --until.
    assert _schedule(run) == _schedule(tmp_path / "reference")
    cur, ref = _state(run)["current"], _state(tmp_path / "reference")["current"]
    assert cur["entry"] == "tour" and cur["started_utc"] == ref["started_utc"] == TOUR_UTC, (cur, ref)
    assert cur["cue_index"] == ref["cue_index"] == 1, (cur, ref)
    _no_restart(run, err)
    # The health said the window was down while it was, and all is well again after it.
    assert ("degraded", ("window:0",)) in seen, seen
    assert _health(run) == ("ok", ()), _health(run)


def test_with_the_x_server_gone_for_good_the_exhibit_plays_on_without_a_picture(profile, tmp_path):
    number = quiet_display_number()
    server, display = start_xvfb(SIZE_PX, SIZE_PX, number)
    env = dict(os.environ, DISPLAY=display)
    env.pop("WAYLAND_DISPLAY", None)
    run = tmp_path / "run"
    # Long enough after the loss for the waits to reach their ceiling (0.5 + 1 + 2 + 4 + 8 s).
    proc = _exhibit(profile, run, env, "window", until=GONE_UNTIL)
    try:
        wait_for(lambda: _has(run, "output window:0 opened") and _has(run, "dome idle"), "the idle", proc)
        time.sleep(0.5)
        kill_server(server)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
        stop_server(server, number)
    assert proc.returncode == 0, err
    window = _window(run)
    statuses = [what.split(":", 1)[0].split(" ")[0] for _, what in window]
    assert statuses[:2] == ["opened", "lost"] and set(statuses[2:]) == {"reopen_failed"}, window
    # Retried with backoff: each wait twice the one before (0.5 s first), at most 10 s.
    waits = [float(RETRY.search(what).group(1)) for _, what in window[1:]]
    assert waits[:6] == [0.5, 1.0, 2.0, 4.0, 8.0, 10.0] and set(waits[6:]) <= {10.0}, waits
    gaps = np.diff([t for t, _ in window[1:]])
    assert all(w - 0.25 <= g for g, w in zip(gaps, waits)), (gaps, waits)
    # The tour started at its time without a picture and played on to --until.
    lost_at = window[1][0]
    starts = [t for t, msg in _lines(run) if msg.startswith("starting tour")]
    assert len(starts) == 1 and starts[0] > lost_at, (lost_at, starts)
    cur = _state(run)["current"]
    assert cur["entry"] == "tour" and cur["started_utc"] == TOUR_UTC and cur["cue_index"] == 1, cur
    _no_restart(run, err)
    assert _health(run) == ("degraded", ("window:0",)), _health(run)   # no picture: said so
