"""Rehearsal scripts: key presses, box commands and mouse drags at set times (tests, demos).

A TOML file of ``[[step]]`` tables; ``at_s`` is real seconds after the window opened::

    [[step]]
    at_s = 0.5
    key = "space"           # a key, as if pressed in the window (devices or pygame key name)
    # shift = true          # with Shift (Shift+2: 2x time)
    [[step]]
    at_s = 3.0
    command = "pause-toggle"   # or a show command pressed on the rehearsal box
    [[step]]
    at_s = 5.0
    drag = [120, -40]       # or a mouse drag in the view, pixels (right, down)
    [[step]]
    at_s = 6.0
    wheel = -2              # or mouse-wheel clicks (negative: towards the target)

Keys and drags go through the window's own event handling; errors name the file, the step and
the key.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from domepilot.console.errors import ShowFileError
from domepilot.console.rehearse.keys import devices_key_name, interpret_key
from domepilot.devices.commands import CommandKind
from domepilot.engine.formats.text import read_utf8
from domepilot.limits import MAX_IMAGE_PX
from domepilot.userfile import load_toml
from domepilot.values import is_real

_WHAT = ("key", "command", "drag", "wheel")
_KEYS = {"at_s", "shift", *_WHAT}


@dataclass(frozen=True)
class ScriptStep:
    """One scripted input at ``at_s`` (s after the window opened)."""

    at_s: float
    key: str | None = None            # devices key name
    shift: bool = False
    command: CommandKind | None = None
    drag_px: tuple[float, float] | None = None
    wheel: int | None = None


def load_script(path: str | Path) -> list[ScriptStep]:
    """The steps of a rehearsal script, in time order. ShowFileError names what is wrong."""
    p = Path(path)
    text = read_utf8(p, "a rehearsal script", missing="rehearsal script not found",
                     error=lambda f, m: ShowFileError(str(f), m))
    data = load_toml(text, p, lambda f, m: ShowFileError(str(f), m))
    unknown = sorted(set(data) - {"step"})
    if unknown:
        raise ShowFileError(str(p), f"unknown top-level key(s) {', '.join(unknown)} "
                                    "(a script is a list of [[step]] tables)")
    raw_steps = data.get("step", [])
    if not isinstance(raw_steps, list):
        raise ShowFileError(str(p), "'step' must be an array of tables ([[step]])", key="step")
    steps = [_step(raw, str(p), i) for i, raw in enumerate(raw_steps)]
    return sorted(steps, key=lambda s: s.at_s)


def _step(raw: object, file: str, i: int) -> ScriptStep:
    def bad(message: str, key: str | None = None) -> ShowFileError:
        return ShowFileError(file, f"step {i + 1}: {message}", key=key)

    if not isinstance(raw, dict):
        raise bad("expected a table ([[step]])")
    unknown = sorted(set(raw) - _KEYS)
    if unknown:
        raise bad(f"unknown key(s) {', '.join(unknown)} (known: {', '.join(sorted(_KEYS))})",
                  unknown[0])
    what = [k for k in _WHAT if k in raw]
    if len(what) != 1:
        raise bad(f"give exactly one of {', '.join(_WHAT)}" + (f" (got {', '.join(what)})" if what else ""))
    at_s = raw.get("at_s")
    if not is_real(at_s) or at_s < 0:
        raise bad(f"at_s must be a number of seconds >= 0, got {at_s!r}", "at_s")
    shift = raw.get("shift", False)
    if not isinstance(shift, bool):
        raise bad(f"shift must be true or false, got {shift!r}", "shift")
    if shift and what[0] != "key":
        raise bad("shift goes with key", "shift")
    kind = what[0]
    value = raw[kind]
    if kind == "key":
        if not isinstance(value, str) or interpret_key(value, shift=shift) is None:
            raise bad(f"key {value!r}{' with shift' if shift else ''} does nothing in the rehearsal "
                      "window (see docs/rehearsal.md for the keys)", "key")
        return ScriptStep(float(at_s), key=devices_key_name(value), shift=shift)
    if kind == "command":
        try:
            return ScriptStep(float(at_s), command=CommandKind.parse(str(value)))
        except ValueError as exc:
            raise bad(str(exc), "command") from None
    if kind == "drag":
        if not (isinstance(value, list) and len(value) == 2
                and all(is_real(v) and abs(v) <= MAX_IMAGE_PX
                        for v in value)):
            raise bad(f"drag must be [right_px, down_px], each at most {MAX_IMAGE_PX} px, got {value!r}", "drag")
        return ScriptStep(float(at_s), drag_px=(float(value[0]), float(value[1])))
    if isinstance(value, bool) or not isinstance(value, int) or value == 0:
        raise bad(f"wheel must be a non-zero whole number of clicks, got {value!r}", "wheel")
    return ScriptStep(float(at_s), wheel=value)
