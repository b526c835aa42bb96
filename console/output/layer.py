"""The output layer: the one GL context, the renderer and every output of a run, one frame at a time.

``play``, ``demo``, ``render``, ``rehearse`` and ``exhibit`` hand their frames here. Where a
window is open the renderer lives in the window's OpenGL context and draws into a framebuffer
that is blitted into the window on the GPU; frames are read back to the CPU only when a folder,
mp4 or stream output is open. Without a window the renderer gets a headless EGL/OSMesa context
(engine.render.context).

Faults never end the run: an output that fails (window closed, display or GL context lost, disk
full, ffmpeg gone) is logged as an ``output`` event, closed, and reopened after a backoff
(0.5 s, 1 s, 2 s ... at most ``backoff_max_s``); the others go on meanwhile (an mp4 recording
keeps recording while the window is down: the renderer moves to a headless context). The
first frame after a reopen is the frame of that instant, drawn fresh: nothing stale is shown.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from domepilot.console.errors import OutputError
from domepilot.console.output import xlink
from domepilot.console.output.quality import QualityGovernor
from domepilot.console.output.sinks import open_sink
from domepilot.console.output.spec import OutputSpec
from domepilot.console.output.still import StillTexture
from domepilot.console.output.window import LiveWindow
from domepilot.engine.render import FrameView, Renderer
from domepilot.engine.render.output import run_frames


@dataclass
class _Slot:
    """One output and its fault state."""

    spec: OutputSpec
    part: Any = None               # LiveWindow or a sink; None while down
    retry_at_s: float | None = None
    delay_s: float = 0.0
    faults: int = 0
    attempts: int = 0
    opened_at_s: float = 0.0

#: An output that has worked this long after a reopen starts its next backoff from the beginning.
HEALTHY_S = 30.0

#: ``draw`` drew the frame straight into the window's framebuffer: ``present`` swaps it.
_IN_WINDOW = object()
#: ``RunnerOutput.draw`` without a prepared view: it computes the view itself.
_UNPREPARED = object()


class OutputLayer:
    """Every output of a run. ``settings``: engine.render.RenderSettings of the frames.

    ``open()`` opens them all (a failure here raises: the operator sees it before the show);
    then ``draw(index, view)`` + ``present()`` per frame (``show`` does both), ``close()``.
    ``events`` (an EventLog) gets ``output`` events; ``clock`` is the monotonic clock of the log.
    """

    def __init__(self, specs: Sequence[OutputSpec], settings: Any, *, fps: float,
                 events: Any = None, clock: Callable[[], float] = time.monotonic,
                 title: str = "domepilot", vsync: bool = True, folder_format: str = "png",
                 workers: int = 2, first_index: int = 0, backoff_initial_s: float = 0.5,
                 backoff_max_s: float = 10.0, window_factory: Callable[..., Any] | None = None,
                 strict: bool = False, adaptive_quality: bool = True) -> None:
        self.settings = settings
        self.fps = float(fps)
        self.events = events
        self.clock = clock
        self.title = title
        self.vsync = vsync
        self.folder_format = folder_format
        self.workers = workers
        self.first_index = first_index
        self.backoff_initial_s = backoff_initial_s
        self.backoff_max_s = backoff_max_s
        self._window_factory = window_factory
        self.strict = strict            # offline: a failing output ends the run (no reopen)
        self.discarded_videos: list[Any] = []
        self._slots = [_Slot(s) for s in specs]
        self._renderer: Any = None
        self._renderer_ctx: Any = None       # the window's context it lives in, None = headless
        self._drawn: Any = None              # what draw() left for present(): fbo, None = black
        self._drawn_ctx: Any = None          # the context that fbo lives in
        self._still: Any = None              # output.still.StillTexture, for still pictures
        self._index = 0
        self._image: np.ndarray | None = None
        self._have_image = False
        self.frames = 0
        self.gl_renderer = ""
        self.opened = False
        # Adaptive quality (console/output/quality.py) only where the window is the only output:
        # files and streams keep the frames of `render`. A pacer feeds it (real time only).
        self.quality: Any = None
        if (adaptive_quality and not strict and specs
                and all(s.kind == "window" for s in specs)):
            self.quality = QualityGovernor(self.fps, on_change=self._quality_changed)

    # -- set-up ---------------------------------------------------------------------------------

    @property
    def image_px(self) -> tuple[int, int]:
        """(width, height) of the frames in pixels."""
        return self.settings.output_size

    @property
    def window(self) -> Any:
        """The open LiveWindow, or None."""
        for slot in self._slots:
            if slot.spec.kind == "window" and slot.part is not None:
                return slot.part
        return None

    @property
    def labels(self) -> list[str]:
        return [s.spec.label for s in self._slots]

    @property
    def down(self) -> list[str]:
        """The labels of the outputs closed after a fault, waiting for their reopen (a window
        lost with its X server until it comes back)."""
        return [s.spec.label for s in self._slots if s.part is None and s.retry_at_s is not None]

    def open(self) -> OutputLayer:
        """Open every output; raises OutputError (or the spec's error) when one cannot open."""
        try:
            for slot in self._slots:
                self._open_slot(slot, first=True)
        except BaseException:
            self.close(complete=False)
            raise
        self.opened = True
        return self

    def _open_slot(self, slot: _Slot, first: bool = False) -> None:
        spec = slot.spec
        if spec.kind == "window":
            if self._window_factory is not None:
                window = self._window_factory(spec, title=self.title, vsync=self.vsync)
            else:
                window = LiveWindow(spec, title=self.title, vsync=self.vsync)
            window.open()
            slot.part = window
            self.gl_renderer = window.gl_renderer
            self._log("opened" if first else "reopened", spec, gl_renderer=window.gl_renderer,
                      window_px=list(window.size_px), image_px=list(self.image_px),
                      screen_px=list(window.screen_px) if window.screen_px else None,
                      vsync=window.vsync, readback=self._sinks_wanted())
            note = getattr(window, "x_note", None)
            if first and note:
                # The operator hears it before the show, not when the X server dies.
                self._log("warning", spec, reason=f"the X server going away would end this "
                          f"process: {note}")
            unwatched = getattr(window, "screens_note", None)
            if first and unwatched:
                self._log("warning", spec, reason=f"a screen turned off under the window would "
                          f"go unnoticed: {unwatched}")
        else:
            slot.part = open_sink(spec, fps=self.fps, size_px=self.image_px, fmt=self.folder_format,
                                  workers=self.workers, first_index=self.first_index if first else self._index,
                                  attempt=slot.attempts)
            self._log("opened" if first else "reopened", spec, where=str(slot.part.where),
                      image_px=list(self.image_px))
        slot.attempts += 1
        slot.retry_at_s = None
        slot.opened_at_s = self.clock()

    def _sinks_wanted(self) -> bool:
        return any(s.spec.kind != "window" for s in self._slots)

    # -- faults ---------------------------------------------------------------------------------

    def _fault(self, slot: _Slot, exc: BaseException) -> None:
        """``slot``'s output failed: log it, close it, schedule a reopen (``strict``: raise)."""
        if self.strict:
            raise exc if isinstance(exc, Exception) else OutputError(str(exc))
        now = self.clock()
        slot.faults += 1
        if now - slot.opened_at_s >= HEALTHY_S:
            slot.delay_s = 0.0
        slot.delay_s = min(self.backoff_max_s, self.backoff_initial_s if slot.delay_s == 0
                           else slot.delay_s * 2.0)
        slot.retry_at_s = now + slot.delay_s
        part, slot.part = slot.part, None
        if slot.spec.kind == "window":
            if self._renderer_ctx is not None:
                # Its GL objects died with the window's context: drop them, never touch them.
                self._abandon_renderer()
            if self._still is not None:
                self._still.forget()
        self._log("lost", slot.spec, reason=str(exc), retry_in_s=round(slot.delay_s, 3))
        try:
            if part is not None:
                part.close(**({} if slot.spec.kind == "window" else {"complete": True}))
        except Exception as close_exc:  # noqa: BLE001 - it is already gone; say so and go on
            self._log("close_failed", slot.spec, reason=str(close_exc))

    def _log_x_errors(self) -> None:
        """The X protocol errors survived since the last frame (console.output.xlink), logged
        against the window's output: once a frame, so that they are seen when they happen,
        also while the window is up and well (a few microseconds where there are none)."""
        errors = xlink.take_errors()
        slot = next((s for s in self._slots if s.spec.kind == "window"), None) if errors else None
        if slot is not None:
            self._log("warning", slot.spec, reason=f"{len(errors)} X protocol error(s) survived "
                      f"(the request failed, the show went on): {'; '.join(errors[:5])}")

    def _retry(self) -> None:
        now = self.clock()
        for slot in self._slots:
            if slot.part is None and slot.retry_at_s is not None and now >= slot.retry_at_s:
                if slot.spec.kind == "window" and self._renderer is not None and self._renderer_ctx is None:
                    # The headless stand-in goes first: its EGL context is released while no
                    # window context is current on this thread (EGL and GLX share the thread's
                    # one current context under libglvnd).
                    self._release_renderer()
                try:
                    self._open_slot(slot)
                except Exception as exc:  # noqa: BLE001 - any failure: try again later
                    slot.delay_s = min(self.backoff_max_s, max(slot.delay_s * 2.0, self.backoff_initial_s))
                    slot.retry_at_s = now + slot.delay_s
                    self._log("reopen_failed", slot.spec, reason=str(exc),
                              retry_in_s=round(slot.delay_s, 3))

    def _quality_changed(self, quality: float, previous: float, reason: str, busy_ms: float) -> None:
        slot = next((s for s in self._slots if s.spec.kind == "window"), None)
        if slot is not None:
            # The reason carries the level: play prints it and the operator's panel shows it.
            self._log("quality", slot.spec, quality=quality, previous=previous,
                      reason=f"quality {previous:g} -> {quality:g} ({reason})",
                      busy_ms=round(busy_ms, 2), face_px=self._face_px_at(quality))

    def _face_px_at(self, quality: float) -> int:
        probe = Renderer(self.settings)     # no GL: only the face size arithmetic
        probe._quality = quality
        return int(probe.face_px)

    def _log(self, status: str, spec: OutputSpec, **fields: Any) -> None:
        if self.events is not None:
            self.events.write("output", self.clock(), output=spec.label, status=status, **fields)

    # -- the renderer ---------------------------------------------------------------------------

    def _abandon_renderer(self) -> None:
        renderer, self._renderer, self._renderer_ctx = self._renderer, None, None
        if renderer is not None:
            renderer._ready = False     # its objects belong to a dead context
            renderer._ctx = None

    def _release_renderer(self) -> None:
        renderer, self._renderer, self._renderer_ctx = self._renderer, None, None
        if renderer is not None:
            renderer.release()

    def _renderer_for_now(self) -> Any:
        """The renderer in the window's context when a window is up, else a headless one when
        a sink is up, else None (nothing needs pixels)."""
        window = self.window
        if window is not None:
            if self._renderer is None or self._renderer_ctx is not window.ctx:
                self._release_renderer()
                self._renderer = Renderer(self.settings, ctx=window.ctx)
                self._renderer_ctx = window.ctx
            return self._renderer
        if any(s.part is not None for s in self._slots if s.spec.kind != "window"):
            if self._renderer is None or self._renderer_ctx is not None:
                self._abandon_renderer() if self._renderer_ctx is not None else self._release_renderer()
                self._renderer = Renderer(self.settings)
                self.gl_renderer = self.gl_renderer or self._renderer.gl_renderer
            return self._renderer
        return None

    # -- frames ---------------------------------------------------------------------------------

    def draw(self, index: int, view: Any) -> None:
        """Draw frame ``index`` (an engine.render.FrameView; None = black; or a still picture,
        an (H, W, 3) uint8 array of the frame's size) for the outputs, without showing it yet
        (``present`` does). Reopens outputs whose backoff has passed."""
        self._retry()
        window = self.window
        if window is not None:
            slot = self._slot_of(window)
            try:
                window.poll()
            except OutputError as exc:
                self._fault(slot, exc)
        self._log_x_errors()
        self._index = index
        self._drawn = self._drawn_ctx = None
        self._have_image = False
        if isinstance(view, np.ndarray):
            self._draw_still(view)
            return
        if view is None or getattr(view, "fade", 0.0) >= 1.0:
            return                                    # black: nothing to draw
        renderer = self._renderer_for_now()
        if renderer is None:
            return
        try:
            if self.quality is not None and renderer.quality != self.quality.quality:
                renderer.set_quality(self.quality.quality)
            origin = self._window_origin(renderer)
            if origin is not None:
                # Straight into the window's framebuffer: no copy (present() only swaps).
                renderer.draw_into(view, self._renderer_ctx.screen, origin)
                self._drawn, self._drawn_ctx = _IN_WINDOW, self._renderer_ctx
                # Start the rasterising now: a software rasteriser would otherwise begin only
                # at the swap, with the CPU idle while the loop prepares the next frame.
                renderer.flush()
                return
            self._drawn = renderer.draw(view)
            self._drawn_ctx = self._renderer_ctx
        except Exception as exc:  # noqa: BLE001 - a GL failure is a fault of the output, not the show
            if self.strict:
                raise
            window = self.window
            if window is not None and self._renderer_ctx is window.ctx:
                self._fault(self._slot_of(window), OutputError(f"drawing failed: {exc}"))
            else:
                self._release_failed_headless(exc)
            return
        if any(s.part is not None for s in self._slots if s.spec.kind != "window"):
            w, h = self.image_px
            if self._image is None:
                self._image = np.empty((h, w, 3), np.uint8)
            renderer.read(self._image)
            self._have_image = True

    def stage(self, view: Any) -> None:
        """Let the renderer work out on the CPU what drawing ``view`` will upload, ahead of
        :meth:`draw` (engine.render.Renderer.stage); nothing where no renderer is up yet."""
        renderer = self._renderer
        if renderer is None or not isinstance(view, FrameView):
            return
        try:
            renderer.stage(view)
        except Exception:  # noqa: BLE001 - the draw works it out again and reports what fails
            if self.strict:
                raise

    def _draw_still(self, image: np.ndarray) -> None:
        """A still picture: into a texture in the window's context, and as the frame of the
        file and stream outputs."""
        w, h = self.image_px
        if image.shape != (h, w, 3):
            raise OutputError(f"a still picture must be {w} x {h} px (RGB), got {image.shape}")
        window = self.window
        if window is not None:
            self._still = self._still or StillTexture()
            try:
                self._drawn = self._still.fbo_for(window.ctx, image)
                self._drawn_ctx = window.ctx
            except Exception as exc:  # noqa: BLE001 - a GL failure is the window's fault
                if self.strict:
                    raise
                self._fault(self._slot_of(window), OutputError(f"drawing the still failed: {exc}"))
        if any(s.part is not None for s in self._slots if s.spec.kind != "window"):
            if self._image is None:
                self._image = np.empty((h, w, 3), np.uint8)
            self._image[...] = image
            self._have_image = True

    def _window_origin(self, renderer: Any) -> tuple[int, int] | None:
        """Where the frame goes when it can be drawn straight into the window (its renderer
        lives there, no file or stream wants it read back, the window shows it pixel for
        pixel, a cube-map projection), else None."""
        window = self.window
        if (window is None or self._renderer_ctx is not window.ctx or not renderer.draws_into_windows
                or any(s.part is not None for s in self._slots if s.spec.kind != "window")):
            return None
        draw_origin = getattr(window, "draw_origin", None)   # a test's stand-in window may lack it
        return None if draw_origin is None else draw_origin(self.image_px)

    def _release_failed_headless(self, exc: BaseException) -> None:
        self._abandon_renderer()
        if self.events is not None:
            self.events.write("output", self.clock(), output="renderer", status="lost", reason=str(exc))

    def present(self) -> None:
        """Show what ``draw`` drew: swap the window (waits for vsync where there is one) and hand
        the frame to the file and stream outputs."""
        for slot in self._slots:
            if slot.part is None:
                continue
            try:
                if slot.spec.kind == "window":
                    if self._drawn is _IN_WINDOW and self._drawn_ctx is slot.part.ctx:
                        slot.part.swap()
                    else:
                        fbo = self._drawn if self._drawn_ctx is slot.part.ctx else None
                        slot.part.present(fbo, self.image_px)
                else:
                    slot.part.write(self._index, self._frame_image())
            except Exception as exc:  # noqa: BLE001 - any output failure: log, close, reopen later
                self._fault(slot, exc)
        self.frames += 1

    @property
    def last_image(self) -> np.ndarray | None:
        """The frame of the last ``draw`` as read back for the file outputs ((H, W, 3) uint8,
        the layer's own buffer: copy it to keep it), or None where nothing was read back."""
        return self._image if self._have_image else None

    def _frame_image(self) -> np.ndarray:
        if self._have_image and self._image is not None:
            return self._image
        w, h = self.image_px
        if self._image is None:
            self._image = np.empty((h, w, 3), np.uint8)
        self._image[...] = 0      # a black frame (blackout, full fade, nothing drawable)
        return self._image

    def show(self, index: int, view: Any) -> None:
        """``draw`` and ``present`` at once (offline use, no pacing between them)."""
        self.draw(index, view)
        self.present()

    def show_sequence(self, view_for_index: Callable[[int], Any], frames: Sequence[int], *,
                      progress: bool = True, label: str = "rendering") -> int:
        """Show ``view_for_index(i)`` for each frame index (offline); a rich progress bar on
        stderr when ``progress``. Returns the number of frames shown."""
        return run_frames(frames, lambda i: self.show(i, view_for_index(i)), progress, label)

    def finish_drawing(self) -> None:
        """Without vsync, wait until the frame ``draw`` drew into the window is rasterised
        (glFinish): the pacer then counts that time as the frame's work, and the swap it
        starts ahead of the frame's instant is only the copy. With vsync, or where the frame is
        read back anyway, nothing: the swap (or the read) waits itself."""
        window = self.window
        if (window is None or window.vsync or self._drawn is None or self._have_image
                or self._drawn_ctx is not window.ctx):
            return
        try:
            with window.ctx:
                window.ctx.finish()
        except Exception as exc:  # noqa: BLE001 - a lost context is the window's fault
            if self.strict:
                raise
            self._fault(self._slot_of(window), OutputError(f"finishing the frame failed: {exc}"))

    def grab_screen(self, path: str) -> bool:
        """Save the X screen under the window (False where no window is up)."""
        window = self.window
        if window is None:
            return False
        try:
            window.grab_screen(path)
        except Exception as exc:  # noqa: BLE001 - the X server may have just gone: the show goes on
            if self.events is not None:
                self.events.write("output", self.clock(), output="screenshot", status="failed",
                                  reason=str(exc))
        return True

    def _slot_of(self, part: Any) -> _Slot:
        return next(s for s in self._slots if s.part is part)

    # -- life cycle -----------------------------------------------------------------------------

    def close(self, complete: bool = True) -> None:
        """Close every output (mp4 files get their final name when ``complete``), the renderer and
        the window. Safe to call twice; errors closing a file are raised after all are closed."""
        errors: list[str] = []
        for slot in self._slots:
            if slot.part is not None and slot.spec.kind != "window":
                part, slot.part = slot.part, None
                try:
                    part.close(complete=complete)
                    discarded = getattr(getattr(part, "writer", None), "discarded_video", None)
                    if discarded is not None:
                        self.discarded_videos.append(discarded)
                except Exception as exc:  # noqa: BLE001 - close the others first
                    errors.append(f"{slot.spec.label}: {exc}")
        self._release_renderer()
        if self._still is not None:
            self._still.release()
        for slot in self._slots:
            if slot.part is not None:
                part, slot.part = slot.part, None
                part.close()
        if errors:
            raise OutputError("; ".join(errors))

    def __enter__(self) -> OutputLayer:
        return self.open() if not self.opened else self

    def __exit__(self, exc_type: Any, *exc: Any) -> None:
        self.close(complete=exc_type is None)


def frame_view(scene: Any, frame: Any) -> Any:
    """The engine.render.FrameView of a runner frame (None for a black one)."""
    if frame is None or frame.pose is None or frame.fade >= 1.0:
        return None
    return FrameView.from_scene(scene, frame.pose, frame.t_tdb_s, fade=frame.fade)


class RunnerOutput:
    """Runner frames (console.runner.Frame) of one ``scene`` onto a layer, for
    console.playback.play_loop. ``captures``: frame index -> PNG path of the X screen to save
    right after that frame is shown (tests, README pictures)."""

    def __init__(self, layer: OutputLayer, scene: Any, captures: dict[int, str] | None = None) -> None:
        self.layer = layer
        self.scene = scene
        self.captures = dict(captures or {})
        self._index = 0

    @property
    def vsync(self) -> bool:
        window = self.layer.window
        return bool(window is not None and window.vsync)

    @property
    def quality(self) -> Any:
        """The layer's adaptive-quality governor (None where it has none), for the pacer."""
        return self.layer.quality

    def prepare(self, frame: Any) -> Any:
        """The view of ``frame`` and what the renderer will upload of it (CPU only, no GL: a
        loop may compute it while the frame before is still being rasterised)."""
        view = frame_view(self.scene, frame)
        if view is not None:
            self.layer.stage(view)
        return view

    def draw(self, index: int, frame: Any, view: Any = _UNPREPARED) -> None:
        """Draw runner frame ``index``; ``view``: the view :meth:`prepare` made of it, if made."""
        self._index = index
        self.layer.draw(index, frame_view(self.scene, frame) if view is _UNPREPARED else view)

    def finish_drawing(self) -> None:
        self.layer.finish_drawing()

    def present(self) -> None:
        self.layer.present()
        path = self.captures.pop(self._index, None)
        if path is not None and not self.layer.grab_screen(path):
            if self.layer.events is not None:
                self.layer.events.write("output", self.layer.clock(), output="screenshot",
                                        status="skipped", reason=f"no window up at frame {self._index}")
