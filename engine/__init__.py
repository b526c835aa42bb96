"""domepilot's engine: the scene, camera maths, camera paths and rendering.

The front door exports the few names a user needs::
    from domepilot.engine import Scene, create_path
    scene = Scene.default(at="2026-12-14T20:00:00Z")
    path = create_path(spec, scene, start=None, profile="monitor")

Rendering (moderngl) lives in :mod:`engine.render` and is imported only when used.
"""

from typing import Any

from domepilot.engine.camera import Pose
from domepilot.engine.errors import EngineError
from domepilot.engine.navstate import NavigationState
from domepilot.engine.profile import Profile, load_profile
from domepilot.engine.scene import Scene

__all__ = ["Scene", "Pose", "NavigationState", "Profile", "load_profile", "EngineError", "create_path"]


def __getattr__(name: str) -> Any:
    # The path engine is imported on first use so `import engine` stays light.
    if name in ("create_path", "Path"):
        from domepilot.engine import path as _path  # here: the path engine on first use (import stays light)

        return getattr(_path, name)
    raise AttributeError(f"module 'engine' has no attribute {name!r}")
