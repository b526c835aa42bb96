"""Scene checks of a show before anything plays: every target exists, every flight can be planned.

Each cue's flight is planned from the previous cue's end state (the first from the show's start),
as it will be flown when no one navigates in between, in the scene at the time of ``scene``.
Errors are ShowFileError naming the cue and the key; the planned durations come back for reports,
and each plan keeps its flight (:class:`console.show.planning.PlannedFlight`), which the show
runner flies instead of planning it again when the cue starts from that pose at that time.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from domepilot.console.errors import ShowFileError
from domepilot.console.show.lines import LineIndex
from domepilot.console.show.model import Cue, Show
from domepilot.console.show.planning import PlannedFlight, plan_flight, start_pose
from domepilot.engine.errors import EngineError, NodeNotFoundError
from domepilot.engine.formats.recorded_flight import recording_report
from domepilot.engine.formats.text import read_utf8


@dataclass(frozen=True)
class CuePlan:
    """The planned flight of one cue: its duration (s) and length (m), and the flight itself
    (path, start pose, scene time) for the runner's hand-over."""

    cue: int
    duration_s: float
    length_m: float
    flight: PlannedFlight | None = field(default=None, compare=False, repr=False)
    recording: dict | None = field(default=None, compare=False)   # recorded flight's figures


def _error(show: Show, cue: Cue, key: str, message: str) -> ShowFileError:
    try:
        index = LineIndex(read_utf8(show.file))
        table, _, last = key.rpartition(".")
        line = index.line(cue.index, table, last)
    except (OSError, EngineError):
        line = None
    return ShowFileError(str(show.file), message, cue=cue.name, key=key, line=line)


def _waypoint_key(cue: Cue, k: int, name: str) -> str:
    return f"flight.waypoints[{k}].{name}" if len(cue.waypoints) > 1 else f"flight.{name}"


def check_targets(show: Show, scene) -> None:
    """Every node a show names exists in ``scene`` (NodeNotFoundError's close matches kept)."""
    if isinstance(show.start, str):
        try:
            scene.node(show.start)
        except NodeNotFoundError as exc:
            try:
                line = LineIndex(read_utf8(show.file)).line(None, "", "start")
            except EngineError:
                line = None
            raise ShowFileError(str(show.file), exc.detail, key="start", line=line) from exc
    for cue in show.cues:
        for k, wp in enumerate(cue.waypoints):
            ins = wp.instruction
            ns = ins.navigation_state
            try:
                if ns is None:
                    scene.node(ins.target)
                else:
                    for name in (ns.anchor, ns.aim, ns.reference_frame):
                        if name and name != "Root":
                            scene.node(name)
            except NodeNotFoundError as exc:
                key = "target" if ns is None else "navigation_state"
                raise _error(show, cue, _waypoint_key(cue, k, key), exc.detail) from exc


def preflight(show: Show, scene, profile) -> list[CuePlan]:
    """Check targets, then plan every cue in order; returns the plans (one per cue)."""
    check_targets(show, scene)
    plans: list[CuePlan] = []
    pose = start_pose(show, scene)
    for cue in show.cues:
        try:
            flight = plan_flight(cue, scene, pose, profile, show.curve)
        except EngineError as exc:
            raise _error(show, cue, "flight", f"cannot plan the flight: {exc}") from None
        path = flight.path
        report = None
        if cue.recording is not None:
            report = recording_report(path, flight.profile)
            if report["collision_bodies"]:
                raise _error(show, cue, "flight.recording",
                             f"the recorded flight passes through {', '.join(report['collision_bodies'])} "
                             "at the show's time")
        plans.append(CuePlan(cue.index, float(path.duration), float(path.length_m), flight, report))
        pose = path.end_pose
    return plans
