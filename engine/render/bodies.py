"""Bodies: spheres drawn as impostors (analytic ray-sphere intersection per pixel), and rings.

Every body is a sphere, so each one is a quad around its silhouette cone and the fragment shader
intersects the pixel's ray with the sphere: exact silhouettes and a per-pixel logarithmic depth
at any scale. The CPU prepares each body camera-relative in float64: the unit direction to the
centre, ``k = radius / distance`` and ``1 - k^2`` (computed as ``(1 - k)(1 + k)`` so a camera 10 m
above a planet keeps its precision), and ``log2(distance)``. A body seen larger than
``FULLSCREEN_DEG`` gets a quad over the whole target instead of a billboard.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from domepilot.engine.render.programs import program, set_uniform
from domepilot.engine.render.view import SURFACES, BodyView

FULLSCREEN_DEG = 40.0
# Beyond this distance a body is drawn at its true size, with no minimum dot: from another star
# the Sun is a star point (engine/render/stars.py) and its planets are not seen (2,000 au).
MIN_DOT_MAX_DISTANCE_M = 2.0e3 * 1.495978707e11
SURFACE_CODES = {name: float(i) for i, name in enumerate(SURFACES)}
_BODY_FLOATS = 3 + 3 + 3 + 3 + 1 + 9
_RING_FLOATS = 3 + 3 + 4 + 3 + 3


def body_instances(bodies: Sequence[BodyView], camera_m: np.ndarray, sun_m: np.ndarray,
                   min_angle_rad: float, mapped: frozenset[str] | set[str] = frozenset(),
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[tuple[str, np.ndarray, bool]]]:
    """Instance rows for billboard bodies, full-target bodies, rings (float32 arrays), and the
    bodies with surface maps (ids in ``mapped``) as ``(id, row, full_target)``, drawn one by one.

    ``min_angle_rad``: the smallest angular radius drawn, so far bodies stay visible as a dot
    (up to MIN_DOT_MAX_DISTANCE_M away).
    Bodies that enclose the camera are skipped.
    """
    small: list[np.ndarray] = []
    large: list[np.ndarray] = []
    rings: list[np.ndarray] = []
    textured: list[tuple[str, np.ndarray, bool]] = []
    for b in bodies:
        c = np.asarray(b.position_m, dtype=float) - camera_m
        dist = float(np.linalg.norm(c))
        if not dist > b.radius_m * (1.0 + 1e-9) or b.radius_m <= 0:
            continue
        k_true = b.radius_m / dist
        k = max(k_true, math.sin(min_angle_rad)) if dist < MIN_DOT_MAX_DISTANCE_M else k_true
        one_minus_k2 = (1.0 - k) * (1.0 + k)
        to_sun = np.asarray(sun_m, dtype=float) - np.asarray(b.position_m, dtype=float)
        n_sun = float(np.linalg.norm(to_sun))
        sun_dir = to_sun / n_sun if n_sun > 0 else np.array([1.0, 0.0, 0.0])
        world_to_body = np.eye(3) if b.rotation is None else np.asarray(b.rotation, float).T
        row = np.concatenate([c / dist, [k, one_minus_k2, math.log2(dist)], sun_dir,
                              np.asarray(b.color_rgb, float), [SURFACE_CODES.get(b.surface, 5.0)],
                              world_to_body.reshape(-1)])
        full = math.degrees(math.asin(min(k, 1.0))) > FULLSCREEN_DEG
        if b.id in mapped:
            textured.append((b.id, row.astype(np.float32).reshape(1, -1), full))
        else:
            (large if full else small).append(row)
        if b.rings_m is not None:
            pole = np.array([0.0, 0.0, 1.0]) if b.rotation is None else np.asarray(b.rotation, float)[:, 2]
            rings.append(np.concatenate([c / dist, pole,
                                         [b.rings_m[0] / dist, b.rings_m[1] / dist, k_true,
                                          math.log2(dist)], sun_dir, np.asarray(b.color_rgb, float)]))

    def pack(rows: list[np.ndarray], width: int) -> np.ndarray:
        return np.array(rows, dtype=np.float32).reshape(-1, width)

    return pack(small, _BODY_FLOATS), pack(large, _BODY_FLOATS), pack(rings, _RING_FLOATS), textured


class BodyLayer:
    """GL side of the bodies: programs, the unit quad and per-frame instance buffers."""

    def __init__(self, ctx: Any, quad: Any) -> None:
        self.ctx = ctx
        self.prog = program(ctx, "body.vert", "body.frag",
                            frag_includes=("common.glsl", "noise.glsl"))
        self.ring_prog = program(ctx, "ring.vert", "ring.frag")
        self.quad = quad
        self._buffers: dict[str, Any] = {}
        self._vaos: dict[str, tuple[Any, int]] = {}

    def _vao(self, key: str, prog: Any, data: np.ndarray, layout: str, names: list[str]) -> Any:
        buf = self._buffers.get(key)
        if buf is None or buf.size < data.nbytes:
            if buf is not None:
                buf.release()
                self._vaos.pop(key)[0].release()
            buf = self.ctx.buffer(reserve=max(data.nbytes, 4096), dynamic=True)
            self._buffers[key] = buf
        buf.write(data.tobytes())
        if key not in self._vaos:
            vao = self.ctx.vertex_array(prog, [(self.quad, "2f", "in_corner"),
                                               (buf, layout + " /i", *names)])
            self._vaos[key] = (vao, 0)
        return self._vaos[key][0]

    def upload(self, small: np.ndarray, large: np.ndarray, rings: np.ndarray) -> None:
        names = ["i_center", "i_shape", "i_sun", "i_color", "i_surface", "i_rot0", "i_rot1", "i_rot2"]
        layout = "3f 3f 3f 3f 1f 3f 3f 3f"
        self.n_small, self.n_large, self.n_rings = len(small), len(large), len(rings)
        self.large = large
        if self.n_small:
            self.small_vao = self._vao("small", self.prog, small, layout, names)
        if self.n_large:
            self.large_vao = self._vao("large", self.prog, large, layout, names)
        if self.n_rings:
            self.ring_vao = self._vao("rings", self.ring_prog, rings, "3f 3f 4f 3f 3f",
                                      ["i_center", "i_normal", "i_radii", "i_sun", "i_color"])

    def upload_textured(self, rows: list[tuple[str, np.ndarray, bool]]) -> None:
        """Bodies with surface maps: one instance buffer each (drawn with their textures bound)."""
        names = ["i_center", "i_shape", "i_sun", "i_color", "i_surface", "i_rot0", "i_rot1", "i_rot2"]
        self.textured = [(body_id, self._vao(f"map:{body_id}", self.prog, row, "3f 3f 3f 3f 1f 3f 3f 3f", names), full)
                         for body_id, row, full in rows]

    def draw_bodies(self, bind_maps: Callable[[Any, str], None] | None = None) -> None:
        """Draw the bodies; ``bind_maps(program, body_id)`` binds a mapped body's textures and
        uniforms (``program``: the moderngl program the body is drawn with)."""
        import moderngl

        if bind_maps is not None:
            for body_id, vao, full in getattr(self, "textured", ()):
                bind_maps(self.prog, body_id)
                self.prog["u_fullscreen"].value = int(full)
                vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=1)
            set_uniform(self.prog, "u_textured", 0)
        if self.n_small:
            self.prog["u_fullscreen"].value = 0
            self.small_vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=self.n_small)
        if self.n_large:
            self.prog["u_fullscreen"].value = 1
            self.large_vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=self.n_large)

    def draw_rings(self) -> None:
        import moderngl

        if self.n_rings:
            self.ring_vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=self.n_rings)

    def programs(self) -> list[Any]:
        return [self.prog, self.ring_prog]

    def release(self) -> None:
        for vao, _ in self._vaos.values():
            vao.release()
        for buf in self._buffers.values():
            buf.release()
        self.prog.release()
        self.ring_prog.release()
        self._vaos.clear()
        self._buffers.clear()
