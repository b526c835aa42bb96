"""Clearance of cubic Bezier pieces against spheres, proved on the continuous curve.

A cubic Bezier piece lies in the convex hull of its four control points, and the hull lies within
``eps = max(dist(P1, chord), dist(P2, chord))`` of the chord ``P0-P3`` (distance to a segment is
convex, so its maximum over the hull is at a vertex). Hence for a sphere (c, r):

    clearance of the piece  >=  dist(c, chord) - eps - r

The check subdivides (de Casteljau at u = 1/2) only where this lower bound is not yet above the
required clearance, until either it is (the piece is clear, proved) or ``eps`` is below a
tolerance (the clearance is then known to within ``eps``, and the bound is compared as it is). Candidates come
from the spatial index once per piece (spheres grown by the required clearance plus ``eps``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from domepilot.engine.spatial import RelevantIndex

_MAX_DEPTH = 60
_REL_TOL = 1e-3          # stop subdividing when eps < this fraction of the body's required clearance


@dataclass(frozen=True)
class Violation:
    """The worst shortfall on one piece: body index, piece, parameter u, clearance and required (m)."""

    body: int
    piece: int
    u: float
    clearance_m: float
    required_m: float


def _segment_distances(c: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    denom = float(ab @ ab)
    ac = c - a
    u = np.clip(ac @ ab / denom, 0.0, 1.0) if denom > 0 else np.zeros(len(c))
    out: npt.NDArray[np.float64] = np.linalg.norm(ac - u[:, None] * ab, axis=1)
    return out


def required_clearance_m(index: RelevantIndex, factor: float, start_m: np.ndarray, end_m: np.ndarray) -> np.ndarray:
    """Required clearance per body (m): ``factor`` radii, but at most half of the clearance the
    segment's own ends have (a camera that starts 10 m above Mars must be allowed to be there)."""
    r = index.radii_m
    required: npt.NDArray[np.float64] = factor * r
    if not len(r) or factor <= 0.0:
        return required
    # Only bodies whose surface lies within 2 x factor x radius of an end get less than
    # factor x radius: ask the index for those (100,000 bodies cost a full pass otherwise).
    reach = 2.0 * factor * index.max_radius_m
    near = np.union1d(index.near_point(start_m, reach), index.near_point(end_m, reach))
    if len(near):
        c, rn = index.positions_m[near], r[near]
        cs = np.linalg.norm(c - start_m, axis=1) - rn
        ce = np.linalg.norm(c - end_m, axis=1) - rn
        required[near] = np.minimum(required[near], 0.5 * np.maximum(np.minimum(cs, ce), 0.0))
    return required


def ends_inside(index: RelevantIndex, start_m: np.ndarray, end_m: np.ndarray) -> np.ndarray:
    """Mask (n,) of the bodies of ``index`` that either end point (world m) lies strictly inside:
    the ``skip`` of :func:`spline_check` (nothing can be done about such a body)."""
    inside = np.zeros(len(index), dtype=bool)
    for p in (start_m, end_m):
        # near_point(p, 0) also returns surfaces exactly at p; strictly inside counts.
        cand = index.near_point(p, 0.0)
        inside[cand] |= np.linalg.norm(index.positions_m[cand] - p, axis=1) < index.radii_m[cand]
    return inside


def _chord_distances(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances (m, k) of points (m, k, 3) to the segments a[i]-b[i] (m, 3), row by row."""
    ab = b - a
    denom = np.einsum("ij,ij->i", ab, ab)
    ac = points - a[:, None, :]
    u = np.einsum("ikj,ij->ik", ac, ab) / np.where(denom > 0, denom, 1.0)[:, None]
    u = np.where(denom[:, None] > 0, np.clip(u, 0.0, 1.0), 0.0)
    out: npt.NDArray[np.float64] = np.linalg.norm(ac - u[..., None] * ab[:, None, :], axis=2)
    return out


def _split_all(ctrl: np.ndarray) -> np.ndarray:
    """De Casteljau halves of pieces (m, 4, 3): (2m, 4, 3), each piece's left half then right."""
    p01 = 0.5 * (ctrl[:, 0] + ctrl[:, 1])
    p12 = 0.5 * (ctrl[:, 1] + ctrl[:, 2])
    p23 = 0.5 * (ctrl[:, 2] + ctrl[:, 3])
    a = 0.5 * (p01 + p12)
    b = 0.5 * (p12 + p23)
    m = 0.5 * (a + b)
    left = np.stack([ctrl[:, 0], p01, a, m], axis=1)
    right = np.stack([m, b, p23, ctrl[:, 3]], axis=1)
    return np.stack([left, right], axis=1).reshape(-1, 4, 3)


def piece_check(index: RelevantIndex, ctrl: np.ndarray, required_m: np.ndarray, piece: int = 0,
                skip: np.ndarray | None = None) -> tuple[Violation | None, float, int]:
    """(worst violation or None, proved lower bound of the clearance over checked bodies, body).

    ``ctrl`` (4, 3) world m; ``required_m`` per body of ``index``; ``skip`` marks bodies not to
    check (a segment end inside the body: nothing can be done there). The subdivision runs a
    whole level of sub-pieces at a time (arrays over sub-pieces x candidate bodies)."""
    if not len(index):
        return None, np.inf, -1
    eps0 = float(max(_segment_distances(ctrl[1:3], ctrl[0], ctrl[3])))
    grow = float(np.max(required_m)) if len(required_m) else 0.0
    cand = index.near_segment(ctrl[0], ctrl[3], buffer_m=eps0 + grow, radius_factor=1.0)
    if skip is not None and len(cand):
        cand = cand[~skip[cand]]
    if not len(cand):
        return None, np.inf, -1
    centres = index.positions_m[cand]
    radii = index.radii_m[cand]
    req = required_m[cand]
    worst: Violation | None = None
    best_lower, best_body = np.inf, -1
    c = np.asarray(ctrl, float)[None]                     # sub-pieces (m, 4, 3)
    u0, u1 = np.zeros(1), np.ones(1)
    live = np.ones((1, len(cand)), dtype=bool)            # candidates still open per sub-piece
    for depth in range(_MAX_DEPTH + 1):
        eps = _chord_distances(c[:, 1:3], c[:, 0], c[:, 3]).max(axis=1)                 # (m,)
        dist = _chord_distances(np.broadcast_to(centres, (len(c),) + centres.shape), c[:, 0], c[:, 3])
        lower = dist - eps[:, None] - radii[None, :]
        clear = live & (lower > req[None, :])
        if np.any(clear):
            masked = np.where(clear, lower, np.inf)
            j = np.unravel_index(int(np.argmin(masked)), masked.shape)
            if masked[j] < best_lower:
                best_lower, best_body = float(masked[j]), int(cand[j[1]])
        open_ = live & ~clear
        has_open = open_.any(axis=1)
        if not np.any(has_open):
            break
        tol = np.maximum(_REL_TOL * req[None, :], 1e-9 * np.maximum(dist, 1.0))
        tol_min = np.where(open_, tol, np.inf).min(axis=1)
        leaf = has_open & ((depth >= _MAX_DEPTH) | (eps <= tol_min))
        if np.any(leaf):
            # Flat enough: the clearance is known to within eps; compare its lower bound.
            approx = np.where(open_[leaf], dist[leaf] - eps[leaf][:, None] - radii[None, :], np.inf)
            j = np.unravel_index(int(np.argmin(approx)), approx.shape)
            if approx[j] < best_lower:
                best_lower, best_body = float(approx[j]), int(cand[j[1]])
            short = np.where(open_[leaf], approx - req[None, :], np.inf)
            j = np.unravel_index(int(np.argmin(short)), short.shape)
            if short[j] < 0 and (worst is None or short[j] < worst.clearance_m - worst.required_m):
                mid = 0.5 * (u0[leaf] + u1[leaf])
                worst = Violation(int(cand[j[1]]), piece, float(mid[j[0]]), float(approx[j]),
                                  float(req[j[1]]))
        go = has_open & ~leaf
        if not np.any(go):
            break
        c = _split_all(c[go])
        mid = 0.5 * (u0[go] + u1[go])
        u0 = np.stack([u0[go], mid], axis=1).reshape(-1)
        u1 = np.stack([mid, u1[go]], axis=1).reshape(-1)
        live = np.repeat(open_[go], 2, axis=0)
    return worst, best_lower, best_body


def spline_check(index: RelevantIndex, controls_world: np.ndarray, required_m: np.ndarray,
                 skip: np.ndarray | None = None) -> tuple[list[Violation], float, int]:
    """Check every piece (k, 4, 3); (violations, proved lower bound of clearance, its body).

    Runs of pieces are tried together first: the run lies in the hull of all its control points,
    within ``eps`` of the chord from its first to its last point. A body that no piece of the run
    can have as a candidate (farther from that chord than ``eps`` + the largest piece's own
    ``eps`` + the largest requirement, beyond its radius) is skipped for the whole run, so a
    curve of hundreds of pieces through empty space costs a few index queries. Only runs with
    candidates are halved down to :func:`piece_check`: the result is the same as checking every
    piece.
    """
    out: list[Violation] = []
    lower, body = np.inf, -1
    k = len(controls_world)
    if not len(index) or k == 0:
        return out, lower, body
    ctrl = np.asarray(controls_world, float)
    eps_piece = _chord_distances(ctrl[:, 1:3], ctrl[:, 0], ctrl[:, 3]).max(axis=1)     # (k,)
    grow = float(np.max(required_m)) if len(required_m) else 0.0
    checked: dict[int, tuple[Violation | None, float, int]] = {}
    stack = [(0, k)]
    while stack:
        i, j = stack.pop()
        if j - i == 1:
            checked[i] = piece_check(index, ctrl[i], required_m, i, skip)
            continue
        pts = ctrl[i:j].reshape(-1, 3)
        eps = float(np.max(_segment_distances(pts, pts[0], pts[-1])))
        cand = index.near_segment(pts[0], pts[-1], buffer_m=eps + float(eps_piece[i:j].max()) + grow,
                                  radius_factor=1.0)
        if skip is not None and len(cand):
            cand = cand[~skip[cand]]
        if not len(cand):
            continue            # no piece of the run has a candidate: each would be clear (inf)
        mid = (i + j) // 2
        stack.append((mid, j))
        stack.append((i, mid))
    for j in sorted(checked):
        v, lo, b = checked[j]
        if v is not None:
            out.append(v)
        if lo < lower:
            lower, body = lo, b
    return out, lower, body
