"""Waypoints: the camera states at the ends of a segment, and the default end states.

A :class:`Waypoint` is a camera state tied to a node: the node's centre (world, m, at the scene
time), the camera's offset from it (world axes, m, kept exactly) and the rotation. The scene is
static over a plan (positions at the scene time), as in the thesis.

Default end state for a node target (thesis fig. 6.1): look at the node centre from
``radius + height`` (default height 2 radii), on the Sun-lit side, with the Sun direction turned by
``DEFAULT_OFFSET_ANGLE_DEG`` towards the side the camera comes from, about
``cross(node -> start, node -> Sun)``, so the node is seen partly lit, with depth. When the target
lies within ``PROXIMITY_FACTOR`` radii of a larger relevant body (the ISS by Earth, a rover on
Mars), the camera goes behind the target as seen from that body (fig. 6.2), and it is pushed out of
any body it would otherwise sit in or graze. With ``approach_side`` (the ``Comfort`` curve), a
camera that starts closer to that body than the target is and on its side (a rover on Mars ->
Phobos) ends on the side it comes from instead: "behind" turned towards the camera, at most so far
that the big body's near limb stays ``BIG_BODY_LIMB_MAX_DEG`` from the view axis (the big body
beside the target in view), so the arrival needs no swing round the target.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation

from domepilot.engine.camera import Oriented, Pose, any_perpendicular, look_at_rotation, normalize
from domepilot.engine.frozen import freeze_arrays
from domepilot.engine.navstate import NavigationState, model_frame_rotation
from domepilot.engine.node import Node
from domepilot.engine.scene import Scene

DEFAULT_HEIGHT_FACTOR = 2.0        # default height above the bounding sphere, in radii
DEFAULT_OFFSET_ANGLE_DEG = 30.0    # turn of the Sun direction towards the approach side
PROXIMITY_FACTOR = 3.0             # "near another node": within this many of its radii
SURFACE_MARGIN_FACTOR = 0.1        # a default end state keeps this many radii clear of other bodies
BIG_BODY_LIMB_MAX_DEG = 80.0      # approach-side end state: the big body's near limb this close to the view axis
SUN_VIEW_ELEVATION_DEG = 60.0      # the Sun's default view: this high above the ICRF equator
MIN_RADIUS_M = 1.0                 # nodes without a bounding sphere are treated as this big


@dataclass(frozen=True, eq=False)
class Waypoint(Oriented):
    """A camera state relative to node ``node_id``: ``offset_m`` from its centre ``node_position_m``."""

    node_id: str
    node_position_m: np.ndarray
    node_radius_m: float
    offset_m: np.ndarray
    rotation: Rotation
    reference_up: np.ndarray | None = None   # the up vector roll removal levels against

    def __post_init__(self) -> None:
        freeze_arrays(self)

    @property
    def roll_reference(self) -> np.ndarray:
        """Up vector that roll removal keeps the camera level with (world, unit)."""
        return self.up if self.reference_up is None else self.reference_up

    @property
    def position_m(self) -> np.ndarray:
        """World position (m)."""
        position: npt.NDArray[np.float64] = self.node_position_m + self.offset_m
        return position

    def pose(self) -> Pose:
        """This state as a camera pose (world position, rotation, anchor)."""
        return Pose(self.position_m, self.rotation, self.node_id)


def valid_radius_m(node: Node) -> float:
    """Bounding-sphere radius used for placing the camera (at least ``MIN_RADIUS_M``)."""
    return max(float(node.radius_m), MIN_RADIUS_M)


def waypoint_from_pose(pose: Pose, scene: Scene) -> Waypoint:
    """A waypoint for a free camera pose: tied to its anchor, or else to the relevant body that
    looks largest from there (smallest distance / radius)."""
    node_id = pose.anchor if pose.anchor is not None and pose.anchor in scene else None
    if node_id is None:
        idx = scene.relevant
        if len(idx):
            dist = np.linalg.norm(idx.positions_m - np.asarray(pose.position, float), axis=1)
            node_id = idx.nodes[int(np.argmin(dist / idx.radii_m))].id
        else:
            node_id = scene.nodes[0].id
    node = scene.node(node_id)
    centre = scene.position(node.id)
    return Waypoint(node.id, centre, valid_radius_m(node), np.asarray(pose.position, float) - centre,
                    pose.rotation)


def _larger_body_near(scene: Scene, node: Node, centre: np.ndarray) -> int | None:
    """Index (relevant index) of the largest body the target lies within PROXIMITY_FACTOR radii of."""
    # The node itself sits at d = 0 and so never counts.
    return scene.relevant.largest_near(centre, PROXIMITY_FACTOR, float(node.radius_m))


def _push_clear(scene: Scene, node_id: str, centre: np.ndarray, direction: np.ndarray,
                distance_m: float) -> float:
    """Distance along ``direction`` from ``centre`` at which the camera sits clear of other bodies."""
    idx = scene.relevant
    for _ in range(8):
        p = centre + direction * distance_m
        blocking = [i for i in idx.near_point(p, 0.0) if idx.nodes[i].id != node_id]
        if not blocking:
            return distance_m
        far = distance_m
        for i in blocking:
            c, r = idx.positions_m[i], idx.radii_m[i] * (1.0 + SURFACE_MARGIN_FACTOR)
            # Exit of the ray centre + x * direction from the sphere (c, r).
            oc = centre - c
            b = float(np.dot(oc, direction))
            disc = b * b - (float(np.dot(oc, oc)) - r * r)
            if disc > 0:
                far = max(far, -b + np.sqrt(disc))
        distance_m = far * (1.0 + 1e-9) if far > distance_m else distance_m * 2.0
    return distance_m


def _approach_side(out: np.ndarray, incoming: np.ndarray, body_angular_radius_rad: float) -> np.ndarray:
    """``out`` (unit, big body -> target) turned towards ``incoming`` (unit, target -> camera)
    by their angle, but at most so far that the big body's near limb stays within
    ``BIG_BODY_LIMB_MAX_DEG`` of the view axis: the camera ends on its own side, the big body
    beside the target in view (its centre is seen ``angle`` off the axis)."""
    axis = np.cross(out, incoming)
    if np.linalg.norm(axis) < 1e-9:
        axis = any_perpendicular(out)
    angle = min(float(np.arccos(np.clip(np.dot(out, incoming), -1.0, 1.0))),
                np.radians(BIG_BODY_LIMB_MAX_DEG) + body_angular_radius_rad)
    return normalize(Rotation.from_rotvec(angle * normalize(axis)).apply(out))


def default_waypoint(scene: Scene, node: Node, start: Waypoint, height_m: float | None = None,
                     use_target_up: bool = False, approach_side: bool = False) -> Waypoint:
    """Default end state for a node target (fig. 6.1, 6.2); see the module docstring.

    ``approach_side``: for a target near a big body, a camera arriving from the big body's side
    ends beside the target on that side (the big body beside the view) instead of behind it,
    so it need not swing round the target in the last seconds (the ``Comfort`` curve).
    """
    centre = scene.position(node.id)
    radius = valid_radius_m(node)
    close = _larger_body_near(scene, node, centre)
    sun_offset = scene.position("Sun") - centre if "Sun" in scene else np.zeros(3)
    if close is not None:
        step_dir = normalize(centre - scene.relevant.positions_m[close])
        big = scene.relevant
        incoming = start.position_m - centre
        orbit_m = float(np.linalg.norm(centre - big.positions_m[close]))
        # From the big body's side: the camera starts closer to the big body than the target is
        # (a rover on Mars -> Phobos), and on its side of the target.
        from_body_side = (np.linalg.norm(start.position_m - big.positions_m[close]) < orbit_m
                          and np.dot(incoming, step_dir) < 0)
        if approach_side and from_body_side:
            ratio = float(big.radii_m[close]) / orbit_m
            step_dir = _approach_side(step_dir, normalize(incoming), float(np.arcsin(min(ratio, 1.0))))
    elif np.linalg.norm(sun_offset) < 1e-6 * radius:
        # The Sun itself: an overview from above the ICRF equator plane, SUN_VIEW_ELEVATION_DEG
        # high on the side the camera comes from (straight down would leave the up vector, and
        # so the roll, undefined).
        side = start.position_m - centre
        side[2] = 0.0
        side = normalize(side) if np.linalg.norm(side) > 0 else np.array([1.0, 0.0, 0.0])
        el = np.radians(SUN_VIEW_ELEVATION_DEG)
        step_dir = np.cos(el) * side + np.sin(el) * np.array([0.0, 0.0, 1.0])
    else:
        to_sun = normalize(sun_offset)
        to_start = start.position_m - centre
        axis = np.cross(to_start, to_sun)
        if np.linalg.norm(axis) < 1e-12 * max(float(np.linalg.norm(to_start)), 1.0):
            axis = any_perpendicular(to_sun)
        turn = Rotation.from_rotvec(-np.radians(DEFAULT_OFFSET_ANGLE_DEG) * normalize(axis))
        step_dir = normalize(turn.apply(to_sun))
    height = DEFAULT_HEIGHT_FACTOR * radius if height_m is None else float(height_m)
    distance = _push_clear(scene, node.id, centre, step_dir, radius + height)
    offset = step_dir * distance
    up = target_up(scene, node.id) if use_target_up else start.roll_reference
    return Waypoint(node.id, centre, radius, offset, look_at_rotation(-offset, up), up)


def target_up(scene: Scene, node_id: str) -> np.ndarray:
    """The node's north pole direction (world), or world +Z where it has no body frame."""
    rot = scene.body_rotation(node_id)
    up: npt.NDArray[np.float64] = np.array([0.0, 0.0, 1.0]) if rot is None else rot.apply([0.0, 0.0, 1.0])
    return up


def position_waypoint(scene: Scene, node: Node, offset_m: np.ndarray, start: Waypoint,
                      use_target_up: bool = False) -> Waypoint:
    """End state at ``offset_m`` (m) from the node centre, looking at the centre. ``offset_m`` is in
    the node's model frame (body-fixed; Galactic for a node without a rotation model), as
    OpenSpace's ``computeWaypointFromNodeInfo`` reads an instruction's ``Position``."""
    centre = scene.position(node.id)
    offset = model_frame_rotation(scene, node.id).apply(np.array(offset_m, dtype=float))
    up = target_up(scene, node.id) if use_target_up else start.roll_reference
    return Waypoint(node.id, centre, valid_radius_m(node), offset, look_at_rotation(-offset, up), up)


def navstate_waypoint(scene: Scene, state: NavigationState, where: str) -> Waypoint:
    """End (or start) state given as a navigation state."""
    pose = state.to_pose(scene, where=where)
    assert pose.anchor is not None      # to_pose always anchors its pose
    node = scene.node(pose.anchor)
    centre = scene.position(node.id)
    return Waypoint(node.id, centre, valid_radius_m(node), pose.position - centre, pose.rotation)


def home_waypoint(scene: Scene) -> Waypoint:
    """Where a plan starts without a start state: Earth seen from 10 radii on its day side."""
    node = scene.node("Earth")
    centre = scene.position(node.id)
    to_sun = scene.sun_direction(centre)
    offset = to_sun * 10.0 * valid_radius_m(node)
    up = np.array([0.0, 0.0, 1.0])
    return Waypoint(node.id, centre, valid_radius_m(node), offset, look_at_rotation(-offset, up), up)
