"""The window's screen check (console.output.xscreens) and the X protocol errors survived
(console.output.xlink). The whole path, a screen turned off and on under a live show, runs
under Xorg's dummy driver in test_screen_off_xorg.py."""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

from domepilot.console.output.xscreens import Rect, open_screens, screen_gone
from tests.output.xhelpers import xvfb

OPERATOR = Rect(0, 0, 1920, 1080)
DOME = Rect(1920, 0, 4096, 4096)


def test_a_window_on_a_lit_monitor_of_its_size_is_on_its_screen():
    assert screen_gone(Rect(1920, 0, 4096, 4096), [OPERATOR, DOME]) is None
    assert screen_gone(Rect(0, 0, 1920, 1080), [OPERATOR, DOME]) is None
    # The operator's screen unplugged: the dome's window is where it was, still lit.
    assert screen_gone(Rect(1920, 0, 4096, 4096), [DOME]) is None


def test_no_lit_monitor_under_the_window_is_a_screen_gone():
    why = screen_gone(Rect(1920, 0, 4096, 4096), [OPERATOR])
    assert why is not None and "no lit monitor at 4096x4096+1920+0" in why
    assert screen_gone(Rect(1920, 0, 4096, 4096), []) is not None
    # A monitor that only touches the window's edge does not hold it.
    assert screen_gone(Rect(1920, 0, 4096, 4096), [Rect(0, 0, 1920, 4096)]) is not None


def test_a_new_mode_under_the_window_is_a_screen_gone_with_its_size():
    why = screen_gone(Rect(1920, 0, 4096, 4096), [OPERATOR, Rect(1920, 0, 3840, 2160)])
    assert why is not None and "changed to 3840x2160" in why and "4096x4096" in why


def test_no_x_connection_turns_the_check_off_with_a_reason():
    screens, why = open_screens(0)
    assert screens is None and why


def test_the_lit_monitors_of_xvfb_are_its_screen():
    code = textwrap.dedent("""
        import ctypes
        from domepilot.console.output.xscreens import Screens, screen_gone
        x11 = ctypes.CDLL("libX11.so.6")
        x11.XOpenDisplay.restype = ctypes.c_void_p
        x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
        display = x11.XOpenDisplay(None)
        screens = Screens(display)
        lit = screens.lit()
        print([(m.x, m.y, m.width, m.height) for m in lit])
    """)
    with xvfb(320, 200) as display:
        done = subprocess.run([sys.executable, "-c", code], env=dict(os.environ, DISPLAY=display),
                              capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[(0, 0, 320, 200)]"


def test_a_failed_x_request_is_counted_not_the_end_of_the_process():
    # libX11's own handler prints a failed request (a protocol error) and exits: the show
    # would end. Once xlink is loaded (as before SDL opens its connections), it is survived.
    code = textwrap.dedent("""
        import ctypes, sys
        from domepilot.console.output import xlink
        if sys.argv[1] == "survive":
            assert xlink.unsupported() is None, xlink.unsupported()
        x11 = ctypes.CDLL("libX11.so.6")
        x11.XOpenDisplay.restype = ctypes.c_void_p
        x11.XOpenDisplay.argtypes = [ctypes.c_char_p]
        x11.XMapWindow.argtypes = [ctypes.c_void_p, ctypes.c_ulong]
        x11.XSync.argtypes = [ctypes.c_void_p, ctypes.c_int]
        display = x11.XOpenDisplay(None)
        x11.XMapWindow(display, 0x1)          # no such window: BadWindow (3) in MapWindow (8)
        x11.XSync(display, 0)
        print(xlink.take_errors())
    """)
    with xvfb(64, 64) as display:
        env = dict(os.environ, DISPLAY=display)
        survived = subprocess.run([sys.executable, "-c", code, "survive"], env=env,
                                  capture_output=True, text=True, timeout=60)
        plain = subprocess.run([sys.executable, "-c", code, "plain"], env=env,
                               capture_output=True, text=True, timeout=60)
    assert survived.returncode == 0, survived.stderr
    assert survived.stdout.strip() == "['X error 3 in request 8.0']"
    # Without xlink loaded: libX11's default, the process is gone.
    assert plain.returncode == 1 and "BadWindow" in plain.stderr, (plain.returncode, plain.stderr)
