"""Quiet hours with a still image: ``[[quiet]] image = "closed.png"``.

The schedule reads the image when it loads (good PNG and JPEG; hostile files refused naming the
schedule, the key and the image, exit 2 also for --dry-run); the supervisor hands it to the
player at the start of quiet hours and the output receives it, fitted to the frame, after the
fade; black stays the default. The real output layer (headless EGL, a folder of frames) writes
exactly the fitted picture.
"""

from __future__ import annotations

import datetime as dt
import math
import os
from pathlib import Path

import numpy as np
import pytest
from exhelpers import schedule_text
from PIL import Image

from domepilot.console.cli import main
from domepilot.console.errors import ShowFileError
from domepilot.console.exhibit.clock import FakeClock
from domepilot.console.exhibit.quiet import fit_still
from domepilot.console.exhibit.runner_player import RunnerPlayer
from domepilot.console.exhibit.schedule import load_schedule
from domepilot.console.exhibit.supervisor import Supervisor

UTC = dt.UTC
KEY = "quiet[0].image"
SHOW = """
[[show]]
name = "a"
show = "a.toml"
at = ["13:30"]
"""


def _schedule(write_schedule, image_line: str) -> Path:
    """A schedule whose quiet hours (18:00-09:00 UTC) have ``image_line`` (or nothing)."""
    return write_schedule(schedule_text("UTC", SHOW, quiet=image_line))


def _picture(w: int = 64, h: int = 40) -> np.ndarray:
    """A picture with structure: a gradient and a white bar (so a scale or shift shows)."""
    yy, xx = np.mgrid[0:h, 0:w]
    img = np.stack([xx * 255 // (w - 1), yy * 255 // (h - 1), np.full_like(xx, 90)], axis=2)
    img[h // 3: h // 3 + 4, :] = 255
    return img.astype(np.uint8)


def test_png_and_jpeg_are_read_and_black_stays_the_default(write_schedule, tmp_path):
    picture = _picture()
    Image.fromarray(picture).save(tmp_path / "closed.png")
    Image.fromarray(picture).save(tmp_path / "closed.jpg", quality=95)
    s = load_schedule(_schedule(write_schedule, 'image = "closed.png"'))
    q = s.quiet[0]
    assert q.image_path == tmp_path / "closed.png"
    assert np.array_equal(q.image, picture)                         # PNG: lossless
    night, noon = dt.datetime(2026, 12, 19, 22, 0), dt.datetime(2026, 12, 19, 12, 0)
    assert s.quiet_image(night) is q.image and s.quiet_image(noon) is None
    s = load_schedule(_schedule(write_schedule, 'image = "closed.jpg"'))
    assert s.quiet[0].image.shape == picture.shape
    assert np.abs(s.quiet[0].image.astype(int) - picture).mean() < 4.0   # JPEG: close
    s = load_schedule(_schedule(write_schedule, ""))
    assert s.quiet[0].image is None and s.quiet_image(night) is None


def _bad(write_schedule, image_line: str, words: str) -> ShowFileError:
    path = _schedule(write_schedule, image_line)
    with pytest.raises(ShowFileError) as info:
        load_schedule(path)
    assert info.value.key == KEY
    assert str(path) in str(info.value) and repr(KEY) in str(info.value)
    assert words in str(info.value), str(info.value)
    return info.value


def test_hostile_images_are_refused_naming_file_key_and_image(write_schedule, tmp_path):
    _bad(write_schedule, 'image = "nowhere.png"', "nowhere.png: no such file")
    (tmp_path / "folder.png").mkdir()
    _bad(write_schedule, 'image = "folder.png"', "is a folder")
    os.mkfifo(tmp_path / "pipe.png")
    _bad(write_schedule, 'image = "pipe.png"', "FIFO")
    (tmp_path / "text.png").write_text("not a picture\n")
    _bad(write_schedule, 'image = "text.png"', "is not a PNG or JPEG image")
    Image.fromarray(_picture()).save(tmp_path / "anim.gif")
    _bad(write_schedule, 'image = "anim.gif"', "is not a PNG or JPEG image")
    Image.fromarray(_picture()).save(tmp_path / "whole.png")
    raw = (tmp_path / "whole.png").read_bytes()
    (tmp_path / "cut.png").write_bytes(raw[: len(raw) // 2])
    _bad(write_schedule, 'image = "cut.png"', "cannot be decoded")
    Image.new("RGB", (16385, 1)).save(tmp_path / "wide.png")
    _bad(write_schedule, 'image = "wide.png"', "16385 x 1 px")
    _bad(write_schedule, "image = 3", "expected the file name")
    _bad(write_schedule, 'image = ""', "expected the file name")


def test_a_file_over_the_size_cap_is_refused_before_decoding(write_schedule, tmp_path, monkeypatch):
    import domepilot.console.exhibit.quiet as quiet

    Image.fromarray(_picture()).save(tmp_path / "big.png")
    size = (tmp_path / "big.png").stat().st_size
    monkeypatch.setattr(quiet, "MAX_STILL_FILE_BYTES", size - 1)
    _bad(write_schedule, 'image = "big.png"', f"is {size:,} bytes")


def test_a_decompression_bomb_is_refused(write_schedule, tmp_path, monkeypatch):
    import domepilot.console.exhibit.quiet as quiet

    Image.new("RGB", (4000, 3000)).save(tmp_path / "bomb.png")       # 12 Mpx of black: 40 kB
    monkeypatch.setattr(quiet, "MAX_STILL_PIXELS", 4 * 1024 * 1024)
    _bad(write_schedule, 'image = "bomb.png"', "4000 x 3000 px")


def test_dry_run_exits_2_naming_the_image_key(write_schedule, tmp_path, capsys):
    (tmp_path / "text.png").write_text("not a picture\n")
    path = _schedule(write_schedule, 'image = "text.png"')
    assert main(["exhibit", str(path), "--dry-run"]) == 2
    err = capsys.readouterr().err
    assert str(path) in err and KEY in err and "text.png" in err and "Traceback" not in err


def _lit_box(img: np.ndarray) -> tuple[int, int, int, int]:
    ys, xs = np.nonzero(img.max(axis=2) > 0)
    return int(xs.min()), int(ys.min()), int(xs.max()) + 1, int(ys.max()) + 1


def test_fit_puts_the_picture_inside_the_dome_circle_or_the_frame():
    from domepilot.engine.render import RenderSettings

    picture = np.full((40, 64, 3), 200, np.uint8)
    dome = RenderSettings(projection="fisheye", size_px=256)
    out = fit_still(picture, dome)
    assert out.shape == (256, 256, 3)
    x0, y0, x1, y1 = _lit_box(out)
    # Centred on the circle, aspect kept, the corners on the circle (diagonal = diameter).
    assert (x0 + x1) / 2 == pytest.approx(128, abs=1) and (y0 + y1) / 2 == pytest.approx(128, abs=1)
    assert (x1 - x0) / (y1 - y0) == pytest.approx(64 / 40, rel=0.03)
    assert math.hypot(x1 - x0, y1 - y0) == pytest.approx(256, abs=2)
    # A projector frame wider than the circle, the circle off centre: it follows the circle.
    frame = RenderSettings(projection="fisheye", size_px=200, frame_width_px=320, frame_height_px=240,
                           circle_x_px=120.0, circle_y_px=120.0)
    out = fit_still(picture, frame)
    assert out.shape == (240, 320, 3)
    x0, y0, x1, y1 = _lit_box(out)
    assert (x0 + x1) / 2 == pytest.approx(120, abs=1) and math.hypot(x1 - x0, y1 - y0) == pytest.approx(200, abs=2)
    # A monitor frame: as large as fits, centred.
    monitor = RenderSettings(projection="perspective", width_px=320, height_px=180)
    x0, y0, x1, y1 = _lit_box(fit_still(picture, monitor))
    assert (y0, y1) == (0, 180) and (x1 - x0) == pytest.approx(180 * 64 / 40, abs=1)
    assert (x0 + x1) / 2 == pytest.approx(160, abs=1)


class _Recorder:
    """A frame output that keeps what it was given (no GL); frame after frame while dark, as
    a window output is fed (RenderOutput.every_frame)."""

    fps = 4.0
    every_frame = True

    def __init__(self) -> None:
        self.frames: list = []

    def write(self, frame) -> None:
        self.frames.append(frame)

    def close(self) -> None:
        pass


def _supervise(tmp_path: Path, schedule_path: Path, start: dt.datetime, seconds: float,
               output_factory) -> list[RunnerPlayer]:
    schedule = load_schedule(schedule_path)
    clock = FakeClock(start)
    players: list[RunnerPlayer] = []

    def factory() -> RunnerPlayer:
        players.append(RunnerPlayer(output_factory=output_factory, wall_clock=clock.now, fade_s=1.0))
        return players[-1]

    sup = Supervisor(schedule, factory, clock, tmp_path / "state", health_every_s=1e9)
    end = clock.t_s + seconds
    while clock.t_s < end:
        sup.step()
        clock.advance(0.25)
    for p in players:
        p.close()                      # the outputs finish their files
    return players


def test_the_output_receives_the_image_during_quiet_hours(write_schedule, tmp_path):
    picture = _picture()
    Image.fromarray(picture).save(tmp_path / "closed.png")
    path = _schedule(write_schedule, 'image = "closed.png"')
    rec = _Recorder()
    # 08:59:55: five seconds of quiet hours, then the idle behaviour from 09:00.
    _supervise(tmp_path, path, dt.datetime(2026, 12, 19, 8, 59, 55, tzinfo=UTC), 8.0, lambda: rec)
    # The player's first frame comes before the supervisor's first decision (black); from the
    # next frame on, the still, through the whole of the quiet hours.
    assert rec.frames[0].t_mono_s == 0.0 and rec.frames[0].black
    quiet = [f for f in rec.frames if 0.0 < f.t_mono_s < 5.0 - 1e-9]
    later = [f for f in rec.frames if f.t_mono_s >= 5.5]
    assert len(quiet) >= 15 and all(f.still is not None and np.array_equal(f.still, picture) for f in quiet)
    # At 09:00 the idle fades in: pictures of the sky, no still any more.
    assert later and all(f.still is None for f in later) and later[-1].fade < 1.0
    # Black stays the default: the same schedule without the image gives black frames.
    rec_black = _Recorder()
    _supervise(tmp_path, _schedule(write_schedule, ""), dt.datetime(2026, 12, 19, 8, 59, 55, tzinfo=UTC),
               3.0, lambda: rec_black)
    assert rec_black.frames and all(f.still is None and f.black for f in rec_black.frames)


def test_the_output_layer_writes_the_fitted_image(write_schedule, tmp_path):
    """The real output (console.exhibit.output.RenderOutput: the output layer, headless GL, a
    folder of frames) during quiet hours writes exactly the picture fitted to the frame."""
    pytest.importorskip("moderngl")
    from testsupport import missing

    from domepilot.console.exhibit.output import RenderOutput
    from domepilot.engine.errors import RenderError
    from domepilot.engine.profile import load_profile
    from domepilot.engine.render import output_settings
    from domepilot.engine.render.context import open_context

    try:
        open_context().release()
    except RenderError as exc:
        missing(f"no OpenGL: {exc}")
    picture = _picture()
    Image.fromarray(picture).save(tmp_path / "closed.png")
    path = _schedule(write_schedule, 'image = "closed.png"')
    frames = tmp_path / "frames"
    outputs: list[RenderOutput] = []

    def factory() -> RenderOutput:
        outputs.append(RenderOutput("dome-unidirectional", fps=4.0, out_dir=frames, size_px=128))
        return outputs[-1]

    _supervise(tmp_path, path, dt.datetime(2026, 12, 19, 3, 0, tzinfo=UTC), 2.0, factory)
    files = sorted(frames.glob("frame_*.png"))
    assert files, f"no frame written: {sorted(p.name for p in tmp_path.rglob('*'))}"
    expected = fit_still(picture, output_settings(load_profile("dome-unidirectional"), size_px=128))
    got = np.asarray(Image.open(files[-1]).convert("RGB"))
    assert got.shape == expected.shape and np.array_equal(got, expected)
    assert got.max() == 255 and got[0, 0].max() == 0       # the picture, black outside it


_WINDOW_SCRIPT = """
import sys
import numpy as np
from PIL import Image
from domepilot.console.exhibit.output import OutputFrame, RenderOutput

still = np.asarray(Image.open(sys.argv[1]).convert("RGB"))
out = RenderOutput("dome-unidirectional", fps=10.0, size_px=128, outputs=("window",))
for i in range(3):                       # a black frame, then the still twice (one texture)
    out.write(OutputFrame(i, i / 10, None, None, 0.0, 1.0, None if i == 0 else still))
out.layer.grab_screen(sys.argv[2])
out.close()
"""


@pytest.mark.slow
def test_a_live_window_shows_the_fitted_image(write_schedule, tmp_path):
    """Under Xvfb: the still reaches the X screen through the layer's window, pixel for pixel."""
    pytest.importorskip("pygame")
    import subprocess
    import sys

    from domepilot.engine.profile import load_profile
    from domepilot.engine.render import output_settings
    from tests.output.xhelpers import xvfb

    picture = _picture()
    Image.fromarray(picture).save(tmp_path / "closed.png")
    shot = tmp_path / "screen.png"
    with xvfb(128, 128) as display:
        env = dict(os.environ, DISPLAY=display)
        env.pop("WAYLAND_DISPLAY", None)
        done = subprocess.run([sys.executable, "-c", _WINDOW_SCRIPT, str(tmp_path / "closed.png"), str(shot)],
                              env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    expected = fit_still(picture, output_settings(load_profile("dome-unidirectional"), size_px=128))
    got = np.asarray(Image.open(shot).convert("RGB")).astype(int)
    assert got.shape == expected.shape
    assert np.abs(got - expected).max() <= 1, np.abs(got - expected).max()
