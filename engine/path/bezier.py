"""Piecewise cubic Bezier splines held in two local frames (start node and end node).

A segment of a path can span 1e22 m while its ends sit metres from a small node far from the world
origin. So a spline is stored twice: with control points relative to the start node and relative to
the end node. Points near an end are *defined* in that end's frame (exact offsets), the rest are
converted by adding or subtracting the node-to-node vector. Evaluation picks the frame of the nearer
end, so the error of a position is round-off of its distance to that node, never of the whole path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from domepilot.engine.frozen import freeze_arrays

START, END = 0, 1  # frame tags


@dataclass(frozen=True, eq=False)
class TaggedPoints:
    """Points given as ``offsets_m`` (n, 3) from the node of their frame ``tags`` (n,) (START/END).

    ``node_delta_m`` is the end node's position minus the start node's (world axes, m).
    """

    offsets_m: np.ndarray
    tags: np.ndarray
    node_delta_m: np.ndarray

    def __post_init__(self) -> None:
        freeze_arrays(self)

    @classmethod
    def build(cls, items: list[tuple[int, np.ndarray]], node_delta_m: np.ndarray) -> TaggedPoints:
        tags = np.array([tag for tag, _ in items], dtype=int)
        offsets = np.array([np.asarray(p, dtype=float) for _, p in items], dtype=float).reshape(-1, 3)
        return cls(offsets, tags, np.asarray(node_delta_m, dtype=float))

    def in_frame(self, frame: int) -> np.ndarray:
        """All points as offsets (m) from the node of ``frame``; points of that frame stay exact."""
        out = self.offsets_m.copy()
        if frame == START:
            other = self.tags == END
            out[other] = out[other] + self.node_delta_m
        else:
            other = self.tags == START
            out[other] = out[other] - self.node_delta_m
        return out

    def __len__(self) -> int:
        return len(self.tags)


def bernstein(u: np.ndarray) -> np.ndarray:
    """Cubic Bernstein weights (n, 4); exactly (1, 0, 0, 0) at u = 0 and (0, 0, 0, 1) at u = 1."""
    u = np.asarray(u, dtype=float)
    v = 1.0 - u
    return np.stack([v * v * v, 3.0 * u * v * v, 3.0 * u * u * v, u * u * u], axis=-1)


@dataclass(frozen=True, eq=False)
class BezierSpline:
    """Cubic Bezier pieces: ``controls_m`` has shape (k, 4, 3), positions in one local frame (m)."""

    controls_m: np.ndarray

    def __post_init__(self) -> None:
        freeze_arrays(self)

    @property
    def n_pieces(self) -> int:
        return int(self.controls_m.shape[0])

    def position(self, piece: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Positions (n, 3) at piece index/indices ``piece`` and parameter(s) ``u`` in [0, 1]."""
        c = self.controls_m[np.asarray(piece)]
        w = bernstein(u)
        result: np.ndarray = np.einsum("...k,...kj->...j", w, c)
        return result

    def derivative(self, piece: np.ndarray, u: np.ndarray) -> np.ndarray:
        """d position / d u (m per unit parameter), shape (n, 3)."""
        c = self.controls_m[np.asarray(piece)]
        u = np.asarray(u, dtype=float)[..., None]
        v = 1.0 - u
        d0 = c[..., 1, :] - c[..., 0, :]
        d1 = c[..., 2, :] - c[..., 1, :]
        d2 = c[..., 3, :] - c[..., 2, :]
        result: np.ndarray = 3.0 * (v * v * d0 + 2.0 * u * v * d1 + u * u * d2)
        return result

    def second_derivative(self, piece: np.ndarray, u: np.ndarray) -> np.ndarray:
        """d^2 position / d u^2, shape (n, 3)."""
        c = self.controls_m[np.asarray(piece)]
        u = np.asarray(u, dtype=float)[..., None]
        a = c[..., 2, :] - 2.0 * c[..., 1, :] + c[..., 0, :]
        b = c[..., 3, :] - 2.0 * c[..., 2, :] + c[..., 1, :]
        result: np.ndarray = 6.0 * ((1.0 - u) * a + u * b)
        return result


def pieces_from_bezier_points(points: np.ndarray) -> np.ndarray:
    """Controls (k, 4, 3) from a chain P0 C C P1 C C P2 ... of 3k + 1 points (shared knots)."""
    points = np.asarray(points, dtype=float)
    k = (len(points) - 1) // 3
    if 3 * k + 1 != len(points) or k < 1:
        raise ValueError(f"a Bezier chain needs 3k + 1 points, got {len(points)}")
    idx = 3 * np.arange(k)[:, None] + np.arange(4)[None, :]
    result: np.ndarray = points[idx]
    return result


def chordal_catmull_rom(points: np.ndarray) -> np.ndarray:
    """Chordal (alpha = 1) Catmull-Rom through ``points`` (n, 3) as Bezier controls (n - 1, 4, 3).

    The knot spacing is the chord length. The end tangents come from reflected phantom points, so
    the spline leaves the first point along the first chord and arrives along the last. Tangents
    are derivatives with respect to the global knot parameter, hence the curve is C1 at every knot.
    Repeated points are dropped first (a zero chord has no direction).
    """
    p = np.asarray(points, dtype=float)
    keep = np.ones(len(p), dtype=bool)
    keep[1:] = np.linalg.norm(np.diff(p, axis=0), axis=1) > 0.0
    p = p[keep]
    if len(p) < 2:
        raise ValueError("a Catmull-Rom spline needs two distinct points")
    ext = np.vstack([2.0 * p[0] - p[1], p, 2.0 * p[-1] - p[-2]])
    dt = np.linalg.norm(np.diff(ext, axis=0), axis=1)  # chord lengths, alpha = 1
    n = len(p)
    # Tangent (d/dt) at each interior knot i of ext (= p[i-1]).
    tangents = np.empty((n, 3))
    for i in range(1, n + 1):
        d_prev, d_next = dt[i - 1], dt[i]
        tangents[i - 1] = ((ext[i] - ext[i - 1]) / d_prev
                           - (ext[i + 1] - ext[i - 1]) / (d_prev + d_next)
                           + (ext[i + 1] - ext[i]) / d_next)
    controls = np.empty((n - 1, 4, 3))
    for j in range(n - 1):
        h = dt[j + 1]  # parameter span of piece j (from p[j] to p[j+1])
        controls[j, 0] = p[j]
        controls[j, 1] = p[j] + tangents[j] * h / 3.0
        controls[j, 2] = p[j + 1] - tangents[j + 1] * h / 3.0
        controls[j, 3] = p[j + 1]
    return controls
