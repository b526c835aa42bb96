"""The rehearsal window: the output layer's live window (console.output.window.LiveWindow) with
the picture on the left and the status panel drawn beside it, in the same OpenGL context.

The picture is the renderer's framebuffer blitted on the GPU exactly as ``play --output
window:WxH`` shows it (pixel for pixel, no read-back); the panel is text drawn by pygame's font
module into a texture that is blitted to the right of the picture before the swap. The window
also turns the keyboard and mouse into :class:`WindowEvent` items for the rehearsal loop (Shift,
drags and the wheel, which the plain live window does not report). pygame is imported when the
window opens (by LiveWindow).
"""

from __future__ import annotations

import ctypes
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from domepilot.console.errors import ConsoleError
from domepilot.console.output.spec import OutputSpec
from domepilot.console.output.still import StillTexture
from domepilot.console.output.window import LiveWindow, WindowLost
from domepilot.console.rehearse.panel import PanelLine
from domepilot.engine.render.context import gl_function

PANEL_WIDTH_PX = 400
MIN_HEIGHT_PX = 512
VALUE_COLUMN_PX = 120     # x of the panel's second column, from the panel's text margin
BACKGROUND = (24, 27, 34)
_COLOURS = {"title": (235, 238, 245), "text": (215, 220, 230), "label": (200, 206, 218),
            "dim": (130, 138, 152), "ok": (140, 210, 150), "over": (255, 120, 100),
            "gap": (0, 0, 0)}
_STATE_COLOURS = {"STANDBY": (120, 190, 255), "FLYING": (140, 230, 140), "PAUSED": (255, 210, 90),
                  "HOLDING": (190, 160, 255), "BLACKOUT": (160, 160, 160), "FINISHED": (220, 220, 220)}
#: The colour of a warning line (the armed Esc guard).
WARN_RGB = (255, 170, 60)
# devices key names whose pygame spelling differs (for scripted presses).
_PYGAME_SPELLING = {"pagedown": "page down", "pageup": "page up", "enter": "return", "period": "."}
_GL_READ_FRAMEBUFFER = 0x8CA8
_GL_RGBA = 0x1908
_GL_UNSIGNED_BYTE = 0x1401


@dataclass(frozen=True)
class WindowEvent:
    """An input from the window: ``kind`` key (``name``, ``shift``), drag (dx, dy px), wheel
    (clicks, positive away from the target), release (mouse button up), quit."""

    kind: str
    name: str = ""
    shift: bool = False
    dx_px: float = 0.0
    dy_px: float = 0.0
    clicks: int = 0


def rehearsal_layout(view_px: tuple[int, int]) -> tuple[tuple[int, int], tuple[int, int, int, int],
                                                         tuple[int, int, int, int]]:
    """Window size, picture rectangle and panel rectangle (x, y from the top left, w, h; px)
    for a picture of ``view_px`` (w, h)."""
    w, h = int(view_px[0]), int(view_px[1])
    size = (w + PANEL_WIDTH_PX, max(h, MIN_HEIGHT_PX))
    return size, (0, (size[1] - h) // 2, w, h), (w, 0, PANEL_WIDTH_PX, size[1])


def rehearsal_spec(view_px: tuple[int, int]) -> OutputSpec:
    """The desktop-window output (``window:WxH``) that holds the picture and the panel."""
    (w, h), _, _ = rehearsal_layout(view_px)
    return OutputSpec("window", f"window:{w}x{h}", window_px=(w, h))


class RehearsalWindow(LiveWindow):
    """A LiveWindow of :func:`rehearsal_spec` that places the picture at ``view_rect`` and draws
    the panel (:meth:`set_panel`) at ``panel_rect``. Made by the output layer (its
    ``window_factory``), so a lost window is reopened like any live output."""

    def __init__(self, spec: OutputSpec, view_px: tuple[int, int], title: str = "domepilot",
                 vsync: bool = True) -> None:
        super().__init__(spec, title=title, vsync=vsync)
        self.view_px = (int(view_px[0]), int(view_px[1]))
        _, self.view_rect, self.panel_rect = rehearsal_layout(self.view_px)
        self.inputs: list[WindowEvent] = []
        self._lines: tuple[PanelLine, ...] | None = None
        self._panel = StillTexture()     # the panel's picture in the window's context
        self._panel_fbo: Any = None
        self._fonts: dict[str, Any] = {}
        self._dragging = False
        self._capture: Path | None = None

    def open(self) -> Any:
        ctx = super().open()
        try:
            self.pg.font.init()
            font = self.pg.font.Font
            self._fonts = {"title": font(None, 30), "state": font(None, 34), "text": font(None, 22),
                           "small": font(None, 20)}
            _, _, pw, ph = self.panel_rect
            self._panel_fbo = self._panel.fbo_for(ctx, np.full((ph, pw, 3), BACKGROUND, np.uint8))
        except Exception as exc:  # noqa: BLE001 - no fonts or no texture: no rehearsal window
            self.close()
            raise WindowLost(f"{self.spec.label}: cannot set up the status panel ({exc})") from None
        if self._lines is not None:
            lines, self._lines = self._lines, None
            self.set_panel(lines)          # a reopened window shows the panel at once
        return ctx

    # -- drawing --------------------------------------------------------------------------------

    def picture_rect(self, image_px: tuple[int, int]) -> tuple[int, int, int, int]:
        x, y, w, h = self.view_rect
        return x, self.size_px[1] - y - h, w, h          # GL: y from the bottom

    def set_panel(self, lines: Sequence[PanelLine]) -> None:
        """The panel's lines from now on (drawn into its texture only when they change)."""
        lines = tuple(lines)
        if lines == self._lines or self._panel_fbo is None:
            self._lines = lines
            return
        self._lines = lines
        pg = self.pg
        _, _, pw, ph = self.panel_rect
        surface = pg.Surface((pw, ph))
        surface.fill(BACKGROUND)
        x, y = 16, 14
        for line in lines:
            if line.role == "gap":
                y += 8
                continue
            font = self._fonts["title" if line.role == "title" else "state" if line.role == "state"
                               else "small" if line.role == "dim" else "text"]
            colour = (_STATE_COLOURS.get(line.text.split(" ")[0], _COLOURS["text"])
                      if line.role == "state" else WARN_RGB if line.role == "warn"
                      else _COLOURS.get(line.role, _COLOURS["text"]))
            surface.blit(font.render(line.text, True, colour), (x, y))
            if line.value:
                surface.blit(font.render(line.value, True, colour), (x + VALUE_COLUMN_PX, y))
            y += font.get_linesize() + 1
        picture = np.frombuffer(pg.image.tobytes(surface, "RGB"), np.uint8).reshape(ph, pw, 3)  # row 0 = top
        self._panel_fbo = self._panel.fbo_for(self.ctx, picture)

    def draw_overlay(self) -> None:
        """The panel, blitted beside the picture (flipped like it: texture row 0 is the top)."""
        if self._panel_fbo is not None:
            x, y, w, h = self.panel_rect
            self.blit_picture(self._panel_fbo, (w, h), (x, self.size_px[1] - y - h, w, h))
        if self._capture is not None:
            path, self._capture = self._capture, None
            self._save_back_buffer(path)

    def capture_next(self, path: Path) -> None:
        """Save the window's next frame (picture and panel, as swapped to the screen) as PNG."""
        self._capture = Path(path)

    def _save_back_buffer(self, path: Path) -> None:
        from PIL import Image

        w, h = self.size_px
        # Raw glReadPixels of the back buffer: moderngl's Framebuffer.read selects a colour
        # attachment as the read buffer, which the default framebuffer has not (an error here).
        read = gl_function(self.ctx, "glReadPixels", None, *([ctypes.c_int] * 4), ctypes.c_uint,
                           ctypes.c_uint, ctypes.c_void_p)
        rgba = np.empty((h, w, 4), np.uint8)
        self._bind(_GL_READ_FRAMEBUFFER, 0)
        read(0, 0, w, h, _GL_RGBA, _GL_UNSIGNED_BYTE, rgba.ctypes.data)
        image = np.ascontiguousarray(rgba[::-1, :, :3])       # GL rows bottom-up
        try:
            Image.fromarray(image).save(path, format="PNG")
        except OSError as exc:
            raise ConsoleError(f"--screenshot {path}: cannot write the screenshot ({exc})") from None

    # -- input ----------------------------------------------------------------------------------

    def poll(self) -> list[str]:
        """The window's events into :attr:`inputs`; returns the key names. Closing the window
        is a ``quit`` input (the rehearsal ends), not a fault."""
        pg = self.pg
        if pg is None or self.ctx is None:
            raise WindowLost(f"{self.spec.label}: the window is closed")
        keys: list[str] = []
        try:
            events = pg.event.get()
        except pg.error as exc:
            raise WindowLost(f"{self.spec.label}: {exc}") from None
        self._check_x()         # the X server went away (console.output.xlink)
        out = self.inputs
        for ev in events:
            if ev.type == pg.QUIT:
                out.append(WindowEvent("quit"))
            elif ev.type == pg.KEYDOWN:
                keys.append(pg.key.name(ev.key))
                out.append(WindowEvent("key", name=keys[-1], shift=bool(ev.mod & pg.KMOD_SHIFT)))
            elif ev.type == pg.MOUSEBUTTONDOWN and ev.button == 1 and self._in_view(ev.pos):
                self._dragging = True
            elif ev.type == pg.MOUSEBUTTONUP and ev.button == 1:
                if self._dragging:
                    out.append(WindowEvent("release"))
                self._dragging = False
            elif ev.type == pg.MOUSEMOTION and self._dragging:
                out.append(WindowEvent("drag", dx_px=float(ev.rel[0]), dy_px=float(ev.rel[1])))
            elif ev.type == pg.MOUSEWHEEL and self._in_view(pg.mouse.get_pos()):
                # Wheel up (away from the user) moves in: fewer metres to the target.
                out.append(WindowEvent("wheel", clicks=-int(ev.y)))
        return keys

    def take_inputs(self) -> list[WindowEvent]:
        """The inputs gathered by :meth:`poll` since the last call."""
        out, self.inputs = self.inputs, []
        return out

    def _in_view(self, pos: tuple[int, int]) -> bool:
        x0, y0, w, h = self.view_rect
        return x0 <= pos[0] < x0 + w and y0 <= pos[1] < y0 + h

    def post_key(self, name: str, shift: bool = False) -> None:
        """Queue a key press as if typed in the window (devices or pygame key name)."""
        pg = self.pg
        spelled = _PYGAME_SPELLING.get(name, name)
        try:
            code = pg.key.key_code(spelled)
        except ValueError:
            raise ConsoleError(f"no key named {name!r} on this keyboard") from None
        pg.event.post(pg.event.Event(pg.KEYDOWN, key=code, mod=pg.KMOD_LSHIFT if shift else 0,
                                     unicode="", scancode=0))

    def post_drag(self, dx_px: float, dy_px: float) -> None:
        """Queue a left-button drag from the view's centre by (dx, dy) pixels."""
        pg = self.pg
        x0, y0, w, h = self.view_rect
        start = (x0 + w // 2, y0 + h // 2)
        end = (start[0] + int(dx_px), start[1] + int(dy_px))
        pg.event.post(pg.event.Event(pg.MOUSEBUTTONDOWN, pos=start, button=1))
        pg.event.post(pg.event.Event(pg.MOUSEMOTION, pos=end, rel=(int(dx_px), int(dy_px)),
                                     buttons=(1, 0, 0)))
        pg.event.post(pg.event.Event(pg.MOUSEBUTTONUP, pos=end, button=1))

    def post_wheel(self, clicks: int) -> None:
        """Queue mouse-wheel clicks (positive: away from the target) over the view."""
        pg = self.pg
        x0, y0, w, h = self.view_rect
        pg.mouse.set_pos((x0 + w // 2, y0 + h // 2))
        pg.event.post(pg.event.Event(pg.MOUSEWHEEL, x=0, y=-int(clicks), flipped=False))

    def close(self) -> None:
        """Release the panel's texture (while its context lives) and close the window."""
        self._panel.release()
        self._panel_fbo = None
        self._fonts = {}
        super().close()

