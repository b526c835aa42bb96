"""A still picture on a live window output (``domepilot testpattern --output window[:N]``).

The picture ((H, W, 3) uint8, row 0 = top) goes into a texture and a framebuffer in the window's
own OpenGL context and is blitted by :meth:`LiveWindow.present`, exactly as the show's frames
are: pixel for pixel and centred on a screen at least its size, black around it. It stays up,
redrawn a few times a second, until the window is closed, Esc or Q is pressed in it, or
``seconds`` have passed. A window that closes or loses its context ends the still: there is no
show to keep going.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from domepilot.console.output.spec import OutputSpec
from domepilot.console.output.window import LiveWindow, WindowLost

REDRAW_S = 0.1
QUIT_KEYS = ("escape", "q")


def show_still(spec: OutputSpec, image: np.ndarray, *, title: str = "domepilot",
               seconds: float | None = None, screenshot: str | None = None,
               say: Callable[[str], None] | None = None,
               window_factory: Callable[..., Any] = LiveWindow) -> str:
    """Show ``image`` on the window ``spec``; returns why it ended (``closed``, ``key``, ``time``).

    ``screenshot``: save the X screen after the first frame is up (tests, documentation).
    """
    height, width = image.shape[:2]
    window = window_factory(spec, title=title, vsync=True)
    ctx = window.open()
    still = StillTexture()
    try:
        fbo = still.fbo_for(ctx, image)
        if say is not None:
            say(f"{spec.label}: {width} x {height} px on a {window.size_px[0]} x {window.size_px[1]} "
                f"window ({window.gl_renderer}); Esc or Q in the window, or Ctrl-C, ends it")
        end = None if seconds is None else time.monotonic() + seconds
        first = True
        while True:
            try:
                keys = window.poll()
                window.present(fbo, (width, height))
            except WindowLost:
                return "closed"
            if first and screenshot:
                window.grab_screen(screenshot)
            first = False
            if any(k in QUIT_KEYS for k in keys):
                return "key"
            if end is not None and time.monotonic() >= end:
                return "time"
            time.sleep(REDRAW_S)
    finally:
        still.release()
        window.close()


class StillTexture:
    """A still picture as a framebuffer in one GL context, ready for :meth:`LiveWindow.present`
    (the one upload of a picture for a window: ``show_still``, the output layer's quiet-hours
    image, the rehearsal's status panel): RGB, uint8, row 0 = the picture's top row (the blit
    flips it), rewritten only when another picture comes. ``forget()`` drops it without
    touching GL (its context died with a window); ``release()`` frees it in its context."""

    def __init__(self) -> None:
        self.ctx: Any = None
        self._texture: Any = None
        self._fbo: Any = None
        self._image: np.ndarray | None = None

    def fbo_for(self, ctx: Any, image: np.ndarray) -> Any:
        """The framebuffer holding ``image`` ((H, W, 3) uint8, row 0 = top) in ``ctx``; a new
        texture only for another context or size, a write only for another array."""
        height, width = image.shape[:2]
        with ctx:
            if self.ctx is not ctx or self._texture is None or self._texture.size != (width, height):
                self.release()
                self._texture = ctx.texture((width, height), 3, alignment=1)
                self._fbo = ctx.framebuffer(color_attachments=[self._texture])
                self.ctx, self._image = ctx, None
            if self._image is not image:
                self._texture.write(np.ascontiguousarray(image, np.uint8).tobytes())
                self._image = image
        return self._fbo

    def forget(self) -> None:
        self.ctx = self._texture = self._fbo = self._image = None

    def release(self) -> None:
        if self.ctx is not None and self._fbo is not None:
            try:
                with self.ctx:
                    self._fbo.release()
                    self._texture.release()
            except Exception:  # noqa: BLE001 - the context may be gone with the window
                pass
        self.forget()
