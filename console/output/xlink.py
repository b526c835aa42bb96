"""Outliving the X server (Xvfb killed, the X session restarting) under the live window.

When a connection to the X server breaks, libX11 calls the I/O error handler and then the
Display's exit handler, whose default calls ``exit(1)``: the whole show would end. libX11 1.7
and later have ``XSetIOErrorExitHandler``: an exit handler that returns lets the program go on,
and libX11 then marks the Display broken (later calls on it return at once). What else it
takes, as found under Xvfb with the SDL 2.28 of the pygame wheel and Mesa's EGL:

- SDL opens two Displays (one for the window and its events, one for wake-up messages) and
  closes both when its video subsystem quits; the second is not reachable through SDL's API.
  Both are learnt while SDL opens them, through libX11's per-connection lock hook
  (``_XInitDisplayLock_fn`` in Xlibint.h, called by XOpenDisplay once thread support is on,
  which SDL turns on), and each gets the returning exit handler.
- The exit handler is read before the I/O error handler runs, so it must be set beforehand.
- No swap after the connection broke: Mesa's software rasteriser copies a swapped frame to the
  server in pieces sized by the connection's maximum request length, which is 0 on a broken
  connection: the copy never ends. :meth:`XLink.alive` is asked before each swap.
- After the break libX11 sends nothing more, and its request buffer jams: where Mesa last had
  the connection's socket libX11 cannot take it back (no room at all), else the buffer fills
  and is never flushed. A request then fails (NULL), and SDL's teardown and libXrandr use it
  (a crash). :meth:`XLink.alive` has libX11 see the break at once where xcb saw it first
  (an XPending) and empties the buffer, at its full size, so that the teardown's requests are
  queued and dropped (``unjam``: three fields of struct _XDisplay, at offsets unchanged since
  X11R6).
- SDL waits for the window's UnmapNotify when it destroys a shown window; on a broken
  connection none comes, so :meth:`XLink.before_close` puts one back into the queue.

Where libX11 lacks the exit handler (older than 1.7) or SDL is not on X11, :func:`watch`
says why and the old behaviour stays: the X server's death ends the process.
"""

from __future__ import annotations

import ctypes
import os
import threading
from collections.abc import Iterator
from contextlib import contextmanager

_IOErrorHandler = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p)
_ErrorHandler = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_void_p)
_ExitHandler = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_void_p)
_InitLock = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p)
_FreeLock = ctypes.CFUNCTYPE(None, ctypes.c_void_p)

_UNMAP_NOTIFY = 18      # X.h
# struct _XDisplay (Xlibint.h; these fields unchanged since X11R6), LP64 offsets: char *buffer,
# *bufptr, *bufmax at 168, 176, 184; unsigned long flags at 248, XlibDisplayIOError its bit 0.
_BUFFER_AT = 168
_FLAGS_AT = 248
_XLIB_DISPLAY_IO_ERROR = 1


def _buffer_size() -> int:
    """The size of libX11's request buffer (XOpenDisplay: XLIBBUFFERSIZE kB, at least 2048 B,
    default 16384 B)."""
    try:
        size = 1024 * int(os.environ.get("XLIBBUFFERSIZE", "16"))
    except ValueError:
        size = 0
    return max(2048, size)


class _XUnmapEvent(ctypes.Structure):
    _fields_ = [("type", ctypes.c_int), ("serial", ctypes.c_ulong), ("send_event", ctypes.c_int),
                ("display", ctypes.c_void_p), ("event", ctypes.c_ulong), ("window", ctypes.c_ulong),
                ("from_configure", ctypes.c_int)]


class _XErrorEvent(ctypes.Structure):
    _fields_ = [("type", ctypes.c_int), ("display", ctypes.c_void_p), ("resourceid", ctypes.c_ulong),
                ("serial", ctypes.c_ulong), ("error_code", ctypes.c_ubyte),
                ("request_code", ctypes.c_ubyte), ("minor_code", ctypes.c_ubyte)]


class _XEvent(ctypes.Union):
    _fields_ = [("xunmap", _XUnmapEvent), ("pad", ctypes.c_long * 24)]


class _Xlib:
    """libX11 (the one SDL loads: same soname, same copy in the process) and the handlers."""

    def __init__(self) -> None:
        x11 = ctypes.CDLL("libX11.so.6")
        self.x11 = x11
        if not hasattr(x11, "XSetIOErrorExitHandler"):
            raise OSError("libX11 has no XSetIOErrorExitHandler (libX11 1.7 or later needed)")
        x11.XSetIOErrorExitHandler.argtypes = [ctypes.c_void_p, _ExitHandler, ctypes.c_void_p]
        x11.XSetIOErrorExitHandler.restype = None
        x11.XSetIOErrorHandler.argtypes = [_IOErrorHandler]
        x11.XSetIOErrorHandler.restype = ctypes.c_void_p
        x11.XPutBackEvent.argtypes = [ctypes.c_void_p, ctypes.POINTER(_XEvent)]
        x11.XPending.argtypes = [ctypes.c_void_p]
        x11.XInitThreads()      # what SDL does first; it sets the lock hook used below
        self.lock_hook = ctypes.c_void_p.in_dll(x11, "_XInitDisplayLock_fn")
        self.free_hook = ctypes.c_void_p.in_dll(x11, "_XFreeDisplayLock_fn")
        if ctypes.sizeof(ctypes.c_void_p) != 8:
            raise OSError("not a 64-bit process (the Display fields used are placed for LP64)")
        if not self.lock_hook.value or not self.free_hook.value:
            raise OSError("libX11 has no per-connection lock hooks (_XInitDisplayLock_fn)")
        xcb = ctypes.CDLL("libxcb.so.1")
        xcb.xcb_connection_has_error.argtypes = [ctypes.c_void_p]
        xcb.xcb_connection_has_error.restype = ctypes.c_int
        x11xcb = ctypes.CDLL("libX11-xcb.so.1")
        x11xcb.XGetXCBConnection.argtypes = [ctypes.c_void_p]
        x11xcb.XGetXCBConnection.restype = ctypes.c_void_p
        self.has_error = xcb.xcb_connection_has_error
        self.xcb_of = x11xcb.XGetXCBConnection
        self.lock = threading.Lock()
        self.watched: set[int] = set()       # Display pointers with our exit handler
        self.broken: set[int] = set()        # ... whose connection broke
        # ctypes callbacks live as long as the process: libX11 keeps their addresses.
        self.on_exit = _ExitHandler(self._on_exit)
        self.on_io_error = _IOErrorHandler(self._on_io_error)
        previous = x11.XSetIOErrorHandler(self.on_io_error)
        self.previous_io_error = _IOErrorHandler(previous) if previous else None
        # libX11's default handler of a failed request (a protocol error, not a lost
        # connection) prints it and exits. SDL's X11 start-up chains to the handler it finds,
        # so one set here first keeps the show going: e.g. SDL asking RandR for the CRTC of an
        # output that was just turned off. Such errors are counted and logged instead.
        self.errors: list[str] = []
        self.on_error = _ErrorHandler(self._on_error)
        x11.XSetErrorHandler.argtypes = [_ErrorHandler]
        x11.XSetErrorHandler.restype = ctypes.c_void_p
        x11.XSetErrorHandler(self.on_error)

    def _on_io_error(self, display: int | None) -> int:
        if display in self.watched:
            with self.lock:
                self.broken.add(display)
            return 0           # then our exit handler, which returns: the program goes on
        if self.previous_io_error is not None:
            return int(self.previous_io_error(display))   # not ours: libX11's message and exit
        return 0

    def _on_error(self, display: int | None, event: int | None) -> int:
        if event:
            e = _XErrorEvent.from_address(event)
            with self.lock:
                if len(self.errors) < 100:
                    self.errors.append(f"X error {e.error_code} in request {e.request_code}.{e.minor_code}")
        return 0

    def _on_exit(self, display: int | None, data: int | None) -> None:
        if display is not None:
            with self.lock:
                self.broken.add(display)

    def watch(self, display: int) -> None:
        self.x11.XSetIOErrorExitHandler(display, self.on_exit, None)
        with self.lock:
            self.watched.add(display)
            self.broken.discard(display)

    def unjam(self, display: int) -> None:
        """Give a broken Display's request buffer back to libX11 (see the module docstring):
        empty (``bufptr`` = ``buffer``) and its full size (``bufmax``), so that requests made
        on it are queued and dropped instead of failing. Only where the Display is marked
        broken (libX11 then sends and reads nothing on it)."""
        flags = ctypes.c_ulong.from_address(display + _FLAGS_AT).value
        buffer = ctypes.c_void_p.from_address(display + _BUFFER_AT).value
        if not flags & _XLIB_DISPLAY_IO_ERROR or not buffer:
            return
        ctypes.c_void_p.from_address(display + _BUFFER_AT + 8).value = buffer
        ctypes.c_void_p.from_address(display + _BUFFER_AT + 16).value = buffer + _buffer_size()

    def forget(self, display: int) -> None:
        with self.lock:
            self.watched.discard(display)
            self.broken.discard(display)


_xlib: _Xlib | None = None
_why_not: str | None = None


def _load() -> _Xlib | None:
    global _xlib, _why_not
    if _xlib is None and _why_not is None:
        try:
            _xlib = _Xlib()
        except (OSError, AttributeError, ValueError) as exc:
            _why_not = str(exc)
    return _xlib


def unsupported() -> str | None:
    """Why the X server's death would end the process here, or None where it is outlived."""
    _load()
    return _why_not


def take_errors() -> list[str]:
    """The X protocol errors seen since the last call (libX11 would have exited on each)."""
    xlib = _xlib
    if xlib is None:
        return []
    with xlib.lock:
        errors, xlib.errors = xlib.errors, []
    return errors


class XLink:
    """The X connections SDL opened for one window (``displays``: Display pointers; the first
    is the window's, ``window``: its X window id)."""

    def __init__(self, xlib: _Xlib, displays: list[int], window: int) -> None:
        # ``window``: 0 until the window exists (then no UnmapNotify is awaited either).
        self._xlib = xlib
        self.displays = displays
        self.window = window
        # Each Display's xcb connection, fixed for its life: one ctypes call per Display on
        # each poll and swap (xcb_connection_has_error), not two.
        self._connections = [xlib.xcb_of(display) for display in displays]

    def alive(self) -> bool:
        """False once any of the window's connections broke (the server went away)."""
        xlib = self._xlib
        alive = True
        for display, connection in zip(self.displays, self._connections):
            if display not in xlib.broken and xlib.has_error(connection):
                # Found by xcb first (Mesa writes to the server through xcb): libX11 is made to
                # see it now, in a call that makes no request (it reads), through the handlers.
                xlib.x11.XPending(display)
            if display in xlib.broken:
                xlib.unjam(display)
                alive = False
        return alive

    def before_close(self) -> None:
        """Before SDL's video subsystem quits: on a broken connection, the UnmapNotify SDL
        waits for when it hides the window (it never comes from a dead server)."""
        if self.alive() or not self.window:     # alive() also unjams broken connections
            return
        for display in self.displays:
            event = _XEvent()
            event.xunmap.type = _UNMAP_NOTIFY
            event.xunmap.display = display
            event.xunmap.event = event.xunmap.window = self.window
            self._xlib.x11.XPutBackEvent(display, ctypes.byref(event))

    def after_close(self) -> None:
        """SDL closed the connections: their pointers may be reused by new ones."""
        for display in self.displays:
            self._xlib.forget(display)
        self.displays, self._connections = [], []


@contextmanager
def opening() -> Iterator[list[int]]:
    """While SDL opens its X connections: yields the list the Display pointers opened in
    the block are added to (empty where :func:`unsupported`)."""
    xlib = _load()
    opened: list[int] = []
    init_at, free_at = (None, None) if xlib is None else (xlib.lock_hook.value, xlib.free_hook.value)
    if xlib is None or not init_at or not free_at:
        yield opened
        return
    init, free = _InitLock(init_at), _FreeLock(free_at)

    def on_init(display: int | None) -> int:
        if display is not None:
            opened.append(display)
        return int(init(display))

    def on_free(display: int | None) -> None:
        # A connection that failed to open (or was closed at once) is freed: never touch it.
        if display in opened:
            opened.remove(display)
        free(display)

    hooks = _InitLock(on_init), _FreeLock(on_free)
    with xlib.lock:
        xlib.lock_hook.value = ctypes.cast(hooks[0], ctypes.c_void_p).value
        xlib.free_hook.value = ctypes.cast(hooks[1], ctypes.c_void_p).value
    try:
        yield opened
    finally:
        with xlib.lock:
            xlib.lock_hook.value = ctypes.cast(init, ctypes.c_void_p).value
            xlib.free_hook.value = ctypes.cast(free, ctypes.c_void_p).value


def watch(opened: list[int]) -> XLink | None:
    """An XLink over the X connections ``opened`` recorded, each given the returning exit
    handler (its ``window`` is set once SDL made the window); None where nothing was
    recorded (see :func:`unsupported`)."""
    xlib = _load()
    if xlib is None or not opened:
        return None
    for display in opened:
        xlib.watch(display)
    return XLink(xlib, list(opened), 0)
