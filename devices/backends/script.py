"""``script://FILE``: a scripted button box that presses inputs at set times or on runner states.

FILE is a path (relative to the working directory, or absolute with ``script:///abs/path``),
TOML (``[[press]]`` tables) or JSON lines (one object per line; ``#`` comments allowed)::

    [[press]]
    at_s = 5.0              # seconds after the controller opened
    command = "go"
    [[press]]
    on_state = "standby"    # each time the runner enters this state (a new state or cue) ...
    after_s = 1.0           # ... press this many seconds later
    command = "go"          # or: input = "key:pagedown" (through the mapping)
    # cue = 3               # only at this cue; times = 2: at most twice

    {"on_state": "standby", "after_s": 1.0, "command": "go"}

No URL options.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from domepilot.devices.backends.virtual import ScheduledController, StateRule
from domepilot.devices.commands import CommandKind
from domepilot.devices.controller import Clock
from domepilot.devices.errors import MappingError, RecordingError
from domepilot.devices.mapping import Mapping, canonical_input
from domepilot.devices.urls import ControllerURL
from domepilot.limits import MAX_STOP_S
from domepilot.userfile import load_json, load_toml, read_text
from domepilot.values import is_real

_KEYS = {"at_s", "on_state", "after_s", "cue", "times", "command", "input"}


def url_path(url: ControllerURL) -> Path:
    """The file a file-backed URL names (``script://rel/path``, ``script:///abs/path``)."""
    if not url.target:
        raise url.error("expected a file path after ://")
    return Path(url.target)


def _entry(raw: Any, where: str) -> tuple[float | None, StateRule | None, str]:
    if not isinstance(raw, dict):
        raise RecordingError(f"{where}: expected a table/object, got {raw!r}")
    unknown = sorted(set(raw) - _KEYS)
    if unknown:
        raise RecordingError(f"{where}: unknown key(s) {', '.join(unknown)} (known: "
                             f"{', '.join(sorted(_KEYS))})")
    if ("command" in raw) == ("input" in raw):
        raise RecordingError(f"{where}: give exactly one of 'command' or 'input'")
    try:
        if "command" in raw:
            name = f"cmd:{CommandKind.parse(str(raw['command'])).value}"
        else:
            name = canonical_input(str(raw["input"]), where)
    except (ValueError, MappingError) as exc:
        raise RecordingError(f"{where}: {exc}") from None
    if ("at_s" in raw) == ("on_state" in raw):
        raise RecordingError(f"{where}: give exactly one of 'at_s' or 'on_state'")

    def number(key: str, default: float) -> float:
        value = raw.get(key, default)
        if not is_real(value) or not 0 <= value <= MAX_STOP_S:
            raise RecordingError(f"{where}: {key!r} must be seconds >= 0 (at most {MAX_STOP_S:g}), "
                                 f"got {value!r}")
        return float(value)

    if "at_s" in raw:
        for key in ("after_s", "cue", "times"):
            if key in raw:
                raise RecordingError(f"{where}: {key!r} goes with 'on_state', not 'at_s'")
        return number("at_s", 0.0), None, name
    cue = raw.get("cue")
    times = raw.get("times")
    for key, value in (("cue", cue), ("times", times)):
        if value is not None and (not isinstance(value, int) or isinstance(value, bool)):
            raise RecordingError(f"{where}: {key!r} must be an integer, got {value!r}")
    rule = StateRule(state=str(raw["on_state"]), input=name, after_s=number("after_s", 0.0),
                     cue=cue, times=times)
    problem = rule.problem()
    if problem:
        raise RecordingError(f"{where}: {problem}")
    return None, rule, name


def load_script(path: Path) -> tuple[list[tuple[float, str]], list[StateRule]]:
    """(timed presses (at_s, input), state rules) from a script file."""
    def error(where: Any, message: str) -> RecordingError:
        return RecordingError(f"{where}: {message}")

    text = read_text(path, "a script file", missing="script not found", error=error)
    entries: list[tuple[Any, str]] = []
    if path.suffix == ".toml":
        data = load_toml(text, path, error)
        extra = sorted(set(data) - {"press"})
        if extra:
            raise RecordingError(f"{path}: unknown key(s) {', '.join(extra)} (expected [[press]])")
        presses = data.get("press", [])
        if not isinstance(presses, list):
            raise RecordingError(f"{path}: 'press' must be an array of tables ([[press]])")
        entries = [(p, f"{path}: press #{i + 1}") for i, p in enumerate(presses)]
    else:
        for lineno, line in enumerate(text.splitlines(), 1):
            stripped = line.strip()
            if not stripped or stripped.startswith("#"):
                continue
            entries.append((load_json(stripped, path, error, first_line=lineno), f"{path}:{lineno}"))
    timed: list[tuple[float, str]] = []
    rules: list[StateRule] = []
    for raw, where in entries:
        at_s, rule, name = _entry(raw, where)
        if rule is not None:
            rules.append(rule)
        else:
            assert at_s is not None
            timed.append((at_s, name))
    return timed, rules


class ScriptController(ScheduledController):
    """``script://FILE``: presses from a script, timed from opening or reacting to states."""

    scheme = "script"

    def __init__(self, url: ControllerURL, mapping: Mapping | None = None, *,
                 clock: Clock = time.monotonic) -> None:
        url.check_options({})
        self.path = url_path(url)
        self._timed, rules = load_script(self.path)
        super().__init__(url, mapping, clock=clock, rules=tuple(rules))

    def _open_internal(self) -> None:
        super()._open_internal()
        for at_s, name in self._timed:
            self._schedule(name, self.t_open_s + at_s)
