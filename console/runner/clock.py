"""Clocks for the runner: real monotonic time, or a virtual clock that tests and --fast advance."""

from __future__ import annotations

import time


class VirtualClock:
    """A clock that moves only when told (s). Callable like ``time.monotonic``."""

    def __init__(self, start_s: float = 0.0) -> None:
        self._start_s = float(start_s)
        # The advances are summed apart from the start (a monotonic reading, 1e4-1e7 s), then
        # added to it once: summed onto the start, each would round at the start's precision,
        # and the same frames would fall at times a few 1e-9 s apart from one start to another.
        self._advanced_s = 0.0
        self.now_s = self._start_s

    def __call__(self) -> float:
        return self.now_s

    def advance(self, dt_s: float) -> float:
        if dt_s < 0:
            raise ValueError(f"a clock cannot go back ({dt_s} s)")
        self._advanced_s += dt_s
        self.now_s = self._start_s + self._advanced_s
        return self.now_s


monotonic = time.monotonic
