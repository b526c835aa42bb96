"""Drawing a frame straight into a window-like framebuffer (rows bottom first, the image at an
offset, black around it) gives exactly the pixels of ``render``, and the fisheye's final pass
covers every pixel of its circle."""

from __future__ import annotations

import numpy as np
import pytest

from domepilot.engine.render import FrameView, RenderSettings, SpriteView
from domepilot.engine.render.projections import image_polygon

from .conftest import CAMERA_POSITION, CAMERA_ROTATION, world_direction

CASES = {
    "domemaster": RenderSettings(size_px=96, tilt_deg=25.0),
    "truncated": RenderSettings(size_px=120, frame_width_px=160, frame_height_px=90, circle_y_px=30.0,
                                rotation_deg=40.0, flip_x=True),
    "equirectangular": RenderSettings(projection="equirectangular", width_px=128, height_px=64, flip_y=True),
}


def _view() -> FrameView:
    glow = [SpriteView(f"g{i}", CAMERA_POSITION + 1e13 * world_direction(d), 12.0, c, 1.0, "glow")
            for i, (d, c) in enumerate([((0.2, 0.3, -1.0), (1.0, 0.4, 0.2)), ((-0.6, 0.1, 0.4), (0.3, 0.9, 0.5)),
                                        ((0.0, 1.0, 0.05), (0.4, 0.5, 1.0))])]
    return FrameView(CAMERA_POSITION, CAMERA_ROTATION, sprites=tuple(glow), stars=True)


@pytest.mark.parametrize("name", sorted(CASES))
def test_draw_into_a_window_framebuffer_equals_render(renderer_for, gl_ctx, name):
    settings = CASES[name]
    renderer = renderer_for(settings)
    view = _view()
    expected = renderer.render(view).copy()
    assert expected.mean() > 1.0                     # a picture, not black
    w, h = settings.output_size
    win_w, win_h, x0, y0 = w + 13, h + 7, 9, 4       # the image off-centre in a larger "window"
    with gl_ctx:
        window = gl_ctx.framebuffer(color_attachments=[gl_ctx.renderbuffer((win_w, win_h), 4)])
        window.use()
        window.clear(0.8, 0.1, 0.3, 1.0)             # garbage that draw_into must clear
    renderer.draw_into(view, window, (x0, y0))
    with gl_ctx:
        raw = np.frombuffer(window.read(components=3, alignment=1), np.uint8).reshape(win_h, win_w, 3)
        window.release()
    shown = raw[::-1]                                # a window's rows run bottom first
    top = win_h - y0 - h
    assert np.array_equal(shown[top:top + h, x0:x0 + w], expected)
    border = np.ones((win_h, win_w), bool)
    border[top:top + h, x0:x0 + w] = False
    assert not shown[border].any()                   # black around the image
    # The renderer's own framebuffer still gets the same frame afterwards (no state left over).
    assert np.array_equal(renderer.render(view), expected)


def test_the_fisheye_polygon_holds_every_pixel_centre_of_its_circle():
    for settings in (CASES["domemaster"], CASES["truncated"], RenderSettings(size_px=1024)):
        fan = image_polygon(settings).reshape(-1, 2).astype(float)
        frame = settings.projector_frame
        cx, cy = frame.center_px
        r = 0.5 * frame.diameter_px
        w, h = settings.output_size
        ys, xs = np.mgrid[0:h, 0:w] + 0.5
        dist = np.hypot(xs - cx, ys - cy)
        inside = (dist <= r) & (dist > r - 3.0)      # the ring that could stick out
        px = np.stack([xs[inside], ys[inside]], axis=1)
        rim = fan[1:]
        # Inside a convex polygon: on the same side of every edge.
        edge, to_px = rim[1:] - rim[:-1], px[:, None, :] - rim[None, :-1]
        cross = edge[None, :, 0] * to_px[..., 1] - edge[None, :, 1] * to_px[..., 0]
        assert (cross >= 0).all() or (cross <= 0).all()
        # ... and it is not much more than the circle (the pass saves the corners).
        area = 0.5 * abs(np.dot(fan[1:-1, 0], fan[2:, 1]) - np.dot(fan[2:, 0], fan[1:-1, 1]))
        assert area < np.pi * (r + 1.1) ** 2 * 1.002


def test_a_lower_quality_draws_smaller_cube_faces_and_1_0_gives_the_same_frames_again(gl_ctx):
    from domepilot.engine.errors import RenderError
    from domepilot.engine.render import Renderer

    settings = RenderSettings(size_px=320, tilt_deg=25.0)
    view = _view()
    with Renderer(settings, ctx=gl_ctx) as renderer:
        full = renderer.render(view).copy()
        assert renderer.face_px == settings.face_px and renderer.quality == 1.0
        renderer.set_quality(0.7)
        assert renderer.face_px < settings.face_px * 0.75
        soft = renderer.render(view).copy()
        assert soft.shape == full.shape
        diff = np.abs(soft.astype(int) - full.astype(int))
        assert diff.any() and diff.mean() < 2.0            # softer, the same picture ...
        assert abs(soft.mean() - full.mean()) < 0.03 * full.mean()   # ... and the same light
        renderer.set_quality(1.0)
        assert np.array_equal(renderer.render(view), full)
        with pytest.raises(RenderError):
            renderer.set_quality(0.05)
