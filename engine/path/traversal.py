"""Frame-stepping along a path, as a show runner does every frame with jittering frame times.

The traversal keeps path time ``t_s`` and returns ``path.pose(t_s)``: it lands on exactly the
poses of the closed-form ``pose(t)``, whatever the frame times. ``speed_factor`` scales how fast
path time runs (PAUSE eases it to 0, CONTINUE back to 1 with :meth:`pause` / :meth:`resume`);
at a ``wait`` stop the traversal halts on the segment's end state until :meth:`continue_`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from domepilot.engine.easing import smootherstep
from domepilot.engine.path.jump import JumpSegment
from domepilot.engine.path.path import Path, PathPose
from domepilot.engine.path.segment import Segment
from domepilot.engine.path.spec import StopKind

if TYPE_CHECKING:  # recorded flights import the path engine
    from domepilot.engine.formats.recorded_flight import RecordedSegment


#: Times closer than this are the same (s), a microsecond, far below a frame: frame times summed
#: from a clock's differences come near the exact multiple of a frame, above or below it by the
#: clock's rounding. Without it a flight of 10.0 s at 10 fps arrived at frame 100 or 101
#: depending on the clock's start (live play against render).
TIME_EPS_S = 1e-6


class Traversal:
    """Walks a :class:`~engine.path.path.Path` frame by frame."""

    def __init__(self, path: Path) -> None:
        self.path = path
        self.t_s = 0.0
        self.speed_factor = 1.0
        self.waiting = False
        self._ease: tuple[float, float, float, float] | None = None  # (from, to, elapsed, length)
        self._released: set[int] = set()
        self.segment_waiting = -1   # the segment whose wait stop holds the traversal

    @property
    def done(self) -> bool:
        """True once the end state is reached."""
        return bool(self.t_s >= self.path.duration - TIME_EPS_S)

    @property
    def segment(self) -> int:
        return self.path.segment_at(self.t_s)

    @property
    def distance_m(self) -> float:
        """Distance travelled since the path start (m)."""
        i = self.segment
        before = sum(s.length_m for s in self.path.segments[:i])
        return float(before + self.path.pose(self.t_s).distance_m)

    def pose(self) -> PathPose:
        """The pose at the current path time."""
        return self.path.pose(self.t_s)

    def pause(self, ease_s: float = 1.0) -> None:
        """Ease the speed factor to 0 over ``ease_s`` seconds of frame time."""
        self._start_ease(0.0, ease_s)

    def resume(self, ease_s: float = 1.0) -> None:
        """Ease the speed factor back to 1 over ``ease_s`` seconds of frame time."""
        self._start_ease(1.0, ease_s)

    def continue_(self) -> None:
        """Release a ``wait`` stop (the operator pressed CONTINUE)."""
        if self.waiting:
            self._released.add(self.segment_waiting)
            self.waiting = False

    def _start_ease(self, target: float, ease_s: float) -> None:
        if ease_s <= 0:
            self.speed_factor, self._ease = target, None
        else:
            self._ease = (self.speed_factor, target, 0.0, float(ease_s))

    def _advance_ease(self, dt_s: float) -> float:
        """Path time advanced during a frame of ``dt_s`` while easing (trapezoid of the factor)."""
        if self._ease is None:
            return self.speed_factor * dt_s
        a, b, elapsed, length = self._ease
        before = self.speed_factor
        elapsed = min(elapsed + dt_s, length)
        self.speed_factor = a + (b - a) * float(smootherstep(elapsed / length))
        self._ease = None if elapsed >= length else (a, b, elapsed, length)
        return 0.5 * (before + self.speed_factor) * dt_s

    def step(self, dt_s: float) -> PathPose:
        """Advance by one frame of ``dt_s`` seconds (frame time) and return the new pose."""
        if dt_s < 0:
            raise ValueError(f"frame time must not be negative, got {dt_s}")
        advance = self._advance_ease(dt_s)
        if self.waiting or self.done:
            return self.path.pose(self.t_s)
        new_t = min(self.t_s + advance, self.path.duration)
        if new_t >= self.path.duration - TIME_EPS_S:
            new_t = self.path.duration
        # Halt on a wait stop that this step would pass.
        for seg in self.path.segments:
            end = seg.end_time_s
            if (seg.stop.kind is StopKind.WAIT and seg.index not in self._released
                    and self.t_s <= end <= new_t and seg.index < len(self.path.segments) - 1):
                new_t = end
                self.waiting = True
                self.segment_waiting = seg.index
                return self._pose_at_end_of(seg, new_t)
        self.t_s = new_t
        return self.path.pose(self.t_s)

    def _pose_at_end_of(self, seg: Segment | JumpSegment | RecordedSegment, t_s: float) -> PathPose:
        self.t_s = t_s
        s = self.path.sample([t_s], np.array([seg.index]))
        return PathPose(s.position[0], s.rotations[0], s.anchor[0], s.offset_m[0], t_s, seg.index,
                        float(s.distance_m[0]))
