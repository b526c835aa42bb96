"""`domepilot exhibit SCHEDULE`: run shows on a schedule, unattended, recovering from faults.

``--print-unit`` / ``--install-unit`` write the systemd unit for this install instead.
See docs/exhibit.md.
"""

from __future__ import annotations

import argparse
import datetime as dt
import logging
import math
import os
import signal
import sys
from pathlib import Path

from domepilot.console.commands._common import check_fps, check_range, load_profile_option
from domepilot.engine.profile import load_profile
from domepilot.limits import MAX_IMAGE_PX, MAX_PORT, MAX_SPEED, MIN_PORT


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the ``exhibit`` sub-command."""
    p = subparsers.add_parser(
        "exhibit", help="unattended exhibit: runs shows on a schedule, recovers from faults",
        description="Run the shows of a schedule file (TOML) unattended: idle behaviour between "
                    "shows, quiet hours, restart of failed parts, resume after a crash, operator "
                    "take-over from a controller, systemd notify/watchdog, health file and "
                    "endpoint. See docs/exhibit.md.")
    p.add_argument("schedule", metavar="SCHEDULE", nargs="?",
                   help="schedule file (TOML; required, --print-unit and --install-unit too)")
    p.add_argument("--state-dir", metavar="DIR", default=None,
                   help="resume state and health.json (default: $STATE_DIRECTORY or "
                        "./exhibit-state)")
    p.add_argument("--health-port", metavar="N", type=int, default=None,
                   help="serve the health JSON on http://127.0.0.1:N/health")
    p.add_argument("--log", metavar="FILE", default=None,
                   help="log file, rotated at 5 MB, 7 kept (default: stderr)")
    p.add_argument("--controller", metavar="URL", action="append", default=[],
                   help="controller for operator take-over (repeatable); absent ones are retried")
    p.add_argument("--mapping", metavar="FILE|NAME", default=None, help="controller mapping")
    p.add_argument("--until", metavar="TIME", default=None,
                   help="stop at this time (ISO-8601; without a zone: the schedule's local time)")
    p.add_argument("--clock", choices=("real", "virtual"), default="real",
                   help="virtual: accelerated time, for trying a schedule")
    p.add_argument("--speed", type=float, default=60.0, help="virtual clock speed (x real time)")
    p.add_argument("--start", metavar="TIME", default=None,
                   help="virtual clock start (ISO-8601; default now)")
    p.add_argument("--dry-run", action="store_true",
                   help="play each show as a timeline only (no runner, no rendering)")
    p.add_argument("--profile", metavar="NAME", default=None,
                   help="display profile for every show and the renderer (shipped name or "
                        ".toml file; default: each show's own)")
    p.add_argument("--output", metavar="OUT", action="append", default=[],
                   help="where the picture goes (repeatable): window (fullscreen on the first screen), "
                        "window:N, window:WxH, DIR, FILE.mp4, stream:URL; without --output and "
                        "--render the exhibit runs headless, without GL")
    p.add_argument("--render", metavar="DIR", default=None,
                   help="numbered frames (domemaster or perspective, after the profile) to DIR")
    p.add_argument("--fps", type=float, default=None,
                   help="output frame rate (default: the profile's)")
    p.add_argument("--size", type=int, default=None, metavar="PX",
                   help="picture size: domemaster side or perspective width (default: the profile's)")
    p.add_argument("--print-unit", action="store_true", help="print the systemd unit and exit")
    p.add_argument("--install-unit", action="store_true",
                   help="write the systemd unit (needs root) and print the next steps")
    p.add_argument("--unit-path", default="/etc/systemd/system/domepilot-exhibit.service",
                   help="where --install-unit writes")
    p.add_argument("--user", default="domepilot", help="service user for the unit")
    p.set_defaults(func=run)


def _parse_time(text: str, tz: dt.tzinfo, what: str) -> dt.datetime:
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light

    try:
        t = dt.datetime.fromisoformat(text.strip().replace("Z", "+00:00"))
    except ValueError:
        raise ConsoleError(f"{what}: expected an ISO-8601 time such as 2026-12-14T18:00 or "
                           f"2026-12-14T17:00:00Z, got {text!r}") from None
    if t.tzinfo is None:
        from domepilot.console.exhibit.calendar import local_to_utc  # here: keeps domepilot --help light

        return local_to_utc(t, tz)  # type: ignore[arg-type]
    return t.astimezone(dt.UTC)


def run(args: argparse.Namespace) -> int:
    """Run the exhibit (or write its unit); returns the exit status."""
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light
    from domepilot.devices.registry import check_url  # here: keeps domepilot --help light

    if not args.schedule:
        raise ConsoleError("a SCHEDULE file is required, e.g. domepilot exhibit "
                           "shows/schedules/museum_day.toml")
    from domepilot.console.exhibit.schedule import (  # here: keeps domepilot --help light
        load_schedule,
        verify_show_files,
    )

    schedule = load_schedule(args.schedule)
    if args.print_unit or args.install_unit:
        return _unit(args)
    check_fps(args.fps)
    check_range(args.size, "--size", 16, MAX_IMAGE_PX, " px")
    if args.clock == "virtual" and not (math.isfinite(args.speed) and 0 < args.speed <= MAX_SPEED):
        raise ConsoleError(f"--speed: must be a finite number above 0 and at most {MAX_SPEED:g} (times "
                           f"real time), got {args.speed:g}")
    if args.health_port is not None and not (args.health_port == 0 or MIN_PORT <= args.health_port <= MAX_PORT):
        raise ConsoleError(f"--health-port: must be a TCP port {MIN_PORT}..{MAX_PORT} (or 0: any free "
                           f"port), got {args.health_port}")
    state_dir = Path(args.state_dir or os.environ.get("STATE_DIRECTORY", "").split(":")[0]
                     or "exhibit-state")
    if state_dir.exists() and not state_dir.is_dir():
        raise ConsoleError(f"--state-dir {state_dir}: is a file, not a folder")
    if args.log is not None and Path(args.log).is_dir():
        raise ConsoleError(f"--log {args.log}: is a folder; give a file name in it")
    # An absent controller is retried for as long as the exhibit runs; a misspelt URL never opens.
    for url in args.controller:
        check_url(url)
    if args.output:
        from domepilot.console.output import display_available, parse_outputs  # here: keeps domepilot --help light

        specs = parse_outputs(args.output, "--output")
        if any(s.kind == "window" for s in specs) and not display_available():
            raise ConsoleError("--output window: no display to open it on ($DISPLAY and "
                               "$WAYLAND_DISPLAY are not set; see docs/exhibit.md for the dome "
                               "PC's session)")
    # --dry-run too: a rehearsal of the schedule must fail where the real run would.
    if args.profile:   # named as the option, not as each show it would override
        load_profile_option(args.profile)
    verify_show_files(schedule)
    cache = _preflight(schedule, args.profile)

    from domepilot.console.exhibit.clock import Clock, RealClock, VirtualClock  # here: keeps domepilot --help light
    from domepilot.console.exhibit.controls import check_urls  # here: keeps domepilot --help light
    from domepilot.console.exhibit.logs import setup_logging  # here: keeps domepilot --help light

    check_urls(args.controller)
    tz = schedule.timezone
    until = _parse_time(args.until, tz, "--until") if args.until else None
    clock: Clock
    if args.clock == "virtual":
        start = _parse_time(args.start, tz, "--start") if args.start else \
            dt.datetime.now(dt.UTC)
        clock = VirtualClock(start, args.speed, held=True)   # begins after the first step
    else:
        clock = RealClock()
    if until is not None and until <= clock.now():
        raise ConsoleError(f"--until {args.until}: is not after the start of the exhibit "
                           f"({clock.now().isoformat(timespec='seconds')}); nothing would play")
    server = None
    latest: dict = {}
    if args.health_port is not None:   # before anything opens: a port in use is the operator's to fix
        from domepilot.console.exhibit.health import HealthServer  # here: keeps domepilot --help light

        try:
            server = HealthServer(args.health_port, lambda: dict(latest))
        except OSError as exc:
            raise ConsoleError(f"--health-port {args.health_port}: cannot serve the health endpoint "
                               f"({exc.strerror or exc}; another exhibit running?)") from None
        print(f"health: http://127.0.0.1:{server.port}/health", file=sys.stderr)
    try:
        try:
            handler = setup_logging(args.log)
        except OSError as exc:
            raise ConsoleError(f"--log {args.log}: cannot write the log ({exc.strerror or exc})") from None
        try:
            sup = _supervise(args, schedule, clock, cache, state_dir, until, server, latest)
        finally:
            logging.getLogger().removeHandler(handler)   # an in-process caller keeps its own logging
            handler.close()
    finally:
        if server is not None:
            server.close()
    counts = dict(sup.counts)
    print(f"exhibit: shows run {counts.get('shows_run', 0)}, missed {counts.get('missed', 0)}, "
          f"faults {dict(sup.faults) or 'none'}; state in {state_dir}", file=sys.stderr)
    return 0


def _supervise(args, schedule, clock, cache, state_dir, until, server, latest: dict):
    """Build the supervisor and run it until ``until``, a stop or SIGTERM; returns it."""
    from domepilot.console.exhibit.controls import Controls  # here: keeps domepilot --help light
    from domepilot.console.exhibit.notify import SdNotifier  # here: keeps domepilot --help light
    from domepilot.console.exhibit.supervisor import Supervisor  # here: keeps domepilot --help light

    factory = _player_factory(args, schedule, clock, cache)
    controls = Controls(args.controller, mapping=args.mapping) if args.controller else None
    sup = Supervisor(schedule, factory, clock, state_dir, controls=controls, notifier=SdNotifier())
    if server is not None:
        sup.on_health = lambda doc: latest.update(doc)
    previous = signal.signal(signal.SIGTERM, lambda *_: sup.stop())
    try:
        sup.run(until=until)
    except KeyboardInterrupt:
        pass
    finally:
        signal.signal(signal.SIGTERM, previous)
        sup.close()
    return sup


def _preflight(schedule, profile):
    """Load and preflight every show the schedule names, and check the idle behaviour against
    the scene, before anything plays: a broken file exits 2 naming the schedule key and the
    show's file, cue and key. Returns the filled show cache for the players."""
    from domepilot.console.errors import ShowFileError, ShowUnavailable  # here: keeps domepilot --help light
    from domepilot.console.exhibit.idle import check_idle  # here: keeps domepilot --help light
    from domepilot.console.exhibit.showcache import ShowCache  # here: keeps domepilot --help light

    cache = ShowCache(profile)
    named = [(f"show[{i}].show", e.show) for i, e in enumerate(schedule.entries)]
    if schedule.idle.show is not None:
        named.append(("idle.show", schedule.idle.show))
    if schedule.operator_show is not None:
        named.append(("operator.show", schedule.operator_show))
    for key, show in named:
        try:
            cache.get(show)
        except ShowUnavailable as exc:
            raise ShowFileError(str(schedule.path), f"show cannot be played: {exc}",
                                key=key) from None
    check_idle(schedule, profile)
    return cache


def _player_factory(args: argparse.Namespace, schedule, clock, cache):
    """Players for the supervisor: the show runner, or the timeline player for --dry-run.

    The players share one show cache (a restart reloads nothing), one frame counter and one
    renderer backoff."""
    if args.dry_run:
        from domepilot.console.exhibit.simulate import SimulatedPlayer  # here: keeps domepilot --help light

        return SimulatedPlayer
    import itertools

    from domepilot.console.exhibit.backoff import Backoff  # here: keeps domepilot --help light
    from domepilot.console.exhibit.runner_player import RunnerPlayer  # here: keeps domepilot --help light

    output_factory = None
    if args.render or args.output:
        from domepilot.console.exhibit.output import RenderOutput  # here: keeps domepilot --help light

        profile = load_profile(args.profile) if args.profile else \
            cache.get(schedule.entries[0].show).profile
        fps = float(args.fps or profile.fps)

        import logging

        log = logging.getLogger("exhibit")

        def log_event(name: str, fields: dict) -> None:
            # The wait before the next reopen goes in the line: the log is the exhibit's only
            # record of the backoff.
            log.info("%s %s %s", name, fields.get("output", ""), fields.get("status", "")
                     + (f": {fields['reason']}" if fields.get("reason") else "")
                     + (f" (retry in {fields['retry_in_s']:g} s)" if "retry_in_s" in fields else ""))

        def output_factory():
            return RenderOutput(profile, fps=fps, out_dir=args.render, size_px=args.size,
                                outputs=tuple(args.output), log_event=log_event)

    frames = itertools.count()
    backoff = Backoff()
    idle_go_s = schedule.auto_go_s if schedule.auto_go_s is not None else 8.0
    return lambda: RunnerPlayer(args.profile, cache=cache, output_factory=output_factory,
                                output_backoff=backoff, frames=frames, wall_clock=clock.now,
                                idle_go_s=idle_go_s)


def _unit(args: argparse.Namespace) -> int:
    from domepilot.console.exhibit.unit import render_unit  # here: keeps domepilot --help light

    text = render_unit(args.schedule, user=args.user,
                       health_port=args.health_port if args.health_port is not None else 8765,
                       controllers=tuple(args.controller))
    if args.print_unit:
        sys.stdout.write(text)
        return 0
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light

    path = Path(args.unit_path)
    try:
        path.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise ConsoleError(f"{path}: cannot write the unit ({exc}); run as root, or use "
                           "--print-unit and copy it") from None
    print(f"wrote {path}. Next:\n  useradd --system --home /var/lib/domepilot-exhibit "
          f"--groups plugdev,dialout {args.user}\n  systemctl daemon-reload\n"
          f"  systemctl enable --now {path.stem}", file=sys.stderr)
    return 0
