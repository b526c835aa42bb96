"""The known-device table: which shipped mapping each HID application collection of a device uses.

The table is data (``shows/controllers/known/hid.toml``), never code. For each application
collection of a device (``keyboard``, ``consumer``, ``gamepad``, ``joystick``, ``mouse`` ...;
:func:`devices.hidusages.application_name`) the mapping is the first of:

1. the device's row (by VID:PID): its ``collections`` entry for that collection, else its
   ``mapping`` (every collection);
2. the vendor's row (by VID): its ``collections`` entry (gamepads by vendor: Sony numbers its
   buttons differently from Microsoft);
3. ``[defaults]`` for the collection (keys -> ``clicker``, buttons -> ``gamepad``);
4. none: the collection's inputs are unmapped (and reported as such).
"""

from __future__ import annotations

import functools
from collections.abc import Iterable
from collections.abc import Mapping as AbcMapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from domepilot import shows
from domepilot.devices.errors import MappingError
from domepilot.userfile import load_toml, read_text

_DEVICE_KEYS = {"vid", "pid", "name", "kind", "mapping", "collections", "source"}
_VENDOR_KEYS = {"vid", "name", "collections", "source"}
_TOP_KEYS = {"defaults", "device", "vendor"}


@dataclass(frozen=True)
class KnownDevice:
    """One row: a device (``pid`` set) or a vendor's gamepads (``pid`` None)."""

    vid: int
    pid: int | None
    name: str
    source: str
    kind: str = ""
    mapping: str | None = None
    collections: dict[str, str] = field(default_factory=dict)

    def mapping_for(self, collection: str) -> str | None:
        """The shipped mapping this row names for ``collection`` (None: it names none)."""
        return self.collections.get(collection, self.mapping)

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready form (``domepilot devices --json``)."""
        return {"vid": f"{self.vid:04x}", "pid": None if self.pid is None else f"{self.pid:04x}",
                "name": self.name, "kind": self.kind, "mapping": self.mapping,
                "collections": dict(self.collections), "source": self.source}


@dataclass(frozen=True)
class KnownTable:
    """The parsed table; ``source`` is the file it came from."""

    source: str
    devices: dict[tuple[int, int], KnownDevice] = field(default_factory=dict)
    vendors: dict[int, KnownDevice] = field(default_factory=dict)
    defaults: dict[str, str] = field(default_factory=dict)

    def device(self, vid: int, pid: int) -> KnownDevice | None:
        """The row for VID:PID, or None."""
        return self.devices.get((vid, pid))

    def mapping_names(self, vid: int, pid: int, collections: Iterable[str]) -> dict[str, str | None]:
        """Collection -> shipped mapping name (None: unmapped), by the rule in the module doc."""
        row = self.devices.get((vid, pid))
        vendor = self.vendors.get(vid)
        out: dict[str, str | None] = {}
        for c in collections:
            name = row.mapping_for(c) if row is not None else None
            if name is None and vendor is not None:
                name = vendor.mapping_for(c)
            if name is None:
                name = self.defaults.get(c)
            out[c] = name
        return out


def _hex_id(value: Any, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= 0xFFFF:
        raise MappingError(f"{where}: expected a 16-bit ID (e.g. 0x1a86), got {value!r}")
    return int(value)


def _text(value: Any, where: str, *, required: bool = True) -> str:
    if value is None and not required:
        return ""
    if not isinstance(value, str) or (required and not value.strip()):
        raise MappingError(f"{where}: expected a non-empty string, got {value!r}")
    return value


def _collections(value: Any, where: str) -> dict[str, str]:
    if value is None:
        return {}
    if not isinstance(value, AbcMapping) or not all(
            isinstance(k, str) and isinstance(v, str) and v for k, v in value.items()):
        raise MappingError(f"{where}: expected a table of collection = \"mapping name\"")
    return dict(value)


def _row(raw: Any, where: str, keys: set[str], *, with_pid: bool) -> KnownDevice:
    if not isinstance(raw, AbcMapping):
        raise MappingError(f"{where}: expected a table")
    unknown = sorted(set(raw) - keys)
    if unknown:
        raise MappingError(f"{where}: unknown key(s) {', '.join(unknown)} (known: "
                           f"{', '.join(sorted(keys))})")
    row = KnownDevice(
        vid=_hex_id(raw.get("vid"), f"{where}.vid"),
        pid=_hex_id(raw.get("pid"), f"{where}.pid") if with_pid else None,
        name=_text(raw.get("name"), f"{where}.name"),
        source=_text(raw.get("source"), f"{where}.source"),
        kind=_text(raw.get("kind"), f"{where}.kind", required=False),
        mapping=_text(raw["mapping"], f"{where}.mapping") if "mapping" in raw else None,
        collections=_collections(raw.get("collections"), f"{where}.collections"))
    if row.mapping is None and not row.collections:
        raise MappingError(f"{where}: names no mapping (give mapping = \"NAME\" or collections)")
    return row


def parse_known(data: AbcMapping[str, Any], source: str) -> KnownTable:
    """Validate a known-device table; MappingError names ``source`` and the key."""
    unknown = sorted(set(data) - _TOP_KEYS)
    if unknown:
        raise MappingError(f"{source}: unknown key(s) {', '.join(unknown)} (known: defaults, "
                           "device, vendor)")
    table = KnownTable(source=source, defaults=_collections(data.get("defaults"),
                                                             f"{source}: [defaults]"))
    for i, raw in enumerate(data.get("device", [])):
        row = _row(raw, f"{source}: device[{i}]", _DEVICE_KEYS, with_pid=True)
        assert row.pid is not None
        if (row.vid, row.pid) in table.devices:
            raise MappingError(f"{source}: device[{i}]: {row.vid:04x}:{row.pid:04x} is listed twice")
        table.devices[(row.vid, row.pid)] = row
    for i, raw in enumerate(data.get("vendor", [])):
        row = _row(raw, f"{source}: vendor[{i}]", _VENDOR_KEYS, with_pid=False)
        if row.vid in table.vendors:
            raise MappingError(f"{source}: vendor[{i}]: {row.vid:04x} is listed twice")
        table.vendors[row.vid] = row
    return table


def load_known(path: str | Path) -> KnownTable:
    """Read a known-device table file."""
    p = Path(path)

    def error(where: Any, message: str) -> MappingError:
        return MappingError(f"{where}: {message}")

    text = read_text(p, "a known-device table", missing="known-device table not found", error=error)
    return parse_known(load_toml(text, p, error), str(p))


@functools.cache
def shipped_known() -> KnownTable:
    """The shipped table (``shows/controllers/known/hid.toml``), read once."""
    return load_known(shows.data_dir() / "controllers" / "known" / "hid.toml")
