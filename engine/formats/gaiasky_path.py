"""Gaia Sky camera paths (``.gsc``): one line per frame, time, position, direction, up.

Layout (Gaia Sky ``gaiasky.util.camera.rec.CameraPath``: ``persist`` writes, the constructor
reads)::
    #fps 30.0
    #time_ms,pos_x,pos_y,pos_z,dir_x,dir_y,dir_z,up_x,up_y,up_z,
    1797278400000,1.2e2,...

- separator ``,`` (Gaia Sky reads any run of commas and white space, ``[\\s,]+``, so the older
  space-separated files read too); lines starting with ``#`` are comments, ``#fps N`` gives the
  playback frame rate (Gaia Sky plays one line per frame);
- time: the simulation time, a Java ``long`` of milliseconds since 1970-01-01 UTC, or (files
  written by Gaia Sky 3.6.1 and later, ``persist`` writing ``Instant.toString()``) ISO-8601 UTC
  such as ``2024-03-22T10:15:30.123Z``; the reader tries the number first, then
  ``Instant.parse``, as Gaia Sky does. domepilot writes milliseconds, which every version reads;
- position in Gaia Sky **internal units**: ``Constants.M_TO_U = 1e-9``, so 1 unit = 1e9 m
  (``U_TO_KM = 1e6``); origin at the Sun's centre (Gaia Sky's scene places the Sun at the origin).
  That is the desktop scale (``Settings.scene.distanceScaleDesktop = 1``); in VR Gaia Sky
  multiplies ``M_TO_U`` by ``distanceScaleVr = 1e4`` (``Constants.initialize``), so a path
  recorded in VR has positions 1e4 times larger. domepilot writes and reads the desktop scale;
- direction and up: unit vectors;
- axes (Gaia Sky "Internal reference system"): XZ is the equatorial plane, Z towards the vernal
  equinox, Y towards the north celestial pole, X completing a right-handed set. From ICRF
  (x to the equinox, z to the pole): ``gs = (y, z, x)`` — a cyclic permutation, a proper rotation.

The conversion: ``p_gs = M @ (p_icrf - p_sun) * 1e-9`` with ``M`` the permutation above,
``d_gs = M @ forward``, ``u_gs = M @ up``. Reading inverts it; the anchor of every sample is the
Sun (Gaia Sky paths carry none) and ``t_s`` is ``frame index / fps``.
"""

from __future__ import annotations

import math
import re
from datetime import UTC, datetime
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from domepilot.engine.camera import look_at_rotation, quat_wxyz
from domepilot.engine.errors import TimeFormatError
from domepilot.engine.formats.atomic import write_text_atomic
from domepilot.engine.formats.errors import FormatError
from domepilot.engine.formats.text import read_text_file
from domepilot.engine.formats.track import CameraTrack, anchor_positions
from domepilot.engine.timeutil import parse_time, to_iso

if TYPE_CHECKING:
    from domepilot.engine.scene import Scene

M_TO_U = 1e-9          # Gaia Sky Constants.M_TO_U: metres -> internal units
U_TO_M = 1.0 / M_TO_U
ORIGIN = "Sun"
# Rows: Gaia Sky X, Y, Z in ICRF components.
ICRF_TO_GAIASKY = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
HEADER_COLUMNS = ("time_ms", "pos_x", "pos_y", "pos_z", "dir_x", "dir_y", "dir_z", "up_x", "up_y", "up_z")
_SEPARATOR = re.compile(r"[\s,]+")


@lru_cache(maxsize=4096)
def tdb_s_to_unix_ms(t_tdb_s: float) -> int:
    """Simulation time as Gaia Sky stores it: whole milliseconds since 1970-01-01 UTC."""
    dt = datetime.fromisoformat(to_iso(t_tdb_s).replace("Z", "+00:00"))
    return int(round(dt.timestamp() * 1000.0))


@lru_cache(maxsize=4096)
def unix_ms_to_tdb_s(ms: int) -> float:
    """J2000 TDB seconds for a Gaia Sky millisecond timestamp."""
    dt = datetime.fromtimestamp(ms / 1000.0, tz=UTC)
    return parse_time(dt.isoformat(timespec="milliseconds").replace("+00:00", "Z"))


def _num(x: float) -> str:
    return repr(float(x))


def format_camera_path(track: CameraTrack, scene: Scene, fps: float | None = None) -> str:
    """The ``.gsc`` text for ``track``; ``fps`` defaults to the track's mean frame rate."""
    n = len(track)
    if n == 0:
        raise FormatError("Gaia Sky camera path: the track is empty")
    if fps is None:
        span = float(track.t_s[-1] - track.t_s[0])
        fps = (n - 1) / span if n > 1 and span > 0 else 30.0
    sun = anchor_positions(scene, [ORIGIN] * n, track.t_tdb_s)
    pos = (track.position_m - sun) @ ICRF_TO_GAIASKY.T * M_TO_U
    d = track.forward @ ICRF_TO_GAIASKY.T
    u = track.up @ ICRF_TO_GAIASKY.T
    lines = [f"#fps {float(fps)!r}", "#" + ",".join(HEADER_COLUMNS) + ","]
    for i in range(n):
        cols = [str(tdb_s_to_unix_ms(float(track.t_tdb_s[i])))]
        cols += [_num(v) for v in (*pos[i], *d[i], *u[i])]
        lines.append(",".join(cols))
    return "\n".join(lines) + "\n"


def write_camera_path(track: CameraTrack, path: str | Path, scene: Scene, fps: float | None = None) -> Path:
    """Write ``track`` as a Gaia Sky ``.gsc`` camera path, atomically."""
    return write_text_atomic(path, format_camera_path(track, scene, fps))


def parse_camera_path(text: str, source: str = "camera path", fps: float | None = None
                      ) -> tuple[float | None, np.ndarray, np.ndarray]:
    """(fps from the file or None, simulation times in J2000 TDB s (n,), state (n, 9) in Gaia Sky
    units and axes). Times are milliseconds since 1970 UTC or ISO-8601 UTC (Gaia Sky 3.6.1+)."""
    file_fps = None
    times: list[float] = []
    rows: list[list[float]] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("#"):
            if line.startswith("#fps"):
                parts = _SEPARATOR.split(line)
                try:
                    file_fps = float(parts[1])
                except (IndexError, ValueError):
                    raise FormatError(f"{source}:{number}: '#fps' needs a number, got {line!r}") from None
                if not (file_fps > 0 and math.isfinite(file_fps)):
                    raise FormatError(f"{source}:{number}: '#fps' must be positive, got {file_fps}")
            continue
        tokens = [t for t in _SEPARATOR.split(line) if t]
        if len(tokens) != 10:
            raise FormatError(f"{source}:{number}: expected 10 fields ({' '.join(HEADER_COLUMNS)}), "
                              f"got {len(tokens)}")
        times.append(_time_tdb_s(tokens[0], f"{source}:{number}"))
        try:
            vals = [float(t) for t in tokens[1:]]
        except ValueError:
            bad = next(t for t in tokens[1:] if not _is_float(t))
            raise FormatError(f"{source}:{number}: {HEADER_COLUMNS[tokens.index(bad)]} must be a number, "
                              f"got {bad!r}") from None
        if not all(math.isfinite(v) for v in vals):
            raise FormatError(f"{source}:{number}: values must be finite")
        if np.linalg.norm(vals[3:6]) == 0 or np.linalg.norm(vals[6:9]) == 0:
            raise FormatError(f"{source}:{number}: direction and up must not be zero vectors")
        rows.append(vals)
    if not rows:
        raise FormatError(f"{source}: no camera lines")
    return file_fps, np.array(times), np.array(rows)


_ISO_INSTANT = re.compile(r"^[+-]?\d{4,}-\d{2}-\d{2}T\d{2}:\d{2}(:\d{2}(\.\d+)?)?Z$")


def _time_tdb_s(token: str, where: str) -> float:
    """A .gsc time field: epoch milliseconds (a Java long) or an ``Instant`` in ISO-8601 UTC."""
    if re.fullmatch(r"[+-]?\d+", token):
        return unix_ms_to_tdb_s(int(token))
    if _ISO_INSTANT.match(token):
        # Instant.toString writes up to nanoseconds; Python's datetime keeps microseconds.
        head, _, frac = token[:-1].partition(".")
        try:
            return parse_time(head + ("." + frac[:6] if frac else "") + "Z", where)
        except TimeFormatError as exc:
            raise FormatError(f"{where}: {exc.detail}") from exc
    raise FormatError(f"{where}: time must be milliseconds since 1970 UTC (an integer) or an ISO-8601 "
                      f"UTC time like 2024-03-22T10:15:30.123Z, got {token!r}")


def _is_float(t: str) -> bool:
    try:
        float(t)
        return True
    except ValueError:
        return False


def read_camera_path(path: str | Path, scene: Scene, fps: float | None = None) -> CameraTrack:
    """Read a ``.gsc`` file into a world-frame track (anchor: the Sun; ``t_s`` = frame / fps).

    ``fps`` is used when the file has no ``#fps`` line (default then: 30).
    """
    p, text = read_text_file(path)
    return track_from_camera_path(text, scene, str(p), fps)


def track_from_camera_path(text: str, scene: Scene, source: str = "camera path", fps: float | None = None) -> CameraTrack:
    """A world-frame track from ``.gsc`` text (see :func:`read_camera_path`)."""
    file_fps, t_tdb, state = parse_camera_path(text, source)
    rate = file_fps or fps or 30.0
    n = len(t_tdb)
    to_icrf = ICRF_TO_GAIASKY.T
    pos = state[:, 0:3] @ to_icrf.T * U_TO_M
    d = state[:, 3:6] @ to_icrf.T
    u = state[:, 6:9] @ to_icrf.T
    sun = anchor_positions(scene, [ORIGIN] * n, t_tdb)
    rot = look_at_rotation(d, u)
    return CameraTrack(np.arange(n) / rate, t_tdb, sun + pos, np.atleast_2d(quat_wxyz(rot)),
                       tuple([scene.node(ORIGIN).id] * n), pos)
