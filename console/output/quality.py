"""Adaptive quality for the live window: fewer cube-face pixels while frames run late.

When a machine cannot draw the profile's size at its frame rate (a 1024 px domemaster on Mesa's
software rasteriser), the window would drop frames for the whole show. The governor watches the
frame pacer (console.output.pacing.LivePacer calls :meth:`QualityGovernor.frame` for every
frame shown) and steps the cube faces' resolution down one level (1.0 -> 0.85 -> 0.7 of the
settings' own, never below :data:`FLOOR`) while frames run late, and back up once frames have
been on time with headroom for a while. The output image keeps its size; the picture is softer.

Only the live window: while a folder, mp4 or stream output is open the governor is held at 1.0
(those frames stay exactly those of ``render``), and a virtual clock (``--fast``) has no pacer,
so it never changes anything. Each change is an ``output`` event with ``status`` ``quality``.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Sequence
from typing import Any

#: Quality levels (cube-face resolution as a share of the settings' own), best first.
LEVELS: tuple[float, ...] = (1.0, 0.85, 0.7)
#: The lowest quality the live window ever shows.
FLOOR = LEVELS[-1]

#: Late frames or dropped slots within ``WINDOW_S`` that step the quality down (a single
#: hiccup, a garbage collection or another process, does not).
DOWN_MISSES = 3
WINDOW_S = 1.0
#: Seconds between two changes; before a step up, seconds of frames all on time.
HOLD_S = 1.0
UP_AFTER_S = 3.0
#: A step up needs the frame's work (draw and present, waits left out) under this share of a
#: frame: the next level draws about 1.4 times the face pixels.
UP_BUSY_SHARE = 0.6
#: A step down this soon after a step up doubles the wait before the next step up (at most
#: ``UP_AFTER_MAX_S``): no see-saw between two levels.
RELAPSE_S = 10.0
UP_AFTER_MAX_S = 60.0


class QualityGovernor:
    """Picks the live window's quality from the frames' timing (``fps``: the frame rate).

    ``on_change(quality, previous, reason, busy_ms)`` is called for every change (the output
    layer logs it and applies it to the renderer). ``enabled`` False holds it at 1.0.
    """

    def __init__(self, fps: float, *, levels: Sequence[float] = LEVELS,
                 on_change: Callable[[float, float, str, float], None] | None = None) -> None:
        if not levels or list(levels) != sorted(levels, reverse=True) or levels[0] != 1.0 or levels[-1] < FLOOR:
            raise ValueError(f"quality levels must fall from 1.0 to at least {FLOOR}, got {list(levels)}")
        self.dt_s = 1.0 / float(fps)
        self.levels = tuple(float(q) for q in levels)
        self.on_change = on_change
        self.level = 0
        self.changes = 0
        self._enabled = True
        self._misses: deque[float] = deque()     # times of late frames and dropped slots
        self._busy_s: float | None = None        # moving average of the frames' work
        self._changed_at_s: float | None = None
        self._on_time_since_s: float | None = None
        self._up_after_s = UP_AFTER_S
        self._last_up_s: float | None = None
        self.time_at_s: dict[float, float] = {q: 0.0 for q in self.levels}   # seconds per level
        self._last_frame_s: float | None = None

    @property
    def quality(self) -> float:
        """The quality to draw the next frame at."""
        return self.levels[self.level] if self._enabled else 1.0

    @property
    def enabled(self) -> bool:
        return self._enabled

    @enabled.setter
    def enabled(self, on: bool) -> None:
        if on == self._enabled:
            return
        previous = self.quality
        self._enabled = bool(on)
        self.level = 0
        self._misses.clear()
        self._busy_s = None
        self._on_time_since_s = self._changed_at_s = None
        if previous != 1.0:
            self._announce(previous, "a file or stream output is open" if not on else "window only again", 0.0)

    def frame(self, now_s: float, late: bool, dropped: int, busy_s: float) -> None:
        """One frame shown at ``now_s`` (s, the pacer's clock): ``late`` or not, ``dropped``
        slots skipped before it, ``busy_s`` its work (pick to ready, plus the present)."""
        if self._last_frame_s is not None:
            self.time_at_s[self.quality] = self.time_at_s.get(self.quality, 0.0) + now_s - self._last_frame_s
        self._last_frame_s = now_s
        if not self._enabled:
            return
        self._busy_s = busy_s if self._busy_s is None else 0.8 * self._busy_s + 0.2 * busy_s
        misses = int(late) + max(0, dropped)
        for _ in range(misses):
            self._misses.append(now_s)
        while self._misses and self._misses[0] < now_s - WINDOW_S:
            self._misses.popleft()
        # The wait for a step up counts frames on time with headroom only.
        if misses or self._busy_s >= UP_BUSY_SHARE * self.dt_s:
            self._on_time_since_s = None
        elif self._on_time_since_s is None:
            self._on_time_since_s = now_s
        if self._changed_at_s is not None and now_s - self._changed_at_s < HOLD_S:
            return
        busy_ms = 1000.0 * self._busy_s
        if len(self._misses) >= DOWN_MISSES and self.level < len(self.levels) - 1:
            if self._last_up_s is not None and now_s - self._last_up_s < RELAPSE_S:
                self._up_after_s = min(UP_AFTER_MAX_S, 2.0 * self._up_after_s)
            self._set(self.level + 1, now_s, f"{len(self._misses)} late or dropped frames in "
                                             f"{WINDOW_S:g} s", busy_ms)
        elif (self.level > 0 and self._on_time_since_s is not None
              and now_s - self._on_time_since_s >= self._up_after_s):
            self._last_up_s = now_s
            self._set(self.level - 1, now_s, f"on time for {now_s - self._on_time_since_s:.0f} s "
                                             f"with headroom", busy_ms)

    def _set(self, level: int, now_s: float, reason: str, busy_ms: float) -> None:
        previous = self.quality
        self.level = level
        self._changed_at_s = now_s
        self._misses.clear()
        self._on_time_since_s = None
        self._busy_s = None
        self._announce(previous, reason, busy_ms)

    def _announce(self, previous: float, reason: str, busy_ms: float) -> None:
        self.changes += 1
        if self.on_change is not None:
            self.on_change(self.quality, previous, reason, busy_ms)

    def summary(self) -> dict[str, Any]:
        """Seconds shown at each level, the number of changes and the quality now."""
        return {"quality": self.quality, "changes": self.changes,
                "seconds_at": {f"{q:g}": round(t, 3) for q, t in self.time_at_s.items()}}
