"""``osc://[HOST]:PORT[?allow=IP,IP&feedback=HOST:PORT,...]``: Open Sound Control over UDP.

Show control from other systems (a lighting desk, QLab, TouchOSC, a planetarium's show system).
The console listens on HOST:PORT (``osc://127.0.0.1:53000``; ``osc://:53000`` is the same:
loopback). HOST is an IP address, never a name (no DNS lookup at show time); PORT 0 takes a free
port (``.port`` says which).

Who may send: with a loopback HOST only loopback senders; any other HOST (``0.0.0.0``, a LAN
address) needs ``allow``, the comma-separated source addresses accepted (``allow=192.168.1.20``);
``allow`` narrows a loopback HOST too. Packets from elsewhere are dropped and counted
(``refused_source``), never answered.

Addresses (through the mapping, shipped ``osc``: input names are ``osc:ADDRESS``):
``/domepilot/go``, ``/pause``, ``/continue``, ``/pause-toggle``, ``/skip``, ``/back``,
``/blackout``, ``/stop`` (all under ``/domepilot``), and ``/domepilot/cue/N/start``, which is GO
when N is the cue GO would start (:mod:`devices.cuefollow`) and refused otherwise. A message
whose first argument is the number 0 is a release (TouchOSC buttons send 1 then 0) and does
nothing. ``/domepilot/subscribe [PORT]`` and ``/domepilot/unsubscribe [PORT]`` add and remove
the sender (at PORT, default its source port) as a feedback subscriber.

Replies and feedback: every accepted sender gets ``/domepilot/reply ADDRESS RESULT`` (``ok``,
``unmapped`` or ``refused: ...``); subscribers and the ``feedback`` targets get
``/domepilot/state STATE CUE`` and ``/domepilot/standby CUE`` (1-based cue numbers, 0 for none)
whenever the runner state changes.

Malformed packets (not OSC, truncated, bad type tags) are counted (``malformed``) and dropped;
messages with an address that is not ASCII are counted as ``malformed`` too.
Options: ``allow``, ``feedback``.
"""

from __future__ import annotations

import ipaddress
import re
import select
import socket
import time
from typing import Any

from domepilot.devices.controller import Clock, Controller, InputEvent
from domepilot.devices.cuefollow import StandbyCue
from domepilot.devices.errors import BackendUnavailableError, DeviceLostError, DeviceNotFoundError
from domepilot.devices.mapping import Mapping
from domepilot.devices.urls import ControllerURL
from domepilot.values import is_real

try:
    from pythonosc import osc_message_builder, osc_packet
except ImportError as exc:  # pragma: no cover - depends on the installation
    raise BackendUnavailableError(
        f"osc:// controllers need python-osc (pip install 'domepilot[osc]'): {exc}") from exc

PREFIX = "/domepilot"
_CUE_START = re.compile(r"^/domepilot/cue/(\d{1,6})/start$")
_MAX_DATAGRAM = 65535
_MAX_SUBSCRIBERS = 16
_OPTIONS = {"allow": "comma-separated source IP addresses accepted",
            "feedback": "comma-separated HOST:PORT that get state feedback"}

Address = tuple[str, int]


def _ip(text: str, url: ControllerURL, what: str) -> ipaddress.IPv4Address | ipaddress.IPv6Address:
    try:
        return ipaddress.ip_address(text.strip().strip("[]"))
    except ValueError:
        raise url.error(f"{what} {text!r} is not an IP address (names are not looked up)") from None


def _host_port(text: str, url: ControllerURL, what: str) -> tuple[str, int]:
    host, sep, port_text = text.strip().rpartition(":")
    if not sep:
        raise url.error(f"{what} {text!r}: expected HOST:PORT")
    try:
        port = int(port_text)
    except ValueError:
        port = -1
    if not 0 <= port <= 0xFFFF:
        raise url.error(f"{what} {text!r}: port must be 0..65535")
    return host, port


class OSCController(Controller):
    """An OSC receiver on a UDP socket, with replies and state feedback."""

    scheme = "osc"
    default_mapping = "osc"

    def __init__(self, url: ControllerURL, mapping: Mapping | None = None, *,
                 clock: Clock = time.monotonic) -> None:
        url.check_options(_OPTIONS)
        if not url.target.strip("/"):
            raise url.error("expected osc://HOST:PORT, e.g. osc://127.0.0.1:53000")
        host, port = _host_port(url.target.strip("/"), url, "address")
        self.host = str(_ip(host or "127.0.0.1", url, "host"))
        self.requested_port = port
        bind_ip = ipaddress.ip_address(self.host)
        allow_text = url.options.get("allow")
        self.allow: set[ipaddress.IPv4Address | ipaddress.IPv6Address] | None
        if allow_text is not None:
            self.allow = {_ip(a, url, "allow address") for a in allow_text.split(",") if a.strip()}
            if not self.allow:
                raise url.error("option allow= needs at least one IP address")
        elif bind_ip.is_loopback:
            self.allow = None  # any loopback sender
        else:
            raise url.error(f"listening on {self.host} (not loopback) needs allow=IP[,IP] naming "
                            "the senders accepted")
        self.feedback: list[Address] = []
        for item in (url.options.get("feedback") or "").split(","):
            if item.strip():
                fhost, fport = _host_port(item, url, "feedback")
                self.feedback.append((str(_ip(fhost, url, "feedback host")), fport))
        self.subscribers: list[Address] = []
        self.standby = StandbyCue()
        self.port = 0
        self._sock: socket.socket | None = None
        super().__init__(url, mapping, clock=clock)

    @property
    def has_output(self) -> bool:
        return True

    def _open_internal(self) -> None:
        family = socket.AF_INET6 if ":" in self.host else socket.AF_INET
        sock = socket.socket(family, socket.SOCK_DGRAM)
        try:
            sock.bind((self.host, self.requested_port))
        except OSError as exc:
            sock.close()
            raise DeviceNotFoundError(f"{self.url}: cannot listen on {self.host}:"
                                      f"{self.requested_port}: {exc}") from None
        try:  # room for a burst while the reader is busy (a storm must not drop the GO after it)
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 1 << 20)
        except OSError:
            pass
        sock.setblocking(False)
        self._sock = sock
        self.port = sock.getsockname()[1]

    def _close_internal(self) -> None:
        sock, self._sock = self._sock, None
        if sock is not None:
            sock.close()

    # -- receiving -----------------------------------------------------------------------------

    def _allowed(self, source: Address) -> bool:
        try:
            ip = ipaddress.ip_address(source[0])
        except ValueError:
            return False
        if self.allow is None:
            return ip.is_loopback
        return ip in self.allow

    def _read_internal(self, timeout_s: float) -> list[InputEvent]:
        sock = self._sock
        if sock is None:
            raise DeviceLostError(f"{self.url}: socket is not open")
        try:
            ready, _, _ = select.select([sock], [], [], timeout_s)
        except (OSError, ValueError) as exc:
            raise DeviceLostError(f"{self.url}: socket failed: {exc}") from None
        events: list[InputEvent] = []
        while ready:
            try:
                data, source = sock.recvfrom(_MAX_DATAGRAM)
            except BlockingIOError:
                break
            except OSError as exc:
                raise DeviceLostError(f"{self.url}: receive failed: {exc}") from None
            if not self._allowed(source):
                self._problem("refused_source", f"packet from {source[0]} refused (not in allow)")
                continue
            events.extend(self._packet(data, source))
        return events

    def _packet(self, data: bytes, source: Address) -> list[InputEvent]:
        try:
            messages = [m.message for m in osc_packet.OscPacket(data).messages]
        except Exception as exc:  # noqa: BLE001 - any parse failure is a malformed packet
            self._problem("malformed", f"malformed OSC packet from {source[0]} dropped ({exc})")
            return []
        events: list[InputEvent] = []
        for message in messages:
            address = message.address
            if not isinstance(address, str) or not address.isascii() or not address.isprintable():
                self._problem("malformed", f"OSC address from {source[0]} is not printable ASCII")
                continue
            events.extend(self._message(address, list(message.params), source))
        return events

    def _message(self, address: str, params: list[Any], source: Address) -> list[InputEvent]:
        t = self.clock()
        if address in (f"{PREFIX}/subscribe", f"{PREFIX}/unsubscribe"):
            self._subscription(address.endswith("/subscribe"), params, source)
            return []
        if params and is_real(params[0]) and params[0] == 0:
            return []  # a button's release
        name = f"osc:{address}"
        cue = _CUE_START.match(address)
        if cue is not None:
            number = int(cue.group(1))
            if self.standby.number != number:
                standby = self.standby.number
                self._reply(source, address, "refused: " + (
                    f"cue {number} is not the standby cue ({standby})" if standby else
                    "the show is not waiting for GO"))
                self._problem("wrong_cue", f"{address} from {source[0]} refused "
                                           f"(standby cue {standby})")
                return []
            name = f"osc:{PREFIX}/cue/start"
        mapped = self.mapping.command_for(name) is not None
        self._reply(source, address, "ok" if mapped else "unmapped")
        return [InputEvent(name, True, t), InputEvent(name, False, t)]

    def _subscription(self, add: bool, params: list[Any], source: Address) -> None:
        port = source[1]
        if params and isinstance(params[0], int) and 0 < params[0] <= 0xFFFF:
            port = params[0]
        target = (source[0], port)
        if add and target not in self.subscribers:
            if len(self.subscribers) >= _MAX_SUBSCRIBERS:
                self._reply(source, f"{PREFIX}/subscribe", "refused: too many subscribers")
                return
            self.subscribers.append(target)
        elif not add and target in self.subscribers:
            self.subscribers.remove(target)
        self._reply(source, f"{PREFIX}/{'subscribe' if add else 'unsubscribe'}", "ok")
        if add and self.standby.state:
            self._send(target, self._state_messages())

    # -- sending -------------------------------------------------------------------------------

    def _send(self, target: Address, messages: list[bytes]) -> None:
        sock = self._sock
        if sock is None:
            return
        for dgram in messages:
            try:
                sock.sendto(dgram, target)
            except OSError as exc:  # a subscriber gone away must not stop the show
                self._problem("send_failed", f"cannot send to {target[0]}:{target[1]}: {exc}")

    def _reply(self, source: Address, address: str, result: str) -> None:
        self._send(source, [_build(f"{PREFIX}/reply", address, result)])

    def _state_messages(self) -> list[bytes]:
        cue = 0 if self.standby.cue_index is None else self.standby.cue_index + 1
        return [_build(f"{PREFIX}/state", self.standby.state, cue),
                _build(f"{PREFIX}/standby", self.standby.number or 0)]

    def _write_state(self, state: str, cue_index: int | None) -> None:
        self.standby.update(state, cue_index)
        messages = self._state_messages()
        for target in [*self.feedback, *self.subscribers]:
            self._send(target, messages)


def _build(address: str, *args: Any) -> bytes:
    builder = osc_message_builder.OscMessageBuilder(address=address)
    for arg in args:
        builder.add_arg(arg)
    return bytes(builder.build().dgram)
