"""What moves the runner's camera, as one tagged value: resting, leaving for a flight, or flying.

:class:`Resting`: a behaviour holds the camera (standby, a cue's stop, finished), and a timed
stop counts in it. :class:`Leaving`: a flight was asked for (GO, BACK, an auto-follow) and waits
until the camera is at rest: the behaviour eases out, or the flight under way brakes.
:class:`Flying`: a flight is under way. The camera is moved by exactly one behaviour or one
flight at a time, and a flight waits for at most one request; these types allow nothing else.

:class:`FlightKind` names what a flight goes to; :class:`PlanSource` where its path came from
(the ``cue`` event's ``plan`` field, ``ShowRunner.plan_counts``).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import Any, TypeAlias

from domepilot.engine.behaviors import Behavior


class FlightKind(str, Enum):
    """What a flight goes to (the ``kind`` field of the ``cue`` and ``arrived`` events)."""

    CUE = "cue"        # a cue's flight (GO, auto-follow)
    BACK = "back"      # BACK to a cue's target: the view it ended in, or its last waypoint
    START = "start"    # BACK before the first cue: to the show's start


class PlanSource(str, Enum):
    """Where a flight's path came from, in the order they are tried (the ``cue`` event's
    ``plan`` field)."""

    PREFLIGHT = "preflight"   # the preflight's plan, handed over (console.runner.handover)
    AHEAD = "ahead"           # planned ahead in the worker thread (console.runner.ahead)
    GO = "go"                 # planned at GO


class Flight:
    """A flight under way: the path (engine.path.Path), its traversal, the cue it flies to and
    what it goes to; ``t_built_s``: the scene time it was planned at (J2000 TDB s)."""

    def __init__(self, path: Any, cue: int, kind: FlightKind, t_built_s: float) -> None:
        self.path = path
        self.traversal = path.traversal()
        self.cue = cue
        self.kind = kind
        self.t_built_s = t_built_s


@dataclass(frozen=True)
class FlightRequest:
    """A flight asked for: to cue ``cue`` (an index into the show's cues), of ``kind``."""

    cue: int
    kind: FlightKind


@dataclass(frozen=True, eq=False)
class Resting:
    """A behaviour holds the camera. ``stop_elapsed_s``: seconds a timed stop has counted since
    the camera arrived; None when no timed stop counts (a stop until GO, standby, finished)."""

    behavior: Behavior
    stop_elapsed_s: float | None = None


@dataclass(frozen=True, eq=False)
class Leaving:
    """``request`` waits until the camera is at rest: ``easing`` is the behaviour easing out, or
    the flight braking (BACK mid-flight), that brings it there."""

    request: FlightRequest
    easing: Behavior | Flight


@dataclass(frozen=True, eq=False)
class Flying:
    """``flight`` is under way."""

    flight: Flight


Motion: TypeAlias = Resting | Leaving | Flying
