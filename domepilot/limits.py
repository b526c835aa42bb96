"""Every bound on what a user may give domepilot, in one place.

Readers, parsers and command-line checks import these names; docs/limits.md is generated from this
module (``python -m domepilot.limits > docs/limits.md``) and a test checks that the two agree. Units are
in the names. This module imports nothing of the project, so engine, devices and console can all
use it without crossing their layers.
"""

from __future__ import annotations

# -- files ---------------------------------------------------------------------------------------
MAX_TEXT_FILE_BYTES = 32 * 1024 * 1024
"""Largest user text file read (show, spec, profile, scene, schedule, mapping, script, recording)."""
MAX_NESTING_DEPTH = 64
"""Deepest nesting of tables/arrays in a TOML, JSON or Lua-table file (and state.json)."""
MAX_INT_DIGITS = 30
"""Most digits of an integer literal in a JSON or Lua-table file."""
MAX_ABS_NUMBER = 1e300
"""Largest magnitude of any number in a user file (every key has its own, smaller range too)."""

# -- distances, durations --------------------------------------------------------------------------
MAX_DISTANCE_M = 1e27
"""Largest position offset or height: about 100 times the observable universe's radius."""
MIN_OFFSET_M = 1e-3
"""Smallest camera offset from a node's centre (a smaller one has no direction to look along)."""
MAX_ANGLE_RAD = 1e6
"""Largest Yaw or Pitch of a navigation state, in radians (OpenSpace writes them within pi)."""
MAX_FLIGHT_S = 3600.0
"""Longest flight duration."""
MAX_STOP_S = 6 * 3600.0
"""Longest timed stop (the longest show the offline timeline plays)."""
MIN_TIME_STEP_S = 1e-6
"""Shortest flight, waypoint time and stop-behaviour period."""
MAX_EASE_S = 600.0
"""Longest ease (pause, stop ease, blackout fade, GO lockout)."""
MIN_PERIOD_S = 1.0
"""Shortest orbit period of a scene-file node (a shorter one is a slipped exponent)."""
MAX_PERIOD_S = 1e12
"""Longest orbit period of a scene-file node (about 30,000 years)."""

MAX_TIME_RATE = 1e9
"""Fastest simulation clock of a show (time_rate, simulation seconds per second; about 30 years)."""

# -- rates, clocks -------------------------------------------------------------------------------
MIN_FPS = 1.0
"""Lowest frame rate (a display profile's fps, --fps): controllers are read once a frame."""
MAX_FPS = 1000.0
"""Highest frame rate."""
MAX_SPEED = 3600.0
"""Fastest virtual clock (--speed): one hour a second."""
MAX_EVERY_MIN = 7 * 24 * 60.0
"""Longest repeat interval of a schedule entry (a week), in minutes."""
MAX_SCHEDULE_DELAY_S = 86400.0
"""Longest late start, auto-GO or hand-back time of a schedule (a day)."""
CRON_HORIZON_DAYS = 366 * 4 + 1
"""A cron expression must fire within this many days (30 February never comes)."""

MAX_IMAGE_PX = 16384
"""Largest image side (--size, a display profile's size_px, width_px, height_px)."""
MAX_STILL_FILE_BYTES = 64 * 1024 * 1024
"""Largest still-image file a schedule names (a quiet-hours picture, PNG or JPEG)."""
MAX_STILL_PIXELS = 64 * 1024 * 1024
"""Most pixels of a decoded still image (a PNG that unpacks to gigabytes is refused)."""

# -- processes, ports ----------------------------------------------------------------------------
MIN_PORT = 1
"""Lowest TCP port (--health-port; 0 means any free port)."""
MAX_PORT = 65535
"""Highest TCP port."""
MAX_RENDER_WORKERS = 64
"""Most encoder/render worker processes (render --workers)."""

# -- logs and state files ------------------------------------------------------------------------
LOG_RETRY_S = 1.0
"""While the event log cannot be written (a full disk), how often a write is tried again."""
MAX_UNWRITTEN_LOG_LINES = 100_000
"""Events kept for the log file during an outage; older ones are dropped beyond this."""
STATE_RETRY_S = 5.0
"""While state.json cannot be written, how often the exhibit tries again."""

# -- devices -------------------------------------------------------------------------------------
MAX_LAMP_QUEUE = 64
"""Lamp/state lines kept for a serial box that does not read them; older ones are dropped."""
MAX_SLCAN_LINE_BYTES = 160
"""Longest line from an slcan CAN adapter (an extended CAN FD frame with a time stamp is 144)."""


def table() -> list[tuple[str, object, str]]:
    """``(name, value, what)`` for every limit, in the order of this module."""
    import ast
    import inspect
    import sys

    tree = ast.parse(inspect.getsource(sys.modules[__name__]))
    rows: list[tuple[str, object, str]] = []
    body = tree.body
    for i, node in enumerate(body):
        if isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
            name = node.targets[0].id
            if not name.isupper():
                continue
            doc = ""
            nxt = body[i + 1] if i + 1 < len(body) else None
            if isinstance(nxt, ast.Expr) and isinstance(nxt.value, ast.Constant) and isinstance(nxt.value.value, str):
                doc = " ".join(nxt.value.value.split())
            rows.append((name, globals()[name], doc))
    return rows


def _fmt(value: object) -> str:
    if isinstance(value, float) and (abs(value) >= 1e6 or 0 < abs(value) < 1e-3):
        return f"{value:g}"
    if isinstance(value, float) and value.is_integer():
        return f"{value:g}"
    if isinstance(value, int) and value >= 1024 * 1024 and value % (1024 * 1024) == 0:
        return f"{value} ({value // (1024 * 1024)} MiB)"
    return str(value)


def markdown() -> str:
    """The limits as a Markdown table (docs/limits.md is this text)."""
    lines = ["# Limits", "",
             "Every bound domepilot puts on its input, from `domepilot/limits.py` (generated by",
             "`python -m domepilot.limits > docs/limits.md`; a test checks this file against the code).",
             "A value outside a bound is refused with exit status 2 and a message naming the file, key or option.",
             "", "| name | value | what |", "| --- | --- | --- |"]
    lines += [f"| `{name}` | {_fmt(value)} | {what} |" for name, value, what in table()]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    print(markdown(), end="")
