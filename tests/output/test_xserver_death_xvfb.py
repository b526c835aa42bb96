"""The X server dying under a live show (Xvfb killed), and coming back on the same display.

`play` of a shipped show to a fullscreen window (and an mp4, which keeps the virtual clock
paced by drawing while the window is down) under a private Xvfb; the test kills the server
mid-flight with SIGKILL and starts a new one on the same display number. The process must go
on, the show must reach the end through the same states as a run without the fault, and the
window must come back on the new server showing the frame `render` draws for that instant.
Under CI=true a missing Xvfb, pygame or OpenGL fails instead of skipping.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tests.output.xhelpers import (
    domepilot,
    kill_server,
    profile_file,
    quiet_display_number,
    read_events,
    start_xvfb,
    stop_server,
    wait_for,
)

pytestmark = pytest.mark.slow

SIZE_PX = 128
SHOW = "thesis_example"
AUTO_GO = "virtual://live?auto=standby&after_s=0"
# 10 fps: the whole show (80 s) is some 800 frames, cheap enough to play to its end.
FPS = 10


@pytest.fixture(scope="module")
def profile(tmp_path_factory) -> Path:
    pytest.importorskip("pygame")
    pytest.importorskip("imageio_ffmpeg")
    return profile_file(tmp_path_factory.mktemp("profile"), SIZE_PX, FPS, outlives_x=True)



def _has(path: Path, pred) -> bool:
    return any(pred(r) for r in read_events(path))


def _states(log: list[dict]) -> list[tuple]:
    return [(r["to"], r.get("cue")) for r in log if r["event"] == "state"]


def _window(log: list[dict]) -> list[dict]:
    """The window's life: opened, lost, reopen_failed, reopened (its quality changes left out)."""
    return [r for r in log if r["event"] == "output" and r["output"] == "window:0"
            and r["status"] != "quality"]


def _png(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB")).astype(int)


def test_the_x_server_dying_mid_show_and_coming_back_leaves_the_show_going(profile, tmp_path):
    reference = tmp_path / "reference.jsonl"
    done = domepilot("play", SHOW, "--profile", str(profile), "--controller", AUTO_GO, "--fast",
                     "--headless", "--events", str(reference), timeout_s=300.0)
    assert done.returncode == 0, done.stderr

    events, video, shots = tmp_path / "events.jsonl", tmp_path / "rec.mp4", tmp_path / "shots"
    shots.mkdir()
    wanted = range(2, 820, 2)
    # A number of its own: while it is down, another test's server must not take it.
    number = quiet_display_number()
    server, display = start_xvfb(SIZE_PX, SIZE_PX, number)
    env = dict(os.environ, DISPLAY=display)
    env.pop("WAYLAND_DISPLAY", None)
    proc = subprocess.Popen([sys.executable, "-m", "domepilot", "play", SHOW, "--profile", str(profile),
                             "--controller", AUTO_GO, "--fast", "--output", "window",
                             "--output", str(video), "--events", str(events),
                             *[a for n in wanted for a in ("--screenshot", f"{n}:{shots / f'{n}.png'}")]],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(lambda: _has(events, lambda r: r.get("to") == "flying"), "the flight", proc, 120)
        time.sleep(1.0)
        kill_server(server)
        wait_for(lambda: _has(events, lambda r: r.get("status") == "lost"), "the loss", proc, 60)
        # The display is gone: reopening fails, with backoff, and the show goes on.
        wait_for(lambda: _has(events, lambda r: r.get("status") == "reopen_failed"), "a failed reopen", proc, 60)
        server, again = start_xvfb(SIZE_PX, SIZE_PX, number)
        assert again == display
        wait_for(lambda: _has(events, lambda r: r.get("status") == "reopened"), "the reopen", proc, 60)
        _, err = proc.communicate(timeout=400)
    finally:
        if proc.poll() is None:
            proc.kill()
        stop_server(server, number)
    assert proc.returncode == 0, err                       # the show ran to its end
    log = read_events(events)
    assert _states(log) == _states(read_events(reference))     # the same cues, in the same order
    assert _states(log)[-1][0] == "finished"
    window = _window(log)
    statuses = [r["status"] for r in window]
    assert statuses[:2] == ["opened", "lost"] and statuses[-1] == "reopened", statuses
    assert set(statuses[2:-1]) == {"reopen_failed"}, statuses
    assert "the X server went away" in window[1]["reason"]
    lost_at, back_at = window[1]["t_mono_s"], window[-1]["t_mono_s"]
    flying = [r for r in log if r["event"] == "state" and r["to"] == "flying"]
    assert flying[0]["t_mono_s"] < lost_at
    # Frames went on through the outage: screenshots due then were skipped, no window being up.
    skipped = [r for r in log if r["event"] == "output" and r["output"] == "screenshot"]
    assert skipped and all(lost_at <= r["t_mono_s"] <= back_at for r in skipped), skipped
    # The recording did not miss a frame while the window was down.
    import imageio_ffmpeg

    played = int(err.rsplit(", ", 1)[-1].split()[0])
    reader = imageio_ffmpeg.read_frames(str(video), pix_fmt="rgb24")
    next(reader)
    assert sum(1 for _ in reader) == played
    # The window is back on the new server with the frame of that instant: the screenshots after
    # the outage (frames with no window up were skipped) are `render`'s frames. The first lit
    # one is compared (the camera may be looking at empty, black space just then).
    missing = [n for n in wanted if n < played and not (shots / f"{n}.png").exists()]
    assert missing, "no screenshot frame fell in the outage"
    first = min(n for n in wanted if n > max(missing) and (shots / f"{n}.png").exists())
    out = tmp_path / "render"
    last = min(first + 120, played - 3)
    done = domepilot("render", SHOW, "--profile", str(profile), "--out", str(out),
                     "--frames", f"{first}:{last + 3}", "--no-progress")
    assert done.returncode == 0, done.stderr
    shown = [n for n in wanted if first <= n <= last and (shots / f"{n}.png").exists()]
    lit = [n for n in shown if _png(out / f"frame_{n:06d}.png").mean() > 1.0]
    assert lit, f"render draws only black frames {first}..{last}"
    def same(n: int, m: int) -> bool:
        diff = np.abs(_png(shots / f"{n}.png") - _png(out / f"frame_{m:06d}.png"))
        return bool(diff.mean() < 0.05 and np.percentile(diff, 99.9) <= 2)

    # Past frame 100 too (the Moon's arrival, the next cue following on at once): a flight's end
    # no longer depends on the clock's start (engine.path.traversal.TIME_EPS_S).
    for n in shown[:shown.index(lit[0]) + 1]:          # black ones on the screen too, then the lit
        assert same(n, n), n
    after = lit[0]
    screen = _png(shots / f"{after}.png")
    diff = np.abs(screen - _png(out / f"frame_{after:06d}.png"))
    assert np.abs(screen - _png(out / f"frame_{after + 2:06d}.png")).mean() > 5 * max(diff.mean(), 0.01)
    assert screen.mean() > 1.0


def test_with_the_x_server_gone_for_good_the_show_goes_on_headless_untilstop_server(profile, tmp_path):
    script = tmp_path / "box.toml"
    script.write_text('[[press]]\non_state = "standby"\nafter_s = 0.0\ncommand = "go"\ntimes = 1\n'
                      '[[press]]\nat_s = 9.0\ncommand = "stop"\n')
    events = tmp_path / "events.jsonl"
    number = quiet_display_number()
    server, display = start_xvfb(SIZE_PX, SIZE_PX, number)
    env = dict(os.environ, DISPLAY=display)
    env.pop("WAYLAND_DISPLAY", None)
    proc = subprocess.Popen([sys.executable, "-m", "domepilot", "play", SHOW, "--profile", str(profile),
                             "--controller", f"script://{script}", "--output", "window",
                             "--events", str(events), "--max-seconds", "12"],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        wait_for(lambda: _has(events, lambda r: r.get("to") == "flying"), "the flight", proc, 120)
        time.sleep(0.5)
        kill_server(server)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
        stop_server(server, number)
    log = read_events(events)
    window = _window(log)
    statuses = [r["status"] for r in window]
    assert statuses[:2] == ["opened", "lost"] and set(statuses[2:]) == {"reopen_failed"}, statuses
    # Retried with backoff: each wait twice the one before (0.5 s first), at most 10 s.
    waits = [r["retry_in_s"] for r in window[1:]]
    assert waits[:4] == [0.5, 1.0, 2.0, 4.0], waits
    # Each wait counts from the start of the failed open before it, logged at its end: the
    # gaps between the events are the waits, give or take an open's duration (well under 0.25 s).
    gaps = np.diff([r["t_mono_s"] for r in window[1:]])
    assert all(w - 0.25 <= g for g, w in zip(gaps, waits)), (gaps, waits)
    assert np.all(np.diff(gaps) > 0), gaps                       # growing: a backoff, not a loop
    # The show went on with no picture until the box's STOP, which ended it as STOP does.
    lost_at = window[1]["t_mono_s"]
    stop = [r for r in log if r["event"] == "command" and r.get("command") == "stop"]
    assert len(stop) == 1 and stop[0]["t_mono_s"] > lost_at + 5.0, stop
    states = [(r["from"], r["to"], r["reason"]) for r in log if r["event"] == "state" and r["t_mono_s"] > lost_at]
    assert states == [("flying", "standby", "reset")], states      # flying on, until STOP reset it
    assert proc.returncode == 1 and "--max-seconds" in err, err   # then on, standing by
    assert "Traceback" not in err
