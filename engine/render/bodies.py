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

from domepilot.engine.render.programs import program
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


# The body program's variant per surface code (shaders/body.frag): sun and star share one.
_VARIANTS = {0.0: "SURFACE_EMISSIVE", 1.0: "SURFACE_EMISSIVE", 2.0: "SURFACE_EARTH",
             3.0: "SURFACE_GAS", 4.0: "SURFACE_ICE"}
_SURFACE_COLUMN = 12            # i_surface in a body row (after centre, shape, sun, colour)
_BODY_NAMES = ["i_center", "i_shape", "i_sun", "i_color", "i_surface", "i_rot0", "i_rot1", "i_rot2"]
_BODY_LAYOUT = "3f 3f 3f 3f 1f 3f 3f 3f"


def surface_variant(code: float) -> str:
    """The body program's define for a surface code (SURFACE_CODES; unknown codes are rocky)."""
    return _VARIANTS.get(float(code), "SURFACE_ROCKY")


class BodyLayer:
    """GL side of the bodies: programs, the unit quad and per-frame instance buffers.

    One body program per surface (and per surface with maps), made when a frame first has such
    a body: a software rasteriser runs every branch of one shared program for every pixel.
    ``configure(program)`` sets a new program's constant uniforms (the renderer's depth range).
    """

    def __init__(self, ctx: Any, quad: Any, configure: Callable[[Any], None] | None = None) -> None:
        self.ctx = ctx
        self.ring_prog = program(ctx, "ring.vert", "ring.frag")
        self.quad = quad
        self._configure = configure
        self._progs: dict[tuple[str, bool], Any] = {}
        self._buffers: dict[str, Any] = {}
        self._vaos: dict[str, tuple[Any, int]] = {}
        self._groups: list[tuple[Any, Any, int, int]] = []     # program, vao, instances, fullscreen
        self.textured: list[tuple[str, Any, Any, bool]] = []
        self.n_rings = 0

    def program_for(self, variant: str, textured: bool = False) -> Any:
        """The body program of a surface variant (``surface_variant``), with maps or without."""
        key = (variant, textured)
        prog = self._progs.get(key)
        if prog is None:
            prog = program(self.ctx, "body.vert", "body.frag", frag_includes=("common.glsl", "noise.glsl"),
                           defines=(variant, "TEXTURED") if textured else (variant,))
            if self._configure is not None:
                self._configure(prog)
            self._progs[key] = prog
        return prog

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
            # A variant may not read every attribute (the Earth's colours are its own): skipped.
            vao = self.ctx.vertex_array(prog, [(self.quad, "2f", "in_corner"),
                                               (buf, layout + " /i", *names)], skip_errors=True)
            self._vaos[key] = (vao, 0)
        return self._vaos[key][0]

    def upload(self, small: np.ndarray, large: np.ndarray, rings: np.ndarray) -> None:
        self.n_small, self.n_large, self.n_rings = len(small), len(large), len(rings)
        self.large = large
        self._groups = []
        for name, rows, fullscreen in (("small", small, 0), ("large", large, 1)):
            # Runs of rows with the same variant, drawn in the rows' order: where two bodies
            # meet at the same depth the first drawn stays in front, as in one draw of them all.
            variants = [surface_variant(c) for c in rows[:, _SURFACE_COLUMN]]
            start = 0
            for end in range(1, len(rows) + 1):
                if end == len(rows) or variants[end] != variants[start]:
                    prog = self.program_for(variants[start])
                    vao = self._vao(f"{name}:{start}:{variants[start]}", prog, rows[start:end],
                                    _BODY_LAYOUT, _BODY_NAMES)
                    self._groups.append((prog, vao, end - start, fullscreen))
                    start = end
        if self.n_rings:
            self.ring_vao = self._vao("rings", self.ring_prog, rings, "3f 3f 4f 3f 3f",
                                      ["i_center", "i_normal", "i_radii", "i_sun", "i_color"])

    def upload_textured(self, rows: list[tuple[str, np.ndarray, bool]]) -> None:
        """Bodies with surface maps: one instance buffer each (drawn with their textures bound)."""
        self.textured = []
        for body_id, row, full in rows:
            prog = self.program_for(surface_variant(row[0, _SURFACE_COLUMN]), textured=True)
            self.textured.append((body_id, prog, self._vao(f"map:{body_id}", prog, row, _BODY_LAYOUT,
                                                           _BODY_NAMES), full))

    def draw_bodies(self, bind_maps: Callable[[Any, str], None] | None = None) -> None:
        """Draw the bodies; ``bind_maps(program, body_id)`` binds a mapped body's textures and
        uniforms (``program``: the moderngl program the body is drawn with)."""
        import moderngl

        if bind_maps is not None:
            for body_id, prog, vao, full in self.textured:
                bind_maps(prog, body_id)
                prog["u_fullscreen"].value = int(full)
                vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=1)
        for prog, vao, instances, fullscreen in self._groups:
            prog["u_fullscreen"].value = fullscreen
            vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=instances)

    def draw_rings(self) -> None:
        import moderngl

        if self.n_rings:
            self.ring_vao.render(moderngl.TRIANGLE_STRIP, vertices=4, instances=self.n_rings)

    def programs(self) -> list[Any]:
        """Every program made so far (the body variants and the rings')."""
        return [*self._progs.values(), self.ring_prog]

    def release(self) -> None:
        for vao, _ in self._vaos.values():
            vao.release()
        for buf in self._buffers.values():
            buf.release()
        for prog in self._progs.values():
            prog.release()
        self._progs.clear()
        self.ring_prog.release()
        self._vaos.clear()
        self._buffers.clear()
