"""Controller mappings: which device input means which show command, and which lamps to light.

A mapping is TOML (shipped ones live in ``shows/controllers/``; a show file may embed one as a
table). Nothing in it is executed. Format::

    name = "Generic presentation clicker"
    description = "PageDown/PageUp/B/./F5/Esc"

    [inputs]                      # or the same quoted keys at the top level
    "key:pagedown" = "go"
    "key:f5" = "pause-toggle"     # the clicker's start/stop button alternates F5 and Esc:
    "key:escape" = "pause-toggle" # both mean "toggle", so every press is exactly one toggle
    "button:1" = "go"
    'line:"GO"' = "go"
    "can:0x101:01" = "go"

    [lamps]                       # HID output usages lit in each runner state
    standby = ["led:numlock"]

    [can]                         # CAN panel settings
    heartbeat_id = 0x701
    heartbeat_timeout_s = 1.0
    edge = false
    state_id = 0x201
    states = { standby = 1, flying = 2, paused = 3 }

Input names: ``key:NAME`` (HID keyboard usage names, Linux style: ``pagedown``, ``f5``,
``period``), ``button:N`` (HID button page, from 1), ``consumer:NAME`` or ``consumer:0xNNN``,
``hat:up|down|left|right``, ``usage:0xPAGE:0xUSAGE``, ``line:WORD`` (serial line protocol,
case-insensitive), ``char:X`` / ``byte:0xNN`` (serial single-byte mode), ``can:0xID[:DATA]`` (CAN
arbitration ID and a prefix of the data bytes in hex), ``osc:/ADDRESS`` (an OSC address),
``note:N`` / ``cc:N`` / ``pc:N`` (MIDI note, control change, program change, 0..127),
``msc:go|stop|resume|fire:N`` (MIDI Show Control), ``sdkey:N`` (a Stream Deck key, from 0),
``cmd:COMMAND`` (built in everywhere: software boxes press commands directly).
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping as AbcMapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from domepilot import shows
from domepilot.devices import hidusages as U
from domepilot.devices.commands import CommandKind, state_problem
from domepilot.devices.errors import MappingError
from domepilot.limits import MAX_STOP_S
from domepilot.userfile import load_toml, read_text
from domepilot.values import is_real

_TOP_KEYS = {"name", "description", "inputs", "lamps", "can"}
_CAN_KEYS = {"heartbeat_id", "heartbeat_timeout_s", "edge", "state_id", "states"}
INPUT_KINDS = ("key", "button", "consumer", "hat", "usage", "line", "char", "byte", "can", "osc",
               "note", "cc", "pc", "msc", "sdkey", "cmd")


@dataclass(frozen=True)
class CANSettings:
    """CAN panel protocol settings (IDs are arbitration IDs; times in seconds)."""

    heartbeat_id: int | None = None
    heartbeat_timeout_s: float = 1.0
    edge: bool = False
    state_id: int | None = None
    states: dict[str, int] = field(default_factory=dict)


@dataclass(frozen=True)
class Mapping:
    """A validated mapping. ``inputs`` holds canonical input names (see the module docstring)."""

    name: str
    source: str
    inputs: dict[str, CommandKind] = field(default_factory=dict)
    lamps: dict[str, tuple[str, ...]] = field(default_factory=dict)
    can: CANSettings = field(default_factory=CANSettings)
    description: str = ""
    collections: dict[str, Mapping] = field(default_factory=dict)

    def command_for(self, input_name: str, collection: str = "") -> CommandKind | None:
        """The command an input means, or None when it is not mapped.

        ``collection`` is the HID application collection the input came from (``keyboard``,
        ``gamepad`` ...; see :func:`devices.hidusages.application_name`). A mapping chosen per
        collection (``collections``) looks the input up in that collection's mapping only, so
        button 1 of a foot pedal's mouse collection is not button 1 of its gamepad collection.
        """
        if self.collections and collection:
            sub = self.collections.get(collection)
            if sub is not None:
                return sub.command_for(input_name)
        kind = self.inputs.get(input_name)
        if kind is None and input_name.startswith("cmd:"):
            try:
                return CommandKind(input_name[4:])
            except ValueError:
                return None
        return kind

    def can_entries(self) -> dict[int, list[tuple[bytes, str]]]:
        """CAN entries by arbitration ID: (data prefix, input name), longest prefix first."""
        table: dict[int, list[tuple[bytes, str]]] = {}
        for name in self.inputs:
            if name.startswith("can:"):
                arb, data = parse_can_input(name)
                table.setdefault(arb, []).append((data, name))
        for entries in table.values():
            entries.sort(key=lambda e: -len(e[0]))
        return table

    @classmethod
    def empty(cls, name: str = "none") -> Mapping:
        """A mapping with no inputs (only ``cmd:`` inputs work)."""
        return cls(name=name, source="<built in>")

    @classmethod
    def per_collection(cls, name: str, by_collection: AbcMapping[str, Mapping]) -> Mapping:
        """One mapping per HID application collection; an input from a collection not named
        here is unmapped. Lamps: the first collection mapping that names a state wins."""
        lamps: dict[str, tuple[str, ...]] = {}
        for sub in by_collection.values():
            for state, names in sub.lamps.items():
                lamps.setdefault(state, names)
        sources = ", ".join(sorted({m.source for m in by_collection.values()}))
        return cls(name=name, source=sources or "<built in>", lamps=lamps,
                   collections=dict(by_collection))

    def for_collection(self, collection: str) -> Mapping:
        """The mapping used for inputs of ``collection`` (this one unless chosen per collection)."""
        if self.collections:
            return self.collections.get(collection, Mapping.empty())
        return self

    @classmethod
    def from_dict(cls, data: AbcMapping[str, Any], source: str) -> Mapping:
        """Validate a mapping table; MappingError names ``source`` and the key."""
        return _from_dict(data, source)

    @classmethod
    def load(cls, path: str | Path) -> Mapping:
        """Read a mapping TOML file."""
        p = Path(path)

        def error(where: Any, message: str) -> MappingError:
            return MappingError(f"{where}: {message}")

        text = read_text(p, "a mapping file", missing="mapping file not found", error=error)
        return _from_dict(load_toml(text, p, error), str(p))


def shipped_mappings() -> list[str]:
    """Names of the mappings shipped in ``shows/controllers/``."""
    folder = shows.data_dir() / "controllers"
    return sorted(p.stem for p in folder.glob("*.toml"))


def load_mapping(spec: Mapping | AbcMapping[str, Any] | str | Path | None,
                 default: str | None = None) -> Mapping:
    """A Mapping from a Mapping, a table, a file path or a shipped name (``"clicker"``).

    ``None`` means the shipped mapping ``default`` (or an empty mapping when that is None too).
    """
    if isinstance(spec, Mapping):
        return spec
    if spec is None:
        return load_mapping(default) if default else Mapping.empty()
    if isinstance(spec, AbcMapping):
        return Mapping.from_dict(spec, "<mapping table>")
    text = str(spec)
    path = Path(text)
    if path.is_file() or isinstance(spec, Path) or "/" in text or text.endswith(".toml"):
        return Mapping.load(path)
    found = shows.resolve(text, "controllers")
    if found is None:
        names = shipped_mappings()
        close = difflib.get_close_matches(text, names, n=3)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        raise MappingError(f"mapping {text!r}: no such file and no shipped mapping of that name "
                           f"(shipped: {', '.join(names)}){hint}")
    return Mapping.load(found)


def parse_can_input(name: str) -> tuple[int, bytes]:
    """``can:0x101:01ff`` -> (0x101, b"\\x01\\xff"); the name must be canonical or close to it."""
    parts = name.split(":")
    arb = int(parts[1], 16)
    data = bytes.fromhex(parts[2]) if len(parts) > 2 and parts[2] else b""
    return arb, data


def can_input_name(arb_id: int, data: bytes) -> str:
    """Canonical ``can:`` input name for an arbitration ID and data bytes."""
    width = 3 if arb_id <= 0x7FF else 8
    base = f"can:0x{arb_id:0{width}x}"
    return f"{base}:{data.hex()}" if data else base


def char_input_name(byte: int) -> str:
    """``char:G`` for printable ASCII, ``byte:0x07`` for everything else."""
    if 0x21 <= byte <= 0x7E:
        return f"char:{chr(byte)}"
    return f"byte:0x{byte:02x}"


def canonical_input(name: str, where: str) -> str:
    """The canonical form of a mapping key; MappingError (naming ``where``) when it is invalid."""
    kind, sep, rest = name.partition(":")
    kind = kind.strip().lower()
    rest = rest.strip()
    if not sep or kind not in INPUT_KINDS:
        raise MappingError(f"{where}: input {name!r}: expected KIND:NAME with KIND one of "
                           f"{', '.join(INPUT_KINDS)}")
    if not rest:
        raise MappingError(f"{where}: input {name!r}: nothing after {kind!r}")
    if kind == "key":
        key = U.normalise_key(rest)
        if key is None:
            close = difflib.get_close_matches(rest.lower(), list(U.KEYBOARD_USAGES), n=3)
            hint = f" (did you mean {', '.join(close)}?)" if close else ""
            raise MappingError(f"{where}: input {name!r}: unknown key name{hint}")
        return f"key:{key}"
    if kind == "button":
        try:
            number = int(rest, 16) if rest.lower().startswith("0x") else int(rest)
        except ValueError:
            number = 0
        if number < 1:
            raise MappingError(f"{where}: input {name!r}: button numbers start at 1")
        return f"button:{number}"
    if kind == "consumer":
        low = rest.lower()
        if low in U.CONSUMER_USAGES:
            return f"consumer:{low}"
        try:
            return U.consumer_name(int(low, 16) if low.startswith("0x") else int(low))
        except ValueError:
            raise MappingError(f"{where}: input {name!r}: unknown consumer control (use a name "
                               f"like playpause or a usage like 0xcd)") from None
    if kind == "hat":
        if rest.lower() not in ("up", "down", "left", "right"):
            raise MappingError(f"{where}: input {name!r}: hat directions are up, down, left, right")
        return f"hat:{rest.lower()}"
    if kind == "usage":
        try:
            page_text, usage_text = rest.split(":")
            return f"usage:0x{int(page_text, 16):04x}:0x{int(usage_text, 16):04x}"
        except ValueError:
            raise MappingError(f"{where}: input {name!r}: expected usage:0xPAGE:0xUSAGE") from None
    if kind == "line":
        word = rest
        if len(word) >= 2 and word[0] == word[-1] and word[0] in "\"'":
            word = word[1:-1]
        word = word.strip()
        if not word or not all(0x20 <= ord(c) < 0x7F for c in word):
            raise MappingError(f"{where}: input {name!r}: a line word must be printable ASCII")
        return f"line:{word.upper()}"
    if kind == "char":
        if len(rest) != 1 or not 0x21 <= ord(rest) <= 0x7E:
            raise MappingError(f"{where}: input {name!r}: char: takes one printable ASCII "
                               "character (use byte:0xNN for others)")
        return f"char:{rest}"
    if kind == "byte":
        try:
            value = int(rest, 16) if rest.lower().startswith("0x") else int(rest)
        except ValueError:
            value = -1
        if not 0 <= value <= 0xFF:
            raise MappingError(f"{where}: input {name!r}: expected byte:0xNN (0x00..0xff)")
        return char_input_name(value)
    if kind == "can":
        parts = rest.split(":")
        try:
            if len(parts) > 2:
                raise ValueError
            arb = int(parts[0], 16)
            data = bytes.fromhex(parts[1]) if len(parts) == 2 else b""
        except ValueError:
            raise MappingError(f"{where}: input {name!r}: expected can:0xID or can:0xID:HEXDATA "
                               "(e.g. can:0x101:01)") from None
        if arb > 0x1FFFFFFF or len(data) > 64:
            raise MappingError(f"{where}: input {name!r}: ID above 29 bits or data too long")
        return can_input_name(arb, data)
    if kind == "osc":
        if not rest.startswith("/") or not rest.isascii() or not rest.isprintable() or " " in rest:
            raise MappingError(f"{where}: input {name!r}: an OSC address starts with / and is "
                               "printable ASCII without spaces (osc:/domepilot/go)")
        return f"osc:{rest}"
    if kind in ("note", "cc", "pc", "sdkey"):
        limit = 255 if kind == "sdkey" else 127
        try:
            number = int(rest, 0)
        except ValueError:
            number = -1
        if not 0 <= number <= limit:
            raise MappingError(f"{where}: input {name!r}: expected {kind}:N with N 0..{limit}")
        return f"{kind}:{number}"
    if kind == "msc":
        low = rest.lower()
        word, _, macro = low.partition(":")
        if word in ("go", "stop", "resume") and not macro:
            return f"msc:{word}"
        if word == "fire" and macro.isdigit() and 0 <= int(macro) <= 127:
            return f"msc:fire:{int(macro)}"
        raise MappingError(f"{where}: input {name!r}: expected msc:go, msc:stop, msc:resume or "
                           "msc:fire:N (N 0..127)")
    # cmd
    try:
        return f"cmd:{CommandKind.parse(rest).value}"
    except ValueError as exc:
        raise MappingError(f"{where}: input {name!r}: {exc}") from None


def _command(value: Any, where: str) -> CommandKind:
    if not isinstance(value, str):
        raise MappingError(f"{where}: expected a command name string, got {value!r}")
    try:
        return CommandKind.parse(value)
    except ValueError as exc:
        raise MappingError(f"{where}: {exc}") from None


def _lamp(value: Any, where: str) -> str:
    if not isinstance(value, str):
        raise MappingError(f"{where}: expected a lamp name string, got {value!r}")
    low = value.strip().lower()
    if low.startswith("led:"):
        rest = low[4:]
        if rest in U.LED_USAGES:
            return f"led:{rest}"
        try:
            return f"led:0x{int(rest, 16):02x}"
        except ValueError:
            raise MappingError(f"{where}: unknown LED {value!r} (known: "
                               f"{', '.join(U.LED_USAGES)}, or led:0xNN)") from None
    if low.startswith("usage:"):
        return canonical_input(low, where)
    raise MappingError(f"{where}: lamp {value!r}: expected led:NAME or usage:0xPAGE:0xUSAGE")


def lamp_usage(name: str) -> tuple[int, int]:
    """(page, usage) of a canonical lamp name."""
    if name.startswith("led:"):
        rest = name[4:]
        return U.PAGE_LED, U.LED_USAGES.get(rest) or int(rest, 16)
    _, page, usage = name.split(":")
    return int(page, 16), int(usage, 16)


def _from_dict(data: AbcMapping[str, Any], source: str) -> Mapping:
    inputs: dict[str, CommandKind] = {}
    origin: dict[str, str] = {}

    def add(key: str, value: Any, where: str) -> None:
        canon = canonical_input(key, where)
        kind = _command(value, where)
        if canon in inputs and inputs[canon] is not kind:
            raise MappingError(f"{where}: {canon} is already mapped to {inputs[canon].value!r} "
                               f"by {origin[canon]!r}")
        inputs[canon] = kind
        origin[canon] = key

    for key, value in data.items():
        if ":" in key:
            add(key, value, f"{source}: key {key!r}")
        elif key not in _TOP_KEYS:
            close = difflib.get_close_matches(key, sorted(_TOP_KEYS), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise MappingError(f"{source}: unknown key {key!r}{hint}; inputs are quoted "
                               "\"KIND:NAME\" keys, e.g. \"key:pagedown\" = \"go\"")
    raw_inputs = data.get("inputs", {})
    if not isinstance(raw_inputs, AbcMapping):
        raise MappingError(f"{source}: key 'inputs' must be a table")
    for key, value in raw_inputs.items():
        add(key, value, f"{source}: key 'inputs.{key}'")

    lamps: dict[str, tuple[str, ...]] = {}
    raw_lamps = data.get("lamps", {})
    if not isinstance(raw_lamps, AbcMapping):
        raise MappingError(f"{source}: key 'lamps' must be a table of state = [lamps]")
    for state, value in raw_lamps.items():
        where = f"{source}: key 'lamps.{state}'"
        problem = state_problem(state)
        if problem:
            raise MappingError(f"{where}: {problem}")
        items = [value] if isinstance(value, str) else value
        if not isinstance(items, list):
            raise MappingError(f"{where}: expected a list of lamp names")
        lamps[str(state)] = tuple(_lamp(v, where) for v in items)

    can = _can_settings(data.get("can", {}), source)
    name = data.get("name", Path(source).stem if source.endswith(".toml") else source)
    description = data.get("description", "")
    if not isinstance(name, str) or not isinstance(description, str):
        raise MappingError(f"{source}: keys 'name' and 'description' must be strings")
    return Mapping(name=name, source=source, inputs=inputs, lamps=lamps, can=can,
                   description=description)


def _can_settings(raw: Any, source: str) -> CANSettings:
    if not isinstance(raw, AbcMapping):
        raise MappingError(f"{source}: key 'can' must be a table")
    for key in raw:
        if key not in _CAN_KEYS:
            raise MappingError(f"{source}: unknown key 'can.{key}' (known: "
                               f"{', '.join(sorted(_CAN_KEYS))})")

    def arb(key: str) -> int | None:
        value = raw.get(key)
        if value is None:
            return None
        if not isinstance(value, int) or isinstance(value, bool) or not 0 <= value <= 0x1FFFFFFF:
            raise MappingError(f"{source}: key 'can.{key}': expected an arbitration ID "
                               f"(integer, e.g. 0x701), got {value!r}")
        return value

    timeout = raw.get("heartbeat_timeout_s", 1.0)
    if not is_real(timeout) or not 0 < timeout <= MAX_STOP_S:
        raise MappingError(f"{source}: key 'can.heartbeat_timeout_s': expected seconds > 0 "
                           f"(at most {MAX_STOP_S:g}), got {timeout!r}")
    edge = raw.get("edge", False)
    if not isinstance(edge, bool):
        raise MappingError(f"{source}: key 'can.edge': expected true or false, got {edge!r}")
    states = raw.get("states", {})
    if not isinstance(states, AbcMapping) or not all(
            isinstance(v, int) and not isinstance(v, bool) and 0 <= v <= 255
            for v in states.values()):
        raise MappingError(f"{source}: key 'can.states': expected a table of state = byte (0..255)")
    for state in states:
        problem = state_problem(state)
        if problem:
            raise MappingError(f"{source}: key 'can.states.{state}': {problem}")
    return CANSettings(heartbeat_id=arb("heartbeat_id"), heartbeat_timeout_s=float(timeout),
                       edge=edge, state_id=arb("state_id"), states=dict(states))
