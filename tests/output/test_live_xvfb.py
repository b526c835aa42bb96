"""The live output under a real X server (Xvfb): `play` to a fullscreen window and an mp4 at once.

What the X server shows (read back from the server with Pillow over XCB, not from GL) at set
frames is compared with `domepilot render` of the same frames; the virtual clock makes frame N
of `play` the same show instant as frame N of `render` (GO at the start, as the offline
timeline gives it). Under CI=true a missing Xvfb or OpenGL fails instead of skipping.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tests.output.xhelpers import close_top_windows, domepilot, profile_file, xvfb

pytestmark = pytest.mark.slow

SIZE_PX = 256
SHOW = "thesis_example"
AUTO_GO = "virtual://live?auto=standby&after_s=0"
FPS = 30


@pytest.fixture(scope="module")
def profile(tmp_path_factory) -> Path:
    pytest.importorskip("moderngl")
    return profile_file(tmp_path_factory.mktemp("profile"), SIZE_PX, FPS)


@pytest.fixture(scope="module")
def rendered(profile, tmp_path_factory) -> Path:
    """`domepilot render` of the first 260 frames (PNG)."""
    out = tmp_path_factory.mktemp("render")
    done = domepilot("render", SHOW, "--profile", str(profile), "--out", str(out), "--frames", "0:260",
                      "--no-progress")
    assert done.returncode == 0, done.stderr
    return out


def _png(path: Path) -> np.ndarray:
    return np.asarray(Image.open(path).convert("RGB")).astype(int)


def _render_frame(rendered: Path, n: int) -> np.ndarray:
    return _png(rendered / f"frame_{n:06d}.png")


def _events(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()]


def _video_frames(path: Path) -> np.ndarray:
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(str(path), pix_fmt="rgb24")
    meta = next(reader)
    w, h = meta["size"]
    return np.stack([np.frombuffer(f, np.uint8).reshape(h, w, 3) for f in reader]).astype(int)


def test_play_to_a_window_and_an_mp4_shows_what_render_draws(profile, rendered, tmp_path):
    pytest.importorskip("pygame")
    pytest.importorskip("imageio_ffmpeg")
    events = tmp_path / "events.jsonl"
    video = tmp_path / "performance.mp4"
    shots = {40: tmp_path / "s40.png", 90: tmp_path / "s90.png"}
    with xvfb(SIZE_PX, SIZE_PX) as display:
        env = dict(os.environ, DISPLAY=display)
        env.pop("WAYLAND_DISPLAY", None)
        done = domepilot("play", SHOW, "--profile", str(profile), "--controller", AUTO_GO, "--fast",
                         "--output", "window", "--output", str(video), "--events", str(events),
                         "--max-seconds", "3.3", *[a for n, p in shots.items() for a in ("--screenshot", f"{n}:{p}")],
                         env=env)
    assert done.returncode == 1 and "--max-seconds" in done.stderr, done.stderr   # stopped mid-flight
    opened = [r for r in _events(events) if r["event"] == "output" and r["status"] == "opened"]
    window = next(r for r in opened if r["output"] == "window:0")
    # Fullscreen at the profile's size: the window covers the whole screen, pixel for pixel.
    assert window["window_px"] == window["screen_px"] == window["image_px"] == [SIZE_PX, SIZE_PX]
    assert window["gl_renderer"]
    for n, path in shots.items():
        screen = _png(path)
        assert screen.shape == (SIZE_PX, SIZE_PX, 3)
        same = np.abs(screen - _render_frame(rendered, n))
        assert same.mean() < 0.05 and np.percentile(same, 99.9) <= 2, n
        # ... and it is that frame, not a neighbour: one frame off differs clearly.
        assert np.abs(screen - _render_frame(rendered, n + 2)).mean() > 5 * max(same.mean(), 0.01), n
        assert screen.mean() > 1.0       # a picture, not a black screen
    # The recording of the same performance: every frame, the same pictures (H.264 loss aside).
    frames = _video_frames(video)
    played = int(done.stderr.rsplit(", ", 1)[-1].split()[0])
    assert len(frames) == played
    for n in shots:
        assert np.abs(frames[n] - _render_frame(rendered, n)).mean() < 4.0, n


def test_closing_the_window_mid_show_reopens_it_and_the_show_goes_on(profile, rendered, tmp_path):
    pytest.importorskip("pygame")
    pytest.importorskip("imageio_ffmpeg")
    events = tmp_path / "events.jsonl"
    video = tmp_path / "rec.mp4"
    late_shot = tmp_path / "s250.png"
    with xvfb(SIZE_PX, SIZE_PX) as display:
        env = dict(os.environ, DISPLAY=display)
        env.pop("WAYLAND_DISPLAY", None)
        proc = subprocess.Popen([sys.executable, "-m", "domepilot", "play", SHOW, "--profile", str(profile),
                                 "--controller", AUTO_GO, "--fast", "--output", "window", "--output", str(video),
                                 "--events", str(events), "--max-seconds", "8.6",
                                 "--screenshot", f"250:{late_shot}"],
                                env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            deadline = time.monotonic() + 120
            while time.monotonic() < deadline:    # the show flying, then the operator closes the window
                if events.exists() and '"to": "flying"' in events.read_text():
                    break
                time.sleep(0.1)
            time.sleep(1.0)
            assert proc.poll() is None, proc.communicate()[1]
            assert close_top_windows(display) >= 1
            _, err = proc.communicate(timeout=240)
        finally:
            if proc.poll() is None:
                proc.kill()
    assert proc.returncode == 1 and "--max-seconds" in err, err
    log = _events(events)
    window = [r for r in log if r["event"] == "output" and r["output"] == "window:0"]
    assert [r["status"] for r in window] == ["opened", "lost", "reopened"], window
    assert "the window was closed" in window[1]["reason"]
    assert window[2]["t_mono_s"] - window[1]["t_mono_s"] >= window[1]["retry_in_s"] - 1e-6
    # The runner went on: the flight kept flying through the outage and after it.
    flying = [r for r in log if r["event"] == "state" and r["to"] == "flying"]
    assert flying and flying[0]["t_mono_s"] < window[1]["t_mono_s"]
    assert not any(r["event"] == "state" and r["to"] in ("standby", "finished") and
                   r["t_mono_s"] > window[1]["t_mono_s"] for r in log)
    # After the reopen the window shows the current frame (frame 250 as render draws it).
    same = np.abs(_png(late_shot) - _render_frame(rendered, 250))
    assert same.mean() < 0.05 and np.percentile(same, 99.9) <= 2
    # The recording did not miss a frame while the window was down.
    played = int(err.rsplit(", ", 1)[-1].split()[0])
    frames = _video_frames(video)
    assert len(frames) == played
    assert np.abs(frames[250] - _render_frame(rendered, 250)).mean() < 4.0


def _free_udp_port() -> int:
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_stream_on_loopback_decodes_to_the_rendered_frames(profile, rendered, tmp_path):
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg")
    port = _free_udp_port()
    # The receiving end: ffmpeg listening on the port, decoding to raw RGB on its stdout; it is
    # asked to finish (SIGTERM: ffmpeg flushes and exits) once the sender is done.
    receiver = subprocess.Popen([imageio_ffmpeg.get_ffmpeg_exe(), "-hide_banner", "-loglevel", "error",
                                 "-i", f"udp://127.0.0.1:{port}?timeout=120000000&overrun_nonfatal=1",
                                 "-f", "rawvideo", "-pix_fmt", "rgb24", "-"],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        time.sleep(0.5)
        done = domepilot("play", SHOW, "--profile", str(profile), "--controller", AUTO_GO, "--fast",
                         "--output", f"stream:udp://127.0.0.1:{port}", "--max-seconds", "3.3")
        assert done.returncode == 1, done.stderr
        time.sleep(2.0)
        receiver.terminate()
        data, err = receiver.communicate(timeout=60)
    finally:
        if receiver.poll() is None:
            receiver.kill()
    frame_bytes = SIZE_PX * SIZE_PX * 3
    decoded = np.frombuffer(data, np.uint8)[: len(data) // frame_bytes * frame_bytes]
    decoded = decoded.reshape(-1, SIZE_PX, SIZE_PX, 3).astype(int)
    played = int(done.stderr.rsplit(", ", 1)[-1].split()[0])
    assert len(decoded) >= played // 2, err          # a live stream may drop frames, not most
    reference = np.stack([_render_frame(rendered, n) for n in range(played + 2)])
    matched = []
    for img in decoded:
        if img.mean() < 2.0:
            continue                                 # the show's fade from black
        errors = np.abs(reference - img).mean(axis=(1, 2, 3))
        best = int(np.argmin(errors))
        assert errors[best] < 4.0, (best, errors[best])   # H.264 loss only
        matched.append(best)
    assert len(matched) >= 20
    assert matched == sorted(matched)                # in show order


def test_exhibit_plays_to_a_window_under_xvfb(profile, tmp_path):
    """The unattended start: the exhibit with --output window in an X session; the dome shows
    the idle behaviour and then the show (never a black screen while something plays)."""
    pytest.importorskip("pygame")
    root = Path(__file__).resolve().parents[2]
    from PIL import ImageGrab

    with xvfb(SIZE_PX, SIZE_PX) as display:
        env = dict(os.environ, DISPLAY=display)
        proc = subprocess.Popen([sys.executable, "-m", "domepilot", "exhibit",
                                 str(root / "shows" / "schedules" / "museum_day.toml"),
                                 "--profile", str(profile), "--clock", "virtual", "--speed", "2",
                                 "--start", "2026-12-19T09:59:54", "--until", "2026-12-19T10:00:12",
                                 "--state-dir", str(tmp_path / "state"), "--output", "window"],
                                env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        lit = 0
        try:
            deadline = time.monotonic() + 120
            while proc.poll() is None and time.monotonic() < deadline:
                try:
                    lit = max(lit, float(np.asarray(ImageGrab.grab(xdisplay=display)).mean()))
                except OSError:
                    pass
                time.sleep(0.3)
            _, err = proc.communicate(timeout=60)
        finally:
            if proc.poll() is None:
                proc.kill()
    assert proc.returncode == 0, err
    assert "output window:0 opened" in err and "faults none" in err
    assert lit > 1.0          # the picture reached the X screen
