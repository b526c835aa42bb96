"""The live window (pygame / SDL2 with an OpenGL 3.3 core context that moderngl adopts).

The renderer draws into this window's GL context. A fisheye or equirectangular frame shown
pixel for pixel is drawn straight into the window's default framebuffer (``draw_origin`` says
where; ``swap`` shows it); otherwise the frame reaches it by ``glBlitFramebuffer`` on the GPU
(``present``; flipped: the renderer's row 0 is the image's top row, the default framebuffer's
row 0 its bottom). No read-back to the CPU either way. pygame is imported here only, when a
window opens; SDL allows one window of this kind per process.

Vsync: SDL is asked for a swap interval of 1. Mesa's software rasteriser (llvmpipe) on X11
accepts it but its swap copies the frame to the X server at once, without waiting for a
refresh (under Xvfb a swap returns at once with either interval), so ``vsync`` is
True only where the driver accepted the interval and the renderer is not a software one.

Faults raise :class:`WindowLost` (closed by the operator or the window manager, the display
gone, the GL context lost); the output layer closes the window and opens a new one later.
The X server itself going away is outlived where libX11 allows it (console.output.xlink):
``x_note`` says why not where it does not.
"""

from __future__ import annotations

import ctypes
import os
import time
import warnings
from typing import Any

from domepilot.console.errors import OutputError
from domepilot.console.output import xlink, xscreens
from domepilot.console.output.spec import OutputSpec
from domepilot.engine.optional import import_optional
from domepilot.engine.render.context import gl_function, is_software_renderer

_GL_READ_FRAMEBUFFER = 0x8CA8
_GL_DRAW_FRAMEBUFFER = 0x8CA9
_GL_COLOR_BUFFER_BIT = 0x4000
_GL_NEAREST = 0x2600
_GL_LINEAR = 0x2601


#: How often a fullscreen window asks the X server whether its screen is lit (s).
SCREEN_CHECK_S = 0.5

_EGL_DRAW = 0x3059
_EGL_READ = 0x305A


def _pointer(capsule: Any) -> int:
    """The C pointer in one of pygame's ``get_wm_info`` capsules (0 where there is none)."""
    if capsule is None:
        return 0
    get = ctypes.pythonapi.PyCapsule_GetPointer
    get.argtypes, get.restype = [ctypes.py_object, ctypes.c_char_p], ctypes.c_void_p
    name = ctypes.pythonapi.PyCapsule_GetName
    name.argtypes, name.restype = [ctypes.py_object], ctypes.c_char_p
    try:
        return int(get(capsule, name(capsule)) or 0)
    except (TypeError, ValueError):
        return 0


def _fullscreen_desktop(pg: Any) -> None:
    """Make pygame's window fullscreen on its screen without a mode of its own (SDL's
    FULLSCREEN_DESKTOP). pygame's FULLSCREEN flag is SDL's real fullscreen even at the
    screen's size: SDL then puts back the mode it found when the window closes, so a mode
    set on the projector while the show ran was undone, and a screen turned off meanwhile
    had its output switched off on the way (found with Xorg's dummy driver)."""
    from pygame._sdl2.video import Window

    Window.from_display_module().set_fullscreen(desktop=True)


class WindowLost(OutputError):
    """The window is gone (closed, display lost, GL context lost)."""


class _EGLCurrent:
    """The EGL context SDL made current for the window, as a moderngl context loader.

    SDL is asked for EGL (``SDL_VIDEO_X11_FORCE_EGL``) rather than GLX: the renderer's headless
    stand-in (while the window is down) is an EGL context too, and EGL and GLX contexts taking
    turns on one thread fail under libglvnd (an X error ends the process). ``with`` makes the
    window's context current and restores the previous one, like glcontext's own contexts.
    """

    def __init__(self) -> None:
        egl = ctypes.CDLL("libEGL.so.1")
        for name in ("eglGetCurrentDisplay", "eglGetCurrentContext", "eglGetCurrentSurface",
                     "eglGetProcAddress"):
            getattr(egl, name).restype = ctypes.c_void_p
        egl.eglGetCurrentSurface.argtypes = [ctypes.c_int]
        egl.eglGetProcAddress.argtypes = [ctypes.c_char_p]
        egl.eglMakeCurrent.argtypes = [ctypes.c_void_p] * 4
        egl.eglMakeCurrent.restype = ctypes.c_uint
        self._egl = egl
        self._mine = self._current()
        if not self._mine[3]:
            raise OutputError("the window has no current EGL context")
        self._saved: list[tuple] = []

    def _current(self) -> tuple:
        e = self._egl
        return (e.eglGetCurrentDisplay(), e.eglGetCurrentSurface(_EGL_DRAW),
                e.eglGetCurrentSurface(_EGL_READ), e.eglGetCurrentContext())

    def load_opengl_function(self, name: str) -> int:
        return self._egl.eglGetProcAddress(name.encode()) or 0

    def __enter__(self) -> None:
        self._saved.append(self._current())
        if not self._egl.eglMakeCurrent(*self._mine):
            raise WindowLost("cannot make the window's GL context current (context lost?)")

    def __exit__(self, *args: Any) -> None:
        previous = self._saved.pop() if self._saved else (None, None, None, None)
        if previous[0] and previous[3] and previous != self._mine:
            self._egl.eglMakeCurrent(*previous)

    def release(self) -> None:
        pass     # SDL owns the context


def fit_rect(image_px: tuple[int, int], window_px: tuple[int, int]) -> tuple[int, int, int, int]:
    """Where an image of ``image_px`` (w, h) lands in a window of ``window_px``: x, y, w, h.

    Pixel for pixel and centred when it fits (a domemaster on a projector of its size); scaled
    down, aspect kept, when the window is smaller. x, y count from the window's bottom left (GL).
    """
    iw, ih = image_px
    ww, wh = window_px
    scale = min(1.0, ww / iw, wh / ih)
    w, h = max(1, round(iw * scale)), max(1, round(ih * scale))
    return (ww - w) // 2, (wh - h) // 2, w, h


class LiveWindow:
    """A borderless fullscreen window on ``spec.screen``, or a desktop window of ``spec.window_px``.

    ``open()`` returns the adopted moderngl context; ``present(fbo, image_px)`` blits a frame
    and swaps; ``poll()`` raises WindowLost when the window was closed.
    """

    def __init__(self, spec: OutputSpec, title: str = "domepilot", vsync: bool = True) -> None:
        self.spec = spec
        self.title = title
        self.want_vsync = vsync
        self.ctx: Any = None
        self.pg: Any = None
        self.size_px: tuple[int, int] = (0, 0)
        self.screen_px: tuple[int, int] | None = None
        self.vsync = False
        self.software = False
        self.gl_renderer = ""
        self._blit: Any = None
        self._bind: Any = None
        self._xlink: xlink.XLink | None = None
        #: Why the X server's death would end the process (None where it is outlived).
        self.x_note: str | None = None
        self._screens: xscreens.Screens | None = None
        self._screens_due_s = 0.0
        self._x_window = 0                 # the window's X id (0: none, or not on X11)
        #: Why a fullscreen window's screen is not watched (None where it is: xscreens).
        self.screens_note: str | None = None

    def open(self) -> Any:
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
        # A fullscreen output must not minimise when the operator's console takes the focus.
        os.environ.setdefault("SDL_VIDEO_MINIMIZE_ON_FOCUS_LOSS", "0")
        os.environ.setdefault("SDL_VIDEO_X11_FORCE_EGL", "1")     # see _EGLCurrent
        pg = import_optional("pygame", "live", "the live window output")
        self.pg = pg
        try:
            with xlink.opening() as opened:
                pg.display.init()
            # Reopened later, the window goes where it went first: SDL must not fall back to
            # another video driver (offscreen, KMS) while the X server is away.
            os.environ.setdefault("SDL_VIDEODRIVER", pg.display.get_driver())
            if pg.display.get_driver() == "x11":
                self._xlink = xlink.watch(opened)
                self.x_note = None if self._xlink is not None else (
                    xlink.unsupported() or "SDL's X connections were not found")
            screens = pg.display.get_desktop_sizes()
            screen = self.spec.screen or 0
            if self.spec.fullscreen and screen >= len(screens):
                raise WindowLost(f"--output {self.spec.text}: there is no screen {screen} "
                                 f"({len(screens)} screen{'s' if len(screens) != 1 else ''}: "
                                 f"0 to {len(screens) - 1})")
            pg.display.gl_set_attribute(pg.GL_CONTEXT_MAJOR_VERSION, 3)
            pg.display.gl_set_attribute(pg.GL_CONTEXT_MINOR_VERSION, 3)
            pg.display.gl_set_attribute(pg.GL_CONTEXT_PROFILE_MASK, pg.GL_CONTEXT_PROFILE_CORE)
            pg.display.gl_set_attribute(pg.GL_DOUBLEBUFFER, 1)
            flags = pg.OPENGL | pg.DOUBLEBUF
            if self.spec.fullscreen:
                # Borderless at the screen's own size: the projector's mode is left as it is.
                self.screen_px = tuple(screens[screen])
                size, flags = self.screen_px, flags | pg.NOFRAME
            else:
                size = self.spec.window_px or (640, 480)
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter("always")
                pg.display.set_mode(size, flags, display=screen if self.spec.fullscreen else 0,
                                    vsync=1 if self.want_vsync else 0)
            if self.spec.fullscreen:
                _fullscreen_desktop(pg)
            # pygame warns (and goes on without it) where the driver offers no vsync.
            accepted = self.want_vsync and not any("vsync" in str(w.message) for w in caught)
            info = pg.display.get_wm_info()
            self._x_window = int(info.get("window", 0))
            if self._xlink is not None:
                self._xlink.window = self._x_window
            if self.spec.fullscreen:
                if pg.display.get_driver() == "x11":
                    self._screens, self.screens_note = xscreens.open_screens(_pointer(info.get("display")))
                else:
                    self.screens_note = f"SDL's video driver is {pg.display.get_driver()}, not x11"
            pg.display.set_caption(self.title)
            pg.mouse.set_visible(not self.spec.fullscreen)
            import moderngl

            loader = _EGLCurrent()
            self.ctx = moderngl.create_context(require=330, context=loader)  # type: ignore[arg-type]
            # engine.render.context.gl_function finds raw GL entry points through this.
            self.ctx.extra = {"domepilot_loader": loader, "domepilot_backend": "window"}
        except WindowLost:
            self.close()
            raise
        except Exception as exc:  # noqa: BLE001 - pygame.error, moderngl.Error: no window here
            self.close()
            display = os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY") or "none"
            raise WindowLost(f"--output {self.spec.text}: cannot open the window ({exc}; display "
                             f"{display})") from None
        self.size_px = tuple(pg.display.get_window_size())
        self.gl_renderer = str(self.ctx.info["GL_RENDERER"])
        # A software rasteriser's swap never waits for a refresh (see the module's docstring).
        self.software = is_software_renderer(self.gl_renderer)
        self.vsync = accepted and not self.software
        self._bind = gl_function(self.ctx, "glBindFramebuffer", None, ctypes.c_uint, ctypes.c_uint)
        self._blit = gl_function(self.ctx, "glBlitFramebuffer", None, *([ctypes.c_int] * 8),
                                 ctypes.c_uint, ctypes.c_uint)
        # Nothing undefined on the screen before the first frame: a black one.
        self.present(None, (1, 1))
        return self.ctx

    def present(self, fbo: Any, image_px: tuple[int, int]) -> None:
        """Blit ``fbo`` (``image_px`` = w, h; row 0 = top) into the window, black around it, and
        swap (with vsync the swap waits for the display). ``fbo`` None: a black frame."""
        if self.ctx is None:
            raise WindowLost(f"{self.spec.label}: the window is closed")
        try:
            with self.ctx:
                screen = self.ctx.screen
                screen.use()
                screen.clear(0.0, 0.0, 0.0, 1.0)
                if fbo is not None:
                    self.blit_picture(fbo, image_px, self.picture_rect(image_px))
                self._overlay_and_flip()
        except WindowLost:
            raise
        except Exception as exc:  # noqa: BLE001 - pygame.error: the display went away
            raise WindowLost(f"{self.spec.label}: {exc}") from None

    def blit_picture(self, fbo: Any, image_px: tuple[int, int], rect: tuple[int, int, int, int]) -> None:
        """Blit ``fbo`` (``image_px`` = w, h; row 0 = top) onto ``rect`` of the window's
        framebuffer (x, y from the bottom left, w, h; px), scaled if the sizes differ. Inside
        ``with self.ctx``."""
        x, y, w, h = rect
        iw, ih = image_px
        self._bind(_GL_READ_FRAMEBUFFER, fbo.glo)
        self._bind(_GL_DRAW_FRAMEBUFFER, 0)
        # Destination y0 > y1 flips the image: top row first in, top row on top.
        self._blit(0, 0, iw, ih, x, y + h, x + w, y, _GL_COLOR_BUFFER_BIT,
                   _GL_NEAREST if (w, h) == (iw, ih) else _GL_LINEAR)
        self._bind(_GL_READ_FRAMEBUFFER, 0)

    def _overlay_and_flip(self) -> None:
        """The overlay, a check for a lost context, the swap (inside ``with self.ctx``)."""
        self.draw_overlay()
        error = self.ctx.error
        if error != "GL_NO_ERROR":
            raise WindowLost(f"{self.spec.label}: OpenGL error {error} (context lost?)")
        self._check_x()         # a swap over a broken X connection may never return
        self.pg.display.flip()

    def _check_x(self) -> None:
        if self._xlink is not None and not self._xlink.alive():
            raise WindowLost(f"{self.spec.label}: the X server went away "
                             f"(display {os.environ.get('DISPLAY', '')})")

    def _check_screen(self) -> None:
        """Twice a second: the fullscreen window's screen is still lit (xscreens), else
        WindowLost, so that the window is closed (not left where no one sees it, nor moved
        onto the operator's screen) and opened again on its screen when that is back."""
        now_s = time.monotonic()
        if self._screens is None or now_s < self._screens_due_s:
            return
        self._screens_due_s = now_s + SCREEN_CHECK_S
        rect = self._screens.window_rect(self._x_window, self.size_px) if self._x_window else None
        if rect is None:
            return
        reason = xscreens.screen_gone(rect, self._screens.lit())
        if reason is not None:
            raise WindowLost(f"{self.spec.label}: screen {self.spec.screen or 0} is gone: {reason}")

    def picture_rect(self, image_px: tuple[int, int]) -> tuple[int, int, int, int]:
        """Where the picture goes (x, y from the window's bottom left, w, h; px): centred,
        :func:`fit_rect`. A front end with its own layout (rehearse) places it elsewhere."""
        return fit_rect(image_px, self.size_px)

    def draw_overlay(self) -> None:
        """Drawn over the window after the picture, before the swap, in the window's context
        (rehearse's status panel); nothing here."""

    def draw_origin(self, image_px: tuple[int, int]) -> tuple[int, int] | None:
        """Where an image of ``image_px`` drawn straight into the window's framebuffer goes:
        its bottom-left corner (x, y) when it is shown pixel for pixel, None when it must be
        scaled (then it is drawn into a framebuffer and ``present`` blits it)."""
        if self.ctx is None:
            raise WindowLost(f"{self.spec.label}: the window is closed")
        x, y, w, h = self.picture_rect(image_px)
        return (x, y) if (w, h) == tuple(image_px) else None

    def swap(self) -> None:
        """Show what was drawn straight into the window's framebuffer (``draw_origin``)."""
        if self.ctx is None:
            raise WindowLost(f"{self.spec.label}: the window is closed")
        try:
            with self.ctx:
                screen = self.ctx.screen
                screen.viewport = (0, 0, *self.size_px)     # the picture's viewport was set
                screen.use()
                self._overlay_and_flip()
        except WindowLost:
            raise
        except Exception as exc:  # noqa: BLE001 - pygame.error: the display went away
            raise WindowLost(f"{self.spec.label}: {exc}") from None

    def poll(self) -> list[str]:
        """Handle the window's events; raise WindowLost when it was closed. Returns key names
        pressed in the window (for a front end that wants them)."""
        pg = self.pg
        if pg is None or self.ctx is None:
            raise WindowLost(f"{self.spec.label}: the window is closed")
        keys: list[str] = []
        self._check_x()
        try:
            for ev in pg.event.get():
                if ev.type == pg.QUIT or getattr(pg, "WINDOWCLOSE", None) == ev.type:
                    raise WindowLost(f"{self.spec.label}: the window was closed")
                if ev.type == pg.KEYDOWN:
                    keys.append(pg.key.name(ev.key))
        except pg.error as exc:
            raise WindowLost(f"{self.spec.label}: {exc}") from None
        self._check_x()         # reading the events is where libX11 sees the server gone
        self._check_screen()
        return keys

    def grab_screen(self, path: str) -> None:
        """Save the X screen the window is on (what a projector would show) as PNG: the X
        server's pixels, read by Pillow over XCB, not the GL back buffer."""
        from PIL import ImageGrab

        with self.ctx:
            self.ctx.finish()
        ImageGrab.grab(xdisplay=os.environ.get("DISPLAY")).convert("RGB").save(path)

    def close(self) -> None:
        """Close the window and its GL context. Safe to call twice."""
        self.ctx = None
        self._blit = self._bind = None
        self._screens = None
        link, self._xlink = self._xlink, None
        if link is not None:
            link.before_close()
        if self.pg is not None:
            try:
                self.pg.display.quit()
            except Exception:  # noqa: BLE001 - the display may be gone already
                pass
        if link is not None:
            link.after_close()
