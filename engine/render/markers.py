"""Markers (spacecraft, surface sites), sprites (far galaxies, the Sun's glow) and orbit trails.

All three arrive in world metres and leave as camera-relative unit directions plus ``log2`` of
the distance (float64 on the CPU): a straight segment between two points covers exactly the
directions of the chord between their unit vectors, so lines and points project exactly however
far they are, and depth stays logarithmic.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from domepilot.engine.render.bodies import MIN_DOT_MAX_DISTANCE_M
from domepilot.engine.render.instances import InstanceBuffers
from domepilot.engine.render.programs import program
from domepilot.engine.render.stars import catalogue_weight, sun_star_weight
from domepilot.engine.render.view import BodyView, MarkerView, SpriteView, TrailView

# The Sun's glow: angular radius as a multiple of the disc's, and at least this many pixels.
GLOW_RADIUS_FACTOR = 9.0
GLOW_MIN_PX = 14.0


def directions_and_log2(points_m: np.ndarray, camera_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit directions (n, 3) from the camera and log2 distances (n,) for world points (n, 3)."""
    rel = np.asarray(points_m, dtype=float).reshape(-1, 3) - camera_m
    dist = np.linalg.norm(rel, axis=1)
    safe = np.where(dist > 0, dist, 1.0)
    return rel / safe[:, None], np.log2(np.maximum(dist, 1e-30))


def marker_rows(markers: Sequence[MarkerView], camera_m: np.ndarray, default_px: float) -> np.ndarray:
    """Point rows ``(dir3, rgb, size_px, intensity, log2dist)`` for the marker program."""
    if not markers:
        return np.zeros((0, 9), np.float32)
    pos = np.array([m.position_m for m in markers], dtype=float)
    dirs, l2 = directions_and_log2(pos, camera_m)
    rgb = np.array([m.color_rgb for m in markers], dtype=float)
    size = np.array([default_px if m.size_px is None else m.size_px for m in markers], dtype=float)
    rows = np.column_stack([dirs, rgb, size, np.ones(len(markers)), l2]).astype(np.float32)
    # Like the bodies' minimum dots, markers are not drawn from beyond 2,000 au (another star).
    return rows[l2 < math.log2(MIN_DOT_MAX_DISTANCE_M)]


def sprite_rows(sprites: Sequence[SpriteView], bodies: Iterable[BodyView], camera_m: np.ndarray,
                pixel_rad: float) -> tuple[np.ndarray, np.ndarray]:
    """Instance rows ``(dir3, tan_r, intensity, shape, log2dist, rgb, cos, sin)``: far, glow.

    Far sprites (galaxies) are background; glows (sun/star bodies) are depth-tested so a planet
    in front hides them.
    """
    far, glow = [], []
    for s in sprites:
        d, l2 = directions_and_log2(np.asarray(s.position_m)[None, :], camera_m)
        r = math.radians(min(max(s.angular_radius_deg, 1e-6), 80.0))
        r = max(r, 3.0 * pixel_rad)
        axis = _position_angle(s.id)
        far.append(np.concatenate([d[0], [math.tan(r), s.intensity,
                                          1.0 if s.shape == "galaxy" else 0.0, l2[0]],
                                   s.color_rgb, axis]))
    bodies = list(bodies)
    sun_m = next((np.asarray(b.position_m, float) for b in bodies if b.surface == "sun"), np.zeros(3))
    star_fade = catalogue_weight(float(np.linalg.norm(sun_m - camera_m)))
    for b in bodies:
        if b.surface not in ("sun", "star"):
            continue
        d, l2 = directions_and_log2(np.asarray(b.position_m)[None, :], camera_m)
        dist = 2.0 ** float(l2[0])
        if dist <= b.radius_m:
            continue
        disc = math.asin(b.radius_m / dist)
        r = min(max(GLOW_RADIUS_FACTOR * disc, GLOW_MIN_PX * pixel_rad), math.radians(70.0))
        intensity = 0.9 if b.surface == "sun" else 0.5
        if b.surface == "sun":
            # Far from the Sun its glow gives way to a star point (engine/render/stars.py).
            intensity *= 1.0 - sun_star_weight(dist)
        else:
            # Other stars' glows fade with the star catalogue past its reach.
            intensity *= star_fade
        if intensity <= 0.0:
            continue
        glow.append(np.concatenate([d[0], [math.tan(r), intensity, 0.0, l2[0]],
                                    b.color_rgb, [1.0, 0.0]]))

    def pack(rows: list[np.ndarray]) -> np.ndarray:
        return np.array(rows, dtype=np.float32).reshape(-1, 12)

    return pack(far), pack(glow)


def _position_angle(sprite_id: str) -> list[float]:
    # A fixed, id-derived orientation so a galaxy's disc does not spin from frame to frame.
    a = (sum(map(ord, sprite_id)) % 180) * math.pi / 180.0
    return [math.cos(a), math.sin(a)]


def polyline_segments(points_m: np.ndarray, camera_m: np.ndarray, rgba_old: Sequence[float],
                      rgba_new: Sequence[float]) -> np.ndarray:
    """GL_LINES vertex rows ``(dir3, log2dist, rgba)`` for a polyline, colour ramped old -> new."""
    pts = np.asarray(points_m, dtype=float).reshape(-1, 3)
    if len(pts) < 2:
        return np.zeros((0, 8), np.float32)
    dirs, l2 = directions_and_log2(pts, camera_m)
    ramp = np.linspace(0.0, 1.0, len(pts))[:, None]
    rgba = (1.0 - ramp) * np.asarray(rgba_old, float) + ramp * np.asarray(rgba_new, float)
    rows = np.column_stack([dirs, l2, rgba])
    idx = np.repeat(np.arange(len(pts)), 2)[1:-1]   # 0 1 1 2 2 3 ...
    return rows[idx].astype(np.float32)


def trail_segments(trails: Sequence[TrailView], camera_m: np.ndarray, alpha_scale: float) -> np.ndarray:
    """Line rows for every trail (fading towards the oldest point where ``fade``)."""
    parts = []
    for t in trails:
        a = t.alpha * alpha_scale
        new = (*t.color_rgb, a)
        old = (*t.color_rgb, 0.0 if t.fade else a)
        parts.append(polyline_segments(t.positions_m, camera_m, old, new))
    return np.concatenate(parts) if parts else np.zeros((0, 8), np.float32)


class _VertexLayer:
    """A program fed from one growing dynamic vertex buffer of float32 rows (``layout``)."""

    layout: tuple[str, ...] = ()   # moderngl buffer format, then the attribute names

    def __init__(self, ctx: Any, vertex_shader: str, fragment_shader: str) -> None:
        self.ctx = ctx
        self.prog = program(ctx, vertex_shader, fragment_shader)
        self.buf: Any = None            # moderngl Buffer and VertexArray, made on the first upload
        self.vao: Any = None
        self.count = 0

    def upload(self, rows: np.ndarray) -> None:
        """Replace the vertices; the buffer is reallocated only when it must grow."""
        rows = np.ascontiguousarray(rows, dtype=np.float32)
        self.count = len(rows)
        if not self.count:
            return
        if self.buf is None or self.buf.size < rows.nbytes:
            if self.buf is not None:
                self.vao.release()
                self.buf.release()
            self.buf = self.ctx.buffer(reserve=max(rows.nbytes, 4096), dynamic=True)
            self.vao = self.ctx.vertex_array(self.prog, [(self.buf, *self.layout)])
        self.buf.write(rows.tobytes())

    def release(self) -> None:
        if self.vao is not None:
            self.vao.release()
            self.buf.release()
        self.prog.release()


class PointLayer(_VertexLayer):
    """Round points: stars (static, background) or markers (rings, depth-tested)."""

    layout = ("3f 3f 1f 1f 1f", "in_dir", "in_color", "in_size", "in_intensity", "in_log2dist")

    def __init__(self, ctx: Any, ring: bool) -> None:
        super().__init__(ctx, "points.vert", "points.frag")
        self.prog["u_ring"].value = 1 if ring else 0

    def draw(self, size_scale: float, depth_bias: float = 0.0) -> None:
        import moderngl

        if self.count:
            self.prog["u_size_scale"].value = size_scale
            if "u_depth_bias" in self.prog:
                self.prog["u_depth_bias"].value = depth_bias
            self.vao.render(moderngl.POINTS, vertices=self.count)


class LineLayer(_VertexLayer):
    """GL_LINES from rows ``(dir3, log2dist, rgba)``."""

    layout = ("3f 1f 4f", "in_dir", "in_log2dist", "in_color")

    def __init__(self, ctx: Any) -> None:
        super().__init__(ctx, "lines.vert", "lines.frag")

    def draw(self) -> None:
        import moderngl

        if self.count:
            self.vao.render(moderngl.LINES, vertices=self.count)


class SpriteLayer:
    """Instanced soft sprites from :func:`sprite_rows` rows."""

    def __init__(self, ctx: Any, quad: Any) -> None:
        self.ctx = ctx
        self.quad = quad
        self.prog = program(ctx, "sprite.vert", "sprite.frag")
        self._rows = InstanceBuffers(ctx, quad, self.prog, "3f 4f 3f 2f",
                                     ("i_center", "i_params", "i_color", "i_axis"))

    def upload(self, key: str, rows: np.ndarray) -> None:
        self._rows.upload(key, rows)

    def draw(self, key: str) -> None:
        self._rows.draw(key)

    def release(self) -> None:
        self._rows.release()
        self.prog.release()
