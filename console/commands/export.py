"""`domepilot export`: write planned flights for other planetarium software, or convert recordings.

``domepilot export SPEC --format openspace|gaiasky|csv|json --out FILE [--fps N] [--at TIME]
[--profile NAME] [--start NAVSTATE]``: plans SPEC (JSON, TOML or Lua-table path instructions)
with ``create_path``, samples it every ``1/fps`` s and writes an OpenSpace session recording
(ASCII 03.00), a Gaia Sky camera path (.gsc) or a camera track (CSV, or JSON with ``--format
json`` or a FILE ending in .json). The file is written through a temp file and a rename, so a
failed export leaves no half-written file.

A recording as INPUT (an OpenSpace ``.osrectxt`` / ``.osrec`` of any version, a Gaia Sky
``.gsc``, a domepilot ``.csv`` or ``.json`` track) is converted sample for sample, with the
frames converted (OpenSpace's Galactic world axes, Gaia Sky's axes and units, ICRF).

A SHOW file (TOML with cues) is flown cue after cue on the offline timeline of
``domepilot render`` (console.timeline): every stop that waits for GO is held for ``--hold-s``
seconds, and the track's simulation time follows the show's (time-lapse stops included).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from domepilot.console.commands._common import (
    add_scene_option,
    add_time_option,
    camera_start,
    check_fps,
    check_seconds,
    check_time_option,
    load_profile_option,
)
from domepilot.engine.scene import Scene

FORMATS = ("openspace", "gaiasky", "csv", "json")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("export", help="write planned flights as OpenSpace, Gaia Sky or CSV camera files",
                       description="Plans a path specification (or flies a show, cue after cue, "
                                   "as `domepilot render` does) and writes it as an OpenSpace session "
                                   "recording (ASCII 03.00), a Gaia Sky camera path (.gsc) or a "
                                   "CSV/JSON camera track.")
    p.add_argument("source", metavar="SHOW|SPEC|RECORDING",
                   help="path specification (.json/.toml/.lua), show file (.toml), or a recording to convert "
                        "(.osrectxt, .osrec, .gsc, or a .csv/.json camera track)")
    p.add_argument("--format", required=True, choices=FORMATS, help="output format")
    p.add_argument("--out", required=True, metavar="FILE", help="output file (written atomically)")
    p.add_argument("--fps", metavar="N", type=float, default=30.0, help="samples per second (default 30)")
    add_time_option(p)
    add_scene_option(p)
    p.add_argument("--profile", metavar="NAME", default=None,
                   help="display profile: a shipped name or a profile .toml (default: the show's, "
                        "or monitor for a SPEC)")
    p.add_argument("--hold-s", type=float, default=3.0,
                   help="SHOW: seconds each stop that waits for GO is held (default 3)")
    p.add_argument("--start", metavar="NAVSTATE", default=None,
                   help="where the camera starts: a .navstate, Lua-table or OpenSpace .profile file, "
                        "or a node id (its default view)")
    p.add_argument("--follow-rotation", action="store_true",
                   help="OpenSpace: store positions in the anchor's rotating frame (flag F)")
    p.set_defaults(func=run)


def _load_document(path: Path):
    """The parsed file (dict) for kind detection; errors name the file."""
    from domepilot.console.errors import ShowFileError  # here: keeps domepilot --help light
    from domepilot.engine.formats.text import read_utf8  # here: keeps domepilot --help light
    from domepilot.userfile import load_json, load_toml  # here: keeps domepilot --help light

    def error(where, message: str) -> ShowFileError:
        return ShowFileError(str(where), message)

    text = read_utf8(path, "a show or path specification file", error=error)
    return (load_toml if path.suffix.lower() == ".toml" else load_json)(text, path, error)


def _recording_input(path: Path) -> bool:
    """True when SOURCE is a recording to convert (by its name; a .json one by its content)."""
    suffix = path.suffix.lower()
    if suffix in (".osrectxt", ".osrec", ".gsc", ".csv"):
        return True
    if suffix == ".json" and path.is_file():
        # A camera track has "samples"; read with the bounded JSON reader (a hostile file is then
        # reported by the specification reader, which names the problem).
        from domepilot.userfile import load_json  # here: keeps domepilot --help light

        def not_a_track(where, message):
            return ValueError(message)

        try:
            doc = load_json(path.read_text(encoding="utf-8"), path, not_a_track)
        except (OSError, UnicodeDecodeError, ValueError):
            return False
        return isinstance(doc, dict) and "samples" in doc
    return False


def _is_show(doc) -> bool:
    return isinstance(doc, dict) and "Instructions" not in doc and any(k in doc for k in ("cue", "cues", "show"))


def build_track(source: str, scene, fps: float, profile: str | None = None, start=None,
                hold_s: float = 3.0):
    """The camera track to export for SOURCE and the scene it lives in.

    A path specification is planned in ``scene``; a show is flown in the scene at its own time.
    """
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light
    from domepilot.engine.formats import CameraTrack  # here: keeps domepilot --help light
    from domepilot.engine.path import create_path  # here: keeps domepilot --help light

    path = Path(source)
    if _recording_input(path):
        from domepilot.engine.formats.recorded_flight import read_any_track  # here: keeps domepilot --help light

        return read_any_track(path, scene), scene
    if not path.exists() and not path.suffix:
        from domepilot.console.show.parse import resolve_show  # here: keeps domepilot --help light

        path = resolve_show(source)   # a shipped show by name, as play and render take it
    doc = _load_document(path)
    if _is_show(doc):
        from domepilot.console.show import load_show, preflight  # here: keeps domepilot --help light
        from domepilot.console.timeline import show_frames  # here: keeps domepilot --help light

        if start is not None:
            raise ConsoleError(f"{path}: --start applies to a path specification; a show has its own start")
        show = load_show(str(path))
        show_profile = load_profile_option(profile, show.profile)
        show_scene = Scene.default(at=show.time) if show.time is not None else scene
        plans = preflight(show, show_scene, show_profile)
        frames = show_frames(show, show_scene, show_profile, fps, hold_s, plans=plans)
        t0 = frames[0].t_mono_s
        track = CameraTrack.from_poses([f.t_mono_s - t0 for f in frames], [f.t_tdb_s for f in frames],
                                       [f.pose for f in frames], show_scene)
        return track, show_scene
    flight = create_path(str(path), scene, start=start, profile=profile or "monitor")
    return CameraTrack.from_path(flight, fps), scene


def _write(args: argparse.Namespace, track, scene) -> Path:
    from domepilot.engine.formats import (  # here: keeps domepilot --help light
        write_camera_path,
        write_recording,
        write_track,
    )
    from domepilot.engine.formats.atomic import write_text_atomic  # here: keeps domepilot --help light
    from domepilot.engine.formats.csv_track import format_json  # here: keeps domepilot --help light

    if args.format == "openspace":
        return write_recording(track, args.out, scene, follow_rotation=args.follow_rotation)
    if args.format == "gaiasky":
        return write_camera_path(track, args.out, scene, fps=args.fps)
    if args.format == "json":
        return write_text_atomic(args.out, format_json(track, scene))
    return write_track(track, args.out, scene)


def run(args: argparse.Namespace) -> int:
    check_fps(args.fps)
    check_seconds(args.hold_s, "--hold-s")
    check_time_option(args.at)
    if args.profile:
        load_profile_option(args.profile)
    scene = Scene.default(at=args.at, scene_file=args.scene)
    track, scene = build_track(args.source, scene, args.fps, args.profile, camera_start(args.start, scene),
                               args.hold_s)
    out = _write(args, track, scene)
    print(f"domepilot export: wrote {len(track)} samples ({track.t_s[-1]:.2f} s) to {out}", file=sys.stderr)
    return 0
