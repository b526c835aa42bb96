"""OpenSpace-compatible navigation states, and their conversion to and from camera poses.

A navigation state places the camera relative to an ``anchor`` node: ``position_m`` is the offset
from the anchor's centre in the axes of ``reference_frame`` (default: the anchor's own body-fixed
frame; ``"Root"``, or a node without a rotation model, = OpenSpace's world axes, which are
**Galactic**, :mod:`engine.galactic`). The orientation is the *neutral* look-at towards the
anchor's centre with ``up`` in the reference frame's axes (default: OpenSpace's world +Y, i.e.
Galactic +Y, whatever the frame), followed by a yaw about -Y and a pitch about +X, as in
OpenSpace's ``NavigationState::cameraPose`` (``src/navigation/navigationstate.cpp``). ``Aim`` is
kept but, as there, does not change the view direction.

Yaw and pitch are kept in **radians**, as OpenSpace writes them, so a state pasted from OpenSpace
means the same here; this is the one place where domepilot's user-facing angles are not degrees.
Read forms: OpenSpace's Lua-table keys (``Anchor``, ``Position`` ...) as a dict, and the
``.navstate`` JSON form that ``saveNavigationState`` writes (``NavigationState::toJson``:
lower-case keys, ``{"x":..,"y":..,"z":..}`` vectors, ``"version": 1``, and a timestamp in SPICE's
``YYYY MON DD HR:MN:SC`` form, UTC, e.g. ``2025 OCT 18 11:09:32``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.spatial.transform import Rotation

from domepilot import limits as _limits
from domepilot.engine.camera import Pose, look_at_rotation, normalize
from domepilot.engine.errors import NavigationStateError, TimeFormatError
from domepilot.engine.frozen import freeze_arrays
from domepilot.engine.galactic import ICRF_TO_GALACTIC_ROTATION, WORLD_UP_ICRF
from domepilot.engine.timeutil import parse_time, to_iso
from domepilot.values import is_real

if TYPE_CHECKING:  # the scene reads no navigation state; only the type is needed here
    from domepilot.engine.scene import Scene

ROOT_FRAME = "Root"
# No camera is farther from its anchor than the observable universe is wide (radius about
# 4.4e26 m): a larger number is a slipped exponent, and overflows the planner's arithmetic.
MAX_DISTANCE_M = _limits.MAX_DISTANCE_M
_KEYS = {"anchor": "Anchor", "aim": "Aim", "referenceframe": "ReferenceFrame", "position": "Position",
         "up": "Up", "yaw": "Yaw", "pitch": "Pitch", "timestamp": "Timestamp"}
# Keys of OpenSpace's .navstate JSON that carry no camera information.
_IGNORED_KEYS = ("version",)
# SPICE's "YYYY MON DD HR:MN:SC[.###]" (what NavigationState::toJson writes; UTC).
_SPICE_DATE = re.compile(r"^\s*(\d{4}) ([A-Za-z]{3}) (\d{1,2}) (\d{1,2}):(\d{2}):(\d{2}(?:\.\d*)?)\s*$")
_MONTHS = ("JAN", "FEB", "MAR", "APR", "MAY", "JUN", "JUL", "AUG", "SEP", "OCT", "NOV", "DEC")


def spice_date_to_iso(text: str) -> str | None:
    """``2025 OCT 18 11:09:32`` -> ``2025-10-18T11:09:32Z``; None when ``text`` is not that form."""
    m = _SPICE_DATE.match(text)
    if not m or m.group(2).upper() not in _MONTHS:
        return None
    year, mon, day, hour, minute, sec = m.groups()
    month = _MONTHS.index(mon.upper()) + 1
    whole, _, frac = sec.partition(".")
    return (f"{year}-{month:02d}-{int(day):02d}T{int(hour):02d}:{minute}:{int(whole):02d}"
            f"{'.' + frac if frac else ''}Z")


def _vector(value: Any, where: str, key: str) -> np.ndarray:
    if isinstance(value, dict):
        try:
            value = [value["x"], value["y"], value["z"]]
        except KeyError:
            raise NavigationStateError(where, f"a vector needs keys x, y, z, got {sorted(value)}", key=key) from None
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise NavigationStateError(where, f"expected three numbers, got {value!r}", key=key)
    try:
        v = np.array([float(x) for x in value])
    except (TypeError, ValueError):
        raise NavigationStateError(where, f"expected three numbers, got {value!r}", key=key) from None
    if not np.all(np.isfinite(v)):
        raise NavigationStateError(where, f"values must be finite, got {value!r}", key=key)
    return v


def _angle(value: Any, where: str, key: str) -> float:
    if not is_real(value):
        raise NavigationStateError(where, f"expected a finite number of radians, got {value!r}", key=key)
    return float(value)


@dataclass(frozen=True, eq=False)
class NavigationState:
    """A camera state relative to an anchor node (see module docstring for the conventions)."""

    anchor: str
    position_m: np.ndarray
    aim: str | None = None
    reference_frame: str | None = None
    up: np.ndarray | None = None
    yaw_rad: float = 0.0
    pitch_rad: float = 0.0
    timestamp: str | float | None = None

    def __post_init__(self) -> None:
        freeze_arrays(self)

    # -- reading and writing ----------------------------------------------------------------

    @classmethod
    def from_dict(cls, data: Any, where: str = "navigation state") -> NavigationState:
        """Read OpenSpace's keys (either capitalisation); unknown keys are errors naming the key."""
        if not isinstance(data, dict):
            raise NavigationStateError(where, f"expected a table of keys (Anchor, Position, ...), got {data!r}")
        norm: dict[str, Any] = {}
        for key, value in data.items():
            if str(key).lower() in _IGNORED_KEYS:
                continue
            canon = _KEYS.get(str(key).lower())
            if canon is None:
                raise NavigationStateError(where, f"unknown key {key!r}; known keys are {', '.join(_KEYS.values())}")
            norm[canon] = value
        for required in ("Anchor", "Position"):
            if required not in norm:
                raise NavigationStateError(where, f"missing key {required!r}")
        anchor = norm["Anchor"]
        if not isinstance(anchor, str) or not anchor:
            raise NavigationStateError(where, f"expected a node identifier, got {anchor!r}", key="Anchor")
        aim = norm.get("Aim") or None
        if aim is not None and not isinstance(aim, str):
            raise NavigationStateError(where, f"expected a node identifier, got {aim!r}", key="Aim")
        frame = norm.get("ReferenceFrame") or None
        if frame is not None and not isinstance(frame, str):
            raise NavigationStateError(where, f"expected a node identifier or 'Root', got {frame!r}",
                                      key="ReferenceFrame")
        up = _vector(norm["Up"], where, "Up") if norm.get("Up") is not None else None
        if up is not None and not np.any(up):
            raise NavigationStateError(where, "must not be the zero vector", key="Up")
        if up is not None and not 1e-150 < np.max(np.abs(up)) < 1e150:
            up = up / np.max(np.abs(up))   # a direction: scaled so its square neither overflows nor vanishes
        stamp = norm.get("Timestamp")
        if isinstance(stamp, str) and spice_date_to_iso(stamp):
            stamp = spice_date_to_iso(stamp)
        if stamp is not None:
            try:
                parse_time(stamp, f"{where}.Timestamp")
            except TimeFormatError as exc:
                raise NavigationStateError(where, exc.detail, key="Timestamp") from exc
        return cls(anchor, _vector(norm["Position"], where, "Position"), aim, frame, up,
                   _angle(norm.get("Yaw", 0.0), where, "Yaw"),
                   _angle(norm.get("Pitch", 0.0), where, "Pitch"), stamp)

    @classmethod
    def from_file(cls, path: str | Path) -> NavigationState:
        """Read a ``.navstate`` (JSON) file."""

        p = Path(path)

        def error(where: Any, message: str) -> NavigationStateError:
            return NavigationStateError(str(where), message)

        from domepilot.userfile import (  # here: start time, not on the import path of domepilot --help
            load_json,
            read_text,
        )
        data = load_json(read_text(p, "a .navstate file", error=error), p, error)
        return cls.from_dict(data, str(p))

    def to_dict(self) -> dict[str, Any]:
        """OpenSpace's Lua-table keys (capitalised), vectors as lists; optional keys omitted."""
        out: dict[str, Any] = {"Anchor": self.anchor, "Position": [float(x) for x in self.position_m]}
        if self.aim:
            out["Aim"] = self.aim
        if self.reference_frame:
            out["ReferenceFrame"] = self.reference_frame
        if self.up is not None:
            out["Up"] = [float(x) for x in self.up]
        if self.yaw_rad:
            out["Yaw"] = self.yaw_rad
        if self.pitch_rad:
            out["Pitch"] = self.pitch_rad
        if self.timestamp is not None:
            out["Timestamp"] = self.timestamp
        return out

    def to_navstate_json(self) -> dict[str, Any]:
        """The ``.navstate`` JSON form (lower-case keys, x/y/z vectors)."""
        out: dict[str, Any] = {"anchor": self.anchor,
                               "position": dict(zip("xyz", (float(x) for x in self.position_m)))}
        if self.aim:
            out["aim"] = self.aim
        if self.reference_frame:
            out["referenceFrame"] = self.reference_frame
        if self.up is not None:
            out["up"] = dict(zip("xyz", (float(x) for x in self.up)))
        out["yaw"] = self.yaw_rad
        out["pitch"] = self.pitch_rad
        if self.timestamp is not None:
            out["timestamp"] = self.timestamp
        return out

    # -- poses --------------------------------------------------------------------------------

    def time_tdb_s(self) -> float | None:
        """The state's timestamp as J2000 TDB seconds, or None."""
        return None if self.timestamp is None else parse_time(self.timestamp)

    def to_pose(self, scene: Scene, t_tdb_s: float | None = None, where: str = "navigation state") -> Pose:
        """The world camera pose this state describes, at ``t_tdb_s`` (default: the scene time).
        An ``Anchor`` of ``"Root"`` (OpenSpace's scene root, as its empty profile has) is the
        solar-system barycentre, with Root's (Galactic) axes as the default reference frame."""
        anchor = scene.node(_node_id(self.anchor), f"{where}.Anchor").id
        frame = _frame_rotation(scene, self.reference_frame or self.anchor, t_tdb_s, where)
        anchor_pos = scene.position(anchor, t_tdb_s)
        pos_rf = np.array(self.position_m)   # a writable copy: Rotation.apply refuses read-only arrays
        if self.aim:
            scene.node(self.aim, f"{where}.Aim")   # must exist; does not turn the view (OpenSpace)
        look_rf = -pos_rf
        if np.linalg.norm(look_rf) == 0:
            raise NavigationStateError(where, "the camera sits on the point it should look at", key="Position")
        # Without Up, OpenSpace uses world +Y (Galactic), not the reference frame's +Y.
        up_rf = self.up if self.up is not None else frame.inv().apply(WORLD_UP_ICRF)
        neutral = look_at_rotation(look_rf, up_rf)
        yaw = Rotation.from_rotvec(self.yaw_rad * np.array([0.0, -1.0, 0.0]))
        pitch = Rotation.from_rotvec(self.pitch_rad * np.array([1.0, 0.0, 0.0]))
        rotation = frame * neutral * yaw * pitch
        return Pose(anchor_pos + frame.apply(pos_rf), rotation, anchor)

    @classmethod
    def from_pose(cls, pose: Pose, scene: Scene, anchor: str, reference_frame: str | None = None,
                  t_tdb_s: float | None = None, with_timestamp: bool = False) -> NavigationState:
        """The navigation state (yaw/pitch form, no aim) that reproduces ``pose`` exactly."""
        anchor_id = scene.node(anchor).id
        frame = _frame_rotation(scene, reference_frame or anchor_id, t_tdb_s, "navigation state")
        pos_rf = frame.inv().apply(pose.position - scene.position(anchor_id, t_tdb_s))
        rot_rf = frame.inv() * pose.rotation
        d = normalize(-pos_rf)
        right = rot_rf.apply([1.0, 0.0, 0.0])
        cam_up = rot_rf.apply([0.0, 1.0, 0.0])
        # The neutral frame's up must be perpendicular to the camera's right vector, so that the
        # residual rotation is a pure yaw-then-pitch with no roll.
        up = np.cross(d * -1.0, right) * -1.0
        if np.linalg.norm(up) < 1e-9 or np.linalg.norm(pos_rf) == 0:
            up = cam_up
        up = normalize(up)
        if np.dot(up, cam_up) < 0:
            up = -up
        neutral = look_at_rotation(d, up)
        residual = neutral.inv() * rot_rf
        a, b, _roll = residual.as_euler("YXZ")
        stamp = None
        if with_timestamp:
            stamp = to_iso(scene.t_tdb_s if t_tdb_s is None else t_tdb_s)
        return cls(anchor_id, pos_rf, None, reference_frame, up, float(-a), float(b), stamp)


def _node_id(identifier: str) -> str:
    """An OpenSpace identifier as a domepilot node id (``Root`` -> the barycentre)."""

    from domepilot.engine.formats.openspace_nodes import domepilot_node  # here: cycle, engine.formats imports navstate
    return domepilot_node(identifier)


def model_frame_rotation(scene: Scene, node_id: str, t_tdb_s: float | None = None) -> Rotation:
    """Node ``node_id``'s model frame -> world (ICRF), as OpenSpace's ``modelTransform()`` rotates:
    its IAU body frame, or OpenSpace's world axes (Galactic) for a node without a rotation model."""
    return _frame_rotation(scene, node_id, t_tdb_s, "node")


def _frame_rotation(scene: Scene, frame: str, t_tdb_s: float | None, where: str) -> Rotation:
    """Reference frame axes -> world (ICRF): a body's IAU frame; OpenSpace's world axes (Galactic)
    for 'Root' and for nodes without a rotation model, whose OpenSpace rotation is the root's."""
    galactic = ICRF_TO_GALACTIC_ROTATION.inv()
    if frame.lower() == ROOT_FRAME.lower():
        return galactic
    node = scene.node(frame, f"{where}.ReferenceFrame").id
    rot = scene.body_rotation(node, t_tdb_s)
    return galactic if rot is None else rot
