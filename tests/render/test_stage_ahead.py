"""Renderer.stage: the CPU's part of a frame worked out ahead gives the same pixels."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from domepilot.engine.camera import Pose
from domepilot.engine.render import FrameView, Renderer, RenderSettings
from domepilot.engine.scene import Scene

SETTINGS = RenderSettings(projection="fisheye", size_px=96, fov_deg=180.0)


def _views():
    scene = Scene.default(at="2026-12-14T20:00:00Z")
    earth = scene.position("Earth")
    views = []
    for i, offset in enumerate(([3.0e7, 1.0e7, 0.0], [-2.0e7, 3.0e7, 1.0e7])):
        turn = Rotation.from_euler("xyz", [10.0 * i, 25.0 + 40.0 * i, 5.0], degrees=True)
        views.append(FrameView.from_scene(scene, Pose(earth + np.array(offset), turn)))
    return views


def test_a_staged_frame_draws_the_same_pixels_and_a_stale_stage_is_not_used(gl_ctx):
    a, b = _views()
    assert a.markers and a.trails and a.bodies          # every kind of row is in play
    plain = Renderer(SETTINGS, ctx=gl_ctx)
    staged = Renderer(SETTINGS, ctx=gl_ctx)
    try:
        want_a, want_b = plain.render(a), plain.render(b)
        assert np.abs(want_a.astype(int) - want_b).mean() > 1.0     # two different pictures
        staged.render(b)                                 # made (stage needs a made renderer)
        staged.stage(a)
        assert np.array_equal(staged.render(a), want_a)
        # Staged for one view, asked for another: the other is drawn, not the staged rows.
        staged.stage(a)
        assert np.array_equal(staged.render(b), want_b)
        assert np.array_equal(staged.render(a), want_a)
    finally:
        plain.release()
        staged.release()
