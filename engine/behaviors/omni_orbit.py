"""``omni-orbit``: the target travels around the room on an omnidirectional dome.

For domes with the audience in a circle (Hayden Planetarium; Broman & Rossing 2020, sec. 5.2):
the camera stays where it is and turns so that the target's dome azimuth (engine.dome) sweeps
360 degrees at a set ``elevation_deg`` once per ``period_s``, and every seat sees it pass in
front. During the ease-in the view tilts from the target (where it arrived, usually at the
view direction) down to the set elevation while the sweep speeds up; the sweep is a turn of the
sky about the dome's zenith axis, the gentlest motion for concentric seating. ``direction``:
``"right"`` (azimuth increasing, front towards right, default) or ``"left"``.
"""

from __future__ import annotations

import math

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
from domepilot.engine.camera import Pose
from domepilot.engine.dome import dome_axes_local, dome_to_local, local_to_dome
from domepilot.engine.easing import smootherstep

DEFAULT_PERIOD_S = 60.0
DEFAULT_ELEVATION_DEG = 30.0
_ZENITH_EL_DEG = 89.999   # above this the azimuth is undefined; the sweep starts from the front


def _align(a: np.ndarray, b: np.ndarray) -> Rotation:
    """The smallest rotation taking unit vector ``a`` to unit vector ``b``."""
    axis = np.cross(a, b)
    s = float(np.linalg.norm(axis))
    angle = math.atan2(s, float(np.dot(a, b)))
    if s < 1e-15:
        return Rotation.identity()
    return Rotation.from_rotvec(axis / s * angle)


class OmniOrbit(Behavior):
    """The target's dome azimuth sweeps 360 degrees at a set elevation."""

    name = "omni-orbit"
    summary = "target circles the dome at elevation_deg, once per period_s (omnidirectional domes)"
    PARAMS = common_params(
        elevation_deg=Param("number", DEFAULT_ELEVATION_DEG, "target elevation above the springline, deg",
                            min_value=0.0, max_value=89.0),
        period_s=Param("number", None, "time for the target to go once around the dome, s",
                       positive=True, min_value=PERIOD_MIN_S, max_value=PERIOD_MAX_S),
        angular_speed_deg_s=Param("number", None, "azimuth speed, deg/s", positive=True),
        direction=Param("str", "right", "sweep direction", choices=("right", "left")),
    )

    def setup(self) -> None:
        self.tilt_deg = float(getattr(self.ctx.profile, "tilt_deg", 0.0))
        rate = rate_from_params(self.params, f"behavior {self.name!r}", DEFAULT_PERIOD_S)
        self.rate_rad_s = self.limit_rate(rate, "azimuth speed")
        if self.params["direction"] == "left":
            self.rate_rad_s = -self.rate_rad_s
        self.elevation_deg = float(self.params["elevation_deg"])
        to_target = self.centre(self.ctx.t_tdb_s) - np.asarray(self.ctx.pose.position, dtype=float)
        self.d0_local = self.ctx.pose.rotation.inv().apply(to_target / np.linalg.norm(to_target))
        az0, el0 = local_to_dome(self.d0_local, self.tilt_deg)
        self.el0_deg = float(el0)
        self.az0_deg = 0.0 if self.el0_deg > _ZENITH_EL_DEG else float(az0)
        zenith, front, right = dome_axes_local(self.tilt_deg)
        # Turning by +angle about this axis moves a direction from the front towards the right.
        self.sweep_axis = np.cross(front, right)

    def elevation_at(self, tau_s: float) -> float:
        """Target elevation (deg): eased from the arrival elevation to the set one."""
        w = 1.0 if self.envelope.ease_in_s == 0 else smootherstep(tau_s / self.envelope.ease_in_s)
        return self.el0_deg + (self.elevation_deg - self.el0_deg) * w

    def azimuth_at(self, tau_s: float) -> float:
        """Target azimuth (deg, unwrapped) at ``tau_s``."""
        return self.az0_deg + math.degrees(self.rate_rad_s * self.envelope.integral(tau_s))

    def frame_at(self, tau_s: float) -> BehaviorFrame:
        az = self.azimuth_at(tau_s)
        el = self.elevation_at(tau_s)
        # Local target direction at the reference azimuth and the current elevation, tilted onto
        # the arrival direction (P), after the sweep about the zenith (S): M = P * S^-1 maps the
        # wanted local direction onto the arrival one, so the camera R0 * M sees it there.
        ref = dome_to_local(self.az0_deg, el, self.tilt_deg)
        tilt = _align(ref / np.linalg.norm(ref), self.d0_local)
        sweep = Rotation.from_rotvec(math.radians(az - self.az0_deg) * self.sweep_axis)
        rotation = self.ctx.pose.rotation * tilt * sweep.inv()
        t = self.sim_time(tau_s)
        return BehaviorFrame(Pose(self.centre(t) + self.offset0_m, rotation, self.ctx.target), t)
