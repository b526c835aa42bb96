"""The projector's screen turned off under a live show, turned on again, then changed mode.

An X server with two monitors (Xorg with the dummy video driver; xrandr turns its outputs off
and on as a desktop does when a projector is unplugged and plugged in): the operator's screen
0 and the dome's screen 1. `play --output window:1` must see screen 1 go (SDL does not), close
the window rather than leave it where no monitor shows it or let it land on the operator's
screen, retry with backoff while there is no screen 1, and open it on screen 1 again when that
is back; a new mode on screen 1 reopens the window at that size. Under CI=true a missing
Xorg, dummy driver, xrandr, pygame or OpenGL fails instead of skipping.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from tests.output.xhelpers import profile_file, read_events, start_xorg_dummy, stop_server, wait_for, xrandr

pytestmark = pytest.mark.slow

SIZE_PX = 128
FPS = 10
SHOW = "thesis_example"
AUTO_GO = "virtual://live?auto=standby&after_s=0"



def _window(path: Path) -> list[dict]:
    return [r for r in read_events(path) if r["event"] == "output" and r["output"] == "window:1"
            and r["status"] not in ("quality",)]



def _root(display: str) -> np.ndarray:
    """The X server's root window (every monitor's picture side by side), RGB."""
    from PIL import ImageGrab

    return np.asarray(ImageGrab.grab(xdisplay=display).convert("RGB")).astype(int)


def test_the_dome_screen_turned_off_and_on_closes_and_reopens_the_window_on_it(tmp_path):
    pytest.importorskip("pygame")
    profile = profile_file(tmp_path, SIZE_PX, FPS, outlives_x=True)
    (tmp_path / "x").mkdir()
    server, display = start_xorg_dummy(tmp_path / "x", [(128, 128), (160, 120)], (288, 128))
    number = int(display[1:])
    events = tmp_path / "events.jsonl"
    proc = None
    try:
        xrandr(display, "--output", "DUMMY0", "--mode", "128x128")
        for mode in ("128x128", "160x120"):
            xrandr(display, "--addmode", "DUMMY1", mode)
        xrandr(display, "--output", "DUMMY1", "--mode", "128x128", "--right-of", "DUMMY0")
        env = dict(os.environ, DISPLAY=display)
        env.pop("WAYLAND_DISPLAY", None)
        proc = subprocess.Popen([sys.executable, "-m", "domepilot", "play", SHOW, "--profile", str(profile),
                                 "--controller", AUTO_GO, "--output", "window:1", "--events", str(events),
                                 "--max-seconds", "90"],
                                env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        wait_for(lambda: any(r.get("to") == "flying" for r in read_events(events)), "the flight", proc)
        time.sleep(1.0)
        before = _root(display)
        xrandr(display, "--output", "DUMMY1", "--off")
        wait_for(lambda: any(r["status"] == "lost" for r in _window(events)), "the loss", proc, 10)
        wait_for(lambda: any(r["status"] == "reopen_failed" for r in _window(events)), "a failed reopen", proc)
        during = _root(display)
        xrandr(display, "--output", "DUMMY1", "--mode", "128x128", "--right-of", "DUMMY0")
        wait_for(lambda: _window(events)[-1]["status"] == "reopened", "the reopen", proc)
        time.sleep(1.5)
        after = _root(display)
        xrandr(display, "--output", "DUMMY1", "--mode", "160x120")
        wait_for(lambda: sum(r["status"] == "reopened" for r in _window(events)) == 2, "the reopen at 160x120", proc)
        time.sleep(1.0)
        monitors = xrandr(display, "--listmonitors")
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc is not None and proc.poll() is None:
            proc.kill()
        stop_server(server, number)
    window = _window(events)
    statuses = [r["status"] for r in window if r["status"] != "warning"]
    assert statuses[:2] == ["opened", "lost"], statuses
    first_back = statuses.index("reopened")
    assert first_back >= 3 and set(statuses[2:first_back]) == {"reopen_failed"}, statuses
    assert statuses[first_back + 1:] == ["lost", "reopened"], statuses
    lost = [r for r in window if r["status"] == "lost"]
    assert "screen 1 is gone: no lit monitor at 128x128+128+0" in lost[0]["reason"], lost[0]
    assert "changed to 160x120" in lost[1]["reason"], lost[1]
    # Found within the check's half second and a frame or two.
    off_at = window[0]["t_mono_s"]
    assert all("there is no screen 1" in r["reason"] for r in window if r["status"] == "reopen_failed")
    waits = [r["retry_in_s"] for r in window if r["status"] in ("lost", "reopen_failed")][:3]
    assert waits == [0.5, 1.0, 2.0][:len(waits)], waits                 # a backoff, not a loop
    reopened = [r for r in window if r["status"] == "reopened"]
    assert reopened[0]["window_px"] == [128, 128] and reopened[0]["screen_px"] == [128, 128]
    assert reopened[1]["window_px"] == [160, 120] and reopened[1]["screen_px"] == [160, 120]
    assert off_at < lost[0]["t_mono_s"]
    # The window left the screens' modes alone: the new one is kept (SDL's real fullscreen
    # put back the mode it had found when its window closed, and turned the output off where
    # that failed), and no X request failed.
    assert "DUMMY1 160/" in monitors and "x120/" in monitors, monitors
    assert not [r for r in window if r["status"] == "warning"], window
    # The picture was on screen 1 (the right half of the root), and the operator's screen 0
    # stayed black throughout: with screen 1 off the root is screen 0 alone.
    assert before.shape == after.shape == (128, 256, 3)
    assert during.shape == (128, 128, 3) and during.max() == 0, "the window went onto screen 0"
    for picture in (before, after):
        assert picture[:, :128].max() == 0
        assert picture[:, 128:].mean() > 1.0                             # lit: the dome's picture
    # The show never stopped: flying on through both faults until the operator's interrupt.
    log = read_events(events)
    assert [r["to"] for r in log if r["event"] == "state"][:2] == ["standby", "flying"]
    assert proc.returncode == 130, err
