"""Plain camera tracks: CSV (one row per sample) and JSON (the ``plan --json`` sample shape).

CSV layout: comment lines starting with ``#`` state the frame and units, then one header row
with exactly these columns, then one row per sample::

    # domepilot camera track
    # frame: ICRF axes, origin at the solar-system barycentre; units: m, s
    # t_s: seconds since the start; sim_time_tdb_s: J2000 TDB seconds; sim_time_utc: ISO-8601
    # rotation: quaternion w,x,y,z taking camera axes to world (camera looks along -Z, +Y up)
    # offset: camera position relative to the anchor node's centre (ICRF axes, m)
    t_s,sim_time_tdb_s,sim_time_utc,position_x_m,...,anchor,offset_x_m,offset_y_m,offset_z_m

JSON: ``{"frame": "ICRF", "units": "m", "time": ISO, "samples": [{"t", "time_tdb_s",
"position", "forward", "up", "rotation", "anchor", "offset"}]}``. Numbers use the shortest
round-trip form, so reading gives back exactly what was written.
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from domepilot.engine.formats.atomic import write_text_atomic
from domepilot.engine.formats.errors import FormatError
from domepilot.engine.formats.text import finite_float, read_text_file
from domepilot.engine.formats.track import CameraTrack
from domepilot.engine.timeutil import to_iso
from domepilot.userfile import load_json

if TYPE_CHECKING:
    from domepilot.engine.scene import Scene

COLUMNS = ("t_s", "sim_time_tdb_s", "sim_time_utc",
           "position_x_m", "position_y_m", "position_z_m",
           "forward_x", "forward_y", "forward_z", "up_x", "up_y", "up_z",
           "rotation_w", "rotation_x", "rotation_y", "rotation_z",
           "anchor", "offset_x_m", "offset_y_m", "offset_z_m")
COMMENTS = (
    "domepilot camera track",
    "frame: ICRF axes, origin at the solar-system barycentre; units: m, s",
    "t_s: seconds since the start; sim_time_tdb_s: J2000 TDB seconds; sim_time_utc: ISO-8601",
    "rotation: quaternion w,x,y,z taking camera axes to world (camera looks along -Z, +Y up)",
    "offset: camera position relative to the anchor node's centre (ICRF axes, m)",
)


def _iso_cache() -> Callable[[float], str]:
    cache: dict[float, str] = {}

    def iso(t: float) -> str:
        if t not in cache:
            cache[t] = to_iso(t)
        return cache[t]
    return iso


def format_csv(track: CameraTrack, scene: Scene) -> str:
    """The CSV text for ``track``."""
    off = track.anchor_offsets(scene)
    fwd, up = track.forward, track.up
    iso = _iso_cache()
    buf = io.StringIO()
    for c in COMMENTS:
        buf.write(f"# {c}\n")
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(COLUMNS)
    for i in range(len(track)):
        nums = [*track.position_m[i], *fwd[i], *up[i], *track.rotation_wxyz[i]]
        w.writerow([repr(float(track.t_s[i])), repr(float(track.t_tdb_s[i])), iso(float(track.t_tdb_s[i])),
                    *(repr(float(x)) for x in nums), track.anchor[i], *(repr(float(x)) for x in off[i])])
    return buf.getvalue()


def format_json(track: CameraTrack, scene: Scene) -> str:
    """The JSON text for ``track``."""
    off = track.anchor_offsets(scene)
    fwd, up = track.forward, track.up
    samples = [{"t": float(track.t_s[i]), "time_tdb_s": float(track.t_tdb_s[i]),
                "position": [float(x) for x in track.position_m[i]],
                "forward": [float(x) for x in fwd[i]], "up": [float(x) for x in up[i]],
                "rotation": [float(x) for x in track.rotation_wxyz[i]],
                "anchor": track.anchor[i], "offset": [float(x) for x in off[i]]} for i in range(len(track))]
    doc = {"frame": "ICRF", "units": "m",
           "time": to_iso(float(track.t_tdb_s[0])) if len(track) else None, "samples": samples}
    return json.dumps(doc, indent=1) + "\n"


def write_track(track: CameraTrack, path: str | Path, scene: Scene) -> Path:
    """Write ``track`` as CSV, or JSON when ``path`` ends in ``.json``, atomically."""
    p = Path(path)
    text = format_json(track, scene) if p.suffix.lower() == ".json" else format_csv(track, scene)
    return write_text_atomic(p, text)


# -- reading ------------------------------------------------------------------------------------


def parse_csv(text: str, source: str = "track.csv") -> CameraTrack:
    """A track from CSV text in the layout above; errors name the line and the column."""
    lines = text.splitlines()
    header_at = None
    for number, line in enumerate(lines, start=1):
        if line.strip() and not line.lstrip().startswith("#"):
            header_at = number
            break
    if header_at is None:
        raise FormatError(f"{source}: no header row (expected: {','.join(COLUMNS)})")
    header = next(csv.reader([lines[header_at - 1]]))
    if tuple(h.strip() for h in header) != COLUMNS:
        missing = [c for c in COLUMNS if c not in header]
        detail = f"missing {', '.join(missing)}" if missing else "columns in another order or extra columns"
        raise FormatError(f"{source}:{header_at}: header row does not match the camera-track layout ({detail}); "
                          f"expected: {','.join(COLUMNS)}")
    t, sim, pos, q, anchors, off = [], [], [], [], [], []
    for number in range(header_at + 1, len(lines) + 1):
        line = lines[number - 1]
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        row = next(csv.reader([line]))
        where = f"{source}:{number}"
        if len(row) != len(COLUMNS):
            raise FormatError(f"{where}: expected {len(COLUMNS)} fields, got {len(row)}")
        v = dict(zip(COLUMNS, row))
        t.append(finite_float(v["t_s"], where, "t_s"))
        sim.append(finite_float(v["sim_time_tdb_s"], where, "sim_time_tdb_s"))
        pos.append([finite_float(v[f"position_{a}_m"], where, f"position_{a}_m") for a in "xyz"])
        q.append([finite_float(v[f"rotation_{a}"], where, f"rotation_{a}") for a in "wxyz"])
        if not v["anchor"].strip():
            raise FormatError(f"{where}: anchor is empty")
        anchors.append(v["anchor"].strip())
        off.append([finite_float(v[f"offset_{a}_m"], where, f"offset_{a}_m") for a in "xyz"])
        if np.linalg.norm(q[-1]) == 0:
            raise FormatError(f"{where}: the rotation quaternion is zero")
    if not t:
        raise FormatError(f"{source}: no samples after the header row")
    return CameraTrack(np.array(t), np.array(sim), np.array(pos), np.array(q), tuple(anchors), np.array(off))


def parse_json(text: str, source: str = "track.json") -> CameraTrack:
    """A track from the JSON form above."""
    doc = load_json(text, source, lambda f, m: FormatError(f"{f}: {m}"))
    if not isinstance(doc, dict) or not isinstance(doc.get("samples"), list):
        raise FormatError(f"{source}: expected an object with a 'samples' list")
    if doc.get("frame", "ICRF") != "ICRF" or doc.get("units", "m") != "m":
        raise FormatError(f"{source}: frame must be 'ICRF' and units 'm', "
                          f"got {doc.get('frame')!r}, {doc.get('units')!r}")
    t, sim, pos, q, anchors, off = [], [], [], [], [], []
    for i, s in enumerate(doc["samples"]):
        where = f"{source}: samples[{i}]"
        try:
            t.append(float(s["t"]))
            sim.append(float(s["time_tdb_s"]))
            pos.append([float(x) for x in s["position"]])
            q.append([float(x) for x in s["rotation"]])
            anchors.append(str(s["anchor"]))
            off.append([float(x) for x in s["offset"]] if s.get("offset") is not None else None)
        except KeyError as exc:
            raise FormatError(f"{where}: missing key {exc.args[0]!r}") from None
        except (TypeError, ValueError) as exc:
            raise FormatError(f"{where}: {exc}") from None
    if not t:
        raise FormatError(f"{source}: no samples")
    offsets = None if any(o is None for o in off) else np.array(off)
    return CameraTrack(np.array(t), np.array(sim), np.array(pos), np.array(q), tuple(anchors), offsets)


def read_track(path: str | Path) -> CameraTrack:
    """Read a CSV or JSON (by suffix) camera track."""
    p, text = read_text_file(path)
    return parse_json(text, str(p)) if p.suffix.lower() == ".json" else parse_csv(text, str(p))
