"""sd_notify over a real unix datagram socket (READY, watchdog pings that stop when the loop
hangs), the loopback health endpoint, and an unplugged controller that does not stop the show."""

from __future__ import annotations

import datetime as dt
import json
import socket
import threading
import time
import urllib.request

from exhelpers import drive, make

from domepilot.console.exhibit.clock import RealClock
from domepilot.console.exhibit.controls import Controls
from domepilot.console.exhibit.health import HealthServer
from domepilot.console.exhibit.notify import SdNotifier
from domepilot.console.exhibit.schedule import load_schedule
from domepilot.console.exhibit.simulate import SimShow, SimulatedPlayer
from domepilot.console.exhibit.supervisor import Supervisor
from domepilot.devices import CommandStream
from domepilot.devices.backends.virtual import VirtualController
from domepilot.devices.errors import DeviceLostError, DeviceNotFoundError
from domepilot.devices.urls import ControllerURL

SCHED = """
timezone = "UTC"
auto_go_s = 1
[[show]]
name = "a"
show = "a.toml"
every_min = 1
from = "00:00"
until = "23:59"
"""


def _listen(tmp_path):
    path = tmp_path / "notify.sock"
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
    sock.bind(str(path))
    sock.settimeout(0.02)
    return sock, str(path)


def _drain(sock, seconds):
    """Datagrams received within ``seconds`` (real time), with arrival times."""
    out = []
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        try:
            out.append((time.monotonic(), sock.recv(4096).decode()))
        except TimeoutError:
            pass
    return out


def _drain_pings(sock, want: int, timeout_s: float = 10.0):
    """Datagrams until ``want`` WATCHDOG=1 pings have come (or ``timeout_s`` of real time): a
    loaded machine may run the main loop late, but a running loop keeps pinging."""
    out = []
    end = time.monotonic() + timeout_s
    while time.monotonic() < end and sum(m == "WATCHDOG=1" for _, m in out) < want:
        out.extend(_drain(sock, 0.05))
    return out


def test_watchdog_pings_stop_when_the_main_loop_hangs(write_schedule, tmp_path):
    sock, path = _listen(tmp_path)
    # WATCHDOG_USEC 100 ms: pings every 50 ms from the main loop.
    notifier = SdNotifier(env={"NOTIFY_SOCKET": path, "WATCHDOG_USEC": "100000"})
    assert notifier.watchdog_interval_s == 0.05
    hang = threading.Event()
    player = SimulatedPlayer(default=SimShow(2, 0.2), hang=hang)
    sup = Supervisor(load_schedule(write_schedule(SCHED)), lambda: player, RealClock(),
                     tmp_path / "state", notifier=notifier, health_every_s=1e9)
    t = threading.Thread(target=sup.run, kwargs={"tick_s": 0.01}, daemon=True)
    t.start()
    try:
        before = _drain_pings(sock, 6)   # ~9 expected in 0.5 s on a quiet machine
        # READY after the first pass of the loop (player built), exactly once
        assert [m for _, m in before if m.startswith("READY=1")] == \
            ["READY=1\nSTATUS=schedule: idle"]
        pings = [at for at, msg in before if msg == "WATCHDOG=1"]
        assert len(pings) >= 6
        hang.set()  # the player blocks inside tick: the main loop hangs
        time.sleep(0.1)  # a ping may be in flight from just before the hang
        _drain(sock, 0.0)
        during = _drain(sock, 0.5)
        assert [m for _, m in during if m == "WATCHDOG=1"] == []
        hang.clear()
        after = _drain_pings(sock, 4)
        assert len([m for _, m in after if m == "WATCHDOG=1"]) >= 4
    finally:
        sup.stop()
        hang.clear()
        t.join(timeout=5)
        sock.close()
    assert not t.is_alive()


def test_no_notify_socket_is_a_no_op():
    n = SdNotifier(env={})
    assert not n.enabled and not n.ready() and not n.ping() and not n.watchdog_due()
    # WATCHDOG_PID of another process: the watchdog is not ours
    n2 = SdNotifier(env={"NOTIFY_SOCKET": "/nonexistent", "WATCHDOG_USEC": "1000000",
                         "WATCHDOG_PID": "1"})
    assert n2.watchdog_interval_s is None


def test_health_endpoint_on_loopback(write_schedule, tmp_path):
    start = dt.datetime(2026, 6, 1, 12, 0, 30, tzinfo=dt.UTC)
    sup, clock, _ = make(write_schedule(SCHED), start, tmp_path / "s", show=SimShow(3, 60.0))
    latest: dict = {}
    sup.on_health = latest.update
    server = HealthServer(0, lambda: dict(latest))
    try:
        assert server._server.server_address[0] == "127.0.0.1"
        drive(sup, clock, 45)
        sup.write_health()
        with urllib.request.urlopen(f"http://127.0.0.1:{server.port}/health", timeout=5) as r:
            doc = json.loads(r.read())
        assert r.status == 200 and r.headers["Content-Type"] == "application/json"
        assert doc["playing"]["entry"] == "a" and doc["faults"] == {}
        assert doc["uptime_s"] > 40 and doc["next_show"]["entry"] == "a"
        try:
            urllib.request.urlopen(f"http://127.0.0.1:{server.port}/other", timeout=5)
        except urllib.error.HTTPError as exc:
            assert exc.code == 404
        else:
            raise AssertionError("expected 404")
    finally:
        server.close()


class FlakyBox(VirtualController):
    """A virtual box that can be unplugged: reads raise DeviceLostError, reopen fails."""

    unplugged = False

    def _read_internal(self, timeout_s):
        if self.unplugged:
            raise DeviceLostError(f"{self.url}: device unplugged")
        return super()._read_internal(timeout_s)

    def _open_internal(self):
        if self.unplugged:
            raise DeviceNotFoundError(f"{self.url}: not present")
        super()._open_internal()


def test_unplugged_controller_does_not_stop_the_exhibit(write_schedule, tmp_path):
    box = FlakyBox(ControllerURL.parse("virtual://box"))
    stream = CommandStream(reconnect_initial_s=0.01, reconnect_max_s=0.02)
    absent_calls = []

    def opener(url):
        if url == "virtual://box":
            return box
        absent_calls.append(url)
        raise DeviceNotFoundError(f"{url}: no such device")

    controls = Controls(["virtual://box", "serial:///dev/ttyUSB-missing"], stream=stream,
                        opener=opener)
    start = dt.datetime(2026, 6, 1, 12, 0, 30, tzinfo=dt.UTC)
    sup, clock, _ = make(write_schedule(SCHED), start, tmp_path / "s", controls=controls,
                         show=SimShow(2, 10.0))
    try:
        drive(sup, clock, 120)
        assert controls.waiting == ["serial:///dev/ttyUSB-missing"]
        assert len(absent_calls) >= 3  # retried with backoff, not given up
        box.unplugged = True
        deadline = time.monotonic() + 5
        while controls.lost == 0 and time.monotonic() < deadline:
            drive(sup, clock, 1)
            time.sleep(0.01)
        assert sup.faults["controller"] >= 1
        drive(sup, clock, 300)  # the schedule goes on without the box
        assert sup.counts["shows_run"] >= 6 and sup.mode == "schedule"
        box.unplugged = False
        deadline = time.monotonic() + 5
        while sup.recovered["controller"] == 0 and time.monotonic() < deadline:
            drive(sup, clock, 1)
            time.sleep(0.01)
        assert sup.recovered["controller"] == 1
        box.press("go")  # the box works again: the operator takes over
        deadline = time.monotonic() + 5
        while sup.mode != "operator" and time.monotonic() < deadline:
            drive(sup, clock, 0.1, step_s=0.1)
            time.sleep(0.01)
        assert sup.mode == "operator"
    finally:
        sup.close()
