"""Path specifications (SPEC): parsing and validation into typed instructions.

A specification is ``{"Instructions": [...], "StopAtTargets": bool, "StartState": {...}}`` or a
single OpenSpace path instruction at the top level, as OpenSpace's ``createPath`` takes it
(``src/navigation/path.cpp``: its ``StartState`` inside the instruction), in JSON, TOML or the
Lua-table form (``{ TargetType = "Node", Target = "Earth", ... }``). Every error is a :class:`SpecError` whose
message names the source, the instruction index and the key, e.g.
``spec.json: Instructions[1].Duration: must be 0 (an instant jump) or a positive number of seconds, got -3``.
Scene-dependent checks (does the target exist?) happen when the path is built, with the same
kind of message.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from typing import Any

import numpy as np

from domepilot import limits as _limits
from domepilot.engine.behaviors.registry import BEHAVIORS
from domepilot.engine.easing import EASINGS
from domepilot.engine.errors import NavigationStateError, SpecError
from domepilot.engine.formats.errors import ExtentError, LuaTableError
from domepilot.engine.formats.lua_table import parse_lua_table
from domepilot.engine.formats.text import read_utf8
from domepilot.engine.frozen import freeze_arrays
from domepilot.engine.navstate import MAX_DISTANCE_M, NavigationState
from domepilot.engine.path.curves import get_curve
from domepilot.userfile import check_tree, load_json, load_toml
from domepilot.values import ValueProblem, is_real, is_vec3, real

INSTRUCTION_KEYS = ("TargetType", "Target", "Height", "Position", "NavigationState", "Duration",
                    "PathType", "UseTargetUpDirection", "Stop", "Waypoints", "StartState")
WAYPOINT_KEYS = ("TargetType", "Target", "Height", "Position", "NavigationState", "UseTargetUpDirection",
                 "Time")
SPEC_KEYS = ("Instructions", "StopAtTargets", "StartState", "Easing")
STOP_KEYS = ("Duration", "Behavior")


class StopKind(str, Enum):
    """What happens at the end of a segment."""

    NONE = "none"          # go straight on with the next segment
    DURATION = "duration"  # hold the end state for ``duration_s``
    WAIT = "wait"          # hold until the operator continues


@dataclass(frozen=True)
class Stop:
    """A stop at a segment's end; ``behavior`` is the idle behaviour name for the show runner."""

    kind: StopKind = StopKind.NONE
    duration_s: float = 0.0
    behavior: str | None = None

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"kind": self.kind.value}
        if self.kind is StopKind.DURATION:
            out["duration_s"] = self.duration_s
        if self.behavior is not None:
            out["behavior"] = self.behavior
        return out


@dataclass(frozen=True, eq=False)
class Instruction:
    """One instruction = one segment. ``where`` locates it in messages: its key path in the
    specification ``source`` (``"Instructions[1]"`` in ``"spec.json"``), or the whole location where
    ``source`` is empty (an instruction a show makes: ``"flight.waypoints[0]"``)."""

    index: int
    where: str
    target_type: str                       # "Node" or "NavigationState"
    target: str | None = None
    height_m: float | None = None
    position_m: np.ndarray | None = None
    navigation_state: Any = None           # engine.navstate.NavigationState
    duration_s: float | None = None
    path_type: str | None = None
    use_target_up: bool = False
    stop: Stop = field(default_factory=Stop)
    waypoints: tuple[Instruction, ...] = ()   # states passed through on the way (in order)
    time_s: float | None = None                 # for a waypoint: seconds after the motion starts
    source: str = ""                            # the specification's source (file name), or ""

    def __post_init__(self) -> None:
        freeze_arrays(self)

    def _key(self) -> tuple[object, ...]:
        """Every field, arrays and navigation states by their bits (what planning reads)."""
        position = None if self.position_m is None else np.asarray(self.position_m, dtype=float).tobytes()
        return (self.index, self.source, self.where, self.target_type, self.target, self.height_m, position,
                _navigation_key(self.navigation_state), self.duration_s, self.path_type,
                self.use_target_up, self.stop, self.waypoints, self.time_s)

    def __eq__(self, other: object) -> bool:
        # By value, so that a flight planned from one instruction is known to fit an equal one
        # (a show's cue copied with another index, a show read twice).
        if not isinstance(other, Instruction):
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())


def _navigation_key(state: Any) -> tuple[object, ...] | None:
    """A navigation state's fields (vectors by their bits), or None."""
    if state is None:
        return None
    up = None if state.up is None else np.asarray(state.up, dtype=float).tobytes()
    return (state.anchor, np.asarray(state.position_m, dtype=float).tobytes(), state.aim,
            state.reference_frame, up, state.yaw_rad, state.pitch_rad, state.timestamp)


@dataclass(frozen=True)
class PathSpec:
    """A parsed specification; ``source`` names it in messages (file name or ``"spec"``)."""

    source: str
    instructions: tuple[Instruction, ...]
    stop_at_targets: bool = False
    start_state: Any = None               # engine.navstate.NavigationState or None
    easing: str | None = None             # "thesis" / "domepilot"; None: the profile's


def _unknown_key(name: str, known: tuple[str, ...], source: str, key: str) -> SpecError:
    close = difflib.get_close_matches(str(name), known, n=1, cutoff=0.5)
    hint = f"; did you mean {close[0]!r}?" if close else f" (known keys: {', '.join(known)})"
    return SpecError(source, f"unknown key {name!r}{hint}", key=key)


def _sub(key: str, name: str) -> str:
    """The key path ``key.name`` (``name`` alone at the top level)."""
    return f"{key}.{name}" if key else name


# Upper bounds that catch a slipped exponent before the planner meets it (it would sample a
# flight of 1e300 s, or overflow on 1e300 m): a flight takes at most an hour; distances at most
# engine.navstate.MAX_DISTANCE_M. Show files use the same bounds.
MAX_FLIGHT_S = _limits.MAX_FLIGHT_S
MAX_STOP_S = _limits.MAX_STOP_S       # a timed stop: at most the longest show the offline timeline plays


def _number(value: Any, source: str, key: str, what: str, *, positive: bool = False,
            non_negative: bool = False, maximum: float | None = None, minimum: float | None = None) -> float:
    try:
        return float(real(value, what, positive=positive, non_negative=non_negative, minimum=minimum, maximum=maximum))
    except ValueProblem as exc:
        raise SpecError(source, exc.detail, key=key) from exc


def _navigation_state(value: Any, source: str, key: str) -> NavigationState:
    where = SpecError.join(source, key, "")
    try:
        # The same bounds as a show's start_state and a --start file (a slipped exponent in
        # Position, Yaw or Pitch), so nothing downstream meets an overflow.
        from domepilot.engine.formats.navigation import check_extent  # here: cycle with engine.formats
        return check_extent(NavigationState.from_dict(value, where), where)
    except NavigationStateError as exc:
        raise SpecError(source, exc.detail, key=_sub(key, exc.key) if exc.key else key) from exc
    except ExtentError as exc:
        raise SpecError(source, exc.detail, key=_sub(key, exc.key)) from exc


def _check_behavior(name: str, source: str, key: str) -> None:
    """A path spec's stop holds the end view (``hold``, what the runner does anyway). The other
    behaviours (orbit, time-lapse, ...) take parameters and run in a show's stop: refused here
    with a pointer to shows, and an unknown name with the known ones."""
    import difflib


    if name == "hold":
        return
    if name in BEHAVIORS:
        raise SpecError(source, f"{name!r} runs only in a show's stop; a path spec's stop holds the view. "
                        f"Put it in a show file's cue: stop = {{ behavior = \"{name}\", ... }} (docs/shows.md)",
                        key=key)
    close = difflib.get_close_matches(name, list(BEHAVIORS), n=1, cutoff=0.4)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise SpecError(source, f"unknown behaviour {name!r}{hint} (show behaviours: {', '.join(sorted(BEHAVIORS))}; "
                    f"a path spec's stop takes only 'hold')", key=key)


def _stop(value: Any, source: str, key: str, stop_at_targets: bool) -> Stop:
    if value is None:
        return Stop(StopKind.WAIT) if stop_at_targets else Stop()
    if isinstance(value, bool):
        return Stop(StopKind.WAIT) if value else Stop()
    if not isinstance(value, dict):
        raise SpecError(source, f"must be a table with Duration (s or null) and Behavior, got {value!r}", key=key)
    for name in value:
        if name not in STOP_KEYS:
            raise _unknown_key(name, STOP_KEYS, source, key)
    behavior = value.get("Behavior")
    if behavior is not None and (not isinstance(behavior, str) or not behavior):
        raise SpecError(source, f"must be the name of an idle behaviour, got {behavior!r}", key=_sub(key, "Behavior"))
    if behavior is not None:
        _check_behavior(behavior, source, _sub(key, "Behavior"))
    duration = value.get("Duration")
    if duration is None:
        return Stop(StopKind.WAIT, 0.0, behavior)
    d = _number(duration, source, _sub(key, "Duration"), "a number of seconds >= 0 or null (wait)",
                non_negative=True, maximum=MAX_STOP_S)
    return Stop(StopKind.DURATION, d, behavior)


def parse_instruction(data: Any, index: int, source: str, stop_at_targets: bool = False,
                      key: str | None = None) -> Instruction:
    """Validate one instruction (a dict of OpenSpace path instruction keys); ``key`` locates it in
    ``source`` (default ``Instructions[index]``)."""
    key = key if key is not None else f"Instructions[{index}]"

    def error(name: str, detail: str) -> SpecError:
        return SpecError(source, detail, key=_sub(key, name) if name else key)

    if not isinstance(data, dict):
        raise error("", f"must be a table of keys (TargetType, Target, ...), got {data!r}")
    for name in data:
        if name not in INSTRUCTION_KEYS:
            raise _unknown_key(name, INSTRUCTION_KEYS, source, key)
    if "StartState" in data and index != 0:
        raise error("StartState", "only the first instruction may carry the start state "
                    "(the camera jumps there before the flight)")
    target_type = data.get("TargetType")
    if target_type is None:
        target_type = "NavigationState" if "NavigationState" in data else "Node"
    if target_type not in ("Node", "NavigationState"):
        raise error("TargetType", f"must be 'Node' or 'NavigationState', got {target_type!r}")
    kw: dict[str, Any] = {}
    if target_type == "Node":
        if "NavigationState" in data:
            raise error("NavigationState", "not allowed with TargetType 'Node' "
                        "(use TargetType 'NavigationState', or Target with Height/Position)")
        target = data.get("Target")
        if target is None:
            raise error("Target", "missing; a Node instruction needs the target node's id")
        if not isinstance(target, str) or not target:
            raise error("Target", f"must be a node identifier, got {target!r}")
        kw["target"] = target
        if "Height" in data and "Position" in data:
            raise error("Position", "contradicts Height; give either a height above the "
                        "node or a position relative to it")
        if "Height" in data:
            kw["height_m"] = _number(data["Height"], source, _sub(key, "Height"),
                                     "a number of metres >= 0 above the bounding sphere", non_negative=True,
                                     maximum=MAX_DISTANCE_M)
        if "Position" in data:
            pos = data["Position"]
            if not is_vec3(pos):
                raise error("Position", f"must be three finite numbers (m, relative to the target node), "
                            f"got {pos!r}")
            p = np.array(pos, dtype=float)
            if np.max(np.abs(p)) > MAX_DISTANCE_M:
                raise error("Position", f"each number must be at most {MAX_DISTANCE_M:g} m in size, got {pos!r}")
            if np.max(np.abs(p)) < _limits.MIN_OFFSET_M:
                raise error("Position", f"must not be [0, 0, 0] (the node's centre) or within "
                            f"{_limits.MIN_OFFSET_M:g} m of it, got {pos!r}")
            kw["position_m"] = p
    else:
        for name in ("Target", "Height", "Position"):
            if name in data:
                raise error(name, "not allowed with TargetType 'NavigationState' "
                            "(the navigation state gives the whole end state)")
        if "NavigationState" not in data:
            raise error("NavigationState", "missing; TargetType 'NavigationState' needs one")
        kw["navigation_state"] = _navigation_state(data["NavigationState"], source, _sub(key, "NavigationState"))
    if "Duration" in data:
        d = data["Duration"]
        # OpenSpace's createPath: a duration of zero is an instant jump to the end state.
        instant = is_real(d) and d == 0
        kw["duration_s"] = 0.0 if instant else _number(
            d, source, _sub(key, "Duration"), "0 (an instant jump) or a positive number of seconds",
            positive=True, maximum=MAX_FLIGHT_S, minimum=_limits.MIN_TIME_STEP_S)
    if "PathType" in data:
        get_curve(data["PathType"], source, key=_sub(key, "PathType"))
        kw["path_type"] = data["PathType"]
    if "UseTargetUpDirection" in data:
        flag = data["UseTargetUpDirection"]
        if not isinstance(flag, bool):
            raise error("UseTargetUpDirection", f"must be true or false, got {flag!r}")
        kw["use_target_up"] = flag
    kw["stop"] = _stop(data.get("Stop"), source, _sub(key, "Stop"), stop_at_targets)
    if "Waypoints" in data:
        if kw.get("duration_s") == 0.0:
            raise error("Waypoints", "an instruction with Duration 0 is an instant jump to its "
                        "target and passes through no waypoints; give it a positive Duration")
        kw["waypoints"] = _waypoints(data["Waypoints"], source, _sub(key, "Waypoints"), kw.get("duration_s"))
    return Instruction(index, key, target_type, **kw, source=source)


def _waypoints(items: Any, source: str, key: str, duration_s: float | None) -> tuple[Instruction, ...]:
    """The ``Waypoints`` list (at ``key``) of an instruction: camera states passed through in one motion."""
    if not isinstance(items, list) or not items:
        raise SpecError(source, f"must be a non-empty list of waypoints (tables with Target or "
                        f"NavigationState, optional Height/Position/Time), got {items!r}", key=key)
    out = []
    last_time = 0.0
    for k, item in enumerate(items):
        wk = f"{key}[{k}]"
        if not isinstance(item, dict):
            raise SpecError(source, f"must be a table (Target or NavigationState, optional Height, "
                            f"Position, Time), got {item!r}", key=wk)
        for name in item:
            if name not in WAYPOINT_KEYS:
                raise _unknown_key(name, WAYPOINT_KEYS, source, wk)
        body = {name: v for name, v in item.items() if name != "Time"}
        ins = parse_instruction(body, 0, source, False, key=wk)
        ins = Instruction(k, wk, ins.target_type, ins.target, ins.height_m, ins.position_m,
                          ins.navigation_state, use_target_up=ins.use_target_up, source=source)
        if "Time" in item:
            t = _number(item["Time"], source, f"{wk}.Time", "a positive number of seconds after the motion starts",
                        positive=True, minimum=_limits.MIN_TIME_STEP_S)
            if duration_s is None:
                raise SpecError(source, "needs the instruction's Duration (the time at a waypoint "
                                "is measured from the start of a motion of known length)", key=f"{wk}.Time")
            if t <= last_time or t >= duration_s:
                raise SpecError(source, f"must lie after the previous waypoint's time and before the "
                                f"Duration ({duration_s:g} s), got {t:g}", key=f"{wk}.Time")
            last_time = t
            ins = Instruction(k, wk, ins.target_type, ins.target, ins.height_m, ins.position_m,
                              ins.navigation_state, use_target_up=ins.use_target_up, time_s=t, source=source)
        out.append(ins)
    return tuple(out)


def parse_spec(data: Any, source: str = "spec") -> PathSpec:
    """Validate a whole specification (dict) into a :class:`PathSpec`."""
    if isinstance(data, dict) and "Instructions" not in data and ("Target" in data or "TargetType" in data
                                                                   or "NavigationState" in data):
        data = {"Instructions": [data]}
    if not isinstance(data, dict):
        raise SpecError(source, f"a path specification must be a table with 'Instructions', got "
                        f"{type(data).__name__}")
    for name in data:
        if name not in SPEC_KEYS:
            raise _unknown_key(name, SPEC_KEYS, source, "")
    if "Instructions" not in data:
        raise SpecError(source, "missing; give a list of path instructions", key="Instructions")
    items = data["Instructions"]
    if not isinstance(items, list) or not items:
        raise SpecError(source, f"must be a non-empty list of instructions, got {items!r}", key="Instructions")
    stop_at = data.get("StopAtTargets", False)
    if not isinstance(stop_at, bool):
        raise SpecError(source, f"must be true or false, got {stop_at!r}", key="StopAtTargets")
    start = None
    if data.get("StartState") is not None:
        start = _navigation_state(data["StartState"], source, "StartState")
    first = items[0]
    if isinstance(first, dict) and first.get("StartState") is not None:
        # OpenSpace's createPath: the StartState of the instruction itself.
        if start is not None:
            raise SpecError(source, "contradicts the specification's StartState; give one",
                            key="Instructions[0].StartState")
        start = _navigation_state(first["StartState"], source, "Instructions[0].StartState")
    easing = data.get("Easing")
    if easing is not None and easing not in EASINGS:
        raise SpecError(source, f"must be one of {', '.join(repr(e) for e in EASINGS)}, got {easing!r}", key="Easing")
    instructions = tuple(parse_instruction(item, i, source, stop_at) for i, item in enumerate(items))
    return PathSpec(source, instructions, stop_at, start, easing)


def _looks_like_lua(text: str) -> bool:
    """``return {`` or ``{ Name =`` (OpenSpace's table form), not JSON's ``{ "Name":``."""
    import re

    return re.match(r"\s*(return\b|\{\s*(--|[A-Za-z_]\w*\s*=|\[))", text) is not None


def _lua_table(text: str, source: str) -> Any:
    """A Lua table constructor as plain data (nothing is run); errors name the line and column."""

    try:
        return parse_lua_table(text, source)
    except LuaTableError as exc:
        raise SpecError(exc.location, exc.detail) from exc


def load_spec(spec: Any) -> PathSpec:
    """A :class:`PathSpec` from a :class:`PathSpec` or an :class:`Instruction` (already checked:
    used as they are), a dict, or a JSON / TOML / Lua file path (checked here)."""
    if isinstance(spec, PathSpec):
        return spec
    if isinstance(spec, Instruction):
        return PathSpec("spec", (spec,))
    if isinstance(spec, dict):
        return parse_spec(spec, "spec")
    if isinstance(spec, (str, Path)):
        p = Path(spec)
        text = read_utf8(p, "a path specification file", error=lambda f, m: SpecError(str(f), m))

        def error(where: object, message: str) -> SpecError:
            return SpecError(str(where), message)

        if p.suffix.lower() == ".toml":
            data = load_toml(text, p, error)
        elif p.suffix.lower() == ".lua" or _looks_like_lua(text):
            data = check_tree(_lua_table(text, str(p)), p, error)
        else:
            data = load_json(text, p, error)
        return parse_spec(data, str(p))
    raise SpecError("", f"a path specification must be a dict or a file path, got {type(spec).__name__}")
