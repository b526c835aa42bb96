"""The renderer: draws a :class:`FrameView` to an RGB image (fisheye, perspective, equirectangular).

Fisheye and equirectangular frames are drawn into the faces of a cube map (only the faces the
field of view needs: four up to 180 degrees) and resampled by a final pass that turns each output
pixel into a direction and samples the ``samplerCube``. Perspective frames are drawn directly.
The image is read back with ``glReadPixels`` straight into a numpy array, rows top first.

Rendering is deterministic: the output depends only on the settings and the view.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from domepilot.engine.errors import RenderError
from domepilot.engine.render.bodies import BodyLayer, body_instances
from domepilot.engine.render.context import gl_function, open_context
from domepilot.engine.render.cubemap import GL_TEXTURE_CUBE_MAP_SEAMLESS, CubeTarget
from domepilot.engine.render.deepsky import GalaxyLayer, galaxy_rows
from domepilot.engine.render.markers import LineLayer, PointLayer, SpriteLayer, marker_rows, sprite_rows, trail_segments
from domepilot.engine.render.overlay import check_fade, debug_markers, debug_segments
from domepilot.engine.render.programs import program, set_uniform
from domepilot.engine.render.projections import (
    cube_frame,
    default_face_px,
    dome_basis,
    face_eye_matrix,
    image_polygon,
    needed_faces,
)
from domepilot.engine.render.settings import RenderSettings
from domepilot.engine.render.stars import StarRows
from domepilot.engine.render.surfaces import MapTextures, ring_texture_span
from domepilot.engine.render.view import FrameView

# Logarithmic depth range: 1 cm to 1e27 m (beyond the observable universe).
LOG2_NEAR = math.log2(1e-2)
LOG2_FAR = math.log2(1e27)
STAR_LOG2_DIST = 200.0            # stars: at "infinity", clamped to the far plane
MARKER_DEPTH_BIAS = 2e-4          # markers on a surface win against the surface (about 1 %)


def _mat3(m: np.ndarray) -> tuple[float, ...]:
    """A numpy 3x3 (acting on column vectors) as GLSL's column-major mat3 value."""
    return tuple(float(x) for x in np.asarray(m, dtype=float).T.ravel())


def set_projector_uniforms(prog: Any, settings: RenderSettings) -> None:
    """The uniforms of ``shaders/projector.glsl`` (and ``u_size``) for the settings' frame."""

    frame = settings.projector_frame
    width, height = settings.output_size
    set_uniform(prog, "u_size", (float(width), float(height)))
    set_uniform(prog, "u_circle", (*frame.center_px, 0.5 * frame.diameter_px))
    # The inverse turn is the transpose; GLSL takes columns, so the turn's rows.
    set_uniform(prog, "u_unturn", tuple(float(x) for x in frame.turn_matrix().ravel()))
    set_uniform(prog, "u_flip", (frame.flip_x, frame.flip_y))


@dataclass(eq=False)
class _Rows:
    """What a frame uploads, worked out on the CPU (engine.render.bodies, markers, deepsky)."""

    bodies: tuple[np.ndarray, np.ndarray, np.ndarray, Any]
    sprites: tuple[np.ndarray, np.ndarray]
    galaxies: tuple[np.ndarray, np.ndarray]
    markers: np.ndarray
    lines: np.ndarray


class Renderer:
    """Draws frames for one :class:`RenderSettings`. ``ctx``: a moderngl context or None (own one).

    The GL objects are created on the first :meth:`render`; call :meth:`release` (or use the
    renderer as a context manager) to free them.
    """

    def __init__(self, settings: RenderSettings | None = None, ctx: Any = None) -> None:
        self.settings = settings or RenderSettings()
        self._ctx = ctx
        self._own_ctx = ctx is None
        self._ready = False
        self._quality = 1.0
        self._cube_px = 0
        self._cube: Any = None           # CubeTarget; None for a perspective frame
        self._gl_flush: Any = None       # glFlush of this renderer's context, once looked up
        self._staged: tuple[FrameView, _Rows] | None = None   # stage(): a view and its rows

    # -- set-up ---------------------------------------------------------------------------------

    @property
    def ctx(self) -> Any:
        """The moderngl context (created on first use)."""
        if self._ctx is None:
            self._ctx = open_context(self.settings.backend)
        return self._ctx

    @property
    def gl_renderer(self) -> str:
        """GL_RENDERER of the context (e.g. ``llvmpipe (LLVM 15...)`` or an NVIDIA GPU)."""
        with self.ctx:
            return str(self.ctx.info["GL_RENDERER"])

    def _setup(self) -> None:
        if self._ready:
            return
        import moderngl

        s = self.settings
        ctx = self.ctx
        ctx.enable(moderngl.PROGRAM_POINT_SIZE)
        self._quad = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], dtype=np.float32).tobytes())
        self._bodies = BodyLayer(ctx, self._quad, configure=self._configure_scene_program)
        self._stars = PointLayer(ctx, ring=False)
        self._markers = PointLayer(ctx, ring=True)
        self._lines = LineLayer(ctx)
        self._sprites = SpriteLayer(ctx, self._quad)
        self._galaxies = GalaxyLayer(ctx, self._quad)

        self._maps = MapTextures(ctx, s.maps_dir)
        # Stars in 3D: rows follow the camera (recomputed only when it has moved enough).
        self._star_rows = StarRows(s.star_mag_limit, s.star_brightness, STAR_LOG2_DIST)
        # The bodies' programs are made as bodies need them (BodyLayer.programs).
        self._layer_programs = [self._stars.prog, self._markers.prog, self._lines.prog,
                                self._sprites.prog, self._galaxies.prog]
        for prog in [*self._bodies.programs(), *self._layer_programs]:
            self._configure_scene_program(prog)
        width, height = s.output_size
        self._out_fbo = ctx.framebuffer(
            color_attachments=[ctx.renderbuffer((width, height), 4)],
            depth_attachment=ctx.depth_renderbuffer((width, height)) if s.projection == "perspective" else None)
        if s.projection == "perspective":
            self._fade_prog = program(ctx, "fullscreen.vert", "fade.frag", (), ())
            self._fade_vao = ctx.vertex_array(self._fade_prog, [(self._quad, "2f", "in_corner")])
            self._cube = None
        else:
            ctx.enable_direct(GL_TEXTURE_CUBE_MAP_SEAMLESS)
            self._make_cube(self.face_px)
            q = cube_frame(s.projection, s.tilt_deg)
            self._cube_to_cam = q
            fisheye = s.projection == "fisheye"
            mode = "FISHEYE" if fisheye else "EQUIRECT"
            # The fisheye's pass covers only its circle (a polygon around it): on a software
            # rasteriser the pixels outside it (a fifth of a domemaster) cost nothing but a clear.
            width, height = s.output_size
            outline = image_polygon(s) if fisheye else np.array(
                [0, 0, width, 0, 0, height, width, height], np.float32)
            self._final_mode = moderngl.TRIANGLE_FAN if fisheye else moderngl.TRIANGLE_STRIP
            self._final_vertices = len(outline) // 2
            self._final_buf = ctx.buffer(outline.tobytes())
            self._final, self._final_vao = self._final_program(q, (mode,))
        self._ready = True

    @staticmethod
    def _configure_scene_program(prog: Any) -> None:
        set_uniform(prog, "u_log2_near", LOG2_NEAR)    # unused (dropped) where depth is fixed
        set_uniform(prog, "u_inv_log2_range", 1.0 / (LOG2_FAR - LOG2_NEAR))

    def _final_program(self, q: np.ndarray, defines: tuple[str, ...]) -> tuple[Any, Any]:
        s = self.settings
        prog = program(self.ctx, "image.vert", "final.frag", (), ("projector.glsl",), defines)
        vao = self.ctx.vertex_array(prog, [(self._final_buf, "2f", "in_corner")])
        set_uniform(prog, "u_half_fov", math.radians(s.resolved_fov_deg / 2.0))
        set_uniform(prog, "u_dome_to_cube", _mat3(q.T @ dome_basis(s.tilt_deg)))
        set_uniform(prog, "u_cam_to_cube", _mat3(q.T))
        set_uniform(prog, "u_cube", 0)
        set_projector_uniforms(prog, s)
        return prog, vao

    def _make_cube(self, face_px: int) -> None:
        s = self.settings
        self._cube = CubeTarget(self.ctx, face_px)
        self._cube_px = face_px
        self._faces = needed_faces(s.projection, s.resolved_fov_deg, s.tilt_deg, face_px)
        for face, box in self._faces:
            self._cube.faces[face].scissor = box

    @property
    def quality(self) -> float:
        """The cube faces' resolution as a share of the settings' own (1.0 unless lowered)."""
        return self._quality

    @property
    def face_px(self) -> int:
        """The cube face resolution drawn now: the settings' ``face_px`` at quality 1.0."""
        s = self.settings
        if self._quality == 1.0:
            return s.face_px
        if s.cube_px is not None:
            return max(16, round(s.cube_px * self._quality / 16.0) * 16)
        return default_face_px(s.projection, s.size_px, s.width_px, s.resolved_fov_deg,
                               s.cube_quality * self._quality)

    def set_quality(self, quality: float) -> None:
        """Draw the cube faces at ``quality`` (0.1..1) times the settings' resolution from the
        next frame on (a live window lowers it while frames run late; see console/output).
        At 1.0 the frames are exactly those of the settings; below, they are softer."""
        if not (0.1 <= quality <= 1.0):
            raise RenderError(f"quality must be within 0.1..1, got {quality!r}")
        self._quality = float(quality)
        if self._ready and self._cube is not None and self.face_px != self._cube_px:
            with self.ctx:
                self._cube.release()
                self._make_cube(self.face_px)

    # -- frame ----------------------------------------------------------------------------------

    @property
    def pixel_rad(self) -> float:
        """Angular size of one output pixel at the image centre (rad)."""
        s = self.settings
        if s.projection == "fisheye":
            return math.radians(s.resolved_fov_deg) / s.size_px
        if s.projection == "perspective":
            return math.radians(s.resolved_fov_deg) / s.width_px
        return 2.0 * math.pi / s.width_px

    @property
    def faces(self) -> list[int]:
        """Cube faces drawn per frame (GL order indices); empty for perspective."""
        self._setup()
        return [] if self._cube is None else [f for f, _ in self._faces]

    def render(self, view: FrameView, out: np.ndarray | None = None) -> np.ndarray:
        """The frame as an ``(H, W, 3)`` uint8 array (row 0 = top); written into ``out`` if given."""
        with self.ctx:       # make this renderer's context current (several may coexist)
            self._draw(view)
            return self._read(out)

    def draw(self, view: FrameView) -> Any:
        """Draw the frame into :attr:`framebuffer` without reading it back (a live window blits
        it on the GPU); :meth:`read` then copies it to the CPU where a file needs it."""
        with self.ctx:
            self._draw(view)
        return self._out_fbo

    @property
    def draws_into_windows(self) -> bool:
        """Whether :meth:`draw_into` can draw a frame straight into a window (the fisheye and
        equirectangular projections; a perspective frame needs its own depth buffer)."""
        return self.settings.projection != "perspective"

    def draw_into(self, view: FrameView, framebuffer: Any, origin_px: tuple[int, int]) -> None:
        """Draw the frame straight into ``framebuffer`` (a window's, rows bottom first), pixel
        for pixel with the image's bottom-left corner at ``origin_px`` (x, y); the rest of it
        is cleared black. The same pixels as :meth:`draw` (the final pass's pixel centres are
        the same numbers), without the copy: nothing is left in :attr:`framebuffer`."""
        if not self.draws_into_windows:
            raise RenderError("draw_into: a perspective frame is drawn with draw() and blitted")
        width, height = self.settings.output_size
        x, y = origin_px
        with self.ctx:
            self._draw(view, (framebuffer, (x, y, width, height)))

    def flush(self) -> None:
        """Hand what was drawn to the GL driver without waiting for it (glFlush): a software
        rasteriser starts rasterising on its own threads at once, not at the swap or read."""
        with self.ctx:
            if self._gl_flush is None:
                self._gl_flush = gl_function(self.ctx, "glFlush", None)
            self._gl_flush()

    @property
    def framebuffer(self) -> Any:
        """The moderngl framebuffer the frames are drawn into (row 0 = the image's top row)."""
        self._setup()
        return self._out_fbo

    def read(self, out: np.ndarray | None = None) -> np.ndarray:
        """The last drawn frame as an ``(H, W, 3)`` uint8 array (row 0 = top)."""
        with self.ctx:
            self._setup()
            return self._read(out)

    def _read(self, out: np.ndarray | None) -> np.ndarray:
        width, height = self.settings.output_size
        if out is None:
            out = np.empty((height, width, 3), np.uint8)
        elif out.shape != (height, width, 3) or out.dtype != np.uint8 or not out.flags.c_contiguous:
            raise RenderError(f"render(out=...) needs a C-contiguous uint8 array of shape {(height, width, 3)}")
        self._out_fbo.read_into(out, components=3, alignment=1)
        return out

    def _draw(self, view: FrameView, into: tuple[Any, tuple[int, int, int, int]] | None = None) -> None:
        self._setup()
        s = self.settings
        width, height = s.output_size
        cam = np.asarray(view.camera_position_m, dtype=float)
        rot = np.asarray(view.camera_rotation, dtype=float)
        if cam.shape != (3,) or rot.shape != (3, 3) or not np.all(np.isfinite(cam)):
            raise RenderError("frame view: camera_position_m must be a finite (3,) vector and "
                              "camera_rotation a 3x3 matrix")
        self._upload(view, cam)
        # The faces' resolution drawn now over the settings' own (exactly 1.0 at quality 1).
        face_share = self._cube_px / self.settings.face_px if self._cube is not None else 1.0
        for prog in (self._stars.prog, self._markers.prog):
            set_uniform(prog, "u_quality", face_share)
        fade = check_fade(view.fade)
        if self._cube is None:
            world_to_eye = rot.T
            fx = 1.0 / math.tan(math.radians(s.resolved_fov_deg) / 2.0)
            # Negative y focal: rows come out top first, so the read-back needs no flip.
            self._draw_scene(self._out_fbo, world_to_eye, (fx, -fx * width / height), 1.0)
            if fade > 0.0:
                self._blend_fade(fade)
        else:
            world_to_cam = rot.T
            scale = self._cube_px * self.pixel_rad / 2.0   # output px -> face px at face centres
            for face, _ in self._faces:
                m = face_eye_matrix(face) @ self._cube_to_cam.T @ world_to_cam
                self._draw_scene(self._cube.faces[face], m, (1.0, 1.0), scale)
            self._resample(fade, into)

    def stage(self, view: FrameView) -> None:
        """Work out on the CPU, without GL, what drawing ``view`` next will upload (bodies,
        sprites, galaxies, markers, trails): a live loop does it while the frame before is still
        being rasterised. Drawing any other view works it out then, as without this call."""
        if not self._ready:
            return                          # the first frame: the renderer is made at its draw
        cam = np.asarray(view.camera_position_m, dtype=float)
        if cam.shape == (3,) and np.all(np.isfinite(cam)):
            self._staged = (view, self._rows(view, cam))

    def _rows(self, view: FrameView, cam: np.ndarray) -> _Rows:
        """The instance and vertex rows of ``view`` seen from ``cam`` (CPU only)."""
        s = self.settings
        pix = self.pixel_rad
        mapped = {b.id for b in view.bodies if b.surface not in ("sun", "star") and self._maps.maps(b.id).day}
        bodies = body_instances(view.bodies, cam, view.sun_position_m, 0.5 * s.min_body_px * pix, mapped)
        marker_px = s.marker_px * s.pixel_scale
        markers = marker_rows(view.markers, cam, marker_px)
        extra = debug_markers(view.debug, cam, marker_px * 1.2)
        lines = trail_segments(view.trails, cam, s.line_alpha)
        dbg = debug_segments(view.debug, cam)
        return _Rows(bodies, sprite_rows(view.sprites, view.bodies, cam, pix),
                     galaxy_rows(view.galaxies, cam, view.sun_position_m, pix),
                     np.concatenate([markers, extra]) if len(extra) else markers,
                     np.concatenate([lines, dbg]) if len(dbg) else lines)

    def _upload(self, view: FrameView, cam: np.ndarray) -> None:
        staged, self._staged = self._staged, None
        frame_rows = staged[1] if staged is not None and staged[0] is view else self._rows(view, cam)
        small, large, rings, textured = frame_rows.bodies
        self._bodies.upload(small, large, rings)
        self._bodies.upload_textured(textured)
        ringed = [b for b in view.bodies if b.rings_m is not None]
        ring_map = self._maps.maps(ringed[0].id).rings if ringed else None
        self._ring_tex = self._maps.texture(ring_map, "RGBA")
        if self._ring_tex is not None:
            rings_m = ringed[0].rings_m
            assert ring_map is not None and rings_m is not None    # a ring texture comes from a ringed body's map
            set_uniform(self._bodies.ring_prog, "u_ring_tex_span", ring_texture_span(ring_map, *rings_m))
        far, glow = frame_rows.sprites
        self._sprites.upload("far", far)
        self._sprites.upload("glow", glow)
        self._galaxies.upload(*frame_rows.galaxies)
        self._markers.upload(frame_rows.markers)
        self._lines.upload(frame_rows.lines)
        self._draw_stars = bool(view.stars)
        if self._draw_stars:
            rows, changed = self._star_rows.rows(cam, np.asarray(view.sun_position_m, float))
            if changed:
                self._stars.upload(rows)

    def _draw_scene(self, fbo: Any, world_to_eye: np.ndarray, focal: tuple[float, float],
                    size_scale: float) -> None:
        import moderngl

        ctx = self.ctx
        m = _mat3(world_to_eye)
        for prog in (*self._bodies.programs(), *self._layer_programs):
            prog["u_world_to_eye"].value = m
            prog["u_focal"].value = (float(focal[0]), float(focal[1]))
        fbo.use()
        fbo.clear(0.0, 0.0, 0.0, 1.0, depth=1.0)
        ps = self.settings.pixel_scale
        # Background: stars and far sprites, no depth.
        ctx.disable(moderngl.DEPTH_TEST)
        ctx.enable(moderngl.BLEND)
        if self._draw_stars:
            ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE
            self._stars.draw(size_scale * ps)
        ctx.blend_func = moderngl.ONE, moderngl.ONE
        self._galaxies.draw()
        self._sprites.draw("far")
        # Opaque bodies with per-pixel depth, then rings.
        ctx.disable(moderngl.BLEND)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.depth_func = "<"
        fbo.depth_mask = True
        self._bodies.draw_bodies(self._bind_maps)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        ring_prog = self._bodies.ring_prog
        set_uniform(ring_prog, "u_ring_textured", int(self._ring_tex is not None))
        if self._ring_tex is not None:
            self._ring_tex.use(4)
            set_uniform(ring_prog, "u_ring_tex", 4)
        self._bodies.draw_rings()
        # Lines and markers, depth-tested but not writing depth.
        fbo.depth_mask = False
        self._lines.draw()
        self._markers.draw(size_scale, MARKER_DEPTH_BIAS)
        ctx.blend_func = moderngl.ONE, moderngl.ONE
        self._sprites.draw("glow")
        fbo.depth_mask = True
        ctx.disable(moderngl.BLEND)
        ctx.disable(moderngl.DEPTH_TEST)

    def _bind_maps(self, prog: Any, body_id: str) -> None:
        """Bind a mapped body's day, night and cloud textures (units 1-3) and set its flags."""
        maps = self._maps.maps(body_id)
        day = self._maps.texture(maps.day, "RGB")
        night = self._maps.texture(maps.night, "RGB")
        clouds = self._maps.texture(maps.clouds, "L")
        set_uniform(prog, "u_textured", int(day is not None))
        for unit, name, flag, tex in ((1, "u_day", None, day), (2, "u_night", "u_has_night", night),
                                      (3, "u_clouds", "u_has_clouds", clouds)):
            if tex is not None:
                tex.use(unit)
                set_uniform(prog, name, unit)
            if flag is not None:
                set_uniform(prog, flag, int(tex is not None))

    def _resample(self, fade: float, into: tuple[Any, tuple[int, int, int, int]] | None = None) -> None:
        import moderngl

        if into is None:
            target, (x, y, w, h), ydir = self._out_fbo, (0, 0, *self.settings.output_size), 1.0
        else:
            (target, (x, y, w, h)), ydir = into, -1.0
        target.use()
        target.clear(0.0, 0.0, 0.0, 1.0)
        self.ctx.viewport = (x, y, w, h)
        self.ctx.disable(moderngl.DEPTH_TEST | moderngl.BLEND)
        self._cube.texture.use(0)
        set_uniform(self._final, "u_origin", (float(x), float(y + h) if ydir < 0 else 0.0))
        set_uniform(self._final, "u_ydir", ydir)
        self._final["u_fade"].value = fade
        self._final_vao.render(self._final_mode, vertices=self._final_vertices)

    def _blend_fade(self, fade: float) -> None:
        import moderngl

        ctx = self.ctx
        self._out_fbo.use()
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self._fade_prog["u_fade"].value = fade
        self._fade_vao.render(moderngl.TRIANGLE_STRIP, vertices=4)
        ctx.disable(moderngl.BLEND)

    # -- life cycle -----------------------------------------------------------------------------

    def release(self) -> None:
        """Free GL objects, and the context if this renderer made it (safe to call twice)."""
        if self._ready:
            self.ctx.__enter__()
            self._bodies.release()
            self._stars.release()
            self._markers.release()
            self._lines.release()
            self._sprites.release()
            self._galaxies.release()
            self._maps.release()
            if self._cube is not None:
                self._cube.release()
                self._final_vao.release()
                self._final_buf.release()
                self._final.release()
            else:
                self._fade_vao.release()
                self._fade_prog.release()
            self._out_fbo.release()
            self._quad.release()
            self._ready = False
        if self._own_ctx and self._ctx is not None:
            self._ctx.release()
            self._ctx = None

    def __enter__(self) -> Renderer:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.release()
