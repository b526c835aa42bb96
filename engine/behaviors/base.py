"""Stop behaviours: what the camera does while a show holds at a target.

A behaviour moves the camera relative to a target node, frame by frame, from the pose in which
the flight arrived. Every behaviour runs under an :class:`Envelope`: its rate (angular speed,
time-lapse rate) eases in from 0 when the stop begins and back to 0 when it is released, with
smootherstep ramps, so the camera never jolts and the next flight (whose speed profile starts at
rest) joins without a jump in velocity. Phases are closed-form integrals of the envelope, so the
result does not depend on the frame times.

Behaviours are data-driven: the show file names one and gives its parameters, which the
behaviour class declares in ``PARAMS`` and validates in :func:`validate_params`. Angles are
degrees and times seconds at that surface.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from domepilot.engine.camera import Pose
from domepilot.engine.easing import SMOOTHERSTEP_PEAK_SLOPE, smootherstep, smootherstep_integral
from domepilot.engine.ephemeris import clamp_to_range
from domepilot.engine.errors import BehaviorParamError
from domepilot.limits import MAX_EASE_S, MAX_PERIOD_S, MIN_TIME_STEP_S
from domepilot.values import ValueProblem, is_real, is_vec3, real

DEFAULT_EASE_S = 2.0


class Envelope:
    """Rate level of a behaviour over its time ``tau`` (s since the stop began).

    0 -> 1 over ``ease_in_s`` (smootherstep), 1 until :meth:`release`, then from the level at
    release to 0 over ``ease_out_s``. :meth:`integral` is the exact integral of the level.
    """

    def __init__(self, ease_in_s: float, ease_out_s: float) -> None:
        self.ease_in_s = max(float(ease_in_s), 0.0)
        self.ease_out_s = max(float(ease_out_s), 0.0)
        self.release_tau: float | None = None
        self._release_level = 1.0
        self._release_integral = 0.0

    def _in_level(self, tau: float) -> float:
        return 1.0 if self.ease_in_s == 0 else smootherstep(tau / self.ease_in_s)

    def _in_integral(self, tau: float) -> float:
        if self.ease_in_s == 0:
            return max(tau, 0.0)
        if tau <= self.ease_in_s:
            return self.ease_in_s * smootherstep_integral(tau / self.ease_in_s)
        return 0.5 * self.ease_in_s + (tau - self.ease_in_s)

    def release(self, tau: float) -> None:
        """Start easing out at ``tau`` (no effect when already released)."""
        if self.release_tau is None:
            self.release_tau = tau
            self._release_level = self._in_level(tau)
            self._release_integral = self._in_integral(tau)

    def level(self, tau: float) -> float:
        """Rate level in [0, 1] at ``tau``."""
        if self.release_tau is None or tau <= self.release_tau:
            return self._in_level(tau)
        if self.ease_out_s == 0:
            return 0.0
        return self._release_level * (1.0 - smootherstep((tau - self.release_tau) / self.ease_out_s))

    def integral(self, tau: float) -> float:
        """Integral of the level from 0 to ``tau`` (s)."""
        if self.release_tau is None or tau <= self.release_tau:
            return self._in_integral(tau)
        if self.ease_out_s == 0:
            return self._release_integral
        u = (tau - self.release_tau) / self.ease_out_s
        return self._release_integral + self._release_level * self.ease_out_s * (
            min(u, 1.0) - smootherstep_integral(u))

    def at_rest(self, tau: float) -> bool:
        """True once released and fully eased out."""
        return self.release_tau is not None and tau >= self.release_tau + self.ease_out_s


@dataclass(frozen=True)
class Param:
    """A behaviour parameter: ``kind`` is ``number``, ``bool``, ``str`` or ``axis``."""

    kind: str
    default: Any = None
    doc: str = ""
    positive: bool = False
    choices: tuple[str, ...] = ()
    min_value: float | None = None
    max_value: float | None = None


@dataclass(frozen=True)
class BehaviorContext:
    """Where a stop begins: the scene (static geometry at the show's time), the target node id,
    the camera pose at arrival (world, m), the simulation time then (J2000 TDB s), the display
    profile and the show's simulation-time rate outside the stop (sim s per s)."""

    scene: Any
    target: str
    pose: Pose
    t_tdb_s: float
    profile: Any
    time_rate: float = 0.0


@dataclass(frozen=True)
class BehaviorFrame:
    """A behaviour's output for one frame: the camera pose and the simulation time (TDB s)."""

    pose: Pose
    t_tdb_s: float


class Behavior(ABC):
    """A stop behaviour (see the module docstring). Subclasses set ``name`` and ``PARAMS`` and
    implement :meth:`frame_at`; they register with :func:`engine.behaviors.register_behavior`."""

    name: ClassVar[str] = ""
    summary: ClassVar[str] = ""
    PARAMS: ClassVar[dict[str, Param]] = {}

    def __init__(self, ctx: BehaviorContext, params: Mapping[str, Any] | None = None) -> None:
        self.ctx = ctx
        self.params = validate_params(type(self), dict(params or {}), f"behavior {self.name!r}")
        self.tau_s = 0.0
        #: Messages for the event log (e.g. a speed clamped to the profile's limit).
        self.notes: list[str] = []
        ease = float(self.params.get("ease_s", DEFAULT_EASE_S))
        self.envelope = Envelope(ease, ease)
        self._centre0 = np.asarray(ctx.scene.position(ctx.target, ctx.t_tdb_s), dtype=float)
        self.offset0_m = np.asarray(ctx.pose.position, dtype=float) - self._centre0
        self.setup()

    def setup(self) -> None:
        """Subclass hook, called once the parameters and the envelope are set."""

    # -- the frame loop -----------------------------------------------------------------------

    def step(self, dt_s: float) -> BehaviorFrame:
        """Advance by ``dt_s`` seconds of show time and return the frame."""
        self.tau_s += max(float(dt_s), 0.0)
        return self.frame_at(self.tau_s)

    def current(self) -> BehaviorFrame:
        """The frame at the present behaviour time (no advance)."""
        return self.frame_at(self.tau_s)

    @abstractmethod
    def frame_at(self, tau_s: float) -> BehaviorFrame:
        """The frame ``tau_s`` seconds after the stop began (given the release so far)."""

    def release(self) -> None:
        """Begin easing out; :attr:`at_rest` turns True when the camera has come to rest."""
        self.envelope.release(self.tau_s)

    @property
    def at_rest(self) -> bool:
        return self.envelope.at_rest(self.tau_s)

    def navigate(self, pose: Pose) -> bool:
        """The operator moved the camera freely; True when this behaviour accepts it."""
        return False

    # -- helpers for subclasses ---------------------------------------------------------------

    def sim_time(self, tau_s: float) -> float:
        """Simulation time (TDB s) with the show's rate running through the stop (held at the
        ephemeris's last instant, see engine.ephemeris.clamp_to_range)."""
        if self.ctx.time_rate == 0.0:
            return self.ctx.t_tdb_s
        return clamp_to_range(self.ctx.t_tdb_s + self.ctx.time_rate * tau_s)

    def centre(self, t_tdb_s: float) -> np.ndarray:
        """The target's centre (world, m) at ``t_tdb_s``; cached while time stands still."""
        if t_tdb_s == self.ctx.t_tdb_s:
            return self._centre0
        return np.asarray(self.ctx.scene.position(self.ctx.target, t_tdb_s), dtype=float)

    def limit_rate(self, rate_rad_s: float, what: str) -> float:
        """``rate_rad_s`` clamped to the profile's angular-speed limit (noted when clamped), and
        the ease lengthened so the peak angular acceleration stays within the profile's limit."""
        limit = math.radians(float(self.ctx.profile.max_angular_speed_deg_s))
        if abs(rate_rad_s) > limit:
            self.notes.append(f"{self.name}: {what} {math.degrees(abs(rate_rad_s)):.3g} deg/s exceeds "
                              f"the profile's {self.ctx.profile.max_angular_speed_deg_s:g} deg/s; "
                              "clamped to the limit")
            rate_rad_s = math.copysign(limit, rate_rad_s)
        accel = math.radians(float(self.ctx.profile.max_angular_accel_deg_s2))
        need_s = SMOOTHERSTEP_PEAK_SLOPE * abs(rate_rad_s) / accel if accel > 0 else 0.0
        if need_s > self.envelope.ease_in_s:
            self.envelope = Envelope(need_s, need_s)
        return rate_rad_s


def rate_from_params(params: Mapping[str, Any], where: str, default_period_s: float) -> float:
    """Angular rate (rad/s) from ``period_s`` or ``angular_speed_deg_s`` (at most one given)."""
    period = params.get("period_s")
    speed = params.get("angular_speed_deg_s")
    if period is not None and speed is not None:
        raise BehaviorParamError(where, "give either period_s or angular_speed_deg_s, not both",
                                 key="angular_speed_deg_s")
    if speed is not None:
        return math.radians(float(speed))
    return 2.0 * math.pi / float(period if period is not None else default_period_s)


def validate_params(cls: type[Behavior], params: dict[str, Any], where: str) -> dict[str, Any]:
    """Checked parameters with defaults filled in; BehaviorParamError names the key."""
    out: dict[str, Any] = {}
    for key, value in params.items():
        spec = cls.PARAMS.get(key)
        if spec is None:
            known = ", ".join(sorted(cls.PARAMS)) or "none"
            raise BehaviorParamError(where, f"not a parameter of behavior {cls.name!r} (its parameters: {known})",
                                     key=key)
        try:
            out[key] = _check(spec, value)
        except ValueProblem as exc:
            raise BehaviorParamError(where, exc.detail, key=key) from exc
    for key, spec in cls.PARAMS.items():
        if key not in out and spec.default is not None:
            out[key] = spec.default
    return out


def _check(spec: Param, value: Any) -> Any:
    """``value`` checked against ``spec``; ValueProblem says what is wrong."""
    if spec.kind == "bool":
        if not isinstance(value, bool):
            raise ValueProblem(f"expected true or false, got {value!r}")
        return value
    if spec.kind == "str":
        if not isinstance(value, str) or (spec.choices and value not in spec.choices):
            raise ValueProblem(f"expected one of {', '.join(spec.choices)}, got {value!r}")
        return value
    if spec.kind == "axis":
        if isinstance(value, str):
            if value not in spec.choices:
                raise ValueProblem(f"expected one of {', '.join(spec.choices)} or three "
                                   f"numbers (world ICRF axes), got {value!r}")
            return value
        if is_vec3(value) and any(x != 0 for x in value):
            return tuple(float(x) for x in value)
        raise ValueProblem(f"expected one of {', '.join(spec.choices)} or three numbers "
                           f"(not all zero), got {value!r}")
    if not is_real(value):
        raise ValueProblem(f"expected a number, got {value!r}")
    if spec.positive and value <= 0:
        raise ValueProblem(f"must be positive, got {value!r}")
    return real(value, minimum=spec.min_value, maximum=spec.max_value)


EASE_PARAM = Param("number", DEFAULT_EASE_S, "ease-in and ease-out time, s", min_value=0.0,
                   max_value=MAX_EASE_S)
PERIOD_MIN_S, PERIOD_MAX_S = MIN_TIME_STEP_S, MAX_PERIOD_S   # a behaviour's period_s


def common_params(**extra: Param) -> dict[str, Param]:
    """``ease_s`` plus the behaviour's own parameters."""
    return {"ease_s": EASE_PARAM, **extra}


__all__ = ["Behavior", "BehaviorContext", "BehaviorFrame", "BehaviorParamError", "Envelope",
           "Param", "common_params", "rate_from_params", "validate_params"]
