"""The scene graph: nodes, their positions over time, body frames, and the collision index.

World frame: ICRF axes, origin at the solar-system barycentre, metres. A :class:`Scene` holds the
nodes and a scene time (J2000 TDB seconds); positions can be asked for at the scene time or at
any array of times (vectorised). The relevant-node index (:attr:`Scene.relevant`) is built once
per scene, at the scene time, for collision checks.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence
from functools import cached_property
from typing import Any, Literal, overload

import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation

from domepilot.engine.ephemeris import check_range
from domepilot.engine.errors import EphemerisRangeError, NodeNotFoundError, SceneError
from domepilot.engine.motion import ECLIPTIC_TO_ICRF, Fixed
from domepilot.engine.node import Node
from domepilot.engine.rotation_models import ROTATION_MODELS
from domepilot.engine.spatial import RelevantIndex
from domepilot.engine.timeutil import parse_time, to_iso

# Kinds that a camera must never fly through (bounding spheres that are solid bodies).
COLLISION_KINDS = frozenset({"star", "planet", "dwarf_planet", "moon", "asteroid"})


class Scene:
    """Nodes plus a scene time. Build with :meth:`default`; derive with :meth:`at`."""

    def __init__(self, nodes: Iterable[Node], t_tdb_s: float, *, check_validity: bool = True) -> None:
        self.t_tdb_s = float(t_tdb_s)
        all_nodes = list(nodes)
        if check_validity:
            all_nodes = [n for n in all_nodes if n.valid_from_tdb_s is None or n.valid_from_tdb_s <= self.t_tdb_s]
        self._all_nodes = tuple(all_nodes)
        self._by_id: dict[str, Node] = {}
        for n in all_nodes:
            if n.id in self._by_id:
                raise SceneError(f"duplicate node id {n.id!r}; node ids must be unique")
            if n.parent is not None and n.parent not in self._by_id:
                raise SceneError(f"node {n.id!r}: parent {n.parent!r} is not defined before it")
            self._by_id[n.id] = n
        self._by_name = {n.name: n for n in all_nodes}
        self._by_lower: dict[str, Node] = {}
        for n in all_nodes:
            self._by_lower.setdefault(n.id.lower(), n)
            self._by_lower.setdefault(n.name.lower(), n)

    # -- construction -----------------------------------------------------------------------

    @classmethod
    def default(cls, at: str | float | None = None, scene_file: str | None = None) -> Scene:
        """The built-in solar system (and far targets) at time ``at`` (ISO-8601 UTC or J2000 s).

        ``scene_file``, a TOML file, adds user nodes (see engine.scene_file).
        """

        t = parse_time(at, "--at" if at is not None else "default time")
        check_range(t, "scene time")
        from domepilot.engine.catalog import builtin_nodes  # here: not on the import path of domepilot --help
        scene = cls(builtin_nodes(), t)
        if scene_file is not None:
            from domepilot.engine.scene_file import load_scene_file  # here: not on the import path of domepilot --help
            scene = scene.with_extra_nodes(load_scene_file(scene_file, scene))
        return scene

    def with_extra_nodes(self, nodes: Iterable[Node]) -> Scene:
        """A new scene with ``nodes`` appended (parents must exist)."""
        return Scene(list(self._all_nodes) + list(nodes), self.t_tdb_s)

    def at(self, time: str | float) -> Scene:
        """The same nodes at another time."""

        t = parse_time(time)
        check_range(t, "scene time")
        # Nodes dropped for validity at this scene's time come back if they exist at the new one.
        from domepilot.engine.catalog import builtin_nodes  # here: not on the import path of domepilot --help
        builtin = {n.id: n for n in builtin_nodes()}
        extra = [n for n in self._all_nodes if n.id not in builtin]
        return Scene(list(builtin.values()) + extra, t)

    # -- lookup -----------------------------------------------------------------------------

    @property
    def nodes(self) -> tuple[Node, ...]:
        """All nodes, parents before children."""
        return self._all_nodes

    @property
    def time_iso(self) -> str:
        """The scene time as ISO-8601 UTC."""
        return to_iso(self.t_tdb_s)

    def __contains__(self, name: str) -> bool:
        return name in self._by_id or name in self._by_name

    def node(self, name: str, where: str = "") -> Node:
        """A node by id or display name (exact; then case-insensitive); else NodeNotFoundError."""
        if not isinstance(name, str):
            raise NodeNotFoundError(repr(name), [], where)
        found = self._by_id.get(name) or self._by_name.get(name) or self._by_lower.get(name.lower())
        if found is not None:
            return found
        keys = list(self._by_id) + list(self._by_name)
        close = difflib.get_close_matches(name, keys, n=3, cutoff=0.5)
        close += [k for k in difflib.get_close_matches(name.lower(), list(self._by_lower), n=3, cutoff=0.5)]
        suggestions = list(dict.fromkeys(self._by_lower[c.lower()].id if c.lower() in self._by_lower else c
                                         for c in close))[:3]
        raise NodeNotFoundError(name, suggestions, where)

    # -- evaluation -------------------------------------------------------------------------

    def _times(self, t_tdb_s: npt.ArrayLike | None) -> npt.NDArray[np.float64]:
        """J2000 TDB seconds as a 1-d float array; None: the scene time."""
        t: npt.NDArray[np.float64] = np.atleast_1d(
            np.asarray(self.t_tdb_s if t_tdb_s is None else t_tdb_s, dtype=float))
        return t

    def _check_valid(self, node: Node, t: np.ndarray) -> None:
        if node.valid_from_tdb_s is not None and t.size and t.min() < node.valid_from_tdb_s:
            raise EphemerisRangeError(
                f"node {node.id!r} has no position before {to_iso(node.valid_from_tdb_s)} "
                f"(asked for {to_iso(float(t.min()))})")

    def local_offset(self, node_id: str, t_tdb_s: npt.ArrayLike | None = None) -> np.ndarray:
        """Position of ``node_id`` relative to its parent, (n, 3) m, ICRF axes."""
        node = self.node(node_id)
        t = self._times(t_tdb_s)
        self._check_valid(node, t)
        return np.asarray(node.model.offset_m(self, t), dtype=float).reshape(len(t), 3)

    def positions(self, node_id: str, t_tdb_s: npt.ArrayLike | None) -> np.ndarray:
        """World positions (n, 3) in metres at J2000 TDB seconds ``t_tdb_s`` (array; None: the
        scene time)."""
        node = self.node(node_id)
        t = self._times(t_tdb_s)
        total = self.local_offset(node.id, t)
        while node.parent is not None:
            node = self._by_id[node.parent]
            total = total + self.local_offset(node.id, t)
        return total

    def position(self, node_id: str, t_tdb_s: float | None = None) -> np.ndarray:
        """World position (3,) in metres; ``None`` = the scene time (cached)."""
        if t_tdb_s is None:
            return self._positions_now[self.node(node_id).id].copy()
        result: np.ndarray = self.positions(node_id, [float(t_tdb_s)])[0]
        return result

    @cached_property
    def _positions_now(self) -> dict[str, np.ndarray]:
        return self.all_positions(None, as_dict=True)

    @overload
    def all_positions(self, t_tdb_s: npt.ArrayLike | None = None, *,
                      as_dict: Literal[False] = False) -> np.ndarray: ...

    @overload
    def all_positions(self, t_tdb_s: npt.ArrayLike | None = None, *,
                      as_dict: Literal[True]) -> dict[str, np.ndarray]: ...

    def all_positions(self, t_tdb_s: npt.ArrayLike | None = None, *,
                      as_dict: bool = False) -> np.ndarray | dict[str, np.ndarray]:
        """Every node's world position: array (nodes, n, 3), or a dict id -> (3,) at one time.

        Parents are evaluated once and reused, and nodes with fixed offsets from the same parent
        are summed in one vectorised step, so this stays fast with 100,000 extra nodes.
        """
        t = self._times(t_tdb_s)
        out = np.zeros((len(self._all_nodes), len(t), 3))
        index = {n.id: i for i, n in enumerate(self._all_nodes)}
        # Parent id -> the indices of its children with fixed offsets, and those offsets (m).
        fixed_groups: dict[str | None, tuple[list[int], list[tuple[float, float, float]]]] = {}
        for i, n in enumerate(self._all_nodes):
            if isinstance(n.model, Fixed) and (n.valid_from_tdb_s is None or n.valid_from_tdb_s <= t.min()):
                group = fixed_groups.setdefault(n.parent, ([], []))
                group[0].append(i)
                group[1].append(n.model.offset)
                continue
            local = self.local_offset(n.id, t)
            out[i] = local if n.parent is None else out[index[n.parent]] + local
        for parent, (members, fixed) in fixed_groups.items():
            offsets = np.array(fixed, dtype=float)
            base = out[index[parent]] if parent is not None else np.zeros((len(t), 3))
            out[members] = base[None, :, :] + offsets[:, None, :]
        if as_dict:
            if len(t) != 1:
                raise ValueError("as_dict needs a single time")
            return {n.id: out[i, 0] for i, n in enumerate(self._all_nodes)}
        return out

    # -- frames -----------------------------------------------------------------------------

    def has_rotation(self, node_id: str) -> bool:
        """Whether the node has an IAU body-fixed frame."""
        return self.node(node_id).id in ROTATION_MODELS

    def body_rotation(self, node_id: str, t_tdb_s: np.ndarray | float | None = None) -> Rotation | None:
        """Body-fixed -> world (ICRF) rotation at the given time(s); None without a rotation model."""
        model = ROTATION_MODELS.get(self.node(node_id).id)
        if model is None:
            return None
        t = self.t_tdb_s if t_tdb_s is None else t_tdb_s
        return model.rotation(t)

    def equator_rotation(self, node_id: str, t_tdb_s: npt.ArrayLike | None = None) -> Rotation:
        """Body equator (x to the node of the equator on the ICRF equator, z to the pole) -> world."""
        model = ROTATION_MODELS.get(self.node(node_id).id)
        t = np.atleast_1d(np.asarray(self.t_tdb_s if t_tdb_s is None else t_tdb_s, dtype=float))
        if model is None:
            return Rotation.identity(len(t))
        a, d, _ = model.angles_deg(t)
        a, d = np.broadcast_arrays(a, d)
        return Rotation.from_euler("ZX", np.stack([90.0 + a, 90.0 - d], axis=-1), degrees=True)

    def sun_direction(self, point_m: np.ndarray) -> np.ndarray:
        """Unit vector from ``point_m`` towards the Sun's centre, at the scene time."""
        v = self.position("Sun") - np.asarray(point_m, dtype=float)
        n = np.linalg.norm(v)
        if n > 0:
            result: np.ndarray = v / n
            return result
        # At the Sun's centre every direction is sunward; the ecliptic pole is a stable choice.

        pole: np.ndarray = ECLIPTIC_TO_ICRF.apply([0.0, 0.0, 1.0])
        return pole

    # -- collision index --------------------------------------------------------------------

    def is_relevant(self, node: Node) -> bool:
        """Whether collision checks consider this node (solid body with a radius)."""
        return node.radius_m > 0 and (node.kind in COLLISION_KINDS or "collision" in node.tags)

    @cached_property
    def relevant(self) -> RelevantIndex:
        """Collision index of the relevant nodes at the scene time (built once)."""
        nodes = [n for n in self._all_nodes if self.is_relevant(n)]
        now = self._positions_now   # the scene-time positions, computed once for both uses
        positions = np.array([now[n.id] for n in nodes]).reshape(-1, 3)
        return RelevantIndex(nodes, positions, np.array([n.radius_m for n in nodes]))

    # -- output -----------------------------------------------------------------------------

    def to_json(self) -> dict[str, Any]:
        """The `domepilot scene --json` document."""
        pos = self._positions_now
        return {
            "frame": "ICRF", "units": "m", "time": self.time_iso, "time_tdb_s": self.t_tdb_s,
            "nodes": [dict(n.to_json(), position=[float(x) for x in pos[n.id]]) for n in self._all_nodes],
        }

    def children(self, node_id: str) -> Sequence[Node]:
        """Direct children of a node."""
        nid = self.node(node_id).id
        return [n for n in self._all_nodes if n.parent == nid]
