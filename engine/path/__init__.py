"""Camera paths after Broman & Rossing (2020): specification -> waypoints -> curve -> motion.

Front door::

    from domepilot.engine.path import create_path
    path = create_path(spec, scene, start=None, profile="monitor")
    path.duration; path.pose(t); path.sample(times); path.quality(); path.traversal()

See docs/path_engine.md for the design (local frames, exact speed integral, curve registry).
"""

from domepilot.engine.path.build import create_path, default_duration_s
from domepilot.engine.path.curves import CURVES, DEFAULT_CURVE, Curve, register_curve
from domepilot.engine.path.path import Path, PathPose, PathSamples
from domepilot.engine.path.spec import Instruction, PathSpec, Stop, StopKind, load_spec
from domepilot.engine.path.traversal import Traversal
from domepilot.engine.path.waypoints import Waypoint

__all__ = ["create_path", "default_duration_s", "Path", "PathPose", "PathSamples", "Instruction", "PathSpec",
           "Stop", "StopKind", "load_spec", "Traversal", "Waypoint", "CURVES", "DEFAULT_CURVE",
           "Curve", "register_curve"]
