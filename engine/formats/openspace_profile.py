"""The camera entry of an OpenSpace ``.profile`` (JSON, profile format 1.x).

OpenSpace profiles (``data/profiles/*.profile``) hold one ``"camera"`` object whose ``"type"``
is one of (OpenSpace ``Profile::CameraNavState`` / ``CameraGoToGeo`` / ``CameraGoToNode``):

- ``setNavigationState``: ``anchor``, ``aim``, ``frame``, ``position`` {x, y, z} (m),
  ``up`` {x, y, z}, ``yaw``, ``pitch`` (radians) — a navigation state as such;
- ``goToGeo``: ``anchor``, ``latitude``, ``longitude`` (degrees), ``altitude`` (m above the
  surface, optional) — converted to a navigation state on that body (below);
- ``goToNode``: ``anchor`` (and optional ``height``, m) — a node to go to. OpenSpace
  (``setCameraFromProfile`` in ``src/engine/openspaceengine.cpp``) places the camera as a path
  to the node would end (``computeWaypointFromNodeInfo``): ``radius + height`` from its centre,
  looking at it, with ``useTargetUpDirection`` (the node's +Z up). With a ``height``, domepilot
  builds that state (:func:`go_to_node_state`); without, the node's default view.

``goToGeo`` becomes a state in the anchor's body-fixed frame: position
``(R + altitude) * (cos lat cos lon, cos lat sin lon, sin lat)`` with ``R`` the node's bounding
radius (OpenSpace uses the globe's ellipsoid; the difference is the body's flattening, 0.3 % of
the altitude above Earth's poles), looking at the centre with north (body +Z) up. Without
``altitude`` the camera goes one radius above the surface.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from domepilot.engine.formats.errors import FormatError
from domepilot.engine.formats.text import read_utf8
from domepilot.engine.navstate import NavigationState
from domepilot.userfile import load_json
from domepilot.values import is_real

if TYPE_CHECKING:
    from domepilot.engine.scene import Scene

CAMERA_TYPES = ("setNavigationState", "goToGeo", "goToNode")


@dataclass(frozen=True)
class ProfileCamera:
    """A profile's camera entry: ``kind`` (one of :data:`CAMERA_TYPES`) and its fields (the
    camera object as the profile has it, values not yet checked)."""

    kind: str
    anchor: str
    fields: dict[str, Any]
    source: str

    def navigation_state(self, scene: Scene | None = None) -> NavigationState:
        """The entry as a navigation state; ``goToGeo`` needs ``scene`` for the body's radius."""
        where = f"{self.source}: camera"
        if self.kind == "setNavigationState":
            return _nav_state(self.fields, where)
        if self.kind == "goToGeo":
            if scene is None:
                raise FormatError(f"{where}: a goToGeo camera needs the scene to know {self.anchor}'s radius")
            return geo_navigation_state(scene, self.anchor, _required(self.fields, "latitude", where),
                                        _required(self.fields, "longitude", where),
                                        _num(self.fields, "altitude", where, required=False))
        raise FormatError(f"{where}: a goToNode camera names a node ({self.anchor!r}), not a navigation "
                          f"state; use the node as the start or a path target")


def _num(fields: dict[str, Any], key: str, where: str, required: bool = True) -> float | None:
    """``fields[key]`` as a float; missing (or null) is an error if ``required``, else None."""
    if key not in fields or fields[key] is None:
        if required:
            raise FormatError(f"{where}: missing key {key!r}")
        return None
    v = fields[key]
    if not is_real(v):
        raise FormatError(f"{where}.{key}: expected a number, got {v!r}")
    return float(v)


def _required(fields: dict[str, Any], key: str, where: str) -> float:
    value = _num(fields, key, where)
    if value is None:
        raise FormatError(f"{where}: missing key {key!r}")
    return value


def _nav_state(fields: dict[str, Any], where: str) -> NavigationState:
    d: dict[str, Any] = {"Anchor": fields.get("anchor"), "Position": fields.get("position")}
    # Profiles write empty strings for "not set".
    if fields.get("aim"):
        d["Aim"] = fields["aim"]
    if fields.get("frame"):
        d["ReferenceFrame"] = fields["frame"]
    if fields.get("up") is not None:
        d["Up"] = fields["up"]
    for key, canon in (("yaw", "Yaw"), ("pitch", "Pitch")):
        if fields.get(key) is not None:
            d[canon] = fields[key]
    unknown = set(fields) - {"type", "anchor", "aim", "frame", "position", "up", "yaw", "pitch"}
    if unknown:
        raise FormatError(f"{where}: unknown key {sorted(unknown)[0]!r} in a setNavigationState camera")
    if d["Position"] is None:
        raise FormatError(f"{where}: missing key 'position'")
    return NavigationState.from_dict(d, where)


def geo_navigation_state(scene: Scene, anchor: str, latitude_deg: float, longitude_deg: float,
                         altitude_m: float | None = None) -> NavigationState:
    """A state ``altitude_m`` above (lat, lon) on ``anchor``, looking at its centre, north up."""
    node = scene.node(anchor, "goToGeo anchor")
    if not -90.0 <= latitude_deg <= 90.0:
        raise FormatError(f"goToGeo: latitude must be within -90..90 degrees, got {latitude_deg}")
    radius = float(node.radius_m)
    alt = radius if altitude_m is None else float(altitude_m)
    if radius + alt <= 0:
        raise FormatError(f"goToGeo: altitude {alt} m puts the camera inside {node.id}")
    lat, lon = math.radians(latitude_deg), math.radians(longitude_deg)
    r = radius + alt
    pos = r * np.array([math.cos(lat) * math.cos(lon), math.cos(lat) * math.sin(lon), math.sin(lat)])
    return NavigationState(node.id, pos, up=np.array([0.0, 0.0, 1.0]))


def go_to_node_state(scene: Scene, anchor: str, height_m: float | None) -> NavigationState:
    """Where OpenSpace's ``goToNode`` puts the camera: the end of a path to ``anchor`` from the
    default start, ``height_m`` above its bounding sphere (default: the node's arrival height),
    the node's +Z up (``useTargetUpDirection = true``), as a navigation state in Root."""

    node = scene.node(anchor, "goToNode anchor")
    if height_m is not None and not (math.isfinite(height_m) and height_m >= 0):
        raise FormatError(f"goToNode: height must be a number of metres >= 0, got {height_m!r}")
    from domepilot.engine.path.waypoints import (  # here: cycle, the path engine reads engine.formats
        default_waypoint,
        home_waypoint,
    )
    wp = default_waypoint(scene, node, home_waypoint(scene), height_m, use_target_up=True)
    return NavigationState.from_pose(wp.pose(), scene, node.id, reference_frame="Root")


def parse_profile_camera(data: Any, source: str = "profile") -> ProfileCamera:
    """The camera entry of a parsed profile document."""
    if not isinstance(data, dict):
        raise FormatError(f"{source}: an OpenSpace profile is a JSON object")
    cam = data.get("camera")
    if cam is None:
        raise FormatError(f"{source}: the profile has no 'camera' entry")
    if not isinstance(cam, dict):
        raise FormatError(f"{source}: camera: expected an object, got {cam!r}")
    kind = cam.get("type")
    if kind not in CAMERA_TYPES:
        raise FormatError(f"{source}: camera.type: expected one of {', '.join(CAMERA_TYPES)}, got {kind!r}")
    anchor = cam.get("anchor")
    if not isinstance(anchor, str) or not anchor:
        raise FormatError(f"{source}: camera.anchor: expected a node identifier, got {anchor!r}")
    return ProfileCamera(kind, anchor, dict(cam), source)


def read_profile_camera(path: str | Path) -> ProfileCamera:
    """Read the camera entry of the ``.profile`` file at ``path``."""

    p = Path(path)
    data = load_json(read_utf8(p, "an OpenSpace .profile file"), p, lambda f, m: FormatError(
        f"{f}: {m.replace('not valid JSON', 'not a valid profile (JSON)')}"))
    return parse_profile_camera(data, str(p))
