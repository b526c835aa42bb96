"""Stop behaviours by name; new behaviours plug in with :func:`register_behavior`."""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from typing import Any

from domepilot.engine.behaviors.base import Behavior, BehaviorContext, BehaviorParamError, validate_params
from domepilot.engine.behaviors.hold import Hold
from domepilot.engine.behaviors.omni_orbit import OmniOrbit
from domepilot.engine.behaviors.orbit import Orbit
from domepilot.engine.behaviors.time_lapse import TimeLapse

BEHAVIORS: dict[str, type[Behavior]] = {}
DEFAULT_BEHAVIOR = "hold"


def register_behavior(cls: type[Behavior]) -> type[Behavior]:
    """Add a behaviour class under its ``name`` (usable as a class decorator)."""
    if not cls.name:
        raise ValueError(f"{cls.__name__}: a behaviour needs a name")
    BEHAVIORS[cls.name] = cls
    return cls


for _cls in (Hold, Orbit, OmniOrbit, TimeLapse):
    register_behavior(_cls)


def get_behavior(name: str, where: str = "behavior") -> type[Behavior]:
    """The behaviour class called ``name``; BehaviorParamError lists the known ones."""
    try:
        return BEHAVIORS[name]
    except (KeyError, TypeError):
        close = difflib.get_close_matches(str(name), list(BEHAVIORS), n=1)
        hint = f"did you mean {close[0]!r}? " if close else ""
        raise BehaviorParamError(where, f"unknown behavior {name!r}; {hint}known behaviors: "
                                 f"{', '.join(sorted(BEHAVIORS))}", suggestion=close[0] if close else None) from None


def check_behavior(name: str, params: Mapping[str, Any], where: str) -> dict[str, Any]:
    """Validate a behaviour name and its parameters without a scene (for show files)."""
    return validate_params(get_behavior(name, where), dict(params), where)


def start_behavior(name: str, ctx: BehaviorContext, params: Mapping[str, Any] | None = None) -> Behavior:
    """A running behaviour ``name`` for a stop that begins in ``ctx``."""
    return get_behavior(name)(ctx, params)
