"""Frame pacing for live outputs: each frame is drawn for the instant it will be shown.

Frames are due on a grid of slots ``start + k / fps`` of the wall clock (monotonic). Before
drawing, :meth:`LivePacer.next_instant` picks the first slot the frame can still make (its
measured time to the screen ahead: see :meth:`LivePacer._lead_time_s`), and the runner is
ticked for that instant, so the show clock follows the wall clock. When the machine falls
behind, the slots it cannot make are skipped: frames are dropped, never time. With vsync the
frame then waits for the slot after; without, it is drawn for the instant it will be ready and
shown then (off the grid). A frame shown more than ``late_tolerance_s`` after its instant is
late. Drops and late frames are counted and logged as ``frames`` events (at most one per
``report_every_s``) with how late the worst one was. Without vsync the present (the swap) is
started its measured duration before the instant; ``quality`` (a
console.output.quality.QualityGovernor) hears of every frame's timing.

A loop may pick the next frame's instant *ahead*, while the frame before it is still being
finished (``next_instant(ahead_of=...)``): console.playback ticks the next frame while the GL
driver rasterises this one. The next frame's work then starts once this one is shown, so its
instant is this one's expected showing plus the measured work between two showings.
"""

from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any


@dataclass
class PacingStats:
    """Counts since the start: ``shown`` frames, ``late`` of them, ``dropped`` slots; ``max_late_s``
    the latest frame; ``frame_times_s`` the intervals between shown frames (for benchmarks)."""

    shown: int = 0
    late: int = 0
    dropped: int = 0
    max_late_s: float = 0.0
    frame_times_s: list[float] = field(default_factory=list)

    @property
    def fps(self) -> float:
        """Measured frame rate over the kept intervals (frames per second)."""
        total = sum(self.frame_times_s)
        return len(self.frame_times_s) / total if total > 0 else 0.0


@dataclass
class _Pending:
    """A frame whose instant was picked and that is not yet shown (clock s)."""

    instant_s: float
    picked_at_s: float
    skipped: int
    ahead: bool
    ready_at_s: float | None = None
    waited_at_s: float | None = None


class LivePacer:
    """Slots every ``1 / fps`` s of ``clock``; ``sleep`` waits (injectable for tests)."""

    KEEP_INTERVALS = 100_000
    KEEP_CYCLES = 60

    def __init__(self, fps: float, *, clock: Callable[[], float] = time.monotonic,
                 sleep: Callable[[float], None] = time.sleep, events: Any = None,
                 late_tolerance_s: float | None = None, report_every_s: float = 1.0,
                 vsync: bool = False, quality: Any = None) -> None:
        self.dt_s = 1.0 / float(fps)
        self.clock = clock
        self.sleep = sleep
        self.events = events
        self.late_tolerance_s = 0.5 * self.dt_s if late_tolerance_s is None else late_tolerance_s
        self.report_every_s = report_every_s
        self.vsync = vsync
        self.quality = quality          # a console.output.quality.QualityGovernor, or None
        self.start_s = clock()
        self.stats = PacingStats()
        self._slot = -1                 # the slot of the frame picked last
        self._work_s = 0.0              # estimated time from the start of a frame's work to ready
        self._work_spread_s = 0.0       # its mean deviation (same moving average)
        self._present_s = 0.0           # estimated time the present (swap) takes, without vsync
        self._lead_s = 0.0              # picked ahead: estimated time from the pick to the
                                        # frame before it being ready
        self._pending: deque[_Pending] = deque()
        self._cycles: deque[float] = deque(maxlen=self.KEEP_CYCLES)   # work + swap, s
        self._presents: deque[float] = deque(maxlen=15)                # swaps, s
        self._cycle_mean_s = 0.0        # moving average of work + swap
        self._last_shown_s: float | None = None
        self._report = {"late": 0, "dropped": 0, "max_late_s": 0.0}
        self._reported_at_s = self.start_s

    def instant(self, slot: int) -> float:
        return self.start_s + slot * self.dt_s

    def next_instant(self, ahead_of: float | None = None) -> float:
        """The instant (clock s) the next frame will be shown at: the next slot it can make, or
        without vsync, where it cannot make the next slot, the instant it will be ready.

        ``ahead_of``: the instant of the frame before it, picked but not yet shown; this frame's
        work starts once that one is on the screen."""
        now = self.clock()
        swap_s = 0.0 if self.vsync else self._present_s
        start = now
        if ahead_of is not None:
            # When the frame before it will be on the screen: at its instant, or later where
            # what is left of it (this pick's own work, then its swap) takes longer.
            start = max(ahead_of, now + self._lead_s + swap_s)
        earliest = start + self._lead_time_s(swap_s)
        slot = max(self._slot + 1, math.ceil((earliest - self.start_s) / self.dt_s - 1e-9))
        instant = self.instant(slot)
        if not self.vsync and self._slot >= 0 and slot > self._slot + 1:
            # Without vsync no refresh holds the frame back: one that cannot make the next slot
            # is drawn for the instant it will be ready and shown then, not a whole slot later
            # (a 40 ms frame at 30 fps is shown every 40 ms, not every 66.7 ms); it stands for
            # the last slot before that instant, and the slots passed before it are dropped.
            instant = earliest
            slot = max(self._slot + 1, math.floor((earliest - self.start_s) / self.dt_s + 1e-9))
        skipped = slot - self._slot - 1 if self._slot >= 0 else 0
        if skipped > 0:
            self.stats.dropped += skipped
            self._report["dropped"] += skipped
        self._slot = slot
        self._pending.append(_Pending(instant, now, skipped, ahead_of is not None))
        return instant

    def _lead_time_s(self, swap_s: float) -> float:
        """How long after its work starts a frame is to be shown (s).

        With vsync a frame not ready in time waits a whole refresh: the mean work and twice its
        spread, so that a frame that varies is still ready. Without, a frame shown a little
        after its instant is shown all the same, and only more than ``late_tolerance_s`` after
        counts as late: the time a frame takes from its start to the screen (its work and its
        swap, taken together: a long tick leaves the rasteriser more time, and the swap less to
        wait) is aimed at three frames in four in time, and at no more than one in fifty late,
        over the last :attr:`KEEP_CYCLES` frames (a single stall among them moves neither), and
        at no less than its moving average (which follows a machine slowing down)."""
        if self.vsync or len(self._cycles) < 8:
            return self._work_s + 2.0 * self._work_spread_s + swap_s
        ordered = sorted(self._cycles)
        last = len(ordered) - 1
        in_time = ordered[round(0.75 * last)]
        not_late = ordered[round(0.98 * last)] - self.late_tolerance_s
        # A moving average follows a machine slowing down (other work starting) within a few
        # frames, where the quantiles of the last 60 would take a dozen late frames to move.
        return max(in_time, not_late, self._cycle_mean_s)

    def _frame(self, instant_s: float) -> _Pending:
        """The pending frame of ``instant_s`` (frames are finished in the order picked)."""
        while self._pending:
            if self._pending[0].instant_s == instant_s:
                return self._pending[0]
            self._pending.popleft()      # picked and never shown (the loop gave it up)
        return _Pending(instant_s, self.clock(), 0, False)

    def wait_until(self, instant_s: float) -> None:
        """Sleep until the frame for ``instant_s`` is to be presented: with vsync half a frame
        before it (the swap then waits for the display's refresh); without, the present's
        measured duration before it (a software rasteriser finishes the frame and copies it to
        the X server in the swap), so that the frame is on the screen at its instant."""
        frame = self._frame(instant_s)
        frame.ready_at_s = self.clock()
        later = self._pending[1] if len(self._pending) > 1 else None
        if later is not None and later.ahead and self.stats.shown > 0:
            # The next frame was picked before this one was ready: how long before.
            lead = max(0.0, frame.ready_at_s - later.picked_at_s)
            self._lead_s = 0.7 * self._lead_s + 0.3 * lead
        target = instant_s - (0.5 * self.dt_s if self.vsync else self._present_s)
        wait = target - frame.ready_at_s
        if wait > 0:
            self.sleep(wait)
        frame.waited_at_s = self.clock()

    def shown(self, instant_s: float) -> float:
        """Record that the frame for ``instant_s`` is on screen now; returns how late (s, >= 0)."""
        now = self.clock()
        late_s = max(0.0, now - instant_s)
        frame = self._frame(instant_s)
        if self._pending:
            self._pending.popleft()
        # The work estimate (waits left out) is a moving average over a few frames; the first
        # frame (shaders compiled, buffers made) is left out of it. A frame picked ahead started
        # its work when the frame before it was shown; any other when its instant was picked.
        ready = frame.ready_at_s if frame.ready_at_s is not None else now
        began = frame.picked_at_s
        if frame.ahead and self._last_shown_s is not None:
            began = max(began, self._last_shown_s)
        cost = max(0.0, ready - began)
        present = max(0.0, now - (frame.waited_at_s if frame.waited_at_s is not None else now))
        if self.quality is not None and self.stats.shown > 0:
            self.quality.frame(now, late_s > self.late_tolerance_s, frame.skipped, cost + present)
        if self.stats.shown > 0:
            first = self.stats.shown == 1
            if not first:
                self._work_spread_s = 0.7 * self._work_spread_s + 0.3 * abs(cost - self._work_s)
            self._work_s = cost if first else 0.7 * self._work_s + 0.3 * cost
            # Capped at two frames: a stall in one swap must not make the next frames early,
            # but a big frame's copy to the X server is real (at 2048 px on llvmpipe it takes
            # longer than half a frame, the cap before, and every frame then counted late).
            present = min(present, 2.0 * self.dt_s)
            # The swap is started its typical duration before the instant: the median of the
            # last few (a moving average would stay high for frames after one stalled swap).
            self._presents.append(present)
            self._present_s = sorted(self._presents)[len(self._presents) // 2]
            cycle = cost + present
            self._cycles.append(cycle)
            self._cycle_mean_s = cycle if first else 0.7 * self._cycle_mean_s + 0.3 * cycle
        self.stats.shown += 1
        if self._last_shown_s is not None and len(self.stats.frame_times_s) < self.KEEP_INTERVALS:
            self.stats.frame_times_s.append(now - self._last_shown_s)
        self._last_shown_s = now
        if late_s > self.late_tolerance_s:
            self.stats.late += 1
            self.stats.max_late_s = max(self.stats.max_late_s, late_s)
            self._report["late"] += 1
            self._report["max_late_s"] = max(self._report["max_late_s"], late_s)
        if now - self._reported_at_s >= self.report_every_s:
            self.flush(now)
        return late_s

    def flush(self, now_s: float | None = None) -> None:
        """Log the late and dropped frames not yet logged (one ``frames`` event)."""
        now = self.clock() if now_s is None else now_s
        r = self._report
        if self.events is not None and (r["late"] or r["dropped"]):
            self.events.write("frames", now, late=r["late"], dropped=r["dropped"],
                              max_late_ms=round(1000.0 * r["max_late_s"], 2),
                              late_total=self.stats.late, dropped_total=self.stats.dropped,
                              shown_total=self.stats.shown)
        self._report = {"late": 0, "dropped": 0, "max_late_s": 0.0}
        self._reported_at_s = now
