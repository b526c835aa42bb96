"""`domepilot testpattern PROFILE [--output OUT]`: the projector alignment picture for a profile.

PROFILE is a shipped display profile name or a profile .toml file; it must be a fisheye (dome)
profile. The picture (engine/render/testpattern.py) honours the profile's projector frame: the
frame size, the circle's size and place, the turn of the front and the mirrors (docs/projector.md).
OUT: ``window`` (borderless fullscreen on the first screen), ``window:N`` (screen N) or
``window:WxH`` (a desktop window): the picture pixel for pixel on the projector, until the window
is closed, Esc or Q is pressed in it, or ``--seconds`` have passed (console/output/still.py);
a ``.png`` file, or an existing folder (``testpattern-NAME.png`` in it); default
``testpattern-NAME.png`` in the current folder. The file is written whole or not at all.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from domepilot.console.commands._common import load_profile_option


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("testpattern", help="the projector alignment picture for a display profile",
                       description="Draw the alignment picture for a fisheye display profile: the dome "
                                   "circle, altitude rings every 10 degrees, azimuth spokes with the "
                                   "front in red, the zenith, colour and grey bars, the resolution and "
                                   "the profile's name, placed in the profile's projector frame.")
    p.add_argument("profile", metavar="PROFILE", help="display profile: shipped name or .toml file")
    p.add_argument("--output", metavar="OUT", default=None,
                   help="window (fullscreen, first screen), window:N (screen N), window:WxH, a .png file "
                        "or an existing folder (default: testpattern-NAME.png here)")
    p.add_argument("--seconds", type=float, default=None, metavar="S",
                   help="window: close after S seconds (default: when closed, Esc or Q)")
    # Saves the X screen once the picture is up (tests, pictures for the docs).
    p.add_argument("--screenshot", metavar="FILE", default=None, help=argparse.SUPPRESS)
    p.add_argument("--size", type=int, default=None, metavar="PX",
                   help="the circle's diameter (px; the frame scales with it; default: the profile's)")
    p.set_defaults(func=run)


def output_path(out: str | None, profile_name: str) -> Path:
    """The PNG file to write for ``--output`` (checked before anything is drawn)."""
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light

    default_name = f"testpattern-{Path(profile_name).name}.png"
    if out is None:
        return Path(default_name)
    if out.startswith("stream:") or out.lower().endswith(".mp4"):
        raise ConsoleError(f"--output {out}: the test pattern is a still picture: give window, "
                           "window:N, window:WxH, a .png file or a folder")
    path = Path(out)
    if path.is_dir():
        return path / default_name
    if path.suffix.lower() != ".png":
        raise ConsoleError(f"--output {out}: give a .png file or an existing folder")
    if not path.parent.is_dir():
        raise ConsoleError(f"--output {out}: the folder {path.parent} does not exist")
    return path


def run(args: argparse.Namespace) -> int:
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light
    from domepilot.engine.render import RenderSettings  # here: keeps domepilot --help light
    from domepilot.engine.render.testpattern import alignment_picture_for  # here: keeps domepilot --help light

    profile = load_profile_option(args.profile, option="PROFILE")
    if profile.projection != "fisheye":
        raise ConsoleError(f"PROFILE {args.profile}: the test pattern is for a dome (fisheye) profile; "
                           f"{profile.name!r} has projection {profile.projection!r}")
    if args.size is not None and not 16 <= args.size <= 16384:
        raise ConsoleError(f"--size: must be 16..16384 px, got {args.size}")
    window = None
    if args.output is not None and (args.output == "window" or args.output.startswith("window:")):
        from domepilot.console.output import display_available, parse_output  # here: keeps domepilot --help light

        window = parse_output(args.output, "--output")
        if not display_available():
            raise ConsoleError(f"--output {args.output}: no display to open it on ($DISPLAY and "
                               "$WAYLAND_DISPLAY are not set)")
    if args.seconds is not None and not (math.isfinite(args.seconds) and args.seconds > 0):
        raise ConsoleError(f"--seconds: must be a positive number of seconds, got {args.seconds:g}")
    path = None if window is not None else output_path(args.output, profile.name)
    overrides = {"size_px": args.size} if args.size else {}
    settings = RenderSettings.from_profile(profile, **overrides)
    image = alignment_picture_for(settings, profile.name)
    height, width = image.shape[:2]
    if window is not None:
        from domepilot.console.output.still import show_still  # here: keeps domepilot --help light

        # A window that cannot open is an OutputError (exit 1): the display, not the input.
        why = show_still(window, image, title=f"domepilot testpattern: {profile.name}",
                         seconds=args.seconds, screenshot=args.screenshot, say=_say)
        _say(f"{profile.name}: {width} x {height} px on {window.label}, ended ({why})")
        return 0
    return _write_png(path or output_path(args.output, profile.name), image, profile.name)


def _write_png(path: Path, image, name: str) -> int:
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light
    from domepilot.engine.render._encoder import encode  # here: keeps domepilot --help light

    height, width = image.shape[:2]
    try:
        encode(str(path), "png", height, width, image.tobytes())
    except OSError as exc:
        Path(f"{path}.part").unlink(missing_ok=True)    # nothing half-written stays behind
        raise ConsoleError(f"--output {path}: cannot write ({exc.strerror or exc})") from None
    _say(f"{name}: {width} x {height} px -> {path}")
    return 0


def _say(text: str) -> None:
    print(f"domepilot testpattern: {text}", file=sys.stderr, flush=True)
