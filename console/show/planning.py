"""Planning a cue's flight with the path engine (shared by the preflight and the runner).

:func:`plan_cue` gives the path; :func:`plan_flight` gives it with everything it was planned
from (:class:`PlannedFlight`), so that a flight planned before it is flown (by the preflight,
or ahead of GO by the runner) can be checked against the camera at the moment it starts.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from domepilot.console.show.model import SPEC_SOURCE, Cue, RecordedFlight, Show
from domepilot.engine import path as engine_path  # create_path looked up per call: tests count the calls
from domepilot.engine.camera import Pose
from domepilot.engine.formats.recorded_flight import joined_path, last_pose, read_any_track
from domepilot.engine.navstate import NavigationState
from domepilot.engine.path.build import share_duration
from domepilot.engine.path.spec import Instruction, PathSpec
from domepilot.engine.path.waypoints import default_waypoint, home_waypoint
from domepilot.engine.profile import load_profile


def start_pose(show: Show, scene) -> Pose:
    """The camera pose at the show's start: its navigation state, its start node's default view,
    or Earth from its day side."""
    if isinstance(show.start, NavigationState):
        return show.start.to_pose(scene, where="start_state")
    home = home_waypoint(scene)
    if isinstance(show.start, str):
        return default_waypoint(scene, scene.node(show.start), home).pose()
    return home.pose()


def plan_cue(cue: Cue, scene, start: Pose, profile: Any, default_curve: str | None = None,
             last_only: bool = False):
    """The path (engine.path.Path) of ``cue``'s flight from ``start`` in ``scene``.

    Several waypoints are flown as consecutive segments of one path. A flight ``duration_s``
    over several waypoints is the total: it is shared out in proportion to the segments' default
    durations. ``last_only`` flies straight to the final waypoint with the default duration (BACK).
    A flight no construction keeps clear of a body is returned (a live show never stops); its
    report says so and the preflight (``check``) fails it.
    """
    if cue.recording is not None:
        return _plan_recorded(cue, scene, start, profile, default_curve, last_only)
    spec = cue.path_spec(last_only=last_only)
    assert isinstance(spec, PathSpec)     # a recorded flight went above
    path = engine_path.create_path(spec, scene, start=start, profile=profile, curve=default_curve,
                       allow_collision=True)
    if cue.duration_s is not None and not last_only and len(path.segments) > 1:
        # The segments keep their geometry; only their motions are retimed to the shares.
        path = share_duration(path, cue.duration_s)
    return path


def _plan_recorded(cue: Cue, scene, start: Pose, profile: Any, default_curve: str | None, last_only: bool):
    """A recorded flight: the recording, after a planned flight to its first pose when the camera
    is elsewhere; BACK (``last_only``) flies straight to the recording's last pose."""
    assert cue.recording is not None     # the caller checked
    track = read_any_track(cue.recording, scene)
    curve = cue.curve or default_curve
    if last_only:
        end = NavigationState.from_pose(last_pose(track, scene), scene, track.anchor[-1])
        back = Instruction(0, f"{SPEC_SOURCE}: Instructions[0]", "NavigationState", navigation_state=end)
        return engine_path.create_path(back, scene, start=start, profile=profile, curve=curve)
    return joined_path(track, scene, start, profile, curve)


@dataclass(frozen=True)
class PlannedFlight:
    """A cue's flight and what it was planned from.

    ``spec`` is the cue's path specification (``Cue.path_spec(last_only)``: the engine's typed
    ``PathSpec``, compared by value, or the recorded flight), ``curve`` the show's
    default curve, ``profile`` the display profile (engine.profile.Profile), ``start`` the camera
    pose it starts from (world ICRF, m; a copy), ``t_tdb_s`` the scene time it was planned at
    (J2000 TDB s), ``path`` the engine.path.Path. The same inputs give the same path, bit for bit.
    """

    cue: int
    spec: PathSpec | RecordedFlight = field(repr=False)
    curve: str | None
    profile: Any = field(repr=False)
    start: Pose = field(repr=False)
    t_tdb_s: float
    last_only: bool
    path: Any = field(repr=False)

    def planned_for(self, cue: Cue, curve: str | None, profile: Any, last_only: bool = False) -> bool:
        """True when this flight was planned for ``cue``'s specification with the same default
        curve and display profile (the start pose and scene time are checked apart)."""
        return (self.last_only == last_only and self.curve == curve
                and (self.profile is profile or self.profile == profile)
                and self.spec == cue.path_spec(last_only=last_only))


def plan_flight(cue: Cue, scene, start: Pose, profile: Any, default_curve: str | None = None,
                last_only: bool = False) -> PlannedFlight:
    """:func:`plan_cue` with what it was planned from (``profile`` loaded when it is a name)."""
    profile = load_profile(profile)
    path = plan_cue(cue, scene, start, profile, default_curve, last_only)
    start_copy = Pose(np.array(start.position, dtype=float), start.rotation, start.anchor)
    return PlannedFlight(cue.index, cue.path_spec(last_only=last_only), default_curve, profile,
                         start_copy, float(scene.t_tdb_s), last_only, path)
