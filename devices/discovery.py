"""What can be opened: HID devices (hidapi), serial ports (pyserial), CAN interfaces (python-can),
MIDI inputs (mido), Stream Decks (streamdeck). HID devices in the known-device table carry its
name and the mappings they get (``details["known"]``, ``details["mappings"]``).

Never raises for missing hardware, missing permissions or a missing library: problems are
returned as messages (and logged) so ``domepilot devices`` always answers.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from dataclasses import dataclass, field

from domepilot.devices.known import shipped_known

log = logging.getLogger("devices")

# python-can interfaces probed for channels; probing a vendor interface without its driver is
# harmless but slow, so the list is short. socketcan covers Linux adapters (incl. slcand).
CAN_INTERFACES: tuple[str, ...] = ("socketcan", "pcan", "kvaser", "ixxat", "vector", "gs_usb")


@dataclass(frozen=True)
class DeviceInfo:
    """One openable device: ``kind`` is ``hid``, ``serial``, ``can``, ``midi`` or ``streamdeck``;
    ``url`` opens it."""

    kind: str
    url: str
    name: str
    details: dict[str, str | int] = field(default_factory=dict)

    def as_dict(self) -> dict[str, object]:
        """JSON-ready form."""
        return {"kind": self.kind, "url": self.url, "name": self.name, "details": self.details}


@dataclass
class Discovery:
    """Devices found and the problems met while looking."""

    devices: list[DeviceInfo] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)


def _hid(found: Discovery) -> None:
    try:
        import hid
    except ImportError as exc:
        found.problems.append(f"hid: hidapi is not installed ({exc}); pip install 'domepilot[hid]'")
        return
    try:
        entries = hid.enumerate()
    except Exception as exc:  # noqa: BLE001 - hidapi raises plain errors
        found.problems.append(f"hid: enumeration failed: {exc}")
        return
    for e in entries:
        vid, pid = int(e.get("vendor_id", 0)), int(e.get("product_id", 0))
        serial = e.get("serial_number") or ""
        url = f"hid://{vid:04x}:{pid:04x}"
        if serial:
            url += f"?serial={serial}"
        name = " ".join(x for x in (e.get("manufacturer_string"), e.get("product_string")) if x)
        path = e.get("path", b"")
        details: dict[str, str | int] = {
            "path": path.decode(errors="replace") if isinstance(path, bytes) else str(path),
            "interface": int(e.get("interface_number", -1)),
            "usage_page": int(e.get("usage_page", 0)), "usage": int(e.get("usage", 0)),
        }
        details.update(_known(vid, pid))
        found.devices.append(DeviceInfo("hid", url, name or url, details))


def _known(vid: int, pid: int) -> dict[str, str]:
    """The known-device table's name for VID:PID and the mappings it names, if it has a row."""
    table = shipped_known()
    row = table.device(vid, pid) or table.vendors.get(vid)
    if row is None:
        return {}
    names = sorted({n for n in (row.mapping, *row.collections.values()) if n})
    return {"known": row.name, "mappings": ", ".join(names)}


def _midi(found: Discovery) -> None:
    try:
        import mido
    except ImportError as exc:
        found.problems.append(f"midi: mido is not installed ({exc}); pip install 'domepilot[midi]'")
        return
    try:
        names = mido.get_input_names()
    except Exception as exc:  # noqa: BLE001 - rtmidi without ALSA/CoreMIDI raises its own errors
        found.problems.append(f"midi: cannot list MIDI inputs: {exc}")
        return
    for name in names:
        found.devices.append(DeviceInfo("midi", f"midi://{name}", name))


def _streamdeck(found: Discovery) -> None:
    try:
        from StreamDeck.DeviceManager import DeviceManager
    except ImportError as exc:
        found.problems.append(f"streamdeck: streamdeck is not installed ({exc}); "
                              "pip install 'domepilot[streamdeck]'")
        return
    try:
        decks = DeviceManager().enumerate()
    except Exception as exc:  # noqa: BLE001 - no libhidapi, no permission
        found.problems.append(f"streamdeck: cannot look for Stream Decks: {exc}")
        return
    for deck in decks:
        try:
            deck.open()
            serial = deck.get_serial_number()
        except Exception as exc:  # noqa: BLE001 - in use by another program
            found.problems.append(f"streamdeck: {deck.deck_type()} cannot be opened: {exc}")
            continue
        finally:
            if deck.is_open():
                deck.close()
        found.devices.append(DeviceInfo("streamdeck", f"streamdeck://{serial}",
                                        deck.deck_type(), {"keys": deck.key_count()}))


def _serial(found: Discovery) -> None:
    try:
        from serial.tools import list_ports
    except ImportError as exc:
        found.problems.append(f"serial: pyserial is not installed ({exc}); pip install 'domepilot[serial]'")
        return
    try:
        ports = list_ports.comports()
    except Exception as exc:  # noqa: BLE001
        found.problems.append(f"serial: listing ports failed: {exc}")
        return
    for p in ports:
        details: dict[str, str | int] = {"description": p.description or ""}
        if p.vid is not None:
            details.update(vid=f"{p.vid:04x}", pid=f"{p.pid or 0:04x}")
        if p.serial_number:
            details["serial"] = p.serial_number
        found.devices.append(DeviceInfo("serial", f"serial://{p.device}",
                                        p.product or p.description or p.device, details))


def _can(found: Discovery, interfaces: Iterable[str]) -> None:
    try:
        import can
    except ImportError as exc:
        found.problems.append(f"can: python-can is not installed ({exc}); pip install 'domepilot[can]'")
        return
    can_log = logging.getLogger("can")
    level = can_log.level
    can_log.setLevel(logging.ERROR)  # each absent vendor driver would log a warning
    try:
        configs = can.detect_available_configs(interfaces=list(interfaces))
    except Exception as exc:  # noqa: BLE001
        found.problems.append(f"can: detection failed: {exc}")
        return
    finally:
        can_log.setLevel(level)
    for cfg in configs:
        interface = str(cfg.get("interface", "?"))
        channel = str(cfg.get("channel", ""))
        found.devices.append(DeviceInfo("can", f"can://{interface}/{channel}",
                                        f"{interface} {channel}".strip(),
                                        {k: str(v) for k, v in cfg.items()
                                         if k not in ("interface", "channel")}))


def discover(kinds: Iterable[str] = ("hid", "serial", "can"),
             can_interfaces: Iterable[str] = CAN_INTERFACES) -> Discovery:
    """Look for devices of ``kinds``; never raises for absent hardware or libraries."""
    found = Discovery()
    for kind in kinds:
        if kind == "hid":
            _hid(found)
        elif kind == "serial":
            _serial(found)
        elif kind == "can":
            _can(found, can_interfaces)
        elif kind == "midi":
            _midi(found)
        elif kind == "streamdeck":
            _streamdeck(found)
        else:
            found.problems.append(f"unknown device kind {kind!r} (hid, serial, can, midi, "
                                  "streamdeck)")
    for problem in found.problems:
        log.warning("%s", problem)
    return found


def list_devices(kinds: Iterable[str] = ("hid", "serial", "can")) -> list[DeviceInfo]:
    """Every device of ``kinds`` that could be opened (HID, serial ports, CAN channels)."""
    return discover(kinds).devices
