"""`domepilot play SHOW`: run a show, commands from the attached controllers.

SHOW is a show file or the name of a shipped show (``shows/NAME.toml``). The show is validated
and every flight preflighted before anything plays (a broken show exits 2). The picture goes to
the ``--output`` outputs (console.output): ``window`` (fullscreen on the first screen, the
default where a display exists), ``window:N``, ``window:WxH``, a folder, ``FILE.mp4``,
``stream:URL``; repeatable. With no display and no ``--output`` the command refuses (exit 2)
rather than play to nothing; ``--headless`` plays with no picture at all. Paced in real time
(each frame drawn for the instant it is shown, late frames dropped); ``--clock virtual``
(``--fast``) runs as fast as the machine allows, waiting in real time only where the show waits
for the operator; for tests, demos and offline renders. ``--render DIR`` is ``--output DIR``.
The terminal shows the operator's view (console.operator): the cue list, times, controllers
and frame rate, redrawn live on a terminal, a status line every 10 s otherwise.
"""

from __future__ import annotations

import argparse
import sys
import time

from domepilot.console.commands._common import check_fps, load_profile_option
from domepilot.engine.scene import Scene


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("play", help="run a show (the main job)",
                       description="Run a show: cues of flights and stops, played from button boxes "
                                   "(GO / PAUSE / CONTINUE).")
    p.add_argument("show", metavar="SHOW", help="show file, or the name of a shipped show")
    p.add_argument("--profile", metavar="NAME", default=None,
                   help="display profile (shipped name or .toml file; default: the show's)")
    p.add_argument("--controller", metavar="URL", action="append", default=[],
                   help="controller URL (repeatable): serial:///dev/ttyUSB0, hid://VID:PID, can://..., "
                        "keyboard://, script://FILE (default: keyboard:// on a terminal)")
    p.add_argument("--output", metavar="OUT", action="append", default=[],
                   help="where the picture goes (repeatable): window (fullscreen, first screen), "
                        "window:N (screen N), window:WxH (desktop window), DIR (numbered PNG frames), "
                        "FILE.mp4, stream:URL (udp://HOST:PORT, srt://...); default: window where a "
                        "display exists")
    p.add_argument("--headless", action="store_true", help="no picture at all (runner and controllers only)")
    p.add_argument("--render", metavar="DIR", default=None, help="the same as --output DIR")
    p.add_argument("--events", metavar="FILE", default=None, help="JSON-lines event log")
    p.add_argument("--clock", choices=("real", "virtual"), default="real",
                   help="real: paced in real time (default); virtual: as fast as possible")
    p.add_argument("--fast", action="store_const", const="virtual", dest="clock", help=argparse.SUPPRESS)
    p.add_argument("--fps", type=float, default=None, help="frame rate (default: the profile's)")
    p.add_argument("--size", type=int, default=None, metavar="PX",
                   help="picture size: domemaster side or perspective width (default: the profile's)")
    p.add_argument("--no-vsync", action="store_true", help="do not wait for the display's refresh")
    p.add_argument("--max-seconds", type=float, default=None, help=argparse.SUPPRESS)
    # Saves the X screen right after frame N is shown (tests, pictures for the docs).
    p.add_argument("--screenshot", metavar="N:FILE", action="append", default=[], help=argparse.SUPPRESS)
    p.set_defaults(func=run)


def _say(text: str) -> None:
    print(f"domepilot play: {text}", file=sys.stderr, flush=True)


def run(args: argparse.Namespace) -> int:
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light
    from domepilot.console.playback import play_loop  # here: keeps domepilot --help light
    from domepilot.console.runner import EventLog, ShowRunner, VirtualClock  # here: keeps domepilot --help light
    from domepilot.console.show import load_show, preflight  # here: keeps domepilot --help light
    from domepilot.devices.registry import check_url  # here: keeps domepilot --help light

    # The options first: a typo is reported at once, not after every flight has been planned.
    check_fps(args.fps)
    if args.size is not None and args.size < 16:
        raise ConsoleError(f"--size: must be at least 16 px, got {args.size}")
    specs = _output_specs(args)
    captures = _captures(args.screenshot)
    for url in args.controller:
        check_url(url)
    show = load_show(args.show)
    profile = load_profile_option(args.profile, show.profile)
    scene = Scene.default(at=show.time)
    plans = preflight(show, scene, profile)
    urls = list(args.controller)
    if not urls:
        if not sys.stdin.isatty():
            raise ConsoleError("no controller: give --controller URL (serial://, hid://, can://, "
                               "script://FILE), or run on a terminal for keyboard://")
        urls = ["keyboard://"]
    fps = float(args.fps or profile.fps)
    virtual = args.clock == "virtual"
    clock = VirtualClock(time.monotonic()) if virtual else time.monotonic
    _say(f"{show.title!r}: {len(show.cues)} cues, planned flights "
         f"{sum(p.duration_s for p in plans):.1f} s, profile {profile.name}, "
         f"{'virtual' if virtual else 'real-time'} clock at {fps:g} fps")

    from domepilot.devices import CommandStream  # here: keeps domepilot --help light

    events = EventLog(args.events)
    stream = runner = layer = view = None
    try:
        stream = CommandStream(urls, go_lockout_s=show.go_lockout_s, clock=clock)
        stream.set_cue_names([cue.name for cue in show.cues])  # key screens show them
        # The preflight's flights are flown where the camera starts as planned; other flights
        # are planned ahead while the camera rests, so GO rarely waits for the planner.
        runner = ShowRunner(show, scene, profile, clock=clock, events=events, plans=plans,
                            plan_ahead=True)

        def on_event(record: dict) -> None:
            if record["event"] == "state":
                _say(f"{record['to']:<9} cue {record.get('cue', 0) + 1} {record.get('cue_name', '')!r}"
                     f" ({record.get('reason', '')})")
            elif record["event"] in ("ignored", "rejected", "note", "notice", "unmapped", "confirm"):
                _say(f"{record['event']}: {record.get('reason', '')}")
            elif record["event"] == "output":
                extra = record.get("reason") or record.get("gl_renderer") or record.get("where") or ""
                _say(f"output {record['output']} {record['status']}" + (f": {extra}" if extra else ""))
            elif record["event"] == "frames":
                _say(f"{record['late']} late, {record['dropped']} dropped frames in the last second "
                     f"(worst {record['max_late_ms']:.0f} ms late)")

        events.subscribe(on_event)
        output = None
        if specs:
            from domepilot.console.output import OutputLayer, RunnerOutput  # here: keeps domepilot --help light
            from domepilot.engine.render import output_settings  # here: keeps domepilot --help light

            layer = OutputLayer(specs, output_settings(profile, size_px=args.size), fps=fps,
                                events=events, clock=clock, title=f"domepilot: {show.title}",
                                vsync=not args.no_vsync).open()
            output = RunnerOutput(layer, scene, captures)

        from domepilot.console.operator import EscapeGuard, start_operator_view  # here: keeps domepilot --help light

        # Esc is STOP, but only on a second press within 2 s (a reflex or a clicker's Esc
        # does not end the show); X stops at once.
        guard = EscapeGuard(clock, events)
        view = start_operator_view(show, runner, stream, events, plans=plans, profile=profile, fps=fps,
                                   virtual=virtual, say=_say, guard=guard)
        result = play_loop(runner, stream, clock, fps=fps, virtual=virtual, events=events,
                           output=output, on_frame=view.frame, max_seconds=args.max_seconds,
                           guard=guard)
        frames = f"{result.frames} frames" + (f" ({result.late} late, {result.dropped} dropped)"
                                              if not virtual else "")
        if result.status == 0:
            _say(f"finished after {result.show_time_s:.1f} s of show time, {frames}")
        else:
            _say(f"stopped after --max-seconds {args.max_seconds:g} in state {result.final_state}, {frames}")
        return result.status
    finally:
        if view is not None:
            view.close()
        if runner is not None:
            runner.close()
        if stream is not None:
            stream.close()
        if layer is not None:
            layer.close()
        events.close()


def _output_specs(args: argparse.Namespace) -> list:
    """The outputs of this run: --output (and --render), else a window where a display exists."""
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light
    from domepilot.console.output import display_available, parse_outputs  # here: keeps domepilot --help light

    texts = list(args.output) + ([args.render] if args.render else [])
    if args.headless:
        if texts:
            raise ConsoleError(f"--headless means no picture at all; it cannot go with --output "
                               f"{texts[0]} (leave out --headless to keep the outputs)")
        return []
    if not texts:
        if not display_available():
            raise ConsoleError("no display to show the live picture on ($DISPLAY and $WAYLAND_DISPLAY "
                               "are not set): run play in the dome PC's desktop session, or give "
                               "--output FILE.mp4, --output stream:URL or --output DIR, or "
                               "--headless for no picture at all")
        texts = ["window"]
    specs = parse_outputs(texts, "--output")
    if any(s.kind == "window" for s in specs) and not display_available():
        raise ConsoleError("--output window: no display to open it on ($DISPLAY and $WAYLAND_DISPLAY "
                           "are not set)")
    return specs


def _captures(texts: list[str]) -> dict[int, str]:
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light

    out: dict[int, str] = {}
    for text in texts:
        index, sep, path = text.partition(":")
        if not sep or not index.isdigit() or not path:
            raise ConsoleError(f"--screenshot {text}: expected N:FILE (frame number, PNG file)")
        out[int(index)] = path
    return out
