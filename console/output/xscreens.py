"""Is the live window's screen still lit? (the projector unplugged or turned off, its mode changed)

SDL (2.28, X11) reads the list of screens once, when its video subsystem starts: a monitor
that RandR turns off later (a desktop's display settings on unplug, ``xrandr --output ...
--off``, a KVM switch) leaves a fullscreen window drawing where no monitor shows it, with no
event. So the window asks the X server itself, over SDL's own connection to it: the lit
monitors (RandR 1.5 ``XRRGetMonitors`` with only active ones, i.e. CRTCs with a mode) and
where the window is on the root window. A fullscreen window's screen is lit while a lit
monitor holds the window's centre at the window's size.

Where a monitor is unplugged but RandR keeps its CRTC (an X session without a desktop that
reconfigures outputs, e.g. the kiosk session of docs/exhibit.md), nothing changes for the
X server, and the picture is back when the cable is: nothing to do and nothing is done.

libXrandr is loaded with ctypes when a window opens; where it or RandR 1.5 is missing,
:func:`open_screens` says why and the check is off (the old behaviour).
"""

from __future__ import annotations

import ctypes
from dataclasses import dataclass


class _XRRMonitorInfo(ctypes.Structure):
    # Xrandr.h (RandR 1.5)
    _fields_ = [("name", ctypes.c_ulong), ("primary", ctypes.c_int), ("automatic", ctypes.c_int),
                ("noutput", ctypes.c_int), ("x", ctypes.c_int), ("y", ctypes.c_int),
                ("width", ctypes.c_int), ("height", ctypes.c_int), ("mwidth", ctypes.c_int),
                ("mheight", ctypes.c_int), ("outputs", ctypes.c_void_p)]


@dataclass(frozen=True)
class Rect:
    """A rectangle on the X root window (px, x right, y down from its top-left corner)."""

    x: int
    y: int
    width: int
    height: int

    def holds(self, px: float, py: float) -> bool:
        return self.x <= px < self.x + self.width and self.y <= py < self.y + self.height


class Screens:
    """RandR's lit monitors and a window's place, over one X connection (a Display pointer
    that someone else keeps open: SDL's)."""

    def __init__(self, display: int) -> None:
        x11 = ctypes.CDLL("libX11.so.6")
        xrandr = ctypes.CDLL("libXrandr.so.2")
        if not hasattr(xrandr, "XRRGetMonitors"):
            raise OSError("libXrandr has no XRRGetMonitors (libXrandr 1.5 or later needed)")
        x11.XDefaultRootWindow.argtypes = [ctypes.c_void_p]
        x11.XDefaultRootWindow.restype = ctypes.c_ulong
        x11.XTranslateCoordinates.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_ulong,
                                              ctypes.c_int, ctypes.c_int,
                                              ctypes.POINTER(ctypes.c_int), ctypes.POINTER(ctypes.c_int),
                                              ctypes.POINTER(ctypes.c_ulong)]
        x11.XTranslateCoordinates.restype = ctypes.c_int
        xrandr.XRRQueryVersion.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_int),
                                           ctypes.POINTER(ctypes.c_int)]
        xrandr.XRRQueryVersion.restype = ctypes.c_int
        xrandr.XRRGetMonitors.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int,
                                          ctypes.POINTER(ctypes.c_int)]
        xrandr.XRRGetMonitors.restype = ctypes.POINTER(_XRRMonitorInfo)
        xrandr.XRRFreeMonitors.argtypes = [ctypes.POINTER(_XRRMonitorInfo)]
        xrandr.XRRFreeMonitors.restype = None
        major, minor = ctypes.c_int(0), ctypes.c_int(0)
        if not xrandr.XRRQueryVersion(display, ctypes.byref(major), ctypes.byref(minor)):
            raise OSError("the X server has no RandR extension")
        if (major.value, minor.value) < (1, 5):
            raise OSError(f"the X server has RandR {major.value}.{minor.value}, monitors need 1.5")
        self._x11, self._xrandr, self._display = x11, xrandr, display
        self._root = x11.XDefaultRootWindow(display)

    def lit(self) -> list[Rect]:
        """The monitors that show a picture now (active CRTCs), in RandR's order."""
        count = ctypes.c_int(0)
        found = self._xrandr.XRRGetMonitors(self._display, self._root, 1, ctypes.byref(count))
        if not found:
            return []
        try:
            return [Rect(m.x, m.y, m.width, m.height) for m in found[:count.value]]
        finally:
            self._xrandr.XRRFreeMonitors(found)

    def window_rect(self, window: int, size_px: tuple[int, int]) -> Rect | None:
        """Where X window ``window`` of ``size_px`` (w, h) is on the root; None if unknown."""
        x, y, child = ctypes.c_int(0), ctypes.c_int(0), ctypes.c_ulong(0)
        if not self._x11.XTranslateCoordinates(self._display, window, self._root, 0, 0,
                                               ctypes.byref(x), ctypes.byref(y), ctypes.byref(child)):
            return None
        return Rect(x.value, y.value, *size_px)


def screen_gone(window: Rect, lit: list[Rect]) -> str | None:
    """Why the fullscreen window at ``window`` shows on no screen, or None where it does: a
    lit monitor must hold its centre at its size (a mode change makes the window the wrong
    size for its screen: it is opened again at the new one)."""
    cx, cy = window.x + window.width / 2.0, window.y + window.height / 2.0
    holding = [m for m in lit if m.holds(cx, cy)]
    if not holding:
        return (f"no lit monitor at {window.width}x{window.height}+{window.x}+{window.y} "
                "(unplugged or turned off)")
    if all((m.width, m.height) != (window.width, window.height) for m in holding):
        m = holding[0]
        return f"its monitor changed to {m.width}x{m.height} (the window is {window.width}x{window.height})"
    return None


def open_screens(display: int) -> tuple[Screens | None, str | None]:
    """A :class:`Screens` on Display pointer ``display``, or None and why not."""
    if not display:
        return None, "SDL named no X connection"
    try:
        return Screens(display), None
    except (OSError, AttributeError) as exc:
        return None, str(exc)
