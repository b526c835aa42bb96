"""`domepilot` command line: one entry point, one module per sub-command.

Every sub-command lives in ``console/commands/<name>.py`` with ``register(subparsers)`` adding its
parser (and setting ``func``). Modules are imported only to build the parser; heavy imports
(moderngl, hidapi, python-can) happen inside the command's ``run``.

Exit status: 0 success, 2 bad input (message names file, key and problem), 1 other failures.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from domepilot.engine.errors import EngineError

# Order is the order of `domepilot --help`.
COMMANDS: tuple[str, ...] = (
    "scene", "plan", "play", "testpattern", "render", "rehearse", "exhibit", "devices", "check", "export", "demo",
)


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser, with every sub-command that is installed."""
    parser = argparse.ArgumentParser(
        prog="domepilot",
        description="Dome show console: procedural camera flights, played from button boxes.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"domepilot.console.commands.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"domepilot.console.commands.{name}":
                continue  # not built into this installation
            raise
        module.register(sub)
    return parser


def _user_error_status(exc: BaseException) -> int | None:
    """Exit status for an exception that carries a user-facing message, else None."""
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light
    from domepilot.devices.errors import DeviceError  # here: keeps domepilot --help light

    if isinstance(exc, (ConsoleError, DeviceError, EngineError)):
        return int(getattr(exc, "exit_status", 1))
    return None


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns (and exits with) the process status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        status = args.func(args)
    except KeyboardInterrupt:
        print(f"domepilot {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # The reader (e.g. `| head`) went away: not an error of ours; silence the final flush.
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except Exception as exc:  # noqa: BLE001 - user errors become messages, the rest re-raise
        status = _user_error_status(exc)
        if status is None:
            raise
        print(f"domepilot {args.command}: error: {exc}", file=sys.stderr)
        return status
    finally:
        _forget_caught_interrupt()
    return int(status or 0)


def _forget_caught_interrupt() -> None:
    """Let a Ctrl-C that a command caught end the process with the command's status.

    CPython (3.11 at least) marks an interrupt that passed through exec() of a string (as the
    creation of a dataclass does, e.g. in a module imported when Ctrl-C came) as unhandled,
    even when it was caught later, and then ends the process by SIGINT instead of with the
    status (130 here; `exhibit` catches it itself). Its next top-level evaluation of a string
    clears that mark; this one is a constant and runs nothing.
    """
    exec("")  # noqa: S102 - a constant empty string, see the docstring


if __name__ == "__main__":
    sys.exit(main())
