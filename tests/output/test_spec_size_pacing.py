"""--output specs, the one output-size rule, and the live pacer on a fake clock."""

from __future__ import annotations

import numpy as np
import pytest

from domepilot.console.errors import ConsoleError
from domepilot.console.output import LivePacer, parse_output, parse_outputs
from domepilot.console.output.window import fit_rect
from tests.testsupport import FakeClock


@pytest.mark.parametrize(("text", "kind", "field", "value"), [
    ("window", "window", "screen", 0),
    ("window:2", "window", "screen", 2),
    ("window:1280x720", "window", "window_px", (1280, 720)),
    ("rec.mp4", "video", "path", "rec.mp4"),
    ("frames", "folder", "path", "frames"),
    ("stream:udp://127.0.0.1:5000", "stream", "container", "mpegts"),
    ("stream:rtmp://media.local/live", "stream", "container", "flv"),
])
def test_output_specs(text, kind, field, value):
    spec = parse_output(text)
    assert spec.kind == kind
    got = getattr(spec, field)
    assert (str(got) if field == "path" else got) == value


@pytest.mark.parametrize(("text", "message"), [
    ("window:big", "expected window, window:N (a screen number) or window:WxH"),
    ("window:8x8", "window size must be 16 to 16384 px each way, got 8x8"),
    ("stream:udp", "expected stream:URL"),
    ("stream:ftp://host/x", "stream scheme 'ftp' is not one of udp, srt, rtp, tcp, rtmp"),
    ("show.mkv", ".mkv files are not written"),
    ("", "empty"),
])
def test_bad_output_specs_name_the_option(text, message):
    with pytest.raises(ConsoleError, match="--output") as info:
        parse_output(text)
    assert message in str(info.value) and info.value.exit_status == 2


def test_one_window_and_no_target_twice(tmp_path):
    with pytest.raises(ConsoleError, match="one window output at a time"):
        parse_outputs(["window", "window:1"])
    with pytest.raises(ConsoleError, match="is given twice"):
        parse_outputs([str(tmp_path / "a.mp4"), str(tmp_path / "." / "a.mp4")])
    (tmp_path / "file").write_text("x")
    with pytest.raises(ConsoleError, match="exists and is not a folder"):
        parse_output(str(tmp_path / "file"))


def test_play_refuses_headless_with_outputs_and_bad_specs_before_planning(capsys, tmp_path):
    from domepilot.console.cli import main

    assert main(["play", "thesis_example", "--headless", "--output", str(tmp_path / "a.mp4"),
                 "--controller", "virtual://x"]) == 2
    err = capsys.readouterr().err
    assert "--headless means no picture at all" in err and "planned flights" not in err
    assert main(["play", "thesis_example", "--output", "stream:gopher://x", "--controller", "virtual://x"]) == 2
    err = capsys.readouterr().err
    assert "--output stream:gopher://x: stream scheme 'gopher'" in err and "Traceback" not in err


def test_one_output_size_rule_for_every_command():
    from domepilot.engine.profile import load_profile
    from domepilot.engine.render import output_settings

    monitor = load_profile("monitor")            # 1280 x 720 perspective
    assert output_settings(monitor).output_size == (1280, 720)
    assert output_settings(monitor, size_px=640).output_size == (640, 360)
    assert output_settings(monitor, size_px=640, projection="fisheye").output_size == (640, 640)
    assert output_settings(monitor, projection="equirectangular", size_px=800).output_size == (800, 400)
    hmd = load_profile("hmd")                    # 1440 x 1600: the profile's own aspect ratio
    assert output_settings(hmd, size_px=720).output_size == (720, 800)
    dome = load_profile("dome-unidirectional")
    assert output_settings(dome, size_px=512).output_size == (512, 512)
    assert output_settings(dome, size_px=512).tilt_deg == 30.0
    assert output_settings(dome, projection="perspective", size_px=640).output_size == (640, 360)


def test_fit_rect_is_pixel_for_pixel_when_it_fits_and_scaled_down_when_not():
    assert fit_rect((1024, 1024), (1920, 1080)) == (448, 28, 1024, 1024)
    assert fit_rect((2048, 2048), (1920, 1080)) == (420, 0, 1080, 1080)
    assert fit_rect((256, 256), (256, 256)) == (0, 0, 256, 256)


class Log:
    def __init__(self) -> None:
        self.records: list[tuple] = []

    def write(self, event, t, **fields):
        self.records.append((event, t, fields))


def _run(pacer: LivePacer, clock: FakeClock, costs_s: list[float], present_s: float = 0.0,
         shown_at: list[float] | None = None) -> list[float]:
    instants = []
    for cost in costs_s:
        instant = pacer.next_instant()
        clock.now_s += cost                      # the frame's work
        pacer.wait_until(instant)
        clock.now_s += present_s                 # the swap (a software rasteriser finishes there)
        pacer.shown(instant)
        instants.append(instant)
        if shown_at is not None:
            shown_at.append(clock.now_s)
    return instants


def test_pacer_on_time_frames_land_on_their_slots():
    clock, log = FakeClock(100.0), Log()
    pacer = LivePacer(30.0, clock=clock, sleep=clock.sleep, events=log)
    instants = _run(pacer, clock, [0.01] * 90)
    steps = [b - a for a, b in zip(instants, instants[1:])]
    assert all(abs(s - 1 / 30) < 1e-9 for s in steps)
    assert pacer.stats.late == 0 and pacer.stats.dropped == 0 and pacer.stats.shown == 90
    assert abs(clock.now_s - (100.0 + 89 / 30)) < 1e-9     # the show clock is the wall clock
    # Frame to frame 1/30 s on the screen (the first frame, at once, is shown after its work).
    assert all(abs(t - 1 / 30) < 1e-9 for t in pacer.stats.frame_times_s[1:])


def test_pacer_starts_the_present_early_by_its_measured_duration_without_vsync():
    clock, log = FakeClock(100.0), Log()
    pacer = LivePacer(30.0, clock=clock, sleep=clock.sleep, events=log)
    shown: list[float] = []
    instants = _run(pacer, clock, [0.01] * 90, present_s=0.014, shown_at=shown)
    # Once the estimate has settled the frame is on the screen at its instant, not a swap later.
    assert all(abs(t - i) < 1e-3 for t, i in zip(shown[20:], instants[20:]))
    assert pacer.stats.late <= 1 and pacer.stats.dropped <= 1    # the first, before any estimate
    # With vsync the swap's wait is the display's: the frame is held half a frame before it.
    clock = FakeClock(100.0)
    synced = LivePacer(30.0, clock=clock, sleep=clock.sleep, vsync=True)
    held: list[float] = []
    instants = _run(synced, clock, [0.01] * 30, present_s=0.0, shown_at=held)
    assert all(abs((i - t) - 0.5 / 30) < 1e-9 for t, i in zip(held[5:], instants[5:]))


def test_pacer_drops_frames_not_time_when_the_machine_is_slow():
    # With vsync, 50 ms a frame at 30 fps: every second slot is skipped once the estimate has
    # it, and each frame waits for its slot on the grid (15 fps).
    clock = FakeClock(100.0)
    synced = LivePacer(30.0, clock=clock, sleep=clock.sleep, vsync=True)
    instants = []
    for _ in range(60):
        instant = synced.next_instant()
        clock.now_s += 0.05
        synced.wait_until(instant)
        clock.now_s = max(clock.now_s, instant)       # the swap waits for the display's refresh
        synced.shown(instant)
        instants.append(instant)
    for a, b in zip(instants[5:], instants[6:]):
        assert abs((b - a) - 2 / 30) < 1e-9
    assert synced.stats.dropped >= 25 and synced.stats.late <= 3
    # Without, each frame is drawn for the instant it is ready and shown then: every 50 ms
    # (20 fps), one slot in three dropped.
    clock, log = FakeClock(100.0), Log()
    pacer = LivePacer(30.0, clock=clock, sleep=clock.sleep, events=log)
    instants = _run(pacer, clock, [0.05] * 60)
    for a, b in zip(instants[5:], instants[6:]):
        assert abs((b - a) - 0.05) < 1e-6
    assert abs(pacer.stats.fps - 20.0) < 0.5
    spanned = round((instants[-1] - instants[0]) * 30)
    assert spanned - 60 <= pacer.stats.dropped <= spanned - 59 + 1
    assert pacer.stats.late <= 3                   # the first frames, before the estimate settled
    # The frame shown last is for (about) the instant it was shown at: time was not lost.
    assert clock.now_s - instants[-1] < 1 / 30
    pacer.flush()
    frames = [f for e, _, f in log.records if e == "frames"]
    assert sum(f["dropped"] for f in frames) == pacer.stats.dropped
    assert frames[-1]["dropped_total"] == pacer.stats.dropped


def test_pacer_counts_a_late_frame_with_how_late():
    clock, log = FakeClock(100.0), Log()
    pacer = LivePacer(30.0, clock=clock, sleep=clock.sleep, events=log, report_every_s=0.0)
    _run(pacer, clock, [0.005] * 10 + [0.2] + [0.005] * 10)
    assert pacer.stats.late == 1
    assert 0.15 < pacer.stats.max_late_s < 0.21
    late = [f for e, _, f in log.records if e == "frames" and f["late"]]
    assert len(late) == 1 and 150 < late[0]["max_late_ms"] < 210
    assert pacer.stats.dropped >= 5            # the slots the slow frame covered


class Busy:
    """A stand-in quality governor: what the pacer tells it of every frame."""

    def __init__(self) -> None:
        self.busy_s: list[float] = []

    def frame(self, now_s, late, dropped, busy_s):
        self.busy_s.append(busy_s)


def _run_ahead(pacer: LivePacer, clock: FakeClock, frames: int, *, draw_s: float, tick_s: float,
               raster_s: float, copy_s: float, ahead: bool) -> tuple[list[float], list[float]]:
    """A software rasteriser's frame loop on the fake clock: the draw (the CPU's GL commands,
    ``draw_s``) starts ``raster_s`` of rasterising on other threads, which the swap waits for
    before its copy (``copy_s``); ``tick_s`` is the runner's tick and the frame's view. With
    ``ahead`` the next frame is picked and ticked while this one rasterises (console.playback's
    live loop); without, after it is shown. Returns (instants, times shown)."""
    instants: list[float] = []
    shown: list[float] = []
    instant = pacer.next_instant()
    clock.now_s += tick_s
    for _ in range(frames):
        clock.now_s += draw_s
        raster_done = clock.now_s + raster_s
        if ahead:
            following = pacer.next_instant(ahead_of=instant)
            clock.now_s += tick_s
        pacer.wait_until(instant)
        clock.now_s = max(clock.now_s, raster_done) + copy_s
        pacer.shown(instant)
        instants.append(instant)
        shown.append(clock.now_s)
        if not ahead:
            following = pacer.next_instant()
            clock.now_s += tick_s
        instant = following
    return instants, shown


def test_pacer_ahead_keeps_every_slot_and_counts_only_the_work_when_frames_are_cheap():
    clock, busy = FakeClock(100.0), Busy()
    pacer = LivePacer(30.0, clock=clock, sleep=clock.sleep, quality=busy)
    instants, shown = _run_ahead(pacer, clock, 120, draw_s=0.004, tick_s=0.003, raster_s=0.006,
                                 copy_s=0.001, ahead=True)
    steps = [b - a for a, b in zip(instants, instants[1:])]
    assert all(abs(s - 1 / 30) < 1e-9 for s in steps)
    assert pacer.stats.dropped == 0 and pacer.stats.late == 0
    # Once the swap's estimate has settled each frame is on the screen at its instant.
    assert all(abs(t - i) < 1e-3 for t, i in zip(shown[10:], instants[10:]))
    # What the quality governor hears is the work between two showings (4 + 3 ms, and the
    # swap's 1 ms copy: the rasterising ended during the sleep), not the sleep before each
    # instant (a pick ahead counted from the pick would hear the whole 33 ms slot).
    assert all(abs(b - 0.008) < 1e-6 for b in busy.busy_s[10:])


def test_pacer_ahead_overlaps_the_tick_with_the_rasterising():
    # 12 ms of GL commands, 10 ms of tick and view, 15 ms of rasterising, 4 ms of copy: one
    # after the other 41 ms a frame (24 fps); with the tick during the rasterising 31 ms, so
    # every 30 fps slot is made.
    rates = {}
    for ahead in (False, True):
        clock = FakeClock(100.0)
        pacer = LivePacer(30.0, clock=clock, sleep=clock.sleep)
        instants, shown = _run_ahead(pacer, clock, 300, draw_s=0.012, tick_s=0.010,
                                     raster_s=0.015, copy_s=0.004, ahead=ahead)
        late = [t - i for t, i in zip(shown[20:], instants[20:]) if t - i > 0.5 / 30]
        assert not late, (ahead, late[:3])
        rates[ahead] = (len(shown) - 21) / (shown[-1] - shown[20])
        # The show clock is the wall clock: the frame shown last is for the instant it is shown.
        assert abs(shown[-1] - instants[-1]) < 1e-3
    assert abs(rates[False] - 1 / 0.041) < 0.3
    assert abs(rates[True] - 30.0) < 0.05


def test_pacer_ahead_without_enough_time_drops_slots_and_shows_frames_when_ready():
    # 25 ms of commands and 15 ms of rasterising behind them: 44 ms a frame even with the
    # overlap; each frame is drawn for the instant it will be on the screen, so none is late.
    clock = FakeClock(100.0)
    pacer = LivePacer(30.0, clock=clock, sleep=clock.sleep)
    instants, shown = _run_ahead(pacer, clock, 200, draw_s=0.025, tick_s=0.010,
                                 raster_s=0.015, copy_s=0.004, ahead=True)
    gaps = [b - a for a, b in zip(shown[20:], shown[21:])]
    assert all(abs(g - 0.044) < 2e-3 for g in gaps)
    assert all(abs(t - i) < 0.5 / 30 for t, i in zip(shown[20:], instants[20:]))
    assert pacer.stats.dropped >= 40


def test_pacer_without_vsync_aims_the_frame_at_its_usual_time_not_its_slowest():
    # Frames of 14 ms and, one in three, 30 ms of work, plus a 2 ms swap: every one fits a
    # 33.3 ms slot. Aiming each frame at its mean work and twice its spread (what vsync needs,
    # where a frame that misses waits a refresh) puts the next frame past its slot after every
    # slow frame; aiming at the usual time (three in four in time, none shown more than half a
    # frame after its instant) keeps every slot.
    rng = np.random.default_rng(7)
    costs = [0.030 if rng.random() < 1 / 3 else 0.014 for _ in range(300)]
    clock, log = FakeClock(100.0), Log()
    pacer = LivePacer(30.0, clock=clock, sleep=clock.sleep, events=log)
    shown: list[float] = []
    instants = _run(pacer, clock, costs, present_s=0.002, shown_at=shown)
    assert pacer.stats.late == 0
    assert pacer.stats.dropped <= 2                 # the first frames, before the estimate
    assert all(abs(t - i) < 1e-3 for t, i in zip(shown[20:], instants[20:]))
    assert abs(pacer.stats.fps - 30.0) < 0.1


def test_pacer_without_vsync_follows_a_machine_slowing_down_within_a_few_frames():
    # 14 ms frames, then other work starts and every frame takes 45 ms: a few frames are late
    # at the step, then each is drawn for the instant it will be ready again.
    clock = FakeClock(100.0)
    pacer = LivePacer(30.0, clock=clock, sleep=clock.sleep)
    shown: list[float] = []
    instants = _run(pacer, clock, [0.014] * 100 + [0.045] * 100, present_s=0.002, shown_at=shown)
    late = [k for k, (t, i) in enumerate(zip(shown, instants)) if t - i > 0.5 / 30]
    assert all(100 <= k < 104 for k in late) and len(late) <= 3, late
    assert all(abs(t - i) < 1e-3 for t, i in zip(shown[110:], instants[110:]))
