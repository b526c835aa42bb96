"""The between-shows behaviour: a stop behaviour of engine.behaviors run around a scene node.

``[idle] behavior = "omni-orbit", options = { target = "Earth", period_s = 600 }`` puts the
camera at the target's default view (the view a flight to it ends in, engine.path.waypoints)
in the sky of the present moment, and runs the named behaviour from there for as long as the
dome is idle. The behaviour eases in from rest, so the idle starts gently; its phase is a
closed-form function of the time since it began, so hours of idle accumulate no error.
"""

from __future__ import annotations

import datetime as dt
from typing import Any

from domepilot.console.errors import ShowFileError
from domepilot.console.exhibit.schedule import IDLE_TARGET_KEY, IdleBehaviour, Schedule
from domepilot.engine.behaviors import BehaviorContext, BehaviorParamError, start_behavior
from domepilot.engine.camera import Pose
from domepilot.engine.errors import NodeNotFoundError
from domepilot.engine.path.waypoints import default_waypoint, home_waypoint
from domepilot.engine.profile import load_profile
from domepilot.engine.scene import Scene


def scene_now(wall: dt.datetime | None = None):
    """The built-in scene at the wall time ``wall`` (aware; default now), for the idle sky."""
    t = (wall or dt.datetime.now(dt.UTC)).astimezone(dt.UTC)
    return Scene.default(at=t.strftime("%Y-%m-%dT%H:%M:%SZ"))


class IdleMotion:
    """``idle.behavior`` around ``idle.target`` in ``scene``; :meth:`step` advances it (s).

    Raises the engine's errors (NodeNotFoundError for an unknown target, BehaviorParamError for
    bad options); the exhibit checks both when it starts (:func:`check_idle`).
    """

    def __init__(self, idle: IdleBehaviour, scene: Any, profile: Any) -> None:
        if idle.behavior is None:
            raise ValueError("IdleMotion needs a behaviour name")
        self.scene = scene
        node = scene.node(idle.target)
        pose = default_waypoint(scene, node, home_waypoint(scene)).pose()
        ctx = BehaviorContext(scene, node.id, pose, scene.t_tdb_s, profile, 0.0)
        self.behavior = start_behavior(idle.behavior, ctx, idle.params)
        self.pose: Pose = pose
        self.t_tdb_s: float = scene.t_tdb_s

    def step(self, dt_s: float) -> tuple[Pose, float]:
        """Advance by ``dt_s`` seconds; the camera pose (world, m) and the time (TDB s)."""
        frame = self.behavior.step(dt_s)
        self.pose, self.t_tdb_s = frame.pose, frame.t_tdb_s
        return self.pose, self.t_tdb_s


def check_idle(schedule: Schedule, profile: Any = None, scene: Any = None) -> None:
    """The schedule's idle behaviour can run: its target is in the scene, its options fit.

    ShowFileError naming the schedule file and the key (``idle.options.target``).
    """
    idle = schedule.idle
    if idle.behavior is None:
        return
    scene = scene if scene is not None else scene_now()
    f = str(schedule.path)
    try:
        IdleMotion(idle, scene, load_profile(profile or "dome-unidirectional"))
    except NodeNotFoundError as exc:
        raise ShowFileError(f, exc.detail, key=f"idle.options.{IDLE_TARGET_KEY}") from exc
    except BehaviorParamError as exc:
        raise ShowFileError(f, exc.detail, key=f"idle.options.{exc.key}" if exc.key else "idle.options") from exc
