"""A camera track: the plain list of camera samples that every exporter writes and importer reads.

One sample per instant: ``t_s`` (seconds since the start of the flight), ``t_tdb_s`` (simulation
time, J2000 TDB seconds), ``position_m`` (world: ICRF axes, solar-system barycentre, metres),
``rotation_wxyz`` (camera -> world, OpenGL camera: looks along local -Z, +Y up) and ``anchor``
(the node the camera is attached to). ``offset_m`` is the camera's position relative to the
anchor's centre (ICRF axes, m); it is kept separately because the formats that store it (OpenSpace
recordings) want it without the round-off of a world coordinate of 1e11 m.

The same type carries a planned path (sampled at an fps, :meth:`CameraTrack.from_path`) and a
played show (recorded frames, :meth:`CameraTrack.from_poses`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
from scipy.spatial.transform import Rotation

from domepilot.engine.camera import Pose, forward_of, quat_wxyz, rotation_from_wxyz, up_of
from domepilot.engine.formats.errors import FormatError
from domepilot.engine.frozen import freeze_arrays

if TYPE_CHECKING:  # only the types: the path engine and the scene import this package
    from domepilot.engine.path.path import Path
    from domepilot.engine.scene import Scene


def _array(value: npt.ArrayLike, shape_tail: tuple[int, ...], name: str) -> np.ndarray:
    a = np.asarray(value, dtype=float)
    if a.ndim != 1 + len(shape_tail) or a.shape[1:] != shape_tail:
        raise FormatError(f"camera track: {name} must have shape (n{''.join(f', {k}' for k in shape_tail)}), "
                          f"got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise FormatError(f"camera track: {name} holds non-finite values")
    return a


@dataclass(frozen=True, eq=False)
class CameraTrack:
    """Camera samples in time order (see the module docstring for units and frames)."""

    t_s: np.ndarray
    t_tdb_s: np.ndarray
    position_m: np.ndarray
    rotation_wxyz: np.ndarray
    anchor: tuple[str, ...]
    offset_m: np.ndarray | None = None

    def __post_init__(self) -> None:
        t = _array(self.t_s, (), "t_s")
        n = len(t)
        sim = np.broadcast_to(np.asarray(self.t_tdb_s, dtype=float), (n,)).copy()
        sim = _array(sim, (), "t_tdb_s")
        pos = _array(self.position_m, (3,), "position_m")
        q = _array(self.rotation_wxyz, (4,), "rotation_wxyz")
        anchors = tuple(str(a) for a in self.anchor)
        if not (len(pos) == len(q) == len(anchors) == n):
            raise FormatError(f"camera track: {n} times but {len(pos)} positions, {len(q)} rotations "
                              f"and {len(anchors)} anchors")
        if n and np.any(np.diff(t) < 0):
            i = int(np.flatnonzero(np.diff(t) < 0)[0]) + 1
            raise FormatError(f"camera track: sample {i} goes back in time ({t[i]} s after {t[i - 1]} s)")
        norms = np.linalg.norm(q, axis=1)
        if n and np.any(norms < 1e-12):
            raise FormatError(f"camera track: sample {int(np.argmin(norms))} has a zero quaternion")
        q = quat_wxyz(rotation_from_wxyz(q)) if n else q
        object.__setattr__(self, "t_s", t)
        object.__setattr__(self, "t_tdb_s", sim)
        object.__setattr__(self, "position_m", pos)
        object.__setattr__(self, "rotation_wxyz", np.atleast_2d(q).reshape(n, 4))
        object.__setattr__(self, "anchor", anchors)
        if self.offset_m is not None:
            off = _array(self.offset_m, (3,), "offset_m")
            if len(off) != n:
                raise FormatError(f"camera track: {n} samples but {len(off)} offsets")
            object.__setattr__(self, "offset_m", off)
        freeze_arrays(self)

    # -- construction -----------------------------------------------------------------------

    @classmethod
    def from_path(cls, path: Path, fps: float = 30.0) -> CameraTrack:
        """Sample a planned :class:`engine.path.Path` every ``1/fps`` s, plus its last instant.

        The plan is static in simulation time (every node where it is at the scene time), so
        every sample carries the path's scene time.
        """
        if not (fps > 0 and np.isfinite(fps)):
            raise FormatError(f"camera track: fps must be a positive number, got {fps!r}")
        duration = float(path.duration)
        n = int(np.floor(duration * fps + 1e-9)) + 1
        times = np.arange(n) / fps
        if times[-1] < duration - 1e-9:
            times = np.append(times, duration)
        s = path.sample(times)
        return cls(np.asarray(s.t_s, float), np.full(len(s.t_s), float(path.scene.t_tdb_s)),
                   s.position, s.rotation, tuple(s.anchor), s.offset_m)

    @classmethod
    def from_poses(cls, t_s: Sequence[float], t_tdb_s: npt.ArrayLike, poses: Sequence[Pose],
                   scene: Scene | None = None) -> CameraTrack:
        """A track from recorded poses (e.g. a played show's frames).

        Poses without an anchor get the scene's nearest body when ``scene`` is given.
        """
        anchors: list[str] = []
        for i, p in enumerate(poses):
            if p.anchor:
                anchors.append(p.anchor)
            elif scene is not None:
                anchors.append(nearest_anchor(scene, p.position))
            else:
                raise FormatError(f"camera track: pose {i} has no anchor and no scene was given to choose one")
        pos = np.array([p.position for p in poses], dtype=float).reshape(-1, 3)
        q = np.array([quat_wxyz(p.rotation) for p in poses], dtype=float).reshape(-1, 4)
        offsets = None
        # Path poses (engine.path.path.PathPose) carry the precise anchor offset; plain poses do not.
        stored = [getattr(p, "offset_m", None) for p in poses]
        if poses and all(o is not None for o in stored):
            offsets = np.vstack([np.asarray(o, dtype=np.float64) for o in stored])
        return cls(np.asarray(t_s, float), np.asarray(t_tdb_s, float), pos, q, tuple(anchors), offsets)

    # -- views ------------------------------------------------------------------------------

    def __len__(self) -> int:
        return len(self.t_s)

    @property
    def rotations(self) -> Rotation:
        """The rotations (camera -> world) as one scipy Rotation stack."""
        return rotation_from_wxyz(self.rotation_wxyz)

    @property
    def forward(self) -> np.ndarray:
        """Unit view directions (n, 3), world."""
        return np.atleast_2d(forward_of(self.rotations))

    @property
    def up(self) -> np.ndarray:
        """Unit up vectors (n, 3), world."""
        return np.atleast_2d(up_of(self.rotations))

    def anchor_offsets(self, scene: Scene) -> np.ndarray:
        """Camera positions relative to their anchors' centres (n, 3), ICRF axes, m.

        Uses the stored ``offset_m`` when present, else the scene's anchor positions at each
        sample's simulation time.
        """
        if self.offset_m is not None:
            return self.offset_m
        offsets: np.ndarray = self.position_m - anchor_positions(scene, self.anchor, self.t_tdb_s)
        return offsets

    def pose(self, i: int) -> Pose:
        """Sample ``i`` as a :class:`~engine.camera.Pose`."""
        return Pose(self.position_m[i].copy(), rotation_from_wxyz(self.rotation_wxyz[i]), self.anchor[i])


def anchor_positions(scene: Scene, anchors: Sequence[str], t_tdb_s: np.ndarray) -> np.ndarray:
    """World positions (n, 3) of ``anchors[i]`` at ``t_tdb_s[i]`` (one ephemeris call per node)."""
    t = np.asarray(t_tdb_s, dtype=float)
    out = np.empty((len(anchors), 3))
    names = np.array(anchors, dtype=object)
    for name in dict.fromkeys(anchors):
        sel = np.flatnonzero(names == name)
        node = scene.node(name, "camera track anchor").id
        ts = t[sel]
        uniq, inv = np.unique(ts, return_inverse=True)
        if len(uniq) == 1 and uniq[0] == scene.t_tdb_s:
            out[sel] = scene.position(node)
        else:
            out[sel] = scene.positions(node, uniq)[inv]
    return out


def nearest_anchor(scene: Scene, position_m: np.ndarray) -> str:
    """The node whose surface is nearest ``position_m`` (for poses that carry no anchor)."""
    idx, _d = scene.relevant.nearest_surface(np.asarray(position_m, float))
    return scene.relevant.nodes[int(idx)].id
