"""``can://INTERFACE/CHANNEL[?bitrate=N&tty_baudrate=N&settle_s=S]``: a CAN button panel.

INTERFACE is a python-can interface name (``socketcan``, ``slcan``, ``pcan``, ``kvaser``,
``virtual`` ...), CHANNEL its channel: ``can://socketcan/can0``, ``can://virtual/dome``,
``can://pcan/PCAN_USBBUS1``. For serial adapters the channel is a path, so it keeps its slash:
``can://slcan//dev/ttyACM0?bitrate=250000``.

Options: ``bitrate`` (bit/s, set on the adapter), ``tty_baudrate`` (slcan serial speed, default
115200), ``settle_s`` (slcan: wait after opening the port, default python-can's 2 s; Arduino
adapters reset on open).

Frames map to commands by arbitration ID and a data prefix (``can:0x101:01`` = ID 0x101 whose
data starts with 01; the longest matching prefix wins). With ``[can] edge = true`` in the
mapping a command fires only when a frame starts matching after a frame that did not (panels
that repeat their button state cyclically). ``[can] heartbeat_id`` / ``heartbeat_timeout_s``
report "controller lost" when the panel's heartbeat stops, and "reopened" when it resumes.
``[can] state_id`` sends ``[state code, cue]`` frames for the panel's lamps. Error frames and
malformed frames are counted (``error_frames``, ``bad_frames``), never turned into commands.
An slcan adapter is read through :mod:`.can_slcan`, which passes python-can only whole,
well-formed lines (a frame whose length digit does not match its data is dropped there).
"""

from __future__ import annotations

import time
from typing import Any

from domepilot.devices.backends import can_slcan
from domepilot.devices.controller import Clock, Controller, InputEvent
from domepilot.devices.errors import BackendUnavailableError, ControllerURLError, DeviceLostError, DeviceNotFoundError
from domepilot.devices.mapping import Mapping, can_input_name
from domepilot.devices.notices import NoticeKind
from domepilot.devices.urls import ControllerURL, parse_int, parse_nonneg_float

try:
    import can
except ImportError as exc:  # pragma: no cover - depends on the installation
    raise BackendUnavailableError(
        f"can:// controllers need python-can (pip install 'domepilot[can]'): {exc}") from exc

_OPTIONS = {"bitrate": "bus bit rate, bit/s", "tty_baudrate": "slcan serial speed",
            "settle_s": "slcan wait after opening, s"}


def slcan_length_problem(line: str) -> str | None:
    """What is wrong with one slcan line (its CR or BEL included or not), or None: a frame's ID,
    length digit and data digits must agree (:func:`.can_slcan.slcan_line_problem`)."""
    return can_slcan.slcan_line_problem(line.rstrip("\r\x07"))


class CANController(Controller):
    """A button panel on any python-can bus."""

    scheme = "can"
    default_mapping = "can"

    def __init__(self, url: ControllerURL, mapping: Mapping | None = None, *,
                 clock: Clock = time.monotonic) -> None:
        url.check_options(_OPTIONS)
        interface, sep, channel = url.target.partition("/")
        if not interface or not sep or not channel:
            raise url.error("expected can://INTERFACE/CHANNEL, e.g. can://socketcan/can0 or "
                            "can://virtual/dome")
        self.interface, self.channel = interface, channel
        self.kwargs: dict[str, Any] = {"interface": interface, "channel": channel}
        if "bitrate" in url.options:
            self.kwargs["bitrate"] = url.option("bitrate", parse_int, 0)
        if interface == "slcan":
            self.kwargs["tty_baudrate"] = url.option("tty_baudrate", parse_int, 115200)
            if "settle_s" in url.options:
                self.kwargs["sleep_after_open"] = url.option("settle_s", parse_nonneg_float, 2.0)
        elif "tty_baudrate" in url.options or "settle_s" in url.options:
            raise url.error("tty_baudrate and settle_s are slcan options")
        self._bus: Any = None
        self._edge_state: dict[int, str | None] = {}
        self._heartbeat_s = 0.0
        self._heartbeat_lost = False
        self._table: dict[int, list[tuple[bytes, str]]] | None = None
        self._slcan_token: str | None = None
        super().__init__(url, mapping, clock=clock)

    @property
    def has_output(self) -> bool:
        return self.mapping.can.state_id is not None

    def _open_internal(self) -> None:
        kwargs = dict(self.kwargs)
        if self.interface == "slcan" and can_slcan.register_handler():
            # python-can opens its channel with pyserial's serial_for_url: the adapter's lines
            # are checked on their way in (without pyserial python-can's slcan does not open)
            kwargs["channel"], self._slcan_token = can_slcan.checked_channel(
                self.channel, lambda message: self._problem("bad_frames", message))
        try:
            self._bus = can.Bus(**kwargs)
        except can.CanInterfaceNotImplementedError as exc:
            raise BackendUnavailableError(
                f"{self.url}: python-can interface {self.interface!r} is not usable here: {exc} "
                "(install the adapter's driver)") from None
        except ValueError as exc:
            raise ControllerURLError(f"controller URL {self.url!r}: {exc}") from None
        except (can.CanError, OSError) as exc:
            raise DeviceNotFoundError(f"{self.url}: cannot open CAN {self.interface} "
                                      f"{self.channel}: {exc}") from None
        finally:
            if self._bus is None:
                self._release_slcan()
        self._heartbeat_s = self.clock()
        self._heartbeat_lost = False
        self._edge_state.clear()

    def _release_slcan(self) -> None:
        if self._slcan_token is not None:
            can_slcan.release(self._slcan_token)
            self._slcan_token = None

    def _close_internal(self) -> None:
        bus, self._bus = self._bus, None
        try:
            if bus is not None:
                bus.shutdown()
        finally:
            self._release_slcan()

    def _check_heartbeat(self, now: float) -> None:
        settings = self.mapping.can
        if settings.heartbeat_id is None or self._heartbeat_lost:
            return
        if now - self._heartbeat_s > settings.heartbeat_timeout_s:
            self._heartbeat_lost = True
            self._notice(NoticeKind.LOST, f"{self.url}: controller lost: no heartbeat "
                                          f"0x{settings.heartbeat_id:x} for "
                                          f"{settings.heartbeat_timeout_s:.1f} s")

    def _read_internal(self, timeout_s: float) -> list[InputEvent]:
        bus = self._bus
        if bus is None:
            raise DeviceLostError(f"{self.url}: bus is not open")
        if self._table is None:
            self._table = self.mapping.can_entries()
        table = self._table
        hb = self.mapping.can.heartbeat_id
        if hb is not None:  # wake up in time to notice a missing heartbeat
            timeout_s = min(timeout_s, self.mapping.can.heartbeat_timeout_s / 4)
        try:
            msg = bus.recv(timeout_s)
        except (ValueError, IndexError, KeyError) as exc:  # slcan: malformed frame text
            self._problem("bad_frames", f"malformed frame: {exc}")
            return []
        except can.CanOperationError as exc:
            raise DeviceLostError(f"{self.url}: {exc} ({exc.__cause__ or 'bus error'})") from None
        except OSError as exc:
            raise DeviceLostError(f"{self.url}: {exc}") from None
        now = self.clock()
        if msg is None:
            self._check_heartbeat(now)
            return []
        if msg.is_error_frame:
            self._problem("error_frames", "CAN error frame")
            self._check_heartbeat(now)
            return []
        if msg.is_remote_frame:
            self.stats["remote_frames"] += 1
            return []
        arb, data = msg.arbitration_id, bytes(msg.data)
        if hb is not None and arb == hb:
            self._heartbeat_s = now
            if self._heartbeat_lost:
                self._heartbeat_lost = False
                self._notice(NoticeKind.REOPENED, f"{self.url}: heartbeat resumed")
            return []
        self._check_heartbeat(now)
        name = None
        for prefix, entry in table.get(arb, ()):
            if data[:len(prefix)] == prefix:
                name = entry
                break
        if self.mapping.can.edge:
            previous = self._edge_state.get(arb)
            self._edge_state[arb] = name
            if name is None or name == previous:
                return []
        if name is None:
            self.stats["unmapped"] += 1
            self._problems.warning("unmapped", f"{self.url}: unmapped frame "
                                               f"{can_input_name(arb, data)}")
            return []
        return [InputEvent(name, True, now)]

    def _write_state(self, state: str, cue_index: int | None) -> None:
        settings = self.mapping.can
        if self._bus is None or settings.state_id is None:
            return
        code = settings.states.get(state, 0)
        cue = 0xFF if cue_index is None else cue_index & 0xFF
        msg = can.Message(arbitration_id=settings.state_id, data=[code, cue],
                          is_extended_id=settings.state_id > 0x7FF)
        try:
            self._bus.send(msg, timeout=0.1)
        except can.CanError as exc:
            raise DeviceLostError(f"{self.url}: cannot send state frame: {exc}") from None
