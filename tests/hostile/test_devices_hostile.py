"""Stuck and hostile devices: a serial box that never reads its lamp lines, pyserial URLs that
would write files, by controller and by URL."""

from __future__ import annotations

import os
import select
import time
import tty

import pytest

from domepilot.devices import ControllerURLError, open_controller


class _Pty:
    def __init__(self) -> None:
        self.master, self.slave = os.openpty()
        tty.setraw(self.slave)
        self.path = os.ttyname(self.slave)

    def read_all(self, timeout_s: float = 0.2) -> bytes:
        out = b""
        while True:
            ready, _, _ = select.select([self.master], [], [], timeout_s)
            if not ready:
                return out
            out += os.read(self.master, 65536)

    def close(self) -> None:
        for fd in (self.master, self.slave):
            try:
                os.close(fd)
            except OSError:
                pass


@pytest.mark.timeout(30)
def test_a_box_that_never_reads_its_lamp_lines_never_blocks_the_frame_loop():
    pytest.importorskip("serial")
    from domepilot.limits import MAX_LAMP_QUEUE

    p = _Pty()
    try:
        with open_controller(f"serial://{p.path}") as c:
            slowest_s = 0.0
            for i in range(20000):                     # far more than the pty's buffer holds
                t0 = time.perf_counter()
                c.set_state("standby", i)
                slowest_s = max(slowest_s, time.perf_counter() - t0)
            assert slowest_s < 0.25                    # the 0.5 s write timeout was waited at every change
            assert c.stats["lamp_dropped"] > 0
            first = p.read_all()
            c.read(0.01)                               # each frame's read writes what is queued
            rest = p.read_all()
            text = (first + rest).decode("ascii")
            lines = text.split("\n")
            assert lines[-1] == ""                     # ends with a whole line
            assert all(ln.startswith("STATE standby ") and ln.split()[-1].isdigit() for ln in lines[:-1])
            assert lines[-2] == "STATE standby 19999"  # the latest state reaches the box
            numbers = [int(ln.split()[-1]) for ln in lines[:-1]]
            assert numbers == sorted(numbers) and len(set(numbers)) == len(numbers)
            assert len(rest.splitlines()) <= MAX_LAMP_QUEUE + 1
    finally:
        p.close()


@pytest.mark.parametrize("url, words", [
    ("serial://spy://loop://%3Ffile={f}", "after decoding"),
    ("serial://spy://loop://?file={f}", "unknown option"),
    ("serial://spy://loop://", "'spy' is not allowed"),
    ("serial://hwgrep://.*", "'hwgrep' is not allowed"),
    ("serial://alt://loop://%3Fclass=VTIMESerial", "after decoding"),
    ("serial://loop://%26x=1", "after decoding"),
])
def test_pyserial_url_handlers_that_write_files_or_pick_ports_are_refused(tmp_path, url, words):
    pytest.importorskip("serial")
    victim = tmp_path / "victim.txt"
    victim.write_text("keep me\n")
    with pytest.raises(ControllerURLError, match=words):
        open_controller(url.format(f=victim))
    assert victim.read_text() == "keep me\n"


def test_the_handlers_a_button_box_uses_still_open():
    pytest.importorskip("serial")
    with open_controller("serial://loop://") as c:
        c.set_state("standby", 0)
        assert c.written == 1


# -- slcan: lines checked on their way in, through pyserial's public URL handlers ----------------

@pytest.mark.parametrize("line, problem", [
    ("t1012ABCD", None), ("T000001011FF", None), ("t1012ABCD1234", None), ("r1012", None),
    ("R000001012", None), ("d101FAA" + "00" * 63, None), ("z", None), ("V1013", None), ("", None),
    ("t101101FF", "length 1 does not match its 4 digits"), ("t1012", "length 2 does not match its 0"),
    ("t1019AB", "not 0..8"), ("t101", "cut short"), ("tZZZ1AA", "ID 'ZZZ' is not hexadecimal"),
    ("t1011ZZ", "data is not hexadecimal"), ("x\x00\x01", "cut short"), ("d101GAA", "not hexadecimal"),
    ("r10121", "length 2 does not match its 1"),
])
def test_an_slcan_line_is_checked_by_kind_length_and_digits(line, problem):
    from domepilot.devices.backends.can_slcan import slcan_line_problem

    found = slcan_line_problem(line)
    assert (found is None) == (problem is None), found
    if problem is not None:
        assert problem in found


@pytest.mark.timeout(30)
def test_the_checked_slcan_port_passes_on_only_whole_good_lines_from_a_real_pty():
    serial = pytest.importorskip("serial")
    from domepilot.devices.backends import can_slcan

    assert can_slcan.register_handler()
    pty = _Pty()
    dropped: list[str] = []
    channel, token = can_slcan.checked_channel(pty.path, dropped.append)
    # as python-can's slcan bus opens its channel
    port = serial.serial_for_url(channel, baudrate=115200, rtscts=False, timeout=0.01)
    try:
        assert isinstance(port, can_slcan.CheckedLines) and port.is_open
        good = [b"t1011AA\r", b"\a", b"\r", b"T000002012AABB1234\r"]
        noise = [b"t101101FF\r", bytes(range(0x80, 0x90)) + b"\r", b"tZZZ1AA\r",
                 b"t" + b"1" * (can_slcan.MAX_LINE_BYTES + 10) + b"\r"]
        for data in (good[0], noise[0], noise[1], good[1], noise[2], good[2], noise[3], good[3]):
            os.write(pty.master, data)
        got = b""
        end = time.monotonic() + 5.0
        while len(got) < sum(map(len, good)) and time.monotonic() < end:
            got += port.read(1)               # one byte at a time, as python-can reads
        assert got == b"".join(good)
        assert port.in_waiting == 0 and port.read(1) == b""
        assert len(dropped) == 4, dropped     # the overlong line dropped to its end
        assert "length 1 does not match" in dropped[0] and "not ASCII" in dropped[1]
        port.write(b"O\r")                    # writes go straight through
        assert pty.read_all() == b"O\r"
        port.timeout = 0.02
        port.write_timeout = 0.1
        assert (port.timeout, port.write_timeout) == (0.02, 0.1)
    finally:
        port.close()
        can_slcan.release(token)
        pty.close()
    assert not port.is_open
