"""User scene files (TOML): extra nodes added to the built-in scene.

```toml
[[nodes]]
id = "Ceres"                 # required, no spaces, case-sensitive
name = "Ceres"               # display name (default: id)
parent = "Sun"               # default: SolarSystemBarycenter
kind = "asteroid"            # one of engine.node.KINDS (default: point)
tags = ["asteroid"]
radius_m = 4.73e5
# exactly one placement:
position_m = [1.0e11, 0, 0]  # fixed offset from the parent, ICRF axes
# or: ra_deg / dec_deg / distance_m (fixed direction and distance from the parent)
# or: [nodes.orbit] semi_major_axis_m, eccentricity, inclination_deg, ascending_node_deg,
#     argument_of_periapsis_deg, mean_anomaly_deg, period_s, epoch, plane ("ecliptic"|"equator"|"icrf")
# or: [nodes.surface] latitude_deg, longitude_deg, altitude_m (parent needs a rotation model)
```
Nothing in the file is executed; every value is checked and errors name the file, node and key.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from domepilot.engine.catalog import ROOT_ID
from domepilot.engine.errors import EngineError, SceneError
from domepilot.engine.formats.text import read_utf8
from domepilot.engine.motion import Fixed, Kepler, PositionModel, SurfaceSite, radec_vector_m
from domepilot.engine.node import KINDS, Node
from domepilot.engine.scene import Scene
from domepilot.engine.timeutil import parse_time
from domepilot.limits import MAX_DISTANCE_M, MAX_PERIOD_S, MIN_PERIOD_S
from domepilot.userfile import load_toml
from domepilot.values import is_real, is_vec3

_NODE_KEYS = {"id", "name", "parent", "kind", "tags", "radius_m", "color_rgb", "position_m",
              "ra_deg", "dec_deg", "distance_m", "orbit", "surface"}
_ORBIT_KEYS = {"semi_major_axis_m", "eccentricity", "inclination_deg", "ascending_node_deg",
               "argument_of_periapsis_deg", "mean_anomaly_deg", "period_s", "epoch", "plane"}
_SURFACE_KEYS = {"latitude_deg", "longitude_deg", "altitude_m"}


def load_scene_file(path: str | Path, scene: Scene) -> list[Node]:
    """Nodes from a TOML scene file, validated against ``scene`` (parents, duplicates)."""

    p = Path(path)
    text = read_utf8(p, "a scene file", missing="no such scene file",
                     error=lambda f, message: SceneError(f"{f}: {message}"))
    data = load_toml(text, p, lambda f, message: SceneError(f"{f}: {message}"))
    unknown = set(data) - {"nodes"}
    if unknown:
        raise SceneError(f"{p}: unknown top-level key {sorted(unknown)[0]!r}; expected [[nodes]] tables")
    entries = data.get("nodes", [])
    if not isinstance(entries, list):
        raise SceneError(f"{p}: 'nodes' must be an array of tables ([[nodes]])")
    known = {n.id for n in scene.nodes}
    out: list[Node] = []
    for i, entry in enumerate(entries):
        node = _node(p, i, entry, known, scene)
        known.add(node.id)
        out.append(node)
    return out


def _err(p: Path, i: int, key: str, message: str, node_id: str | None = None) -> SceneError:
    label = f"nodes[{i}]" + (f" ({node_id})" if node_id else "")
    return SceneError(f"{p}: {label}: key {key!r}: {message}")


def _number(p: Path, i: int, nid: str, table: dict[str, Any], key: str, *, positive: bool = False,
            default: float | None = None, minimum: float | None = None,
            maximum: float | None = None) -> float:
    if key not in table:
        if default is not None:
            return float(default)
        raise _err(p, i, key, "is required", nid)
    v = table[key]
    if not is_real(v):
        raise _err(p, i, key, f"expected a finite number, got {v!r}", nid)
    if positive and v <= 0:
        raise _err(p, i, key, f"must be positive, got {v!r}", nid)
    if (minimum is not None and v < minimum) or (maximum is not None and abs(v) > maximum):
        bounds = f"between {minimum:g} and {maximum:g}" if minimum is not None else f"at most {maximum:g} in magnitude"
        raise _err(p, i, key, f"must be {bounds}, got {v!r}", nid)
    return float(v)


def _node(p: Path, i: int, entry: Any, known: set[str], scene: Scene) -> Node:
    if not isinstance(entry, dict):
        raise SceneError(f"{p}: nodes[{i}]: expected a table")
    nid = entry.get("id")
    if not isinstance(nid, str) or not nid or any(c.isspace() for c in nid):
        raise _err(p, i, "id", f"expected an identifier without spaces, got {nid!r}")
    for key in entry:
        if key not in _NODE_KEYS:
            raise _err(p, i, key, f"unknown key; known keys: {', '.join(sorted(_NODE_KEYS))}", nid)
    if nid in known:
        raise _err(p, i, "id", "a node with this id already exists", nid)
    parent = entry.get("parent", ROOT_ID)
    if not isinstance(parent, str) or not parent:
        raise _err(p, i, "parent", f"expected a node identifier, got {parent!r}", nid)
    if parent not in known:
        try:
            parent = scene.node(parent, f"{p}: nodes[{i}] ({nid}): key 'parent'").id
        except EngineError:
            raise
    kind = entry.get("kind", "point")
    if kind not in KINDS:
        raise _err(p, i, "kind", f"must be one of {', '.join(KINDS)}, got {kind!r}", nid)
    tags = entry.get("tags", [])
    if not isinstance(tags, list) or not all(isinstance(t, str) for t in tags):
        raise _err(p, i, "tags", "expected a list of strings", nid)
    radius = _number(p, i, nid, entry, "radius_m", default=0.0, maximum=MAX_DISTANCE_M)
    if radius < 0:
        raise _err(p, i, "radius_m", f"must not be negative, got {radius}", nid)
    color = entry.get("color_rgb", [0.7, 0.7, 0.7])
    if not (isinstance(color, list) and len(color) == 3 and all(isinstance(c, (int, float)) and 0 <= c <= 1 for c in color)):
        raise _err(p, i, "color_rgb", "expected three numbers between 0 and 1", nid)
    placements = [k for k in ("position_m", "ra_deg", "orbit", "surface") if k in entry]
    if len(placements) != 1:
        raise _err(p, i, "position_m", "give exactly one of position_m, ra_deg/dec_deg/distance_m, "
                   f"[orbit] or [surface] (found {placements or 'none'})", nid)
    model = _placement(p, i, nid, entry, placements[0], parent, scene)
    name = entry.get("name", nid)
    if not isinstance(name, str):
        raise _err(p, i, "name", "expected a string", nid)
    r, g, b = color
    return Node(nid, name, parent, kind, tuple(tags), radius, model, (float(r), float(g), float(b)))


def _placement(p: Path, i: int, nid: str, entry: dict[str, Any], how: str, parent: str,
               scene: Scene) -> PositionModel:
    """The node's position model from its one placement key ``how`` (checked)."""
    if how == "position_m":
        v = entry["position_m"]
        if not (isinstance(v, list) and is_vec3(v)):
            raise _err(p, i, "position_m", f"expected three finite numbers (m), got {v!r}", nid)
        if max(abs(x) for x in v) > MAX_DISTANCE_M:
            raise _err(p, i, "position_m", f"each at most {MAX_DISTANCE_M:g} m in magnitude, got {v!r}", nid)
        x, y, z = v
        return Fixed((float(x), float(y), float(z)))
    if how == "ra_deg":
        ra = _number(p, i, nid, entry, "ra_deg")
        dec = _number(p, i, nid, entry, "dec_deg")
        if not -90 <= dec <= 90:
            raise _err(p, i, "dec_deg", f"must lie in -90..90, got {dec}", nid)
        return Fixed(radec_vector_m(ra, dec, _number(p, i, nid, entry, "distance_m", positive=True,
                                                     maximum=MAX_DISTANCE_M)))
    if how == "orbit":
        o = entry["orbit"]
        if not isinstance(o, dict):
            raise _err(p, i, "orbit", "expected a table", nid)
        for key in o:
            if key not in _ORBIT_KEYS:
                raise _err(p, i, f"orbit.{key}", f"unknown key; known keys: {', '.join(sorted(_ORBIT_KEYS))}", nid)
        e = _number(p, i, nid, o, "eccentricity", default=0.0)
        if not 0 <= e < 1:
            raise _err(p, i, "orbit.eccentricity", f"must lie in [0, 1) for a closed orbit, got {e}", nid)
        plane = o.get("plane", "ecliptic")
        if plane not in ("ecliptic", "equator", "icrf"):
            raise _err(p, i, "orbit.plane", f"must be ecliptic, equator or icrf, got {plane!r}", nid)
        epoch = parse_time(o.get("epoch", 0.0), f"{p}: nodes[{i}] ({nid}): key 'orbit.epoch'")
        return Kepler(_number(p, i, nid, o, "semi_major_axis_m", positive=True, maximum=MAX_DISTANCE_M), e,
                      _number(p, i, nid, o, "inclination_deg", default=0.0),
                      _number(p, i, nid, o, "ascending_node_deg", default=0.0),
                      _number(p, i, nid, o, "argument_of_periapsis_deg", default=0.0),
                      _number(p, i, nid, o, "mean_anomaly_deg", default=0.0),
                      _number(p, i, nid, o, "period_s", minimum=MIN_PERIOD_S, maximum=MAX_PERIOD_S), epoch, plane, parent)
    s = entry["surface"]
    if not isinstance(s, dict):
        raise _err(p, i, "surface", "expected a table", nid)
    for key in s:
        if key not in _SURFACE_KEYS:
            raise _err(p, i, f"surface.{key}", f"unknown key; known keys: {', '.join(sorted(_SURFACE_KEYS))}", nid)
    if not scene.has_rotation(parent):
        raise _err(p, i, "surface", f"parent {parent!r} has no rotation model, so a surface site cannot turn with it", nid)
    lat = _number(p, i, nid, s, "latitude_deg")
    if not -90 <= lat <= 90:
        raise _err(p, i, "surface.latitude_deg", f"must lie in -90..90, got {lat}", nid)
    return SurfaceSite(parent, lat, _number(p, i, nid, s, "longitude_deg"),
                       _number(p, i, nid, s, "altitude_m", default=0.0, maximum=MAX_DISTANCE_M), scene.node(parent).radius_m)
