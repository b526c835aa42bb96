"""One entry for whatever an operator pastes as a camera start: ``.navstate`` JSON, OpenSpace's
Lua-table form, or an OpenSpace ``.profile``.

``read_navigation_state(path_or_text)`` -> :class:`~engine.navstate.NavigationState`;
``read_camera_start(path_or_text)`` also accepts a profile's ``goToNode`` and returns the node
id then (which ``create_path(start=...)`` takes as "that node's default view").
"""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import TYPE_CHECKING, Any

from domepilot import limits as _limits
from domepilot.engine.errors import EngineError
from domepilot.engine.formats.errors import ExtentError, FormatError, LuaTableError
from domepilot.engine.formats.lua_table import parse_lua_table
from domepilot.engine.formats.openspace_nodes import domepilot_node
from domepilot.engine.formats.openspace_profile import ProfileCamera, go_to_node_state, parse_profile_camera
from domepilot.engine.formats.text import read_utf8
from domepilot.engine.navstate import MAX_DISTANCE_M, NavigationState
from domepilot.limits import MAX_NESTING_DEPTH
from domepilot.userfile import check_tree, json_int
from domepilot.values import is_real

if TYPE_CHECKING:
    from domepilot.engine.scene import Scene

_MAX_PATH_CHARS = 4096
_JSON_KEY = re.compile(r'\s*\{\s*"')

# Finite numbers beyond these are slips (an exponent too many), not places: distances beyond
# engine.navstate.MAX_DISTANCE_M, and yaw and pitch, which are turns of a few radians.
MAX_ANGLE_RAD = _limits.MAX_ANGLE_RAD


def check_extent(state: NavigationState, where: str) -> NavigationState:
    """``state`` unchanged, or ExtentError naming ``where`` and the key when a value is out of all
    proportion."""
    import numpy as np

    largest_m = float(np.max(np.abs(state.position_m)))   # not the norm: its square overflows
    if not largest_m <= MAX_DISTANCE_M:
        raise ExtentError(where, "Position", f"{largest_m:.3g} m from the anchor is farther than "
                          f"{MAX_DISTANCE_M:g} m (beyond the observable universe)")
    for key, value in (("Yaw", state.yaw_rad), ("Pitch", state.pitch_rad)):
        if abs(value) > MAX_ANGLE_RAD:
            raise ExtentError(where, key, f"{value:g} rad is more than {MAX_ANGLE_RAD:g} rad "
                              "(radians, a turn is 6.28)")
    return state


def check_nodes(state: NavigationState, scene: Scene, where: str) -> None:
    """NodeNotFoundError naming ``where`` and the key when the state's anchor, aim or reference
    frame is not a node of ``scene`` (``"Root"`` is the world frame)."""

    scene.node(domepilot_node(state.anchor), f"{where}: key 'Anchor'")
    if state.aim:
        scene.node(state.aim, f"{where}: key 'Aim'")
    if state.reference_frame and state.reference_frame.lower() != "root":
        scene.node(state.reference_frame, f"{where}: key 'ReferenceFrame'")


def _load(path_or_text: str | os.PathLike[str]) -> tuple[str, str, bool]:
    """(text, source name, is_profile_file)."""
    if isinstance(path_or_text, os.PathLike):
        p = Path(path_or_text)
    else:
        text = str(path_or_text)
        stripped = text.strip()
        if stripped.startswith(("{", "return")) or "\n" in stripped or len(stripped) > _MAX_PATH_CHARS:
            return text, "navigation state text", False
        p = Path(stripped)
    text = read_utf8(p, "a .navstate, .profile or Lua-table file",
                     missing="no such file (expected a .navstate, .profile or Lua-table file, "
                             "or the text of a navigation state)")
    return text, str(p), p.suffix.lower() == ".profile"


def _is_profile(data: Any) -> bool:
    return isinstance(data, dict) and "camera" in data and ("version" in data or "assets" in data)


def _bounded(data: Any, source: str) -> Any:
    return check_tree(data, source, lambda f, m: FormatError(f"{f}: {m}"))


def _parse(path_or_text: str | os.PathLike[str]) -> tuple[Any, str]:
    text, source, profile_file = _load(path_or_text)
    stripped = text.lstrip()
    if profile_file or stripped.startswith("{"):
        try:
            data = json.loads(text, parse_int=json_int)
        except RecursionError:
            raise FormatError(f"{source}: nested more than {MAX_NESTING_DEPTH} tables/arrays deep") from None
        except json.JSONDecodeError as exc:
            if profile_file:
                raise FormatError(f"{source}:{exc.lineno}: not a valid profile (JSON): {exc.msg}") from None
            try:
                data = parse_lua_table(text, source)     # not JSON: OpenSpace's Lua-table form
            except LuaTableError:
                if _JSON_KEY.match(text):
                    # `{"anchor": ...`: JSON with a mistake; its JSON error says more than Lua's.
                    raise FormatError(f"{source}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}"
                                      ) from None
                raise
        _bounded(data, source)
        if profile_file or _is_profile(data):
            return parse_profile_camera(data, source), source
        return data, source
    return _bounded(parse_lua_table(text, source), source), source


def read_camera_start(path_or_text: str | os.PathLike[str], scene: Scene | None = None) -> NavigationState | str:
    """A navigation state, or a node id for a profile whose camera is ``goToNode``."""
    data, source = _parse(path_or_text)
    if isinstance(data, ProfileCamera):
        if data.kind == "goToNode":
            if scene is not None:
                scene.node(data.anchor, f"{source}: camera.anchor")
            height = data.fields.get("height")
            if height is None:
                return data.anchor
            if not is_real(height):
                raise FormatError(f"{source}: camera.height: expected a number of metres, got {height!r}")
            if scene is None:
                raise FormatError(f"{source}: a goToNode camera with a height needs the scene "
                                  f"(to know {data.anchor}'s radius)")

            return check_extent(go_to_node_state(scene, data.anchor, float(height)), source)
        state = check_extent(data.navigation_state(scene), source)
        if scene is not None:
            check_nodes(state, scene, f"{source}: camera")
        return state
    try:
        state = NavigationState.from_dict(data, f"{source}: navigation state")
    except EngineError:
        raise
    except Exception as exc:  # noqa: BLE001 - any shape problem is the user's input
        raise FormatError(f"{source}: not a navigation state: {exc}") from None
    check_extent(state, source)
    if scene is not None:
        check_nodes(state, scene, source)
    return state


def read_navigation_state(path_or_text: str | os.PathLike[str], scene: Scene | None = None) -> NavigationState:
    """Read a ``.navstate`` JSON file, Lua-table text (or file), or an OpenSpace ``.profile``.

    ``path_or_text``: a file path, or the text itself (anything starting with ``{`` or
    ``return``). ``scene`` is needed only for a profile's ``goToGeo`` camera (the body's radius).
    """
    result = read_camera_start(path_or_text, scene)
    if isinstance(result, str):
        raise FormatError(f"{path_or_text}: the profile's camera is goToNode ({result!r}), a node to fly "
                          f"to, not a navigation state")
    return result
