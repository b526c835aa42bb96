"""The show model: a title, a start, and cues like slides, each a flight and a stop.

Everything is data parsed from a show file (see docs/shows.md); nothing in it is code. A cue's
flight is held as the path engine's typed instructions (``engine.path.spec.Instruction``), made
and checked once when the file is read and handed to ``create_path`` as they are.
Units: seconds, metres; simulation time as J2000 TDB seconds.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from enum import Enum
from pathlib import Path
from typing import Any

from domepilot.engine.path.spec import Instruction, PathSpec, Stop


class Until(str, Enum):
    """How a stop ends."""

    GO = "go"            # hold until the operator presses GO
    DURATION = "time"    # hold for ``duration_s``


@dataclass(frozen=True)
class StopSpec:
    """The stop at a cue's target: how long, and the behaviour with its checked parameters."""

    until: Until = Until.GO
    duration_s: float = 0.0
    behavior: str = "hold"
    params: dict[str, Any] = field(default_factory=dict)

    def to_json(self) -> dict:
        out: dict[str, Any] = {"until": self.until.value, "behavior": self.behavior, **self.params}
        if self.until is Until.DURATION:
            out["duration_s"] = self.duration_s
        return out


@dataclass(frozen=True)
class Waypoint:
    """One motion target: the path engine's typed instruction (``engine.path.spec.Instruction``,
    checked when the show was read; ``where`` is set when a flight is put together);
    ``time_s``: when a flight through several waypoints in one motion passes it (s after the
    flight starts), None: planned."""

    instruction: Instruction
    time_s: float | None = None

    @property
    def target(self) -> str:
        """The node the camera ends at (anchor of a navigation state, or the target node)."""
        ins = self.instruction
        if ins.navigation_state is not None:
            return str(ins.navigation_state.anchor)
        return str(ins.target)

    @property
    def own_segment(self) -> bool:
        """True when the waypoint gives its own duration or curve (a segment of its own)."""
        return self.instruction.duration_s is not None or self.instruction.path_type is not None


@dataclass(frozen=True)
class RecordedFlight:
    """A cue's recorded flight: the track ``file``, flown as recorded after a flight of ``curve``
    to its first pose; ``last_only``: straight to its last pose instead (BACK)."""

    file: Path
    last_only: bool = False
    curve: str | None = None


#: The name a cue's path specification goes by in the engine's messages.
SPEC_SOURCE = "spec"


@dataclass(frozen=True)
class Cue:
    """A slide: fly through ``waypoints`` (or replay ``recording``, a camera track file), then ``stop``; ``auto_follow`` starts the next cue when
    a timed stop ends. ``duration_s`` None: the profile's default duration. ``one_motion``:
    several waypoints are passed in one continuous motion (one path instruction with
    ``Waypoints``: the camera does not slow down at them); otherwise each waypoint is a segment
    of its own, easing to rest at its end (a curve that flies to one target only, or waypoints
    with their own duration or curve)."""

    index: int
    name: str
    waypoints: tuple[Waypoint, ...]
    stop: StopSpec
    auto_follow: bool = False
    duration_s: float | None = None
    curve: str | None = None
    one_motion: bool = False
    recording: Path | None = None      # a recorded flight (engine.formats.recorded_flight)

    @property
    def target(self) -> str:
        return self.waypoints[-1].target

    def path_spec(self, last_only: bool = False) -> PathSpec | RecordedFlight:
        """The path specification of this cue's flight (``engine.path.PathSpec``, what
        ``create_path`` takes, put together from the waypoints' instructions without checking
        them again), or the recorded flight."""
        if self.recording is not None:
            return RecordedFlight(self.recording, last_only, self.curve)
        wps = self.waypoints[-1:] if last_only else self.waypoints
        if self.one_motion and len(wps) > 1:
            first = f"{SPEC_SOURCE}: Instructions[0]"
            via = tuple(replace(w.instruction, index=k, where=f"{first}.Waypoints[{k}]", duration_s=None,
                                path_type=None, stop=Stop(), waypoints=(), time_s=w.time_s)
                        for k, w in enumerate(wps[:-1]))
            end = wps[-1].instruction
            ins = replace(end, index=0, where=first,
                          path_type=self.curve if self.curve is not None else end.path_type,
                          duration_s=self.duration_s if self.duration_s is not None else end.duration_s,
                          waypoints=via)
            return PathSpec(SPEC_SOURCE, (ins,))
        instructions = []
        for i, wp in enumerate(wps):
            ins = wp.instruction
            instructions.append(replace(ins, index=i, where=f"{SPEC_SOURCE}: Instructions[{i}]",
                                        path_type=ins.path_type if ins.path_type is not None else self.curve))
        if self.duration_s is not None and len(instructions) == 1 and not last_only \
                and instructions[0].duration_s is None:
            instructions[0] = replace(instructions[0], duration_s=self.duration_s)
        return PathSpec(SPEC_SOURCE, tuple(instructions))


@dataclass(frozen=True)
class Show:
    """A parsed show file. ``start`` is a node id, a NavigationState, or None (Earth, day side)."""

    file: Path
    title: str
    cues: tuple[Cue, ...]
    profile: str = "monitor"
    curve: str | None = None
    time: str | float | None = None
    time_rate: float = 0.0
    start: Any = None
    default_stop: StopSpec = field(default_factory=StopSpec)
    go_lockout_s: float = 0.3
    pause_ease_s: float = 1.5
    blackout_fade_s: float = 1.0

    def cue(self, index: int) -> Cue:
        return self.cues[index]
