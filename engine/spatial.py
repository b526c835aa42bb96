"""Spatial index of the bodies that collision checks must consider.

Radii span 10 orders of magnitude (a 1 km asteroid, the 7e8 m Sun), so one k-d tree with one
search radius would either miss large bodies or return everything. Bodies are grouped by radius
decade; each group has its own :class:`scipy.spatial.cKDTree` and its largest radius, so a query
enlarges its search ball only by what that group can need. Queries are exact after the tree
pre-filter (segment-to-centre distance against radius + buffer).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt
from scipy.spatial import cKDTree

from domepilot.engine.frozen import freeze_arrays

if TYPE_CHECKING:  # only the type: the index holds the scene's nodes
    from domepilot.engine.node import Node

# Upper bound on the balls that cover one segment per radius group.
_MAX_PIECES = 256
# Groups this small are checked directly: cheaper than walking a tree.
_BRUTE_FORCE_MAX = 256


@dataclass(frozen=True, eq=False)
class _Group:
    indices: np.ndarray
    tree: cKDTree
    max_radius_m: float

    def __post_init__(self) -> None:
        freeze_arrays(self)


def point_segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance(s) from point(s) ``p`` (n, 3) to the segment a-b, metres."""
    ab = b - a
    denom = float(np.dot(ab, ab))
    ap = p - a
    u = np.clip(ap @ ab / denom, 0.0, 1.0) if denom > 0 else np.zeros(len(p))
    out: npt.NDArray[np.float64] = np.linalg.norm(ap - u[:, None] * ab, axis=1)
    return out


class RelevantIndex:
    """Bodies (centre, radius) with fast segment, point and nearest-surface queries.

    ``nodes`` are the bodies' scene nodes; ``positions_m`` (n, 3) and ``radii_m`` (n,) are the
    bodies' centres (world, m) and bounding-sphere radii (m) at one instant.
    """

    def __init__(self, nodes: Iterable[Node], positions_m: np.ndarray, radii_m: np.ndarray) -> None:
        self.nodes = tuple(nodes)
        self.positions_m = np.asarray(positions_m, dtype=float).reshape(-1, 3)
        self.radii_m = np.asarray(radii_m, dtype=float).reshape(-1)
        decade = np.floor(np.log10(np.maximum(self.radii_m, 1e-3))).astype(int)
        self._groups: list[_Group] = []
        for d in np.unique(decade):
            idx = np.flatnonzero(decade == d)
            self._groups.append(_Group(idx, cKDTree(self.positions_m[idx]), float(self.radii_m[idx].max())))

    def __len__(self) -> int:
        return len(self.nodes)

    def largest_near(self, p: np.ndarray, factor: float, larger_than_m: float = 0.0) -> int | None:
        """Index of the largest body bigger than ``larger_than_m`` whose centre lies within
        ``factor`` of its radii of point ``p`` (m), or None. A body centred on ``p`` itself (the
        same object under another node) does not count."""
        p = np.asarray(p, dtype=float)
        # d < k r implies a surface distance d - r < (k - 1) r_max: one ball query finds them.
        cand = self.near_point(p, max(factor - 1.0, 0.0) * self.max_radius_m)
        if not len(cand):
            return None
        r = self.radii_m[cand]
        d = np.linalg.norm(self.positions_m[cand] - p, axis=1)
        ok = (r > larger_than_m) & (d < factor * r) & (d > 1e-6 * np.maximum(r, 1.0))
        if not np.any(ok):
            return None
        return int(cand[int(np.argmax(np.where(ok, r, -np.inf)))])

    @property
    def max_radius_m(self) -> float:
        """The largest body's radius (m); 0 without bodies."""
        return max((g.max_radius_m for g in self._groups), default=0.0)

    def near_segment(self, a: np.ndarray, b: np.ndarray, buffer_m: float = 0.0,
                     radius_factor: float = 1.0) -> np.ndarray:
        """Indices of bodies whose sphere the segment a-b touches (sorted).

        Each sphere is grown to ``radius_factor * radius + buffer_m``: a factor above 1 asks for a
        clearance proportional to each body's size (a planet needs more room than a moonlet).
        """
        a = np.asarray(a, dtype=float)
        b = np.asarray(b, dtype=float)
        length = float(np.linalg.norm(b - a))
        hits: list[np.ndarray] = []
        for g in self._groups:
            grown = self.radii_m[g.indices] * radius_factor + buffer_m
            if len(g.indices) <= _BRUTE_FORCE_MAX:
                d = point_segment_distance(self.positions_m[g.indices], a, b)
                hits.append(g.indices[d <= grown])
                continue
            reach = g.max_radius_m * radius_factor + buffer_m
            # A long segment is covered by a chain of small balls rather than one huge ball, so
            # the tree returns only bodies near the segment, not everything around its midpoint.
            pieces = int(min(_MAX_PIECES, max(1, np.ceil(length / max(2.0 * reach, 1e-9)))))
            u = (np.arange(pieces) + 0.5) / pieces
            centres = a + u[:, None] * (b - a)
            lists = g.tree.query_ball_point(centres, 0.5 * length / pieces + reach)
            cand = np.unique(np.concatenate([np.asarray(c, dtype=int) for c in lists]))
            if cand.size == 0:
                continue
            idx = g.indices[cand]
            d = point_segment_distance(self.positions_m[idx], a, b)
            hits.append(idx[d <= self.radii_m[idx] * radius_factor + buffer_m])
        return np.sort(np.concatenate(hits)) if hits else np.empty(0, dtype=int)

    def near_polyline(self, points_m: np.ndarray, radius_factor: float = 1.0,
                      run: int = 32) -> np.ndarray:
        """Indices of bodies whose sphere grown to ``radius_factor * radius`` any segment of the
        polyline ``points_m`` (n, 3) touches (sorted): the same set as :meth:`near_segment` on
        every segment, with one tree query per ``run`` segments (a run lies within ``eps`` of
        its chord; its candidates are then tested against each segment)."""
        pts = np.asarray(points_m, dtype=float).reshape(-1, 3)
        if len(pts) < 2 or not len(self):
            return np.empty(0, dtype=int)
        found: list[np.ndarray] = []
        for i in range(0, len(pts) - 1, run):
            chunk = pts[i:i + run + 1]
            a, b = chunk[0], chunk[-1]
            eps = float(point_segment_distance(chunk, a, b).max())
            cand = self.near_segment(a, b, buffer_m=eps, radius_factor=radius_factor)
            if not len(cand):
                continue
            grown = radius_factor * self.radii_m[cand]
            c = self.positions_m[cand]
            hit = np.zeros(len(cand), dtype=bool)
            for s0, s1 in zip(chunk[:-1], chunk[1:]):
                hit |= point_segment_distance(c, s0, s1) <= grown
            found.append(cand[hit])
        return np.unique(np.concatenate(found)) if found else np.empty(0, dtype=int)

    def near_point(self, p: np.ndarray, radius_m: float) -> np.ndarray:
        """Indices of bodies whose surface lies within ``radius_m`` of point ``p`` (sorted)."""
        p = np.asarray(p, dtype=float)
        hits: list[np.ndarray] = []
        for g in self._groups:
            cand = g.tree.query_ball_point(p, radius_m + g.max_radius_m)
            if not cand:
                continue
            idx = g.indices[np.asarray(cand)]
            surface = np.linalg.norm(self.positions_m[idx] - p, axis=1) - self.radii_m[idx]
            hits.append(idx[surface <= radius_m])
        return np.sort(np.concatenate(hits)) if hits else np.empty(0, dtype=int)

    def nearest_surface(self, p: np.ndarray) -> tuple[int, float]:
        """(index, distance from ``p`` to that body's surface in m; negative inside)."""
        p = np.asarray(p, dtype=float)
        best_i, best_d = -1, np.inf
        for g in self._groups:
            # Surface distance >= centre distance - max radius: prune with the nearest centre bound.
            dist, j = g.tree.query(p, k=1)
            if dist - g.max_radius_m >= best_d:
                continue
            # Inside this group the nearest surface may not be the nearest centre: check the ball.
            # The nearest centre itself is always a candidate: far out (1e22 m) rounding in the
            # ball query could otherwise leave the ball empty.
            cand = g.tree.query_ball_point(p, (dist + g.max_radius_m) * (1.0 + 1e-12))
            idx = g.indices[np.union1d(np.asarray(cand, dtype=int), [int(j)])]
            surface = np.linalg.norm(self.positions_m[idx] - p, axis=1) - self.radii_m[idx]
            k = int(np.argmin(surface))
            if surface[k] < best_d:
                best_i, best_d = int(idx[k]), float(surface[k])
        return best_i, best_d

