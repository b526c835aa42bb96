"""The laptop keyboard as a button box: key names -> show commands and rehearsal actions.

Key names are the devices package's ``key:`` names without the prefix (``space``, ``pagedown``,
``backspace``, ``escape``, ``period``, ``f5``, ``a``..``z``, ``0``..``9``); pygame's names
(``page down``, ``return``, ``.``) are translated by :func:`devices_key_name`. Show commands go
through a :class:`devices.Mapping` built from :data:`KEY_COMMANDS`, the same table the window's
``virtual://rehearse`` box uses, so a key means the same whether it is pressed or scripted.
Rehearsal actions (jump to a cue, rehearse a cue again, time speed, quit) never reach the runner
as commands. Pure functions: no pygame, no display.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from functools import lru_cache

from domepilot.devices.commands import CommandKind
from domepilot.devices.mapping import Mapping

#: Key -> show command. Space/Backspace/Esc as on the issue's button-box layout; PageDown/PageUp
#: and Right/Left are what presentation clickers send; F5 is a clicker's start/stop button.
KEY_COMMANDS: dict[str, CommandKind] = {
    "space": CommandKind.GO,
    "pagedown": CommandKind.GO,
    "right": CommandKind.GO,
    "p": CommandKind.PAUSE_TOGGLE,
    "f5": CommandKind.PAUSE_TOGGLE,
    "c": CommandKind.CONTINUE,
    "s": CommandKind.SKIP,
    "b": CommandKind.BLACKOUT,
    "period": CommandKind.BLACKOUT,
    "backspace": CommandKind.BACK,
    "pageup": CommandKind.BACK,
    "left": CommandKind.BACK,
    "escape": CommandKind.STOP,
}

#: Time speeds the rehearsal clock offers (show seconds per real second).
SPEEDS: tuple[int, ...] = (1, 2, 4)

# pygame.key.name() spellings that differ from the devices names.
_PYGAME_NAMES = {"page down": "pagedown", "page up": "pageup", "return": "enter", ".": "period",
                 ",": "comma", "-": "minus", "=": "equal", "/": "slash", ";": "semicolon",
                 "esc": "escape", "pgdn": "pagedown", "pgup": "pageup", "dot": "period"}


class RehearsalAction(enum.Enum):
    """What a key does in the rehearsal window besides show commands."""

    JUMP = "jump"        # put the show at cue ``value`` (1-based) and start its flight
    AGAIN = "again"      # rehearse the cue just flown (or being flown) again
    SPEED = "speed"      # run the show clock at ``value`` x real time
    QUIT = "quit"        # close the window


@dataclass(frozen=True)
class RehearsalKey:
    """A rehearsal action with its argument (cue number for JUMP, factor for SPEED)."""

    action: RehearsalAction
    value: int = 0


def devices_key_name(name: str) -> str:
    """A key name in the devices spelling (``"page down"`` -> ``"pagedown"``), lower case."""
    key = name.strip().lower()
    if key.startswith("key:"):
        key = key[4:]
    return _PYGAME_NAMES.get(key, key.replace(" ", ""))


@lru_cache(maxsize=1)
def rehearsal_mapping() -> Mapping:
    """The devices mapping for the rehearsal box (``key:NAME`` inputs -> commands)."""
    return Mapping.from_dict(
        {"name": "Rehearsal keyboard",
         "description": "Space/PageDown = GO, P = pause toggle, S = skip, B = blackout, "
                        "Backspace/PageUp = back, Esc = stop (twice within 2 s)",
         "inputs": {f"key:{k}": v.value for k, v in KEY_COMMANDS.items()}},
        "domepilot.console.rehearse.keys")


def command_for_key(name: str) -> CommandKind | None:
    """The show command a key presses on the rehearsal box, or None."""
    return rehearsal_mapping().command_for(f"key:{devices_key_name(name)}")


def interpret_key(name: str, *, shift: bool = False) -> CommandKind | RehearsalKey | None:
    """What a key press means in the rehearsal window.

    Digits 1-9 jump to that cue; with Shift, 1, 2 and 4 set the time speed; R rehearses the
    current cue again; Q quits. Everything else is looked up in :data:`KEY_COMMANDS`.
    """
    key = devices_key_name(name)
    if len(key) == 1 and key.isdigit():
        digit = int(key)
        if shift:
            return RehearsalKey(RehearsalAction.SPEED, digit) if digit in SPEEDS else None
        return RehearsalKey(RehearsalAction.JUMP, digit) if digit >= 1 else None
    if key == "r":
        return RehearsalKey(RehearsalAction.AGAIN)
    if key == "q":
        return RehearsalKey(RehearsalAction.QUIT)
    return command_for_key(key)


def key_help() -> list[str]:
    """Short lines describing the keys, for the status panel."""
    return ["Space/PgDn GO   P pause   S skip   B blackout",
            "Bksp/PgUp back   Esc Esc stop   C continue",
            "1-9 cue   R again   Shift+1/2/4 speed   Q quit",
            "drag: orbit (hold)   wheel: distance"]
