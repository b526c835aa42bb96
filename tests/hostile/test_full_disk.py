"""A full disk never ends a show: the event log and the exhibit's state.json on a full disk.

Two disks, each test on both: a real 256 KiB tmpfs mounted by the test (root, Linux; skipped
where mounting is not allowed), and a stand-in that runs everywhere: the ``os`` module of the
one writer module (console/runner/events.py for the event log, engine/formats/atomic.py for
state.json and health.json) is replaced by one whose writes fail with ENOSPC once the bytes
left are used up, a write that starts with room writing only what fits, as a real file system
does at its last bytes. The disk is filled before the show; space is freed when the first
warning is logged, and the retry interval is set to 0, so the log and the state file must
resume during the show. Each line of the log is whole JSON, none is lost, the show finishes.
"""

from __future__ import annotations

import errno
import json
import logging
import os
import subprocess
import uuid
from pathlib import Path

import pytest

from tests.hostile.conftest import run_cli

ROOT = Path(__file__).resolve().parents[2]


class SmallDisk:
    """A 256 KiB tmpfs at ``path``; ``fill()`` takes every free byte, ``free()`` gives them back."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.filler = path / "filler.bin"

    def fill(self) -> None:
        with open(self.filler, "ab", buffering=0) as fh:
            chunk = b"\0" * 4096
            try:
                while True:
                    fh.write(chunk)
            except OSError as exc:
                assert exc.errno == errno.ENOSPC
        with open(self.filler, "ab", buffering=0) as fh:   # the last bytes of a page, one at a time
            try:
                while True:
                    fh.write(b"\0")
            except OSError as exc:
                assert exc.errno == errno.ENOSPC

    def free(self) -> None:
        self.filler.unlink(missing_ok=True)


class StandInDisk:
    """A folder whose writes through the patched writer modules fail with ENOSPC while it is
    full: ``fill(room_bytes)`` leaves that many bytes, ``free()`` ends the outage."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.room: int | None = None      # None: as much room as the real disk has

    def fill(self, room_bytes: int = 0) -> None:
        self.room = room_bytes

    def free(self) -> None:
        self.room = None

    def take(self, wanted: int) -> int:
        """Bytes of a ``wanted``-byte write that fit (all of them when not full)."""
        if self.room is None:
            return wanted
        n = min(wanted, self.room)
        self.room -= n
        return n


def _enospc() -> OSError:
    return OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))


class _FileOnAFullDisk:
    """A text file from ``os.fdopen`` whose writes stop where the stand-in disk is full."""

    def __init__(self, fh, disk: StandInDisk) -> None:
        self._fh, self._disk = fh, disk

    def write(self, text: str) -> int:
        size = len(text.encode("utf-8"))
        if self._disk.take(size) < size:
            raise _enospc()
        return self._fh.write(text)

    def __getattr__(self, name: str):
        return getattr(self._fh, name)

    def __enter__(self):
        return self

    def __exit__(self, *exc) -> None:
        self._fh.close()


class _OsOnAFullDisk:
    """``os`` as one writer module sees it: ``write`` and the files of ``fdopen`` go through the
    stand-in disk; everything else is the real module."""

    def __init__(self, disk: StandInDisk) -> None:
        self._disk = disk

    def __getattr__(self, name: str):
        return getattr(os, name)

    def write(self, fd: int, data) -> int:
        n = self._disk.take(len(data))
        if n == 0 and len(data):
            raise _enospc()
        return os.write(fd, bytes(data[:n]))

    def fdopen(self, fd: int, *args, **kwargs):
        return _FileOnAFullDisk(os.fdopen(fd, *args, **kwargs), self._disk)


def _tmpfs(tmp_path: Path):
    mnt = tmp_path / f"disk-{uuid.uuid4().hex[:6]}"
    mnt.mkdir()
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(mnt)],
                          capture_output=True, text=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here ({done.stderr.strip() or done.returncode}); "
                    "the stand-in disk runs the same test")
    return mnt


@pytest.fixture
def small_disk(tmp_path):
    """The real tmpfs (for the writers the stand-in does not patch)."""
    mnt = _tmpfs(tmp_path)
    try:
        yield SmallDisk(mnt)
    finally:
        subprocess.run(["umount", "-l", str(mnt)], capture_output=True)


@pytest.fixture(params=["tmpfs", "stand-in"])
def full_disk(request, tmp_path, monkeypatch):
    """Each test on the real tmpfs and on the stand-in disk."""
    if request.param == "stand-in":
        from domepilot.console.runner import events as events_module
        from domepilot.engine.formats import atomic as atomic_module

        disk = StandInDisk(tmp_path / "stand-in")
        disk.path.mkdir()
        for module in (events_module, atomic_module):
            monkeypatch.setattr(module, "os", _OsOnAFullDisk(disk))
        yield disk
        return
    mnt = _tmpfs(tmp_path)
    try:
        yield SmallDisk(mnt)
    finally:
        subprocess.run(["umount", "-l", str(mnt)], capture_output=True)


class FreeOnWarning(logging.Handler):
    """Frees the disk at the first warning that names ``words`` (and counts those warnings)."""

    def __init__(self, disk: SmallDisk | StandInDisk, words: str) -> None:
        super().__init__(logging.WARNING)
        self.disk, self.words, self.count, self.messages = disk, words, 0, []

    def emit(self, record: logging.LogRecord) -> None:
        message = record.getMessage()
        self.messages.append(message)
        if self.words in message:
            self.count += 1
            self.disk.free()


def _lines(path: Path) -> list[dict]:
    raw = path.read_bytes()
    assert raw.endswith(b"\n"), "the log ends in the middle of a line"
    return [json.loads(line) for line in raw.decode("utf-8").splitlines()]


@pytest.mark.timeout(60)
def test_the_event_log_never_holds_half_a_line_and_resumes_in_order(full_disk, monkeypatch):
    from domepilot.console.runner import events as events_module
    from domepilot.console.runner.events import EventLog

    monkeypatch.setattr(events_module, "LOG_RETRY_S", 3600.0)   # no retry until we say so
    small_disk = full_disk
    path = small_disk.path / "events.jsonl"
    log = EventLog(path)
    for i in range(3):
        log.write("note", i, reason="before")
    if isinstance(small_disk, StandInDisk):
        small_disk.fill(1000)                    # ten lines and a bit: the last one is cut
    else:
        small_disk.fill()
    for i in range(3, 200):                      # the page's slack fills mid-line, then ENOSPC
        log.write("note", i, reason="x" * 40)
    assert log.failing
    written = _lines(path)                       # whole lines only, a prefix of the records
    assert written == log.records[:len(written)] and len(written) < 200
    small_disk.free()
    monkeypatch.setattr(events_module, "LOG_RETRY_S", 0.0)
    log.write("note", 200, reason="after")
    log.close()
    assert _lines(path) == log.records and len(log.records) == 201


@pytest.mark.timeout(120)
def test_play_on_a_full_disk_finishes_the_show_and_the_log_resumes(full_disk, tmp_path, capsys, monkeypatch):
    from domepilot.console.runner import events as events_module

    monkeypatch.setattr(events_module, "LOG_RETRY_S", 0.0)
    script = tmp_path / "go.toml"
    script.write_text('[[press]]\non_state = "standby"\nafter_s = 0.1\ncommand = "go"\n'
                      '[[press]]\non_state = "holding"\nafter_s = 0.1\ncommand = "go"\n', encoding="utf-8")
    argv = ["play", "thesis_example", "--headless", "--fast", "--fps", "10", "--controller", f"script://{script}"]
    status, _, err = run_cli(capsys, argv + ["--events", tmp_path / "baseline.jsonl"])   # a disk with room
    assert status == 0, err
    baseline = _lines(tmp_path / "baseline.jsonl")
    small_disk = full_disk
    handler = FreeOnWarning(small_disk, "cannot write")
    logging.getLogger("domepilot.events").addHandler(handler)
    small_disk.fill()
    try:
        status, _, err = run_cli(capsys, argv + ["--events", small_disk.path / "events.jsonl"])
    finally:
        logging.getLogger("domepilot.events").removeHandler(handler)
    assert status == 0, err
    assert handler.count == 1                     # warned once
    assert any("written again" in m for m in handler.messages)
    records = _lines(small_disk.path / "events.jsonl")
    # The show's course, state by state, in order, as on a disk with room: none lost, none cut.
    # (A box's presses arrive from its own thread: where its command, ignored and stop-ended
    # events fall between the states depends on the machine's load, not on the disk.)
    def course(rs):
        return [(r["to"], r.get("cue")) for r in rs if r["event"] == "state"]

    assert course(records) == course(baseline)
    assert len(records) >= len(course(baseline))
    assert [r["to"] for r in records if r["event"] == "state"][-1] == "finished"


@pytest.mark.timeout(120)
def test_exhibit_on_a_full_disk_keeps_playing_and_writes_its_state_when_it_can(full_disk, capsys, monkeypatch):
    from domepilot.console.exhibit import supervisor as supervisor_module

    monkeypatch.setattr(supervisor_module, "STATE_RETRY_S", 0.0)
    small_disk = full_disk
    handler = FreeOnWarning(small_disk, "could not write")
    logging.getLogger("exhibit").addHandler(handler)
    state = small_disk.path / "state"
    state.mkdir()
    small_disk.fill()                             # full before the exhibit starts
    try:
        status, _, err = run_cli(capsys, [
            "exhibit", ROOT / "shows" / "schedules" / "museum_day.toml", "--dry-run", "--clock", "virtual",
            "--speed", "600", "--start", "2026-12-19T09:59:50", "--until", "2026-12-19T10:08:00",
            "--state-dir", state])
    finally:
        logging.getLogger("exhibit").removeHandler(handler)
    assert status == 0, err
    assert handler.count >= 1 and any("written again" in m for m in handler.messages)
    doc = json.loads((state / "state.json").read_text(encoding="utf-8"))
    # the 10:00 tour (4 cues of 60 s, each GO-stop given its GO after 10 s) ran to its end
    assert doc["counts"].get("shows_run") == 1 and doc["current"] is None, doc
    assert doc["done"] == ["tour@2026-12-19T09:00:00Z"]
    assert json.loads((state / "health.json").read_text(encoding="utf-8"))["counts"]["shows_run"] == 1
    assert not [p for p in state.iterdir() if p.name.startswith(".") or p.suffix == ".tmp"], \
        "a temporary file was left behind"


def test_a_state_file_is_written_with_the_umask_like_any_file(tmp_path):
    from domepilot.console.exhibit.persist import atomic_write_json

    old = os.umask(0o022)
    try:
        atomic_write_json(tmp_path / "state.json", {"a": 1})
        plain = tmp_path / "plain"
        plain.write_text("x")
    finally:
        os.umask(old)
    assert (tmp_path / "state.json").stat().st_mode & 0o777 == plain.stat().st_mode & 0o777 == 0o644


@pytest.mark.timeout(60)
def test_a_frame_that_does_not_fit_leaves_no_part_file(small_disk):
    from domepilot.engine.render._encoder import encode

    small_disk.fill()
    target = small_disk.path / "frame_000000.png"
    noise = os.urandom(64 * 64 * 3)               # does not compress: needs more than the free bytes
    with pytest.raises(OSError) as err:
        encode(str(target), "png", 64, 64, noise)
    assert err.value.errno == errno.ENOSPC
    assert sorted(p.name for p in small_disk.path.iterdir()) == ["filler.bin"]


@pytest.mark.timeout(60)
def test_the_exhibit_log_file_on_a_full_disk_says_so_once_and_resumes(small_disk, capsys):
    from domepilot.console.exhibit.logs import setup_logging

    log = logging.getLogger("exhibit.test")
    handler = setup_logging(small_disk.path / "exhibit.log")
    try:
        log.info("before")
        small_disk.fill()
        for i in range(50):
            log.info("during %d %s", i, "x" * 200)
        err = capsys.readouterr().err
        assert err.count("cannot write the log file") == 1 and "Traceback" not in err
        small_disk.free()
        log.info("after")
        handler.flush()
        assert "written again" in capsys.readouterr().err
    finally:
        logging.getLogger().removeHandler(handler)
        handler.close()
    text = (small_disk.path / "exhibit.log").read_text()
    assert "before" in text and "after" in text
