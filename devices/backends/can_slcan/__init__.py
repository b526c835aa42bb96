"""slcan lines checked before python-can reads them: a pyserial URL handler, ``dpslcan://``.

python-can's slcan reader takes as many data digits as a frame's length digit says and ignores
the rest (or keeps fewer), and it keeps undecodable bytes in its line buffer, where they fail
every later frame. So a frame cut short or run together with the next on the line would still
become a command. Instead of reaching into python-can's reader, the CAN backend opens the
adapter as ``dpslcan://TOKEN/PORT``: python-can hands its channel to pyserial's
``serial_for_url``, whose documented ``protocol_handler_packages`` finds this package's
``protocol_dpslcan`` module, and :class:`CheckedLines` opens PORT (a device path or any pyserial
URL) and passes on only whole, well-formed lines. What it drops is reported to the callback
registered under TOKEN (the controller's ``bad_frames``). Only public interfaces: python-can's
``channel`` and pyserial's URL handlers.
"""

from __future__ import annotations

import itertools
import threading
from collections.abc import Callable
from typing import Any

from domepilot.limits import MAX_SLCAN_LINE_BYTES as MAX_LINE_BYTES

SCHEME = "dpslcan"
_CR, _BEL = 0x0D, 0x07
_FD_LENGTHS = (0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64)
_HEX = frozenset("0123456789abcdefABCDEF")

_reporters: dict[str, Callable[[str], None]] = {}
_tokens = itertools.count(1)
_lock = threading.Lock()


def register_handler() -> bool:
    """Put this package on pyserial's URL handler path (once); False without pyserial."""
    try:
        import serial
    except ImportError:
        return False
    if __name__ not in serial.protocol_handler_packages:
        serial.protocol_handler_packages.append(__name__)
    return True


def checked_channel(port: str, report: Callable[[str], None]) -> tuple[str, str]:
    """(the channel to give python-can's slcan bus for ``port``, the token to :func:`release`)."""
    with _lock:
        token = f"c{next(_tokens)}"
        _reporters[token] = report
    return f"{SCHEME}://{token}/{port}", token


def release(token: str) -> None:
    """Forget the callback of a closed bus."""
    with _lock:
        _reporters.pop(token, None)


def _hex(text: str) -> bool:
    return all(c in _HEX for c in text)


def slcan_line_problem(text: str) -> str | None:
    """What is wrong with one slcan line (CR or BEL stripped), or None. Frames (``t``/``T``/``x``
    data, ``r``/``R`` remote, ``d``/``D``/``b``/``B`` CAN FD) need a hexadecimal ID of 3 or 8
    digits, a length digit, exactly that many data bytes in hex digits and at most a 4-digit
    time stamp; other lines (the adapter's replies) are passed on as they are."""
    if not text or text[0] not in "tTxrRdDbB":
        return None
    kind = text[0]
    head = 4 if kind in "trdb" else 9
    if len(text) <= head:
        return "cut short before its length digit"
    if not _hex(text[1:head]):
        return f"ID {text[1:head]!r} is not hexadecimal"
    digit = text[head]
    if kind in "dDbB":
        if digit not in _HEX:
            return f"length digit {digit!r} is not hexadecimal"
        length = _FD_LENGTHS[int(digit, 16)]
    else:
        if not digit.isdigit() or int(digit) > 8:
            return f"length digit {digit!r} is not 0..8"
        length = int(digit)
    rest = text[head + 1:]
    data = 0 if kind in "rR" else 2 * length
    if len(rest) not in (data, data + 4):
        return f"length {length} does not match its {len(rest)} digits after it"
    if not _hex(rest):
        return "data is not hexadecimal"
    return None


def _ignore(_message: str) -> None:
    pass


class _PortSetting:
    """A setting of :class:`CheckedLines` that is the real port's setting of the same name
    (seconds or None: ``timeout``, ``write_timeout``)."""

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name

    def __get__(self, lines: CheckedLines, owner: type | None = None) -> float | None:
        return getattr(lines._port(), self.name)   # type: ignore[no-any-return]

    def __set__(self, lines: CheckedLines, value: float | None) -> None:
        setattr(lines._port(), self.name, value)


class CheckedLines:
    """A serial port for python-can's slcan bus that passes on only whole, well-formed lines.

    Built by pyserial's ``serial_for_url`` as ``CheckedLines(None, **settings)``, then given
    ``port`` (``dpslcan://TOKEN/PORT``) and opened. Reads go through the real port; a line that
    is not ASCII, longer than MAX_LINE_BYTES or a malformed frame is dropped and reported.
    """

    def __init__(self, port: str | None = None, **settings: Any) -> None:
        self.port = port
        self._settings = settings
        self._inner: Any = None
        self._line = bytearray()     # the line being received
        self._ready = bytearray()    # checked lines, not read yet
        self._skipping = False       # inside an overlong line: dropped up to its end
        self._report: Callable[[str], None] = _ignore

    # -- opening and closing -------------------------------------------------------------------

    def open(self) -> None:
        import serial

        if not self.port or "://" not in self.port:
            raise serial.SerialException(f"expected {SCHEME}://TOKEN/PORT, got {self.port!r}")
        token, _, inner = self.port.split("://", 1)[1].partition("/")
        if not inner:
            raise serial.SerialException(f"{self.port}: no port after the token")
        with _lock:
            self._report = _reporters.get(token, _ignore)
        self._inner = serial.serial_for_url(inner, **self._settings)

    @property
    def is_open(self) -> bool:
        return self._inner is not None and bool(self._inner.is_open)

    def close(self) -> None:
        inner, self._inner = self._inner, None
        if inner is not None:
            inner.close()

    def fileno(self) -> int:
        return int(self._port().fileno())

    # -- settings python-can changes: the real port's ------------------------------------------

    timeout = _PortSetting()
    write_timeout = _PortSetting()

    # -- writing: straight through --------------------------------------------------------------

    def write(self, data: bytes) -> int | None:
        return self._port().write(data)   # type: ignore[no-any-return]

    def flush(self) -> None:
        self._port().flush()

    # -- reading: whole checked lines -----------------------------------------------------------

    @property
    def in_waiting(self) -> int:
        if not self._ready:
            self._pump(wait=False)
        return len(self._ready)

    def read(self, size: int = 1) -> bytes:
        """Up to ``size`` bytes of checked lines; waits at most the port's timeout for more."""
        if not self._ready:
            self._pump(wait=True)
        out = bytes(self._ready[:size])
        del self._ready[:size]
        return out

    def reset_input_buffer(self) -> None:
        self._line.clear()
        self._skipping = False
        self._ready.clear()
        self._port().reset_input_buffer()

    def _port(self) -> Any:
        if self._inner is None:
            import serial

            raise serial.PortNotOpenError()
        return self._inner

    def _pump(self, *, wait: bool) -> None:
        port = self._port()
        waiting = port.in_waiting
        if not waiting and not wait:
            return
        for byte in port.read(waiting or 1):
            if self._skipping:
                self._skipping = byte not in (_CR, _BEL)
                continue
            self._line.append(byte)
            if byte in (_CR, _BEL):
                self._accept(bytes(self._line))
                self._line.clear()
            elif len(self._line) >= MAX_LINE_BYTES:
                self._report(f"slcan line of more than {MAX_LINE_BYTES} bytes: dropped")
                self._line.clear()
                self._skipping = True

    def _accept(self, line: bytes) -> None:
        try:
            text = line.decode("ascii")
        except UnicodeDecodeError:
            self._report(f"slcan line {line!r}: not ASCII")
            return
        problem = slcan_line_problem(text[:-1])
        if problem:
            self._report(f"slcan frame {text.strip()!r}: {problem}")
            return
        self._ready.extend(line)
