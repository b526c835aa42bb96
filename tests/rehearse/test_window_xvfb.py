"""The real rehearsal window under Xvfb: a scripted run, a screenshot from the X server.

The window is the output layer's live window (OpenGL, the renderer's frames blitted on the GPU)
with the status panel beside the picture. The X server runs with a white root window, so the
window's rectangle is where the screen is not white. Skipped only when the Xvfb binary is
missing (./dev setup installs the xvfb package); under CI=true that fails.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from testsupport import wait_until

from domepilot.console.rehearse.window import MIN_HEIGHT_PX, PANEL_WIDTH_PX
from tests.rehearse.conftest import DOME_PROFILE, REPO, THESIS_SHOW

WINDOW_POS = (40, 30)
SCREEN = (1280, 800)
# What the panel draws the FLYING state and the armed Esc in (console/rehearse/window.py).
FLYING_RGB = (140, 230, 140)
PAUSED_RGB = (255, 210, 90)
WARN_RGB = (255, 170, 60)


@pytest.fixture(scope="module")
def xdisplay():
    """A private Xvfb server; yields its display name (":N")."""
    binary = shutil.which("Xvfb")
    if binary is None:
        from testsupport import missing

        missing("Xvfb is not installed (apt-get install xvfb, or ./dev setup)")
    read_fd, write_fd = os.pipe()
    # -displayfd: the server picks a free display number and writes it to the pipe.
    proc = subprocess.Popen([binary, "-displayfd", str(write_fd), "-screen", "0",
                             f"{SCREEN[0]}x{SCREEN[1]}x24", "-wr", "-nolisten", "tcp"],
                            pass_fds=(write_fd,), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    os.close(write_fd)
    with os.fdopen(read_fd) as pipe:
        number = pipe.readline().strip()
    if not number:
        proc.kill()
        raise RuntimeError(f"Xvfb did not start: {proc.stderr.read().decode(errors='replace')}")
    yield f":{number}"
    proc.terminate()
    proc.wait(timeout=10)


def _grab(display: str) -> np.ndarray:
    from PIL import ImageGrab

    return np.asarray(ImageGrab.grab(xdisplay=display).convert("RGB")).astype(int)


def _events(tmp_path: Path) -> list[dict]:
    return [json.loads(line) for line in (tmp_path / "events.jsonl").read_text().splitlines()]


def _start(display, tmp_path, script, *extra):
    script_path = tmp_path / "steps.toml"
    script_path.write_text(script)
    env = dict(os.environ, DISPLAY=display, SDL_VIDEODRIVER="x11", SDL_AUDIODRIVER="dummy",
               SDL_VIDEO_WINDOW_POS=f"{WINDOW_POS[0]},{WINDOW_POS[1]}")
    status = tmp_path / "status.json"
    proc = subprocess.Popen(
        [sys.executable, "-m", "console", "rehearse", str(THESIS_SHOW), "--profile", DOME_PROFILE,
         "--script", str(script_path),
         "--status", str(status), "--events", str(tmp_path / "events.jsonl"), *extra],
        cwd=REPO, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    return proc, status


def _wait_for(proc, status_path: Path, ready, timeout_s: float = 30.0) -> dict:
    def reached() -> dict | None:
        status = json.loads(status_path.read_text()) if status_path.exists() else None
        return status if status is not None and ready(status) else None

    status = wait_until(reached, timeout_s, interval_s=0.05, alive=lambda: proc.poll() is None)
    if status is not None:
        return status
    if proc.poll() is not None:
        raise AssertionError(f"rehearse ended early ({proc.returncode}): {proc.stderr.read()}")
    proc.kill()
    raise AssertionError(f"rehearse did not reach the expected state: {status_path.read_text()}")


def _finish(proc) -> None:
    out, err = proc.communicate(timeout=30)
    assert proc.returncode == 0, err


def _window_box(screen: np.ndarray) -> tuple[int, int, int, int]:
    """(x, y, width, height) of what is not the white root window."""
    ys, xs = np.nonzero((screen < 250).any(axis=2))
    return int(xs.min()), int(ys.min()), int(xs.max() - xs.min() + 1), int(ys.max() - ys.min() + 1)


def _crop(screen, rect):
    x, y, w, h = rect
    return screen[WINDOW_POS[1] + y:WINDOW_POS[1] + y + h, WINDOW_POS[0] + x:WINDOW_POS[0] + x + w]


def _has_colour(img, rgb, tol=6) -> int:
    return int((np.abs(img - np.array(rgb)).max(axis=2) <= tol).sum())


def _assert_dome_circle(view: np.ndarray) -> None:
    """Dark outside the inscribed circle, stars and bodies inside."""
    h, w = view.shape[:2]
    yy, xx = np.mgrid[0:h, 0:w]
    r = np.hypot(xx + 0.5 - w / 2, yy + 0.5 - h / 2) / (w / 2)
    brightness = view.max(axis=2)
    outside, inside = brightness[r > 1.02], brightness[r < 0.98]
    assert outside.max() <= 10, f"light outside the dome circle: max {outside.max()}"
    assert (inside > 60).sum() >= 300, f"too few lit pixels inside the dome: {(inside > 60).sum()}"
    # Lit pixels spread over the dome (a star field), not one blob.
    lit_y, lit_x = np.nonzero((brightness > 60) & (r < 0.98))
    assert np.ptp(lit_x) > 0.6 * w and np.ptp(lit_y) > 0.6 * h


def test_dome_window_after_a_scripted_go(xdisplay, tmp_path):
    shot = tmp_path / "window.png"
    # A drag while the camera holds at the start (free navigation), then GO.
    proc, status_path = _start(xdisplay, tmp_path, '[[step]]\nat_s = 0.2\ndrag = [60, 20]\n'
                               '[[step]]\nat_s = 0.5\nkey = "space"\n',
                               "--screenshot", str(shot), "--exit-after-s", "4")
    try:
        status = _wait_for(proc, status_path, lambda s: s["state"] == "flying"
                           and s["time_left"]["s"] is not None and s["time_left"]["s"] < 9.0)
        screen = _grab(xdisplay)
    finally:
        _finish(proc)
    width, height = 512 + PANEL_WIDTH_PX, max(512, MIN_HEIGHT_PX)
    assert status["window_size_px"] == [width, height]
    # The window exists on the X server where SDL put it, with the expected size.
    assert _window_box(screen) == (*WINDOW_POS, width, height)
    view = _crop(screen, status["view_rect_px"])
    panel = _crop(screen, status["panel_rect_px"])
    assert view.shape[:2] == (512, 512)
    _assert_dome_circle(view)
    # The panel shows text: many distinct colours (anti-aliased glyphs) and the FLYING state.
    assert len(np.unique(panel.reshape(-1, 3), axis=0)) > 30
    assert panel.std() > 10
    assert _has_colour(panel, FLYING_RGB) > 50
    # Text on many rows of the panel (the lines of the status and the key help).
    text_rows = np.nonzero((panel.max(axis=2) > 120).any(axis=1))[0]
    assert len(np.unique(text_rows // 18)) >= 12
    # After the scripted GO: flying the first cue, pressed as Space on the rehearsal box.
    assert status["cue_number"] == 1 and status["cue_index"] == 0 and status["cue_name"] == "Moon"
    assert status["standby_cue"]["name"] == "Jupiter" and status["next_target"] == "Moon"
    events = _events(tmp_path)
    go = [e for e in events if e["event"] == "command" and e["command"] == "go"]
    assert len(go) == 1 and go[0]["input"] == "key:space" and go[0]["source"] == "virtual://rehearse"
    nav = [e for e in events if e["event"] == "navigate"]
    assert len(nav) == 1 and nav[0]["source"] == "mouse" and nav[0]["state"] == "standby"
    assert events.index(nav[0]) < events.index(go[0])
    final = json.loads(status_path.read_text())
    # Frames kept coming (how many depends on the load of the machine: llvmpipe at 512 px).
    assert final["final"] and final["state"] == "flying" and final["frames"] > 10
    # The tool's own screenshot: the window as it was at the end.
    from PIL import Image

    own = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    assert own.shape == (height, width, 3)
    _assert_dome_circle(own[:512, :512])


def test_monitor_view_cue_jump_4x_pause_and_a_controller(xdisplay, tmp_path):
    box = tmp_path / "box.toml"
    # The blackout 3 s after the pause: a loaded machine's slow frames still show the pause in
    # the status file before it (one status write per frame).
    box.write_text('[[press]]\nat_s = 4.0\ncommand = "blackout"\n')
    proc, status_path = _start(xdisplay, tmp_path, '[[step]]\nat_s = 1.0\nkey = "p"\n',
                               "--view", "monitor", "--size", "640", "--cue", "2", "--speed", "4",
                               "--controller", f"script://{box}", "--exit-after-s", "5.0")
    try:
        status = _wait_for(proc, status_path, lambda s: s["state"] == "paused")
        screen = _grab(xdisplay)
    finally:
        _finish(proc)
    assert status["view"] == "monitor" and status["speed"] == 4.0
    assert status["cue_number"] == 2 and status["cue_name"] == "Jupiter"
    assert status["window_size_px"] == [640 + PANEL_WIDTH_PX, max(360, MIN_HEIGHT_PX)]
    assert _window_box(screen) == (*WINDOW_POS, *status["window_size_px"])
    assert status["view_rect_px"][2:] == [640, 360]
    panel = _crop(screen, status["panel_rect_px"])
    assert _has_colour(panel, PAUSED_RGB) > 50
    view = _crop(screen, status["view_rect_px"])
    assert (view.max(axis=2) > 60).sum() > 50          # stars in the perspective view
    # 4x time: between the jump (its STOP) and the pause, the runner's clock ran four times as
    # fast as the wall clock (command events are logged as they are applied).
    events = [json.loads(line) for line in (tmp_path / "events.jsonl").read_text().splitlines()]
    began = [e for e in events if e["event"] == "command" and e["input"] == "jump"][0]
    assert began["command"] == "stop"
    pause = [e for e in events if e["event"] == "command" and e["command"] == "pause-toggle"][0]
    assert pause["input"] == "key:p"
    ratio = (pause["t_mono_s"] - began["t_mono_s"]) / (pause["t_wall_s"] - began["t_wall_s"])
    assert ratio == pytest.approx(4.0, rel=0.02)
    # A controller given with --controller works alongside the keyboard.
    blackout = [e for e in events if e["event"] == "command" and e["command"] == "blackout"]
    assert len(blackout) == 1 and blackout[0]["source"] == f"script://{box}"
    final = json.loads(status_path.read_text())
    assert final["state"] == "blackout" and final["state_beneath"] == "paused"


def test_number_keys_again_speed_and_stop(xdisplay, tmp_path):
    script = ('[[step]]\nat_s = 0.3\nkey = "3"\n'            # jump to Mars
              '[[step]]\nat_s = 0.8\nkey = "r"\n'            # Mars again
              '[[step]]\nat_s = 1.0\nkey = "2"\nshift = true\n'
              '[[step]]\nat_s = 1.4\nkey = "escape"\n'       # Esc once: asks for a second
              '[[step]]\nat_s = 1.6\nkey = "escape"\n')      # stop: standby at cue 1
    proc, status_path = _start(xdisplay, tmp_path, script, "--fast", "--exit-after-s", "2.0")
    _finish(proc)
    final = json.loads(status_path.read_text())
    assert final["final"] and final["state"] == "standby" and final["cue_number"] == 1
    assert final["speed"] == 2.0 and not final["esc_armed"]
    events = _events(tmp_path)
    flights = [(e["cue"], e["kind"]) for e in events if e["event"] == "cue"]
    # Each jump to Mars flies cues 1 and 2 (skipped) and then starts cue 3's flight.
    assert flights == [(0, "cue"), (1, "cue"), (2, "cue")] * 2
    stop = [e for e in events if e["event"] == "command" and e["command"] == "stop"]
    assert [e["input"] for e in stop] == ["jump", "jump", "key:escape"]
    confirm = [e for e in events if e["event"] == "confirm"]
    assert len(confirm) == 1 and confirm[0]["input"] == "key:escape"
    assert confirm[0]["reason"] == "press Esc again within 2 s to stop"
    # The first Esc is 0.2 s (virtual real time, 2x show time) before the stop it confirms.
    assert stop[-1]["t_mono_s"] - confirm[0]["t_mono_s"] == pytest.approx(0.4, abs=0.07)
    assert any(e["event"] == "note" and e["reason"] == "rehearsal time 2x" for e in events)


def test_a_single_esc_shows_the_prompt_and_does_not_stop(xdisplay, tmp_path):
    shot = tmp_path / "armed.png"
    proc, status_path = _start(xdisplay, tmp_path, '[[step]]\nat_s = 0.0\nkey = "space"\n'
                               '[[step]]\nat_s = 0.5\nkey = "escape"\n', "--fast", "--size", "256",
                               "--screenshot", f"30:{shot}", "--exit-after-s", "3.0")
    _finish(proc)
    events = _events(tmp_path)
    assert not [e for e in events if e["event"] == "command" and e["command"] == "stop"]
    assert len([e for e in events if e["event"] == "confirm"]) == 1
    final = json.loads(status_path.read_text())
    assert final["state"] == "flying" and not final["esc_armed"]     # 2.5 s later: expired
    from PIL import Image

    panel = _crop_own(np.asarray(Image.open(shot).convert("RGB")).astype(int), final["panel_rect_px"])
    assert _has_colour(panel, WARN_RGB) > 40          # the prompt, 0.5 s after the Esc


def _crop_own(img: np.ndarray, rect) -> np.ndarray:
    x, y, w, h = rect
    return img[y:y + h, x:x + w]


def test_a_frame_of_the_window_is_what_render_draws(xdisplay, tmp_path):
    """--fast: the window's frames are show instants on the frame grid; the picture area of a
    saved frame matches `domepilot render` of that instant (tolerance as tests/output uses)."""
    shots = {40: tmp_path / "w40.png", 75: tmp_path / "w75.png"}
    proc, status_path = _start(xdisplay, tmp_path, '[[step]]\nat_s = 0.0\nkey = "space"\n',
                               "--fast", "--size", "256", "--fps", "30", "--exit-after-s", "2.7",
                               *[a for n, p in shots.items() for a in ("--screenshot", f"{n}:{p}")])
    _finish(proc)
    events = _events(tmp_path)
    go = next(e for e in events if e["event"] == "command" and e["command"] == "go")
    saved = {e["frame"]: e for e in events if e["event"] == "output" and e.get("output") == "screenshot"}
    assert sorted(saved) == sorted(shots) and all(e["status"] == "saved" for e in saved.values())
    # The render frame of each saved instant. Frame k of render is k/30 s of flight after its
    # GO; the rehearsal's GO is taken between two frames and the runner's first step of the
    # flight covers the time since its last frame (ShowRunner.tick steps by the time between
    # ticks), so the flight counts from the frame before the GO's: one frame more.
    instants = {n: round((saved[n]["t_frame_s"] - go["t_mono_s"]) * 30) + 1 for n in shots}
    for n in shots:
        assert abs((saved[n]["t_frame_s"] - go["t_mono_s"]) * 30 + 1 - instants[n]) < 1e-3
    first, last = min(instants.values()), max(instants.values()) + 3
    out = tmp_path / "render"
    done = subprocess.run([sys.executable, "-m", "domepilot", "render", str(THESIS_SHOW), "--profile",
                           DOME_PROFILE, "--size", "256", "--fps", "30", "--out", str(out),
                           "--frames", f"{first}:{last}", "--no-progress"],
                          cwd=REPO, capture_output=True, text=True, timeout=240)
    assert done.returncode == 0, done.stderr
    from PIL import Image

    status = json.loads(status_path.read_text())
    for n, path in shots.items():
        window = np.asarray(Image.open(path).convert("RGB")).astype(int)
        assert window.shape[:2] == (status["window_size_px"][1], status["window_size_px"][0])
        picture = _crop_own(window, status["view_rect_px"])
        k = instants[n]
        reference = np.asarray(Image.open(out / f"frame_{k:06d}.png").convert("RGB")).astype(int)
        same = np.abs(picture - reference)
        assert same.mean() < 0.05 and np.percentile(same, 99.9) <= 2, (n, k, same.mean())
        # ... and it is that instant, not a neighbour: two frames on differ clearly.
        later = np.asarray(Image.open(out / f"frame_{k + 2:06d}.png").convert("RGB")).astype(int)
        assert np.abs(picture - later).mean() > 5 * max(same.mean(), 0.01), n
        assert picture.mean() > 1.0
        # Around the picture (the 256 px view in a 512 px high window): black, nothing stale.
        x, y, w, h = status["view_rect_px"]
        assert window[:y, :w].max() == 0 and window[y + h:, :w].max() == 0
