"""Adaptive quality of the live window (console/output/quality.py): down in steps while frames
run late, never below the floor, up again with headroom; only where the window is alone."""

from __future__ import annotations

import pytest

from domepilot.console.output import OutputLayer, parse_outputs
from domepilot.console.output.pacing import LivePacer
from domepilot.console.output.quality import FLOOR, LEVELS, UP_AFTER_S, QualityGovernor
from tests.testsupport import FakeClock

FPS = 30.0
DT = 1.0 / FPS


def _feed(governor: QualityGovernor, t0: float, seconds: float, *, late_every: int = 0,
          busy_s: float = 0.01) -> float:
    """Frames every DT from ``t0`` for ``seconds``; every ``late_every``-th late. Returns the end."""
    t = t0
    for i in range(round(seconds * FPS)):
        t = t0 + (i + 1) * DT
        governor.frame(t, bool(late_every) and i % late_every == 0, 0, busy_s)
    return t


def test_late_frames_step_the_quality_down_to_the_floor_and_headroom_brings_it_back():
    changes: list[tuple] = []
    g = QualityGovernor(FPS, on_change=lambda *a: changes.append(a))
    assert g.quality == 1.0 and LEVELS[0] == 1.0 and FLOOR == min(LEVELS) >= 0.5
    t = _feed(g, 0.0, 1.0, late_every=4, busy_s=0.04)          # a quarter of the frames late
    assert g.quality == LEVELS[1]                            # one step, then a second's hold
    t = _feed(g, t, 1.0, late_every=4, busy_s=0.04)
    assert g.quality == FLOOR
    t = _feed(g, t, 5.0, late_every=2, busy_s=0.05)            # worse: still the floor
    assert g.quality == FLOOR
    assert [c[0] for c in changes] == [LEVELS[1], FLOOR]
    assert changes[0][1] == 1.0 and "late" in changes[0][2]
    # On time but busy (no headroom for more face pixels): it stays.
    t = _feed(g, t, 2 * UP_AFTER_S, busy_s=0.9 * DT)
    assert g.quality == FLOOR
    # On time with headroom: one step per UP_AFTER_S of frames on time.
    t = _feed(g, t, UP_AFTER_S + 0.2, busy_s=0.3 * DT)
    assert g.quality == LEVELS[1]
    t = _feed(g, t, UP_AFTER_S + 0.2, busy_s=0.3 * DT)
    assert g.quality == 1.0
    assert "headroom" in changes[-1][2] and len(changes) == 4
    summary = g.summary()
    assert summary["changes"] == 4 and summary["seconds_at"]["0.7"] > 5.0


def test_a_single_hiccup_does_not_lower_the_quality():
    g = QualityGovernor(FPS)
    t = _feed(g, 0.0, 2.0)
    for _ in range(10):           # one late frame every 1.5 s: a garbage collection, a cron job
        g.frame(t + DT, True, 1, 0.01)
        t = _feed(g, t + DT, 1.5)
    assert g.quality == 1.0 and g.changes == 0


def test_a_relapse_after_a_step_up_doubles_the_wait_before_the_next():
    g = QualityGovernor(FPS)
    t = _feed(g, 0.0, 0.25, late_every=3)                    # three late frames, then on time
    assert g.quality == LEVELS[1]
    t = _feed(g, t, UP_AFTER_S + 0.2, busy_s=0.2 * DT)
    assert g.quality == 1.0                                  # up again ...
    i = 0
    while g.quality == 1.0 and i < 60:                       # late again: every third frame
        t += DT
        g.frame(t, i % 3 == 0, 0, 0.01)
        i += 1
    assert g.quality == LEVELS[1] and i <= 45                # ... and down at once: a relapse
    t = _feed(g, t, UP_AFTER_S + 0.2, busy_s=0.2 * DT)
    assert g.quality == LEVELS[1]                            # the next step up waits longer
    _feed(g, t, UP_AFTER_S, busy_s=0.2 * DT)
    assert g.quality == 1.0


def test_the_pacer_feeds_the_governor_late_frames_and_their_work():
    clock = FakeClock(100.0)
    g = QualityGovernor(FPS)
    pacer = LivePacer(FPS, clock=clock, sleep=clock.sleep, quality=g)
    for _ in range(90):           # 50 ms of work a frame at 30 fps: it cannot keep up
        instant = pacer.next_instant()
        clock.now_s += 0.05
        pacer.wait_until(instant)
        pacer.shown(instant)
    assert pacer.stats.dropped > 20 and g.quality < 1.0


def test_only_a_window_alone_gets_adaptive_quality():
    from domepilot.engine.render import RenderSettings

    settings = RenderSettings(size_px=64)
    assert OutputLayer(parse_outputs(["window"]), settings, fps=FPS).quality is not None
    # A recording or a stream beside the window keeps the frames of `render`.
    assert OutputLayer(parse_outputs(["window", "rec.mp4"]), settings, fps=FPS).quality is None
    assert OutputLayer(parse_outputs(["stream:udp://127.0.0.1:5000"]), settings, fps=FPS).quality is None
    assert OutputLayer(parse_outputs(["window"]), settings, fps=FPS, adaptive_quality=False).quality is None
    assert OutputLayer(parse_outputs(["window"]), settings, fps=FPS, strict=True).quality is None


def test_levels_must_fall_from_one_to_the_floor():
    with pytest.raises(ValueError):
        QualityGovernor(FPS, levels=(1.0, 0.5))
    with pytest.raises(ValueError):
        QualityGovernor(FPS, levels=(0.9, 0.8))


def test_the_layer_logs_each_quality_change_with_the_level_and_face_size():
    from domepilot.engine.render import RenderSettings

    class Log:
        records: list[tuple] = []

        def write(self, event, t, **fields):
            self.records.append((event, fields))

    settings = RenderSettings(size_px=1024)
    layer = OutputLayer(parse_outputs(["window"]), settings, fps=FPS, events=Log(), clock=lambda: 0.0)
    _feed(layer.quality, 0.0, 0.5, late_every=2)
    changes = [f for e, f in Log.records if e == "output" and f["status"] == "quality"]
    assert len(changes) == 1 and changes[0]["output"] == "window:0"
    assert changes[0]["quality"] == LEVELS[1] and changes[0]["previous"] == 1.0
    assert "1 -> 0.85" in changes[0]["reason"]
    assert 0.8 * settings.face_px < changes[0]["face_px"] < settings.face_px
