"""hid-recorder text recordings (the Linux hid-tools format), read and written.

Lines::

    # comment
    D: 0                                   device number (several devices per file)
    R: 63 05 01 09 06 a1 01 ...            report descriptor: length, then hex bytes
    N: Generic USB Clicker                 name
    P: usb-0000:00:14.0-2/input0           physical path
    I: 3 1d57 ad03                         bus, vendor ID, product ID (hex)
    E: 0.123456 8 00 00 4e 00 00 00 00 00  event: seconds.microseconds, length, hex bytes

Only device 0 is read unless another is asked for.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from domepilot.devices.errors import RecordingError
from domepilot.userfile import read_text


@dataclass
class HIDRecording:
    """One recorded device: descriptor, identity and timestamped input reports (s from start)."""

    descriptor: bytes = b""
    name: str = ""
    phys: str = ""
    bus: int = 0
    vendor_id: int = 0
    product_id: int = 0
    events: list[tuple[float, bytes]] = field(default_factory=list)

    def to_text(self) -> str:
        """The recording in hid-recorder's text format."""
        lines = ["D: 0", f"R: {len(self.descriptor)} {self.descriptor.hex(' ')}"]
        if self.name:
            lines.append(f"N: {self.name}")
        if self.phys:
            lines.append(f"P: {self.phys}")
        lines.append(f"I: {self.bus:x} {self.vendor_id:04x} {self.product_id:04x}")
        for t, data in self.events:
            sec = int(t)
            usec = int(round((t - sec) * 1e6))
            lines.append(f"E: {sec:06d}.{usec:06d} {len(data)} {data.hex(' ')}")
        return "\n".join(lines) + "\n"


def _hex_payload(path: str, lineno: int, fields: list[str], what: str) -> bytes:
    if not fields:
        raise RecordingError(f"{path}:{lineno}: {what} line has no length")
    try:
        length = int(fields[0])
        data = bytes(int(b, 16) for b in fields[1:])
    except ValueError as exc:
        raise RecordingError(f"{path}:{lineno}: {what} line: bad number ({exc})") from None
    if len(data) != length:
        raise RecordingError(
            f"{path}:{lineno}: {what} line says {length} bytes but has {len(data)}")
    return data


def parse_recording(text: str, path: str = "<recording>", device: int = 0) -> HIDRecording:
    """Parse hid-recorder text; RecordingError names the file and line of a problem."""
    recordings: dict[int, HIDRecording] = {}
    current = 0
    rec = recordings.setdefault(0, HIDRecording())
    for lineno, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        tag, sep, rest = line.partition(":")
        if not sep or len(tag) != 1:
            raise RecordingError(f"{path}:{lineno}: expected 'X: ...' (D, R, N, P, I or E), "
                                 f"got {raw[:40]!r}")
        rest = rest.strip()
        fields = rest.split()
        if tag == "D":
            try:
                current = int(rest)
            except ValueError:
                raise RecordingError(f"{path}:{lineno}: bad device number {rest!r}") from None
            rec = recordings.setdefault(current, HIDRecording())
        elif tag == "R":
            rec.descriptor = _hex_payload(path, lineno, fields, "R: (report descriptor)")
        elif tag == "N":
            rec.name = rest
        elif tag == "P":
            rec.phys = rest
        elif tag == "I":
            try:
                rec.bus, rec.vendor_id, rec.product_id = (int(x, 16) for x in fields)
            except ValueError:
                raise RecordingError(
                    f"{path}:{lineno}: I: line needs 'BUS VID PID' in hex, got {rest!r}") from None
        elif tag == "E":
            if not fields:
                raise RecordingError(f"{path}:{lineno}: E: line without a timestamp")
            try:
                t = float(fields[0])
            except ValueError:
                raise RecordingError(f"{path}:{lineno}: bad timestamp {fields[0]!r}") from None
            if not 0.0 <= t < math.inf:
                raise RecordingError(f"{path}:{lineno}: timestamp {fields[0]!r} must be finite seconds >= 0")
            data = _hex_payload(path, lineno, fields[1:], "E: (event)")
            if rec.events and t < rec.events[-1][0]:
                raise RecordingError(f"{path}:{lineno}: timestamp {t} goes back in time")
            rec.events.append((t, data))
        else:
            raise RecordingError(f"{path}:{lineno}: unknown line type {tag!r} "
                                 "(expected D, R, N, P, I or E)")
    if device not in recordings:
        raise RecordingError(f"{path}: no device {device} (has {sorted(recordings)})")
    chosen = recordings[device]
    if not chosen.descriptor:
        raise RecordingError(f"{path}: device {device} has no R: (report descriptor) line")
    return chosen


def load_recording(path: str | Path, device: int = 0) -> HIDRecording:
    """Read a hid-recorder text file."""
    p = Path(path)
    text = read_text(p, "a hid-recorder recording", missing="recording not found",
                     error=lambda f, m: RecordingError(f"{f}: {m}"))
    return parse_recording(text, str(p), device)
