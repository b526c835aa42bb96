"""`domepilot plan`: build the camera path for a path specification and print it.

Without ``--json``: a readable summary (segments, then the path report). With ``--json``: the
document of the interfaces (frame, time, profile, duration, segments, samples at ``--fps``
including the first and last instant of every segment, bodies, quality).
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
    check_time_option,
    load_profile_option,
    print_json,
)
from domepilot.engine.scene import Scene


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("plan", help="build and print the camera path for a path specification",
                       description="Builds the path for SPEC (JSON or TOML path instructions) and "
                                   "prints its segments and report, or with --json the full plan "
                                   "sampled at --fps.")
    p.add_argument("spec", metavar="SPEC", help="path specification file (.json or .toml)")
    add_time_option(p)
    add_scene_option(p)
    p.add_argument("--start", metavar="NAVSTATE", default=None,
                   help="where the camera starts: a .navstate, Lua-table or OpenSpace .profile file, "
                        "or a node id (its default view); "
                        "default: Earth from 10 radii on its day side")
    p.add_argument("--profile", metavar="NAME", default="monitor",
                   help="display profile: a shipped name or a profile .toml (default: monitor)")
    p.add_argument("--curve", metavar="TYPE", default=None,
                   help="curve type for instructions without a PathType (default: Comfort)")
    p.add_argument("--fps", metavar="N", type=float, default=30.0, help="samples per second for --json (default 30)")
    p.add_argument("--json", action="store_true", help="machine-readable output on stdout")
    p.add_argument("--allow-collision", action="store_true",
                   help="print a flight that enters a body and exit 0 (for studying the thesis curves); "
                        "without it such a flight exits 1")
    p.add_argument("--plot", metavar="FILE", default=None,
                   help="write a PNG picture of the path (views, speed, rotation, clearance) to FILE")
    p.set_defaults(func=run)


def _human(m: float) -> str:
    au, ly = 1.495978707e11, 9.4607304725808e15
    if m >= 0.1 * ly:
        return f"{m / ly:.3g} ly"
    if m >= 0.01 * au:
        return f"{m / au:.4g} au"
    if m >= 1e4:
        return f"{m / 1e3:,.0f} km"
    return f"{m:.4g} m"


def _plot_file(text: str) -> Path:
    """The file ``--plot`` writes: a name without a suffix gets ``.png`` (as matplotlib would
    add); a folder or a suffix matplotlib cannot write is an error naming the option."""
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light
    from domepilot.engine.optional import import_optional  # here: keeps domepilot --help light

    Figure = import_optional("matplotlib.figure", "plots", "--plot").Figure

    out = Path(text)
    if out.is_dir():
        raise ConsoleError(f"--plot {text}: is a folder; give a file name, e.g. {out / 'path.png'}")
    if not out.suffix:
        return out.with_name(out.name + ".png")
    kinds = Figure().canvas.get_supported_filetypes()
    if out.suffix.lower().lstrip(".") not in kinds:
        raise ConsoleError(f"--plot {text}: cannot write a {out.suffix} picture; use .png "
                           f"(or {', '.join('.' + k for k in sorted(kinds) if k != 'png')})")
    return out


def run(args: argparse.Namespace) -> int:
    from domepilot.engine.path import create_path  # here: keeps domepilot --help light

    check_fps(args.fps)
    check_time_option(args.at)
    load_profile_option(args.profile)
    plot = _plot_file(args.plot) if args.plot else None
    scene = Scene.default(at=args.at, scene_file=args.scene)
    path = create_path(args.spec, scene, start=camera_start(args.start, scene), profile=args.profile,
                       curve=args.curve, allow_collision=args.allow_collision)
    if plot is not None:
        from domepilot.engine.path.report_plot import plot_path_report  # here: keeps domepilot --help light

        written = plot_path_report(path, args.profile, plot)
        print(f"domepilot plan: wrote the picture to {written}", file=sys.stderr)
    if args.json:
        doc = path.to_json(args.fps)
        print_json(doc)
        return _collision_status(doc["quality"], args.allow_collision)
    print(f"Plan {args.spec} at {path.scene.time_iso}, profile {path.profile}: "
          f"{len(path.segments)} segment(s), {path.duration:.2f} s, {_human(path.length_m)}")
    if path.start_jump:
        print(f"  starts with a jump to the StartState at {path.segments[0].start.node_id}")
    print(f"  {'#':>2} {'curve':<16} {'target':<16} {'start s':>8} {'dur s':>7} {'length':>12}  stop")
    for seg in path.segments:
        stop = seg.stop.kind.value
        if stop == "duration":
            stop += f" {seg.stop.duration_s:g} s"
        if seg.stop.behavior:
            stop += f" ({seg.stop.behavior})"
        print(f"  {seg.index:>2} {seg.curve:<16} {seg.target:<16} {seg.start_time_s:>8.2f} "
              f"{seg.duration_s:>7.2f} {_human(seg.length_m):>12}  {stop}")
    q = path.quality()
    print("Report:")
    print(f"  collisions {q['collisions']}{' (' + ', '.join(q['collision_bodies']) + ')' if q['collisions'] else ''}; "
          f"min clearance {_human(q['min_clearance_m'])} ({q['min_clearance_body']})")
    print(f"  view direction: max {q['max_angular_speed_deg_s']:.2f} deg/s, "
          f"max {q['max_angular_accel_deg_s2']:.2f} deg/s^2; max roll {q['max_roll_deg']:.3g} deg, "
          f"max roll rate {q['max_roll_rate_deg_s']:.3g} deg/s; image spin max {q['max_spin_deg_s']:.2f} deg/s")
    print(f"  max speed {_human(q['max_speed_m_s'])}/s; target in the {q['target_cone_deg']:g}-degree cone "
          f"{q['target_in_view_s']:.1f} s of {path.duration:.1f} s (start node or target "
          f"{q['start_or_target_in_view_s']:.1f} s)")
    return _collision_status(q, args.allow_collision)


def _collision_status(q: dict, allowed: bool) -> int:
    """1 (and a line on stderr) when the printed flight enters a body, unless ``allowed``."""
    if not q["collisions"]:
        return 0
    bodies = ", ".join(q["collision_bodies"])
    if allowed:
        print(f"domepilot plan: the flight enters {bodies} (allowed by --allow-collision)", file=sys.stderr)
        return 0
    print(f"domepilot plan: the flight enters {bodies}; choose another curve or start "
          f"(--allow-collision prints it with exit status 0)", file=sys.stderr)
    return 1
