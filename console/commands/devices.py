"""`domepilot devices`: the HID, serial and CAN controllers that can be opened.

``--watch URL`` opens one controller and prints its commands as they arrive, and the inputs its
mapping does not name (``unmapped``), to try a box and its mapping before a show.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time


def register(subparsers: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    """Add the ``devices`` sub-command."""
    p = subparsers.add_parser(
        "devices", help="list the HID, serial and CAN controllers that can be opened",
        description="List the HID, serial and CAN controllers that can be opened, with the "
                    "URL to pass to --controller. With --watch, print a controller's commands.")
    p.add_argument("--json", action="store_true", help="machine-readable output on stdout")
    p.add_argument("--kind", action="append",
                   choices=("hid", "serial", "can", "midi", "streamdeck"),
                   help="only this kind (repeatable; default hid, serial and can)")
    p.add_argument("--watch", metavar="URL", help="open URL and print its commands and its "
                   "unmapped inputs as they arrive")
    p.add_argument("--mapping", metavar="FILE|NAME", help="mapping for --watch (default: the "
                   "backend's shipped mapping)")
    p.add_argument("--seconds", type=float, default=None,
                   help="stop --watch after this many seconds (default: until Ctrl-C)")
    p.add_argument("--learn", metavar="URL", help="open URL, ask for the input of each show "
                   "command in turn and write the mapping to --out")
    p.add_argument("--out", metavar="FILE", help="mapping file --learn writes (TOML)")
    p.add_argument("--timeout-s", type=float, default=10.0, metavar="S",
                   help="--learn: seconds to wait for each input before skipping it (default 10)")
    p.add_argument("--commands", metavar="LIST",
                   help="--learn: comma-separated commands to ask for (default: go, pause, "
                        "continue, pause-toggle, skip, back, blackout, stop)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """List devices (or watch one); returns the exit status."""
    if args.seconds is not None and not (math.isfinite(args.seconds) and args.seconds > 0):
        from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light

        raise ConsoleError(f"--seconds: must be a finite number of seconds above 0 (leave it out to "
                           f"watch until Ctrl-C), got {args.seconds:g}")
    if args.learn:
        return _learn(args)
    if args.out or args.commands:
        from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light

        raise ConsoleError("--out and --commands go with --learn URL")
    if args.watch:
        return _watch(args)
    from domepilot.devices.discovery import discover  # here: keeps domepilot --help light

    found = discover(tuple(args.kind or ("hid", "serial", "can")))
    if args.json:
        json.dump({"devices": [d.as_dict() for d in found.devices],
                   "problems": found.problems}, sys.stdout, indent=2)
        sys.stdout.write("\n")
        return 0
    if not found.devices:
        print("no controllers found", file=sys.stderr)
    width = max((len(d.url) for d in found.devices), default=0)
    for d in found.devices:
        known = f"  [{d.details['known']}: {d.details['mappings']}]" if "known" in d.details else ""
        print(f"{d.kind:<10} {d.url:<{width}}  {d.name}{known}")
    return 0


def _watch(args: argparse.Namespace) -> int:
    from domepilot.devices import CommandStream, NoticeKind, open_controller  # here: keeps domepilot --help light

    controller = open_controller(args.watch, args.mapping)
    print(f"watching {controller.url} (mapping: {controller.mapping.name}); Ctrl-C to stop",
          file=sys.stderr)
    end = None if args.seconds is None else time.monotonic() + args.seconds
    with CommandStream([controller]) as stream:
        while end is None or time.monotonic() < end:
            wait = 0.2 if end is None else max(0.0, min(0.2, end - time.monotonic()))
            command = stream.get(wait)
            for notice in stream.notices():
                if args.json:
                    print(json.dumps(notice.as_dict()), flush=True)
                elif notice.kind is NoticeKind.UNMAPPED:
                    print(f"{notice.t_mono_s:12.3f}  {'unmapped':<12} {notice.input}", flush=True)
                else:
                    print(f"notice  {notice.kind.value}: {notice.message}", flush=True)
            if command is not None:
                if args.json:
                    print(json.dumps(command.as_dict()), flush=True)
                else:
                    print(f"{command.t_mono_s:12.3f}  {command.kind.value:<12} "
                          f"{command.input}", flush=True)
        if not args.json:
            print(f"dropped: {dict(controller.stats) or 'nothing'}", file=sys.stderr)
    return 0


def _learn(args: argparse.Namespace) -> int:
    from pathlib import Path

    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light
    from domepilot.devices import (  # here: keeps domepilot --help light
        CommandKind,
        Mapping,
        load_mapping,
        open_controller,
    )
    from domepilot.devices.learn import (  # here: keeps domepilot --help light
        LEARN_ORDER,
        check_target,
        learn,
        mapping_text,
        verify,
        write_mapping,
    )

    if not args.out:
        raise ConsoleError("--learn needs --out FILE, the mapping file to write")
    if not (math.isfinite(args.timeout_s) and args.timeout_s > 0):
        raise ConsoleError(f"--timeout-s: must be a finite number of seconds above 0, "
                           f"got {args.timeout_s:g}")
    commands = LEARN_ORDER
    if args.commands:
        try:
            commands = tuple(CommandKind.parse(c) for c in args.commands.split(",") if c.strip())
        except ValueError as exc:
            raise ConsoleError(f"--commands: {exc}") from None
    out = Path(args.out)
    check_target(out)  # refuse a folder or a device before the operator presses anything

    def ask(kind: CommandKind, timeout_s: float) -> None:
        print(f"press the input for {kind.value.upper()} (skipped after {timeout_s:g} s)",
              file=sys.stderr, flush=True)

    def told(kind: CommandKind, inp: str | None) -> None:
        print(f"  {kind.value:<12} {inp or '(skipped)'}", file=sys.stderr, flush=True)

    # an empty mapping: every input is raw, nothing is a command yet
    with open_controller(args.learn, Mapping.empty("learning")) as controller:
        result = learn(controller, commands, timeout_s=args.timeout_s, ask=ask, told=told)
    if not result.learned:
        print(f"nothing heard from {args.learn}; {out} not written", file=sys.stderr)
        return 1
    write_mapping(out, mapping_text(result, out.stem))
    problems = verify(result, load_mapping(out))
    for problem in problems:
        print(f"check failed: {problem}", file=sys.stderr)
    if problems:
        return 1
    print(f"wrote {out}: {len(result.learned)} input(s), {len(result.skipped)} skipped; replaying "
          f"the {len(result.heard)} press(es) heard gives each command back", file=sys.stderr)
    return 0
