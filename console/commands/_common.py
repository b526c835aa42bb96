"""Helpers shared by the sub-commands: JSON output and common options."""

from __future__ import annotations

import json
import math
import sys
from typing import Any

import numpy as np

from domepilot import limits as _limits
from domepilot.engine.ephemeris import range_problem
from domepilot.engine.errors import TimeFormatError
from domepilot.engine.profile import ProfileError, load_profile
from domepilot.engine.timeutil import parse_time


def _clean(value: Any) -> Any:
    """JSON-safe copy: numpy scalars/arrays to Python, non-finite floats to None."""
    if isinstance(value, np.ndarray):
        return [_clean(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    return value


def print_json(document: Any) -> None:
    """Write ``document`` to stdout as JSON (one document, newline-terminated)."""
    json.dump(_clean(document), sys.stdout, indent=2)
    sys.stdout.write("\n")


def add_time_option(parser) -> None:
    """``--at TIME``: ISO-8601 UTC or J2000 TDB seconds."""
    parser.add_argument("--at", metavar="TIME", default=None,
                        help="simulation time: ISO-8601 UTC (2026-12-14T20:00:00Z) or J2000 TDB seconds")


def add_scene_option(parser) -> None:
    """``--scene FILE``: extra nodes from a TOML scene file."""
    parser.add_argument("--scene", metavar="FILE", default=None, help="TOML file with extra scene nodes")


# The highest frame or sample rate the commands take: a typo such as 3000 instead of 30 would
# otherwise build a timeline of millions of frames (or samples) before anything is written; the
# lowest, because controllers are read once a frame. Both from domepilot.limits, like the profile's.
MAX_FPS = _limits.MAX_FPS
MIN_FPS = _limits.MIN_FPS


def check_fps(value: float | None, option: str = "--fps") -> None:
    """Raise ConsoleError unless ``value`` (frames or samples per second) is None or in [MIN_FPS, MAX_FPS]."""
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light

    if value is not None and not (math.isfinite(value) and MIN_FPS <= value <= MAX_FPS):
        raise ConsoleError(f"{option}: must be a positive number per second, at most {MAX_FPS:g} "
                           f"and at least {MIN_FPS:g}, got {value:g}")


def check_range(value: float | None, option: str, low: float, high: float, unit: str = "") -> None:
    """Raise ConsoleError naming ``option`` unless ``value`` is None or finite within [low, high]."""
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light

    if value is not None and not (math.isfinite(value) and low <= value <= high):
        raise ConsoleError(f"{option}: must lie in {low:g}..{high:g}{unit}, got {value:g}")


def check_out_folder(path: str | None, option: str) -> None:
    """Raise ConsoleError naming ``option`` when ``path`` exists and is not a folder (a file, a
    device, a FIFO): frames or reports would be written into it."""
    from pathlib import Path

    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light

    if path is not None and Path(path).exists() and not Path(path).is_dir():
        raise ConsoleError(f"{option} {path}: is a file, not a folder; give a folder for the output")


def check_seconds(value: float | None, option: str, *, positive: bool = False) -> None:
    """Raise ConsoleError unless ``value`` (s) is None or finite and >= 0 (> 0 with ``positive``)."""
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light

    if value is None:
        return
    if not math.isfinite(value) or value < 0 or (positive and value == 0):
        raise ConsoleError(f"{option}: must be a finite number of seconds "
                           f"{'above 0' if positive else '>= 0'}, got {value:g}")


def check_time_option(value: str | None, option: str = "--at") -> None:
    """Raise an error naming ``option`` unless ``value`` is a time inside the ephemeris range."""
    if value is None:
        return
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light

    try:
        t_tdb_s = parse_time(value, option)
    except TimeFormatError as exc:
        raise ConsoleError(f"{option}: {exc.detail}") from exc
    problem = range_problem(t_tdb_s)
    if problem:
        raise ConsoleError(f"{option} {value}: {problem}")


def load_profile_option(name: str | None, default: str = "monitor", option: str = "--profile"):
    """The display profile ``name`` (a shipped name or a .toml file), else ``default`` (the show's,
    already checked by the show parser); an unknown or broken ``name`` is an error naming ``option``."""
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light

    if not name:
        return load_profile(default)
    try:
        return load_profile(name)
    except ProfileError as exc:
        raise ConsoleError(f"{option} {name}: {exc}") from None


def camera_start(value: str | None, scene):
    """``--start``: a .navstate, Lua-table or OpenSpace .profile file (or Lua text), else a node id.

    Returns what ``create_path(start=...)`` takes: a NavigationState or a node id (or None).
    """
    if value is None:
        return None
    from pathlib import Path

    from domepilot.engine.formats import read_camera_start  # here: keeps domepilot --help light

    p = Path(value)
    if p.exists() or p.suffix.lower() in (".navstate", ".json", ".profile", ".lua") or value.lstrip().startswith("{"):
        return read_camera_start(value, scene)
    scene.node(value, "--start")   # a node id: fails here with close matches
    return value
