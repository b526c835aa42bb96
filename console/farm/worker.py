"""The worker side: one GL context and one scene per worker process, and the frame-range task.

:class:`FarmPlugin` (a dask WorkerPlugin, registered by the client) holds the per-process state:
the :class:`Renderer` (its own EGL/OSMesa context) for the job's settings and the scene for the
job's time, made on the first task and kept for every later one. :func:`render_range` is the
task: a pure function of the job, the shipped timeline and its frames, returning small results
(frame numbers, checksums), so Dask may run it again anywhere after a fault.

A frame is encoded on a second thread while the next one is drawn; at most one frame is being
encoded, so a worker holds two output images and one encoded file at a time whatever the length
of the range (at 8192 px an image is 192 MiB).
"""

from __future__ import annotations

import hashlib
import os
import resource
import threading
import time
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

from distributed.diagnostics.plugin import WorkerPlugin

from domepilot.console.farm import manifest
from domepilot.console.farm.job import FrameSpec, RenderJob, renderer_version
from domepilot.engine.errors import RenderError
from domepilot.engine.render import FrameView, Renderer
from domepilot.engine.render._encoder import encoded_bytes
from domepilot.engine.scene import Scene

PLUGIN_NAME = "domepilot-farm"


class _ProcessState:
    """The renderer and scene of this process, for the last job seen (one job at a time)."""

    def __init__(self) -> None:
        self.lock = threading.Lock()     # one GL context: one task draws at a time
        self.key: tuple | None = None
        self.renderer: Any = None
        self.scene: Any = None
        self.gl_renderer = ""
        self.setups = 0                  # how often a context and scene were made (tests read it)

    def for_job(self, job: RenderJob) -> tuple[Any, Any]:
        key = (job.settings, str(job.scene_at))
        if key != self.key:
            self.release()
            renderer = Renderer(job.settings)
            check_gl_limits(renderer)
            self.renderer, self.scene, self.key = renderer, Scene.default(at=job.scene_at), key
            self.gl_renderer = renderer.gl_renderer
            self.setups += 1
        return self.renderer, self.scene

    def release(self) -> None:
        if self.renderer is not None:
            self.renderer.release()
        self.renderer = self.scene = self.key = None


def check_gl_limits(renderer: Any) -> None:
    """Raise RenderError when the cube faces or the output image exceed this GL's limits.

    llvmpipe and current GPUs allow 16384 px (and more), twice what an 8192 px domemaster needs
    (faces of 4176 px), so the check names the limit instead of drawing in tiles.
    """
    s = renderer.settings
    info = renderer.ctx.info
    max_rb = int(info.get("GL_MAX_RENDERBUFFER_SIZE", 0) or 0)
    max_cube = int(info.get("GL_MAX_CUBE_MAP_TEXTURE_SIZE", 0) or 0)
    max_vp = min(info.get("GL_MAX_VIEWPORT_DIMS", (0, 0)) or (0, 0))
    width, height = s.output_size
    if max_rb and max(width, height) > min(max_rb, max_vp or max_rb):
        raise RenderError(f"{width}x{height} px is larger than this OpenGL's largest framebuffer "
                          f"({min(max_rb, max_vp or max_rb)} px, {renderer.gl_renderer})")
    if s.projection != "perspective" and max_cube and s.face_px > max_cube:
        raise RenderError(f"cube faces of {s.face_px} px are larger than this OpenGL allows "
                          f"({max_cube} px, {renderer.gl_renderer}); lower cube_quality or the size")


class FarmPlugin(WorkerPlugin):
    """Per-process render state on a Dask worker (released when the worker closes)."""

    name = PLUGIN_NAME
    state: _ProcessState          # made in setup, on the worker (a lock does not pickle)

    def setup(self, worker: Any) -> None:
        self.state = _ProcessState()

    def teardown(self, worker: Any) -> None:
        self.state.release()


_FALLBACK = _ProcessState()   # a worker without the plugin (a task run by hand) still works


def _state() -> _ProcessState:
    try:
        from distributed import get_worker

        plugin = get_worker().plugins.get(PLUGIN_NAME)
    except ValueError:           # not inside a worker
        plugin = None
    state = getattr(plugin, "state", None) if isinstance(plugin, FarmPlugin) else None
    return state if state is not None else _FALLBACK


def peak_rss_bytes() -> int:
    """Peak resident memory of this process so far (bytes; Linux reports KiB)."""
    return int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss) * 1024


def render_range(job: RenderJob, timeline: tuple[FrameSpec, ...], frames: tuple[int, ...]) -> dict:
    """Render ``frames`` of ``timeline`` into ``job.out_dir``; returns what was done.

    ``{"frames": [{"frame", "file", "sha256", "bytes", ...}], "rendered": n, "reused": n,
    "render_s": s, "peak_rss_bytes": n, "pid": n, "setups": n}``. Frames that a killed attempt
    at this range finished (a valid record) are taken as they are (``reused``).
    """
    if job.renderer_version != renderer_version():
        raise RenderError(f"worker pid {os.getpid()} has renderer {renderer_version()}, the client "
                          f"{job.renderer_version}: install the same domepilot on every machine")
    out_dir = Path(job.out_dir)
    (out_dir / manifest.RECORD_DIR).mkdir(parents=True, exist_ok=True)
    state = _state()
    results: list[dict] = []
    rendered = reused = 0
    with state.lock:
        renderer, scene = state.for_job(job)
        width, height = job.settings.output_size
        import numpy as np

        buffers = [np.empty((height, width, 3), np.uint8) for _ in range(2)]
        pending: Future | None = None

        def store(index: int, img: np.ndarray) -> dict:
            data = encoded_bytes(job.fmt, height, width, img.data.cast("B"))
            name = manifest.frame_file(index, job.fmt)
            manifest.atomic_write(out_dir / name, data)
            record = {"frame": index, "file": name, "sha256": hashlib.sha256(data).hexdigest(),
                      "bytes": len(data), "job": job.job_key, "renderer": job.renderer_version,
                      "gl_renderer": state.gl_renderer, "pid": os.getpid()}
            manifest.write_record(out_dir, record)
            return record

        t0 = time.perf_counter()
        with ThreadPoolExecutor(max_workers=1, thread_name_prefix="domepilot-encode") as encoder:
            for index in frames:
                done = manifest.load_record(out_dir, index, job.job_key, job.renderer_version)
                if done is not None:
                    results.append(done)
                    reused += 1
                    continue
                f = timeline[index]
                img = renderer.render(FrameView.from_scene(scene, f.pose, f.t_tdb_s, fade=f.fade),
                                      out=buffers[rendered % 2])
                if pending is not None:
                    results.append(pending.result())   # the other buffer is free again
                pending = encoder.submit(store, index, img)
                rendered += 1
            if pending is not None:
                results.append(pending.result())
        render_s = time.perf_counter() - t0
    return {"frames": results, "rendered": rendered, "reused": reused, "render_s": render_s,
            "peak_rss_bytes": peak_rss_bytes(), "pid": os.getpid(), "setups": state.setups}
