"""``orbit``: a slow orbit around the target at constant radius.

The camera's offset from the target centre turns about an axis through the centre, and the camera
turns with it, so the target stays where it was in view. ``axis``: ``"up"`` (the camera's up
vector at arrival, default), ``"north"`` (the target's north pole; world +Z for nodes without a
body frame) or three numbers (world ICRF axes). Speed: ``period_s`` (default 120 s) or
``angular_speed_deg_s``; negative speeds orbit the other way. The view turns at the orbit's
angular speed, which is clamped to the display profile's limit.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from domepilot.engine.behaviors.base import (
    PERIOD_MAX_S,
    PERIOD_MIN_S,
    Behavior,
    BehaviorFrame,
    Param,
    common_params,
    rate_from_params,
)
from domepilot.engine.camera import Pose, normalize

DEFAULT_PERIOD_S = 120.0


class Orbit(Behavior):
    """Constant-radius orbit about an axis through the target's centre."""

    name = "orbit"
    summary = "orbit the target at constant radius (axis, period_s or angular_speed_deg_s)"
    PARAMS = common_params(
        axis=Param("axis", "up", "orbit axis: up, north or [x, y, z] (world)", choices=("up", "north")),
        period_s=Param("number", None, "time for one revolution, s", positive=True,
                       min_value=PERIOD_MIN_S, max_value=PERIOD_MAX_S),
        angular_speed_deg_s=Param("number", None, "angular speed, deg/s (sign: direction)"),
    )

    def setup(self) -> None:
        axis = self.params["axis"]
        if axis == "up":
            vec = self.ctx.pose.up
        elif axis == "north":
            from domepilot.engine.path.waypoints import target_up  # here: cycle with path.spec (the behaviour registry)
            vec = target_up(self.ctx.scene, self.ctx.target)
        else:
            vec = np.array(axis, dtype=float)
        self.axis = normalize(np.asarray(vec, dtype=float))
        rate = rate_from_params(self.params, f"behavior {self.name!r}", DEFAULT_PERIOD_S)
        self.rate_rad_s = self.limit_rate(rate, "angular speed")

    def angle_rad(self, tau_s: float) -> float:
        """Orbit angle turned since arrival (rad)."""
        return self.rate_rad_s * self.envelope.integral(tau_s)

    def frame_at(self, tau_s: float) -> BehaviorFrame:
        turn = Rotation.from_rotvec(self.angle_rad(tau_s) * self.axis)
        t = self.sim_time(tau_s)
        return BehaviorFrame(Pose(self.centre(t) + turn.apply(self.offset0_m), turn * self.ctx.pose.rotation,
                                  self.ctx.target), t)
