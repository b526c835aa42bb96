"""The exhibit supervisor: runs the schedule, recovers from faults, lets an operator take over.

One main loop (:meth:`Supervisor.run`, or :meth:`Supervisor.step` from tests) does everything in
order, so nothing needs locks: read the controllers, tick the player, start what is due, persist
state, write the health file, ping the systemd watchdog. If the loop hangs, the pings stop.

Schedule rules:

- an occurrence is *due* at its instant; it starts as soon as no other show plays, if that is at
  most ``late_start_s`` after its instant, else it is *missed* (counted, logged);
- a stop that waits for GO gets one after ``auto_go_s`` (unattended);
- between shows the idle behaviour runs; in quiet hours the dome is dark.

Faults: any exception from the player is a fault of the ``player`` part: it is closed, and a
new one is built after a backoff (1, 2, 4 ... 60 s); the show that was playing resumes at the cue
it had reached. Lost controllers are reopened by the command stream (``controller`` faults).

Crash recovery: the state (current show and cue, occurrences done, counters) is written
atomically to ``state_dir/state.json`` on every change. A new supervisor built on the same folder
resumes the interrupted show at its cue if the crash is at most ``late_start_s`` ago, and treats
occurrences that came due while it was down by the late-start rule.

Operator take-over: any command from a controller switches to ``operator`` mode. GO with no show
playing starts the operator show (``[operator] show``, else the next scheduled show); other
commands go to the show in progress; STOP ends it. STOP with no show playing, or
``hand_back_after_s`` without input and no show playing, hands back to the schedule.
"""

from __future__ import annotations

import datetime as dt
import logging
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from domepilot.console.errors import ShowUnavailable
from domepilot.console.exhibit.backoff import Backoff
from domepilot.console.exhibit.calendar import Occurrence, next_occurrence, occurrences
from domepilot.console.exhibit.clock import Clock
from domepilot.console.exhibit.controls import Controls
from domepilot.console.exhibit.notify import SdNotifier
from domepilot.console.exhibit.persist import DamagedFile, atomic_write_json, read_json
from domepilot.console.exhibit.player import PlayerStatus, ShowPlayer
from domepilot.console.exhibit.schedule import Schedule
from domepilot.console.operator.escape import EscapeGuard
from domepilot.devices.commands import Command, CommandKind
from domepilot.devices.notices import DeviceNotice, NoticeKind
from domepilot.engine.formats.errors import FormatError
from domepilot.limits import STATE_RETRY_S

log = logging.getLogger("exhibit")

STATE_VERSION = 1
_DONE_KEEP = 500  # occurrence keys remembered (a few days of shows) to never run one twice
_UTC = dt.UTC


def _iso(t: dt.datetime | None) -> str | None:
    return None if t is None else t.astimezone(_UTC).strftime("%Y-%m-%dT%H:%M:%SZ")


def _parse_iso(text: Any) -> dt.datetime | None:
    if not isinstance(text, str):
        return None
    try:
        return dt.datetime.fromisoformat(text.replace("Z", "+00:00")).astimezone(_UTC)
    except ValueError:
        return None


@dataclass
class Current:
    """The show in progress: its occurrence key, entry, file, start and the cue reached."""

    key: str
    entry: str
    show: str
    started: dt.datetime
    cue_index: int = 0
    operator: bool = False
    waiting_since_s: float | None = None

    def as_dict(self) -> dict[str, Any]:
        return {"key": self.key, "entry": self.entry, "show": self.show,
                "started_utc": _iso(self.started), "cue_index": self.cue_index,
                "operator": self.operator}


class Supervisor:
    """Runs ``schedule`` with players from ``player_factory`` on ``clock``.

    ``state_dir`` holds ``state.json`` and ``health.json``; ``controls`` may be None (no
    controllers). ``health_every_s`` is in clock seconds.
    """

    def __init__(self, schedule: Schedule, player_factory: Callable[[], ShowPlayer],
                 clock: Clock, state_dir: str | Path, *, controls: Controls | None = None,
                 notifier: SdNotifier | None = None, health_every_s: float = 5.0,
                 backoff: Backoff | None = None, on_health: Callable[[dict], None] | None = None
                 ) -> None:
        self.schedule = schedule
        self.player_factory = player_factory
        self.clock = clock
        self.state_dir = Path(state_dir)
        self.state_path = self.state_dir / "state.json"
        self.health_path = self.state_dir / "health.json"
        self.controls = controls
        # Esc (the keyboard mapping's STOP) counts on its second press within 2 s of real time,
        # as in play and rehearse: a reflex or a clicker's Esc does not end the show.
        self.esc_guard = EscapeGuard(time.monotonic, _LogConfirm())
        self.notifier = notifier or SdNotifier(env={})
        self.health_every_s = health_every_s
        self.backoff = backoff or Backoff()
        self.on_health = on_health

        self.mode = "schedule"
        self.activity = "starting"
        self.current: Current | None = None
        self.pending: list[Occurrence] = []
        self.done: list[str] = []
        self.faults: Counter[str] = Counter()
        self.recovered: Counter[str] = Counter()
        self.counts: Counter[str] = Counter()  # shows_run, missed, interrupted, auto_go, ...
        self.history: list[dict[str, Any]] = []  # finished shows this process (for tests/soak)
        self.player: ShowPlayer | None = None
        self.player_restart_s: float | None = 0.0  # build the first player on the first step
        self.last_status: PlayerStatus | None = None
        self.started_utc = clock.now()
        self.started_mono_s = clock.monotonic()
        self.operator_input_s: float | None = None
        self._checked_until = self.started_utc
        self._upcoming: list[Occurrence] = []
        self._horizon = self.started_utc
        self._resume: Current | None = None
        self._dirty = True
        self._next_health_s = -1e300
        self._stop = False
        self._pushed_state: tuple[str, int | None] | None = None
        self._state_failing = False       # the last write of state.json failed
        self._health_failing = False      # the last write of health.json failed
        self._state_retry_s = -1e300      # monotonic time of the next try while it fails
        self._load_state()

    # -- persisted state -------------------------------------------------------------------

    def _load_state(self) -> None:
        try:
            doc = read_json(self.state_path)
        except DamagedFile as exc:
            log.error("%s; starting from the schedule", exc)
            return
        if doc is None:
            return
        if not isinstance(doc, dict) or doc.get("version") != STATE_VERSION:
            log.error("%s: state file of another version; starting from the schedule",
                      self.state_path)
            return
        kept = (list(self.done), self.faults.copy(), self.recovered.copy(), self.counts.copy(),
                self._checked_until, self._resume)
        try:
            self._restore(doc)
        except (TypeError, ValueError, AttributeError, KeyError, OverflowError) as exc:
            # Wrong types in a damaged file ("done": null, "counts": {"shows_run": "many"}):
            # logged and ignored, as if there were none.
            (self.done, self.faults, self.recovered, self.counts, self._checked_until,
             self._resume) = kept
            log.error("%s: damaged state file (%s: %s); starting from the schedule",
                      self.state_path, type(exc).__name__, exc)

    def _restore(self, doc: dict[str, Any]) -> None:
        now = self.clock.now()
        saved = _parse_iso(doc.get("saved_utc")) or now
        for key, kind in (("done", list), ("faults", dict), ("recovered", dict), ("counts", dict)):
            if key in doc and not isinstance(doc[key], kind):
                raise TypeError(f"{key!r} must be {'a list' if kind is list else 'an object'}, "
                                f"got {type(doc[key]).__name__}")
        self.done = [str(k) for k in doc.get("done", [])][-_DONE_KEEP:]
        self.faults.update({str(k): int(v) for k, v in doc.get("faults", {}).items()})
        self.recovered.update({str(k): int(v) for k, v in doc.get("recovered", {}).items()})
        self.counts.update({str(k): int(v) for k, v in doc.get("counts", {}).items()})
        self.counts["restarts"] += 1
        checked = _parse_iso(doc.get("checked_until_utc"))
        if checked is not None and checked <= now:
            self._checked_until = checked
        cur = doc.get("current")
        if isinstance(cur, dict) and cur.get("key"):
            c = Current(key=str(cur["key"]), entry=str(cur.get("entry", "")),
                        show=str(cur.get("show", "")),
                        started=_parse_iso(cur.get("started_utc")) or saved,
                        cue_index=int(cur.get("cue_index", 0) or 0),
                        operator=bool(cur.get("operator", False)))
            if (now - saved).total_seconds() <= self.schedule.late_start_s and not c.operator:
                self._resume = c
                log.warning("resuming %s (%s) at cue %d after a restart", c.entry, c.key,
                            c.cue_index)
            else:
                self.counts["interrupted"] += 1
                log.warning("show %s (%s) was interrupted %.0f s ago; not resumed", c.entry,
                            c.key, (now - saved).total_seconds())
        log.info("state restored from %s (saved %s)", self.state_path, _iso(saved))

    def _save_state(self) -> None:
        cur = self.current or self._resume
        doc = {"version": STATE_VERSION, "saved_utc": _iso(self.clock.now()),
               "schedule": str(self.schedule.path), "mode": self.mode,
               "current": cur.as_dict() if cur is not None else None,
               "done": self.done[-_DONE_KEEP:], "checked_until_utc": _iso(self._checked_until),
               "faults": dict(self.faults), "recovered": dict(self.recovered),
               "counts": dict(self.counts)}
        try:
            atomic_write_json(self.state_path, doc)
        except (OSError, FormatError) as exc:
            # A full disk or a read-only folder must not end the exhibit: keep playing, keep the
            # state in memory, try again (at most once a few seconds), warn once per outage.
            self._state_retry_s = self.clock.monotonic() + STATE_RETRY_S
            if not self._state_failing:
                log.warning("could not write %s: %s; the exhibit goes on, retrying every %g s",
                            self.state_path, getattr(exc, "strerror", None) or exc, STATE_RETRY_S)
            self._state_failing = True
            return
        if self._state_failing:
            log.warning("%s written again", self.state_path)
        self._state_failing = False
        self._dirty = False

    # -- the loop --------------------------------------------------------------------------

    def run(self, until: dt.datetime | None = None, tick_s: float = 0.05) -> None:
        """Run until ``stop()`` or the clock passes ``until``; ``tick_s`` in clock seconds."""
        self.step()
        begin = getattr(self.clock, "begin", None)   # a held virtual clock starts once all is ready
        if begin is not None:
            begin()
        self.notifier.ready(self.status_line())
        while not self._stop and (until is None or self.clock.now() < until):
            self.clock.sleep(tick_s)
            self.step()
        self.notifier.stopping()

    def stop(self) -> None:
        """Ask :meth:`run` to return after the current step (e.g. from a signal handler)."""
        self._stop = True

    def step(self) -> None:
        """One pass of the main loop."""
        now = self.clock.now()
        now_s = self.clock.monotonic()
        self._read_controls(now_s)
        self._ensure_player(now_s)
        self._tick_player(now_s)
        self._collect_due(now)
        self._maybe_hand_back(now_s)
        self._start_next(now, now_s)
        if self._dirty and now_s >= self._state_retry_s:
            self._save_state()
        if now_s >= self._next_health_s:
            self._next_health_s = now_s + self.health_every_s
            self.write_health()
        self.notifier.ping_if_due()

    def close(self) -> None:
        """Save state, close the player and the controllers."""
        self._save_state()
        self._close_player()
        if self.controls is not None:
            self.controls.close()
        self.notifier.close()

    # -- parts -----------------------------------------------------------------------------

    def _fault(self, part: str, exc: BaseException, now_s: float) -> None:
        self.faults[part] += 1
        self._dirty = True
        log.error("%s fault: %r", part, exc, exc_info=not isinstance(exc, (OSError,)))

    def _close_player(self) -> None:
        if self.player is not None:
            try:
                self.player.close()
            except Exception as exc:  # noqa: BLE001 - it is being replaced anyway
                log.warning("player close failed: %r", exc)
            self.player = None

    def _player_failed(self, exc: BaseException, now_s: float) -> None:
        self._fault("player", exc, now_s)
        self._close_player()
        self.player_restart_s = self.backoff.on_fault(now_s)
        if self.current is not None:
            self._resume = self.current  # play on from the cue it had reached
            self.current = None
        self.activity = "recovering"
        log.warning("restarting the player in %.1f s", self.player_restart_s - now_s)

    def _ensure_player(self, now_s: float) -> None:
        if self.player is not None or self.player_restart_s is None \
                or now_s < self.player_restart_s:
            return
        first = self.faults["player"] == 0 and self.activity == "starting"
        try:
            self.player = self.player_factory()
        except Exception as exc:  # noqa: BLE001 - building the renderer can fail; retry
            self._player_failed(exc, now_s)
            return
        self.player_restart_s = None
        if not first and self.faults["player"] > self.recovered["player"]:
            # one good restart clears every fault since the last one (build retries included)
            self.recovered["player"] = self.faults["player"]
            log.info("player restarted")
        self.activity = "none"
        self._dirty = True
        if self._resume is not None:
            c, self._resume = self._resume, None
            self._begin(c, now_s)

    def _tick_player(self, now_s: float) -> None:
        if self.player is None:
            return
        try:
            status = self.player.tick(now_s)
        except Exception as exc:  # noqa: BLE001 - any player failure is a fault to recover
            self._player_failed(exc, now_s)
            return
        self.last_status = status
        for r in status.parts:
            if r.event == "fault":
                self._dirty = True
                self.faults[r.part] += 1
                log.error("%s fault: %s", r.part, r.message)
            elif self.faults[r.part] > self.recovered[r.part]:
                # one good restart clears every fault of that part before it
                self.recovered[r.part] = self.faults[r.part]
                self._dirty = True
                log.info("%s restarted", r.part)
        cur = self.current
        if cur is None:
            return
        if status.cue_index is not None and status.cue_index != cur.cue_index:
            cur.cue_index = status.cue_index
            self._dirty = True
        for state, cue_index in status.passed:   # every state the show went through, in order
            self._push_state(state, cue_index)
        if status.state:
            self._push_state(status.state, status.cue_index)
        if status.finished or status.activity != "show":
            self._finish(now_s, "finished")
            return
        if status.waiting_for_go and self.schedule.auto_go_s is not None \
                and not (cur.operator or self.mode == "operator"):
            if cur.waiting_since_s is None:
                cur.waiting_since_s = now_s
            elif now_s - cur.waiting_since_s >= self.schedule.auto_go_s:
                cur.waiting_since_s = None
                self.counts["auto_go"] += 1
                self._player_call(lambda p: p.command(CommandKind.GO, now_s), now_s)
        else:
            cur.waiting_since_s = None

    def _push_state(self, state: str, cue_index: int | None) -> None:
        """Lamps on the boxes, sent only when the state changes."""
        if self.controls is None or (state, cue_index) == self._pushed_state:
            return
        self._pushed_state = (state, cue_index)
        try:
            self.controls.set_state(state, cue_index)
        except Exception as exc:  # noqa: BLE001 - lamps must never stop a show
            log.warning("could not send state to the controllers: %r", exc)

    def _player_call(self, fn: Callable[[ShowPlayer], None], now_s: float) -> bool:
        if self.player is None:
            return False
        try:
            fn(self.player)
        except Exception as exc:  # noqa: BLE001
            self._player_failed(exc, now_s)
            return False
        return True

    # -- schedule --------------------------------------------------------------------------

    def _refresh_upcoming(self, now: dt.datetime) -> None:
        """Keep the occurrences of the next two days in memory (computed once a day)."""
        if now + dt.timedelta(days=1) < self._horizon:
            return
        start = max(self._horizon, self._checked_until)
        end = now + dt.timedelta(days=2)
        self._upcoming.extend(o for o in occurrences(self.schedule, start, end)
                              if o.key not in self.done)
        self._upcoming.sort()
        self._horizon = end

    def _collect_due(self, now: dt.datetime) -> None:
        self._refresh_upcoming(now)
        while self._upcoming and self._upcoming[0].due <= now:
            o = self._upcoming.pop(0)
            if o.key in self.done or any(p.key == o.key for p in self.pending):
                continue
            if self.current is not None and self.current.key == o.key:
                continue
            if self._resume is not None and self._resume.key == o.key:
                continue
            self.pending.append(o)
            log.info("due: %s at %s (local %s)", o.entry, _iso(o.due), o.local.isoformat())
        if now > self._checked_until:
            self._checked_until = now
        late = self.schedule.late_start_s
        keep = []
        for o in self.pending:
            if (now - o.due).total_seconds() > late:
                self.counts["missed"] += 1
                if self.mode == "operator":
                    self.counts["missed_operator"] += 1
                self._mark_done(o.key)
                log.warning("missed %s (%s): could not start within %.0f s", o.entry, o.key,
                            late)
            else:
                keep.append(o)
        self.pending = keep

    def _mark_done(self, key: str) -> None:
        self.done.append(key)
        if len(self.done) > _DONE_KEEP:
            del self.done[: len(self.done) - _DONE_KEEP]
        self._dirty = True

    def _start_next(self, now: dt.datetime, now_s: float) -> None:
        if self.player is None or self.current is not None:
            return
        if self.mode == "schedule" and self.pending:
            o = self.pending.pop(0)
            entry = self.schedule.entry(o.entry)
            self._begin(Current(key=o.key, entry=o.entry, show=str(entry.show), started=now),
                        now_s)
            return
        local = now.astimezone(self.schedule.timezone).replace(tzinfo=None)
        want = "dark" if self.schedule.is_quiet(local) else "idle"
        if want != self.activity:
            if want == "dark":
                still = self.schedule.quiet_image(local)    # None: black
                ok = self._player_call(lambda p: p.go_dark(now_s, still=still), now_s)
            else:
                ok = self._player_call(lambda p: p.start_idle(self.schedule.idle, now_s), now_s)
            if ok:
                self.activity = want
                self._dirty = True
                log.info("dome %s", "dark (quiet hours)" if want == "dark"
                         else f"idle: {self.schedule.idle.label}")
                self._push_state(want, None)

    def _begin(self, c: Current, now_s: float) -> None:
        resumed = c.cue_index > 0
        if self.player is None:
            self._resume = c
            return
        try:
            self.player.start_show(Path(c.show), now_s, from_cue=c.cue_index)
        except ShowUnavailable as exc:
            self._show_unavailable(c, exc)
            return
        except Exception as exc:  # noqa: BLE001 - a player fault: rebuild, then start it again
            self._player_failed(exc, now_s)
            self._resume = c
            return
        self.current = c
        self.activity = "show"
        self._dirty = True
        if resumed:
            self.counts["resumed"] += 1
        log.info("%s %s (%s)%s", "resuming" if resumed else "starting", c.entry, c.key,
                 f" at cue {c.cue_index}" if resumed else "")

    def _show_unavailable(self, c: Current, exc: ShowUnavailable) -> None:
        """A show file that cannot be played: skip this occurrence; the player is healthy, so
        the exhibit goes on (the fault counts as recovered). An edited file is loaded again at
        its next occurrence."""
        self.faults["show"] += 1
        self.recovered["show"] += 1
        self.counts["show_failed"] += 1
        if not c.operator:
            self._mark_done(c.key)
        self.activity = "none"
        self.history.append({"key": c.key, "entry": c.entry, "started_utc": _iso(c.started),
                             "ended_utc": _iso(self.clock.now()), "how": f"failed: {exc}",
                             "operator": c.operator})
        self._dirty = True
        log.error("cannot play %s (%s): %s", c.entry, c.key, exc)

    def _finish(self, now_s: float, how: str) -> None:
        c = self.current
        if c is None:
            return
        self.current = None
        self.activity = "none"
        if not c.operator:
            self._mark_done(c.key)
            self.counts["shows_run"] += 1
        else:
            self.counts["operator_shows"] += 1
        self.history.append({"key": c.key, "entry": c.entry, "started_utc": _iso(c.started),
                             "ended_utc": _iso(self.clock.now()), "how": how,
                             "operator": c.operator})
        self._dirty = True
        log.info("%s %s (%s)", how, c.entry, c.key)

    # -- operator --------------------------------------------------------------------------

    def _read_controls(self, now_s: float) -> None:
        if self.controls is None:
            return
        try:
            commands, notices = self.controls.poll(now_s)
        except Exception as exc:  # noqa: BLE001 - the exhibit goes on without controllers
            self._fault("controller", exc, now_s)
            return
        for n in notices:
            self._on_notice(n)
        for c in self.esc_guard.filter(commands):
            self.operator_command(c, now_s)

    def _on_notice(self, n: DeviceNotice) -> None:
        if n.kind is NoticeKind.LOST:
            self.faults["controller"] += 1
            self._dirty = True
        elif n.kind is NoticeKind.REOPENED \
                and self.faults["controller"] > self.recovered["controller"]:
            # a controller open again (reopened, or opened by a restarted exhibit) heals a loss
            self.recovered["controller"] += 1
            self._dirty = True

    def operator_command(self, command: Command | CommandKind, now_s: float) -> None:
        """Handle a controller command: take over, forward, or hand back."""
        kind = command.kind if isinstance(command, Command) else command
        self.operator_input_s = now_s
        if self.mode != "operator":
            self.mode = "operator"
            self.counts["take_overs"] += 1
            self._dirty = True
            log.info("operator took over (%s)", kind.value)
        playing = self.current is not None
        if kind is CommandKind.STOP:
            if playing:
                self._player_call(lambda p: p.command(CommandKind.STOP, now_s), now_s)
                self._finish(now_s, "stopped by the operator")
            else:
                self.hand_back("STOP with no show playing")
            return
        if kind is CommandKind.GO and not playing:
            show = self._operator_show()
            if show is not None and self.player is not None:
                self._begin(Current(key=f"operator@{_iso(self.clock.now())}", entry="operator",
                                    show=str(show), started=self.clock.now(), operator=True),
                            now_s)
            return
        if playing:
            self._player_call(lambda p: p.command(kind, now_s), now_s)

    def _operator_show(self) -> Path | None:
        if self.schedule.operator_show is not None:
            return self.schedule.operator_show
        nxt = next_occurrence(self.schedule, self.clock.now())
        name = nxt.entry if nxt is not None else self.schedule.entries[0].name
        return self.schedule.entry(name).show

    def hand_back(self, why: str) -> None:
        """Return control to the schedule."""
        if self.mode == "schedule":
            return
        self.mode = "schedule"
        self.activity = "none"  # re-enter idle/dark by the schedule
        self._dirty = True
        log.info("handed back to the schedule (%s)", why)

    def _maybe_hand_back(self, now_s: float) -> None:
        if self.mode != "operator" or self.current is not None:
            return
        if self.operator_input_s is None or \
                now_s - self.operator_input_s >= self.schedule.hand_back_after_s:
            self.hand_back(f"no operator input for {self.schedule.hand_back_after_s:.0f} s")

    # -- health ----------------------------------------------------------------------------

    def status_line(self) -> str:
        """One line for ``systemctl status``."""
        if self.current is not None:
            return f"{self.mode}: playing {self.current.entry} (cue {self.current.cue_index})"
        return f"{self.mode}: {self.activity}"

    def health(self) -> dict[str, Any]:
        """The health document (what the file and the endpoint serve)."""
        now = self.clock.now()
        nxt = self.pending[0] if self.pending else (
            self._upcoming[0] if self._upcoming else None)
        failed = ["player"] if self.player is None and self.player_restart_s is not None else []
        if self.player is not None and self.last_status is not None:
            failed.extend(self.last_status.down)
        if self.controls is not None and self.controls.waiting:
            failed.append("controller")
        cur = self.current
        return {
            "status": "ok" if not failed else "degraded",
            "now_utc": _iso(now), "started_utc": _iso(self.started_utc),
            "uptime_s": round(self.clock.monotonic() - self.started_mono_s, 3),
            "schedule": str(self.schedule.path), "timezone": self.schedule.timezone.key,
            "mode": self.mode, "activity": self.activity,
            "playing": None if cur is None else {
                "entry": cur.entry, "show": cur.show, "key": cur.key,
                "started_utc": _iso(cur.started), "cue_index": cur.cue_index,
                "state": self.last_status.state if self.last_status else "",
                "operator": cur.operator},
            "next_show": None if nxt is None else {
                "entry": nxt.entry, "due_utc": _iso(nxt.due),
                "local": nxt.local.isoformat(timespec="minutes")},
            "faults": dict(self.faults), "recovered": dict(self.recovered),
            "failed_parts": failed,
            "counts": dict(self.counts),
            "controllers": {"waiting": self.controls.waiting if self.controls else [],
                            "open": [c.url for c in self.controls.stream.controllers]
                            if self.controls else []},
            "pid_time_s": round(time.process_time(), 3),
        }

    def write_health(self) -> None:
        """Write ``health.json`` atomically (and hand it to ``on_health``)."""
        doc = self.health()
        try:
            atomic_write_json(self.health_path, doc)
            if self._health_failing:
                log.warning("%s written again", self.health_path)
            self._health_failing = False
        except (OSError, FormatError) as exc:
            if not self._health_failing:   # once per outage, not at every health tick
                log.warning("could not write %s: %s; retrying", self.health_path, exc)
            self._health_failing = True
        if self.on_health is not None:
            self.on_health(doc)
        self.notifier.status(self.status_line())


class _LogConfirm:
    """The Esc guard's ``confirm`` events as log lines (the supervisor has no event log)."""

    def write(self, event: str, t_mono_s: float, **fields: Any) -> None:
        log.info("%s (%s from %s)", fields.get("reason", event), fields.get("input"), fields.get("source"))
