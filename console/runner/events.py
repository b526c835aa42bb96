"""The runner's event log: every command and state change, as JSON lines.

Each record has ``event``, ``t_mono_s`` (the runner's clock), ``t_wall_s`` (Unix seconds) and
``wall`` (ISO-8601 UTC), ``state``, ``cue`` (index) and ``cue_name``, and per event ``command``,
``source``, ``input``, ``reason``, ``from`` / ``to``. Events: ``command`` (accepted), ``ignored``
(not applicable in this state), ``rejected`` (GO lockout), ``state``, ``cue`` (a flight began;
``kind``, ``duration_s``, ``length_m``, and ``plan``: where its path came from, ``preflight``,
``ahead`` or ``go``), ``arrived``, ``stop-ended``, ``navigate``, ``note``, ``notice`` (from a
controller: ``source``, ``kind``, ``reason``), ``unmapped`` (a controller input its mapping does
not name: ``source``, the controller URL, and ``input``, e.g. ``key:b``; see docs/devices.md).
"""

from __future__ import annotations

import datetime as _dt
import json
import logging
import os
import time
from collections import deque
from collections.abc import Callable
from pathlib import Path
from typing import Any

from domepilot.console.errors import ConsoleError
from domepilot.limits import LOG_RETRY_S, MAX_UNWRITTEN_LOG_LINES

log = logging.getLogger("domepilot.events")


def _iso(t_wall_s: float) -> str:
    return _dt.datetime.fromtimestamp(t_wall_s, _dt.UTC).isoformat(timespec="milliseconds").replace(
        "+00:00", "Z")


def write_notice(events: EventLog, t_mono_s: float, notice: Any) -> dict[str, Any]:
    """A controller notice (``devices.DeviceNotice``) as its event: ``unmapped`` with ``source``
    and ``input``, or ``notice`` with ``source``, ``kind`` and ``reason``."""
    if notice.kind.value == "unmapped":
        return events.write("unmapped", t_mono_s, source=notice.source, input=notice.input,
                            reason=notice.message)
    return events.write("notice", t_mono_s, source=notice.source, kind=notice.kind.value,
                        reason=notice.message)


class LineFile:
    """A file that only ever ends at a line boundary: :meth:`append` writes whole lines, and where
    the disk fills part-way it cuts the file back to the last complete line before re-raising."""

    def __init__(self, path: str | Path) -> None:
        # 0o666 and the umask, as open() would; not a temp-file 0600.
        self.fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o666)
        self.size = 0   # bytes of complete lines in the file

    def append(self, data: bytes) -> None:
        """Write ``data`` (whole lines) in full, or leave the file as it was and raise OSError."""
        view = memoryview(data)
        done = 0
        try:
            while done < len(data):
                done += os.write(self.fd, view[done:])
        except OSError:
            if done:
                try:
                    os.ftruncate(self.fd, self.size)
                    os.lseek(self.fd, self.size, os.SEEK_SET)
                except OSError:
                    pass
            raise
        self.size += len(data)

    def close(self) -> None:
        if self.fd >= 0:
            os.close(self.fd)
            self.fd = -1


class EventLog:
    """Collects events in memory (``records``) and writes them to a JSON-lines file if given.

    A write that fails (a full disk) never ends the show: the event is kept (in ``records`` and in
    a queue of unwritten lines, at most MAX_UNWRITTEN_LOG_LINES), one warning is logged, and the
    queue is written again at most every LOG_RETRY_S seconds, so the file resumes with
    every line in order once there is room; the file never holds half a line."""

    def __init__(self, path: str | Path | None = None, *, wall_clock: Callable[[], float] = time.time,
                 keep: bool = True) -> None:
        self.wall_clock = wall_clock
        self.records: list[dict[str, Any]] = []
        self.keep = keep
        self.path = None if path is None else Path(path)
        self._file: LineFile | None = None
        self._unwritten: deque[bytes] = deque()
        self.dropped = 0            # lines dropped from a full queue during a long outage
        self.failing = False        # the last write failed
        self._retry_at_s = 0.0
        self._listeners: list[Callable[[dict[str, Any]], None]] = []
        if path is not None:
            try:
                self._file = LineFile(path)
            except OSError as exc:
                what = "is a folder" if Path(path).is_dir() else (exc.strerror or str(exc))
                raise ConsoleError(f"--events {path}: cannot write the event log ({what})") from None

    def subscribe(self, listener: Callable[[dict[str, Any]], None]) -> None:
        """Call ``listener(record)`` for every event."""
        self._listeners.append(listener)

    def write(self, event: str, t_mono_s: float, **fields: Any) -> dict[str, Any]:
        wall = self.wall_clock()
        record = {"event": event, "t_mono_s": round(float(t_mono_s), 6), "t_wall_s": round(wall, 6),
                  "wall": _iso(wall), **{k: v for k, v in fields.items() if v is not None}}
        if self.keep:
            self.records.append(record)
        if self._file is not None:
            self._unwritten.append((json.dumps(record) + "\n").encode("utf-8"))
            if len(self._unwritten) > MAX_UNWRITTEN_LOG_LINES:
                self._unwritten.popleft()
                self.dropped += 1
            self.flush()
        for listener in self._listeners:
            listener(record)
        return record

    def flush(self, force: bool = False) -> bool:
        """Write the queued lines; True when none is left. While writes fail, tries again only
        every LOG_RETRY_S (or now with ``force``)."""
        if self._file is None or not self._unwritten:
            return True
        now_s = time.monotonic()
        if self.failing and not force and now_s < self._retry_at_s:
            return False
        try:
            self._file.append(b"".join(self._unwritten))
        except OSError as exc:
            self._retry_at_s = now_s + LOG_RETRY_S
            if not self.failing:
                log.warning("event log %s: cannot write (%s); the show goes on, the events are kept "
                            "and written when there is room (tried every %g s)",
                            self.path, exc.strerror or exc, LOG_RETRY_S)
            self.failing = True
            return False
        if self.failing:
            log.warning("event log %s: written again (%d events were late%s)", self.path,
                        len(self._unwritten), f", {self.dropped} dropped" if self.dropped else "")
        self.failing = False
        self._unwritten.clear()
        return True

    def of(self, event: str) -> list[dict[str, Any]]:
        """The kept records of one kind."""
        return [r for r in self.records if r["event"] == event]

    def close(self) -> None:
        if self._file is not None:
            if not self.flush(force=True):
                log.warning("event log %s: %d events could not be written", self.path, len(self._unwritten))
            self._file.close()
            self._file = None
