"""`domepilot rehearse SHOW`: laptop rehearsal in a preview window, the keyboard as the button box.

The window is the output layer's live window (the same GL path as ``play --output window:WxH``):
the renderer's frames (the dome fisheye as it will look, or a monitor view) with the status panel
beside them. Keys: Space/PageDown GO, P pause toggle, S skip, B blackout, Backspace/PageUp back,
Esc twice within 2 s stop, 1-9 jump to a cue, R rehearse the cue again, Shift+1/2/4 time speed,
Q quit; mouse drag orbits the camera during a hold. Controllers given with ``--controller`` work
too. ``--script FILE --screenshot OUT --exit-after-s S`` runs it unattended (tests, README
pictures); ``--fast`` runs it on a virtual clock, frame for frame as ``render`` draws.
See docs/rehearsal.md.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from domepilot.console.commands._common import load_profile_option
from domepilot.engine.scene import Scene


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("rehearse", help="laptop rehearsal: preview window, keyboard as the button box",
                       description="Rehearse a show in a preview window: the dome as it will look "
                                   "(or a monitor view), a status panel, the keyboard as the button "
                                   "box, controllers too.")
    p.add_argument("show", metavar="SHOW", help="show file, or the name of a shipped show")
    p.add_argument("--profile", metavar="NAME", default=None,
                   help="display profile (shipped name or .toml file; default: the show's)")
    p.add_argument("--view", choices=("dome", "monitor"), default=None,
                   help="dome fisheye or monitor (perspective) view (default: after the profile)")
    p.add_argument("--size", type=int, default=None, metavar="PX",
                   help="view size: dome diameter or monitor width, px (default 512 dome, 640 monitor)")
    p.add_argument("--controller", metavar="URL", action="append", default=[],
                   help="also take commands from this controller (repeatable; see docs/devices.md)")
    p.add_argument("--speed", type=int, choices=(1, 2, 4), default=1,
                   help="run the show clock at 1x, 2x or 4x real time")
    p.add_argument("--cue", type=int, default=None, metavar="N",
                   help="start at cue N (1-based): its flight starts from where cue N-1 ends")
    p.add_argument("--fps", type=float, default=None, help="frame rate (default: the profile's, at most 30)")
    p.add_argument("--script", metavar="FILE", default=None,
                   help="TOML file of scripted key presses, commands and drags ([[step]] at_s = ...)")
    p.add_argument("--screenshot", metavar="[N:]FILE", action="append", default=[],
                   help="save the window to FILE (PNG) when the rehearsal ends, or after frame N "
                        "(repeatable)")
    p.add_argument("--fast", action="store_true",
                   help="virtual clock: 1/fps s of show time per frame, as fast as it draws "
                        "(script times and --exit-after-s on that clock; tests, pictures)")
    p.add_argument("--no-vsync", action="store_true", help="do not wait for the display's refresh")
    p.add_argument("--exit-after-s", type=float, default=None, metavar="S",
                   help="end the rehearsal after S seconds of real time")
    p.add_argument("--status", metavar="FILE", default=None,
                   help="keep a JSON status file (state, cues, time left, comfort) up to date")
    p.add_argument("--events", metavar="FILE", default=None, help="JSON-lines event log")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light
    from domepilot.console.output import display_available  # here: keeps domepilot --help light
    from domepilot.console.rehearse import RehearsalOptions, load_script, rehearse  # here: keeps domepilot --help light
    from domepilot.console.show import load_show, preflight  # here: keeps domepilot --help light
    from domepilot.devices.registry import check_url  # here: keeps domepilot --help light

    if args.size is not None and not 64 <= args.size <= 4096:
        raise ConsoleError(f"--size must be 64 to 4096 px, got {args.size}")
    if args.fps is not None and not 1 <= args.fps <= 120:
        raise ConsoleError(f"--fps must be 1 to 120, got {args.fps}")
    if args.exit_after_s is not None and not args.exit_after_s > 0:
        raise ConsoleError(f"--exit-after-s must be positive, got {args.exit_after_s}")
    screenshot, captures = _screenshots(args.screenshot)
    for name, value in (*(("--screenshot", str(p)) for p in [screenshot, *captures.values()] if p),
                        ("--status", args.status), ("--events", args.events)):
        if value is not None and not Path(value).resolve().parent.is_dir():
            raise ConsoleError(f"{name} {value}: the folder {Path(value).resolve().parent} does not exist")
        if value is not None and Path(value).is_dir():
            raise ConsoleError(f"{name} {value}: is a folder; give a file name")
    for url in args.controller:
        check_url(url)
    script = load_script(args.script) if args.script else []
    show = load_show(args.show)
    if args.cue is not None and not 1 <= args.cue <= len(show.cues):
        raise ConsoleError(f"--cue {args.cue}: {show.file} has cues 1 to {len(show.cues)}")
    profile = load_profile_option(args.profile, show.profile)
    scene = Scene.default(at=show.time)
    plans = preflight(show, scene, profile)  # a broken show exits 2 before the window opens
    if not display_available():
        raise ConsoleError("rehearse needs a desktop session ($DISPLAY and $WAYLAND_DISPLAY are not "
                           "set), or a virtual one: xvfb-run domepilot rehearse ...")
    view = args.view or ("dome" if profile.projection == "fisheye" else "monitor")
    options = RehearsalOptions(
        view=view, size_px=args.size or (512 if view == "dome" else 640), speed=float(args.speed),
        cue=args.cue, fps=float(args.fps or min(float(profile.fps), 30.0)),
        controllers=list(args.controller), script=script,
        screenshot=screenshot, captures=captures, fast=args.fast, vsync=not args.no_vsync,
        exit_after_s=args.exit_after_s, status_path=Path(args.status) if args.status else None,
        events_path=Path(args.events) if args.events else None)
    return rehearse(show, scene, profile, options, plans=plans)


def _screenshots(texts: list[str]) -> tuple[Path | None, dict[int, Path]]:
    """``--screenshot FILE`` (at the end, at most one) and ``--screenshot N:FILE`` (after frame N)."""
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light

    end: Path | None = None
    at: dict[int, Path] = {}
    for text in texts:
        index, sep, path = text.partition(":")
        if sep and index.isdigit():
            if not path:
                raise ConsoleError(f"--screenshot {text}: expected N:FILE (frame number, PNG file)")
            at[int(index)] = Path(path)
        elif end is not None:
            raise ConsoleError(f"--screenshot {text}: one end-of-rehearsal screenshot at most "
                               f"(also {end}); give N:FILE for a frame")
        else:
            end = Path(text)
    return end, at
