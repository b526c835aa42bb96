"""A private Xvfb server and a window-manager's close request, for the live-output tests.

The close request is what a window manager sends when the operator closes a window (a
WM_DELETE_WINDOW ClientMessage, ICCCM 4.2.8.1), sent here through libX11 with ctypes.
Under CI=true a missing Xvfb or libX11 fails the test instead of skipping it.
"""

from __future__ import annotations

import ctypes
import json
import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest


def need(ok: bool, why: str) -> None:
    """Skip (fail under CI=true) unless ``ok``."""
    if ok:
        return
    if os.environ.get("CI", "").lower() in ("1", "true", "yes"):
        pytest.fail(f"{why} (CI=true: required)")
    pytest.skip(why)


def start_xvfb(width_px: int, height_px: int, number: int | None = None) -> tuple[subprocess.Popen, str]:
    """An Xvfb server with one screen of the given size on display ``:number`` (None: the
    first free one), ready to take clients; returns the process and its display name (":N")."""
    binary = shutil.which("Xvfb")
    need(binary is not None, "Xvfb is not installed (apt-get install xvfb, or ./dev setup)")
    where = [] if number is None else [f":{number}"]
    return _start_server("Xvfb", [binary, *where, "-screen", "0", f"{width_px}x{height_px}x24",
                                  "-nolisten", "tcp"])


def _start_server(name: str, command: list[str]) -> tuple[subprocess.Popen, str]:
    """Start X server ``command`` with ``-displayfd`` added; once it takes clients, the
    process and its display name (":N")."""
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen([*command, "-displayfd", str(write_fd)], pass_fds=(write_fd,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    os.close(write_fd)
    with os.fdopen(read_fd) as pipe:
        got = pipe.readline().strip()     # written once the server takes clients
    if not got:
        proc.kill()
        raise RuntimeError(f"{name} did not start: {proc.stderr.read().decode(errors='replace')[-2000:]}")
    return proc, f":{got}"


def read_events(path: Path) -> list[dict]:
    """The JSON lines of an ``--events`` file (none yet: empty)."""
    return [json.loads(line) for line in path.read_text().splitlines()] if path.exists() else []


def wait_for(pred, what: str, proc: subprocess.Popen, timeout_s: float = 60.0, each=None) -> None:
    """Until ``pred()`` (an AssertionError after ``timeout_s`` or when ``proc`` ends first);
    ``each()`` is called at every look (to watch something meanwhile)."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if each is not None:
            each()
        if pred():
            return
        assert proc.poll() is None, f"the process ended while waiting for {what}: {proc.communicate()[1]}"
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


def quiet_display_number() -> int:
    """A display number that no X server holds and that other tests' servers (which take the
    first free number) will not take while this one is down: 100 and up."""
    for offset in range(400):
        number = 100 + (os.getpid() + offset) % 400
        if not os.path.exists(f"/tmp/.X11-unix/X{number}") and not os.path.exists(f"/tmp/.X{number}-lock"):
            return number
    raise RuntimeError("no free X display number in :100 to :499")


@contextmanager
def xvfb(width_px: int, height_px: int) -> Iterator[str]:
    """An Xvfb server with one screen of the given size; yields its display name (":N")."""
    proc, display = start_xvfb(width_px, height_px)
    try:
        yield display
    finally:
        proc.terminate()
        proc.wait(timeout=10)


class _ClientMessage(ctypes.Structure):
    _fields_ = [("type", ctypes.c_int), ("serial", ctypes.c_ulong), ("send_event", ctypes.c_int),
                ("display", ctypes.c_void_p), ("window", ctypes.c_ulong),
                ("message_type", ctypes.c_ulong), ("format", ctypes.c_int),
                ("data", ctypes.c_long * 5)]


class _XEvent(ctypes.Union):
    _fields_ = [("xclient", _ClientMessage), ("pad", ctypes.c_long * 24)]


def close_top_windows(display: str) -> int:
    """Ask every top-level window on ``display`` to close, as a window manager would; returns
    how many were asked."""
    try:
        x = ctypes.CDLL("libX11.so.6")
    except OSError as exc:
        need(False, f"libX11 is not available: {exc}")
    x.XOpenDisplay.restype = ctypes.c_void_p
    x.XOpenDisplay.argtypes = [ctypes.c_char_p]
    x.XDefaultRootWindow.restype = ctypes.c_ulong
    x.XDefaultRootWindow.argtypes = [ctypes.c_void_p]
    x.XInternAtom.restype = ctypes.c_ulong
    x.XInternAtom.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int]
    x.XQueryTree.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.POINTER(ctypes.c_ulong),
                             ctypes.POINTER(ctypes.c_ulong),
                             ctypes.POINTER(ctypes.POINTER(ctypes.c_ulong)),
                             ctypes.POINTER(ctypes.c_uint)]
    x.XSendEvent.argtypes = [ctypes.c_void_p, ctypes.c_ulong, ctypes.c_int, ctypes.c_long,
                             ctypes.POINTER(_XEvent)]
    x.XFlush.argtypes = [ctypes.c_void_p]
    x.XCloseDisplay.argtypes = [ctypes.c_void_p]
    x.XFree.argtypes = [ctypes.c_void_p]
    dpy = x.XOpenDisplay(display.encode())
    assert dpy, f"cannot open X display {display}"
    try:
        root = x.XDefaultRootWindow(dpy)
        protocols = x.XInternAtom(dpy, b"WM_PROTOCOLS", 0)
        delete = x.XInternAtom(dpy, b"WM_DELETE_WINDOW", 0)
        root_ret, parent_ret = ctypes.c_ulong(), ctypes.c_ulong()
        children = ctypes.POINTER(ctypes.c_ulong)()
        count = ctypes.c_uint()
        x.XQueryTree(dpy, root, ctypes.byref(root_ret), ctypes.byref(parent_ret),
                     ctypes.byref(children), ctypes.byref(count))
        for i in range(count.value):
            ev = _XEvent()
            ev.xclient.type = 33          # ClientMessage
            ev.xclient.window = children[i]
            ev.xclient.message_type = protocols
            ev.xclient.format = 32
            ev.xclient.data[0] = delete
            ev.xclient.data[1] = 0        # CurrentTime
            x.XSendEvent(dpy, children[i], 0, 0, ctypes.byref(ev))
        if children:
            x.XFree(children)
        x.XFlush(dpy)
        return count.value
    finally:
        x.XCloseDisplay(dpy)


def dome_profile(size_px: int, fps: int) -> str:
    """A display profile's text: a tilted 180-degree domemaster of ``size_px`` at ``fps``."""
    return (f'description = "test dome, {size_px} px domemaster, {fps} fps"\n'
            f'projection = "fisheye"\nfov_deg = 180.0\ntilt_deg = 30.0\n'
            f"size_px = {size_px}\nfps = {fps}\n")


def domepilot(*args: str, env: dict | None = None, timeout_s: float = 240.0) -> subprocess.CompletedProcess:
    """`python -m domepilot ARGS` in a fresh process, its output captured as text."""
    return subprocess.run([sys.executable, "-m", "domepilot", *args], capture_output=True, text=True,
                          env=env, timeout=timeout_s)


def profile_file(folder: Path, size_px: int, fps: int, *, outlives_x: bool = False) -> Path:
    """The :func:`dome_profile` as a file in ``folder``, once OpenGL (and, with ``outlives_x``,
    the window's way of outliving the X server, console.output.xlink) is known to be here."""
    from domepilot.engine.errors import RenderError
    from domepilot.engine.render.context import open_context

    try:
        open_context().release()
    except RenderError as exc:
        need(False, f"no OpenGL: {exc}")
    if outlives_x:
        from domepilot.console.output import xlink

        need(xlink.unsupported() is None, f"the X server's death cannot be outlived here: {xlink.unsupported()}")
    path = folder / f"dome{size_px}.toml"
    path.write_text(dome_profile(size_px, fps))
    return path


def kill_server(proc: subprocess.Popen) -> None:
    """SIGKILL the X server: a crash, no goodbye to the clients."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=10)


def stop_server(proc: subprocess.Popen, number: int) -> None:
    """End a test's server; a killed one leaves its lock and socket behind: removed."""
    if proc.poll() is None:
        proc.terminate()
    proc.wait(timeout=10)
    for leftover in (Path(f"/tmp/.X{number}-lock"), Path(f"/tmp/.X11-unix/X{number}")):
        leftover.unlink(missing_ok=True)


# Two monitors of the dummy video driver (xserver-xorg-video-dummy): an X server whose RandR
# outputs can be turned off and on (xrandr), as a desktop does when a projector is unplugged.
_XORG_CONF = """\
Section "Device"
    Identifier "dummy"
    Driver "dummy"
    VideoRam 256000
EndSection
Section "Monitor"
    Identifier "monitor"
    HorizSync 1.0 - 1000.0
    VertRefresh 1.0 - 200.0
{modelines}EndSection
Section "Screen"
    Identifier "screen"
    Device "dummy"
    Monitor "monitor"
    DefaultDepth 24
    SubSection "Display"
        Depth 24
        Virtual {virtual}
    EndSubSection
EndSection
"""


def modeline(width_px: int, height_px: int) -> str:
    """An X modeline named ``WxH`` at about 60 Hz (its timings matter to no one here; the
    dummy driver takes pixel clocks from 11 MHz: small modes get long blanking)."""
    v_total = height_px + 6
    h_total = max(width_px + 24, -(-12_000_000 // (60 * v_total * 8)) * 8)
    clock_mhz = h_total * v_total * 60 / 1e6
    return (f'    Modeline "{width_px}x{height_px}" {clock_mhz:.3f} {width_px} {width_px + 8} '
            f"{width_px + 16} {h_total} {height_px} {height_px + 2} {height_px + 4} {v_total}\n")


def xrandr(display: str, *args: str) -> str:
    """Run xrandr on ``display``; its output (an AssertionError with its message on failure).
    After a change the outputs are probed again (a plain ``xrandr``), as the X server does on
    a real hotplug: the dummy driver says an output is connected only once it is probed, and
    SDL lists connected outputs only (from RandR's last probe)."""
    done = subprocess.run(["xrandr", "--display", display, *args], capture_output=True, text=True, timeout=30)
    assert done.returncode == 0, f"xrandr {' '.join(args)}: {done.stderr}"
    if args:
        xrandr(display)
    return done.stdout


def start_xorg_dummy(folder: Path, modes_px: list[tuple[int, int]], virtual_px: tuple[int, int]
                     ) -> tuple[subprocess.Popen, str]:
    """Xorg with the dummy driver on the first free display, a black root window, the modes
    ``modes_px`` known to it and a root window up to ``virtual_px``; returns the process and
    its display name. Monitors are set with :func:`xrandr` (outputs DUMMY0, DUMMY1, ...)."""
    binary = shutil.which("Xorg")
    need(binary is not None and shutil.which("xrandr") is not None
         and Path("/usr/lib/xorg/modules/drivers/dummy_drv.so").exists(),
         "Xorg, its dummy driver or xrandr is not installed (apt-get install xserver-xorg-core "
         "xserver-xorg-video-dummy x11-xserver-utils, or ./dev setup)")
    need(os.geteuid() == 0 or os.access("/usr/lib/xorg/Xorg.wrap", os.X_OK),
         "Xorg needs root here")
    config = folder / "xorg.conf"
    config.write_text(_XORG_CONF.format(modelines="".join(modeline(*m) for m in modes_px),
                                        virtual=f"{virtual_px[0]} {virtual_px[1]}"))
    (folder / "xorg.conf.d").mkdir(exist_ok=True)
    return _start_server("Xorg", [binary, "-config", str(config), "-configdir", str(folder / "xorg.conf.d"),
                                  "-noreset", "-nolisten", "tcp", "-br", "-logfile", str(folder / "Xorg.log"),
                                  "-novtswitch", "-sharevts"])
