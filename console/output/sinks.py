"""Outputs that need the frame on the CPU: numbered frames, an mp4 recording, a network stream.

Folders and mp4 files go through engine.render.FrameWriter (encoder processes, ffmpeg for mp4).
A stream is an ffmpeg process (the binary imageio-ffmpeg ships) reading raw RGB frames on its
stdin and sending H.264 in MPEG-TS (FLV for rtmp) to the URL. The stream is live: a writer
thread feeds ffmpeg and, when ffmpeg falls behind, the newest frame replaces the queued one
(a frame dropped, counted) instead of the show loop waiting.
"""

from __future__ import annotations

import queue
import subprocess
import threading
from pathlib import Path
from typing import Any

import numpy as np

from domepilot.console.errors import OutputError
from domepilot.console.output.spec import OutputSpec
from domepilot.engine.optional import import_optional
from domepilot.engine.render import FrameWriter


class FileSink:
    """A folder of numbered frames or an mp4 file (``spec.kind`` folder or video).

    ``attempt`` > 0 (reopened after a fault) records to ``NAME-2.mp4``, ``NAME-3.mp4``, ...: the
    recording made before the fault is kept as it was written.
    """

    def __init__(self, spec: OutputSpec, *, fps: float, fmt: str = "png", workers: int = 2,
                 first_index: int = 0, attempt: int = 0) -> None:
        self.spec, self.label = spec, spec.label
        path = Path(spec.path or ".")
        if spec.kind == "video":
            name = path.stem if attempt == 0 else f"{path.stem}-{attempt + 1}"
            self.writer = FrameWriter(path.parent if str(path.parent) else ".", fmt="mp4", fps=fps,
                                      name=name, first_index=first_index)
            self.where = self.writer.video_path
        else:
            self.writer = FrameWriter(path, fmt=fmt, fps=fps, workers=workers, first_index=first_index)
            self.where = path
        self._next: int | None = None

    def write(self, index: int, img: np.ndarray) -> None:
        if self.spec.kind == "video":
            # An mp4 takes frames in order, one after the other: its own count, not the show's
            # (frames the show dropped are not holes in the video).
            index = self.writer.written + self.writer.first_index
        self.writer.write(index, img)

    def close(self, complete: bool = True) -> None:
        self.writer.close(complete=complete)


class StreamSink:
    """H.264 frames pushed to ``spec.url`` by ffmpeg. ``dropped`` counts frames ffmpeg had no
    time for."""

    def __init__(self, spec: OutputSpec, *, fps: float, size_px: tuple[int, int]) -> None:
        ffmpeg = import_optional("imageio_ffmpeg", "live", "stream output").get_ffmpeg_exe()
        self.spec, self.label, self.where = spec, spec.label, spec.url
        w, h = size_px
        if w % 2 or h % 2:
            raise OutputError(f"--output {spec.text}: H.264 needs even frame sizes, got {w}x{h}")
        self.size_px = (w, h)
        gop = max(1, round(fps))
        cmd = [ffmpeg, "-hide_banner", "-loglevel", "error", "-f", "rawvideo", "-pix_fmt", "rgb24",
               "-s", f"{w}x{h}", "-r", f"{fps:g}", "-i", "-",
               "-c:v", "libx264", "-preset", "ultrafast", "-tune", "zerolatency",
               "-pix_fmt", "yuv420p", "-g", str(gop), "-bf", "0",
               "-f", spec.container, spec.url]
        try:
            self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stderr=subprocess.PIPE)
        except OSError as exc:
            raise OutputError(f"--output {spec.text}: cannot start ffmpeg: {exc}") from exc
        self.dropped = 0
        self.sent = 0
        self._queue: queue.Queue[bytes | None] = queue.Queue(maxsize=1)
        self._error: str | None = None
        self._thread = threading.Thread(target=self._feed, name="stream-output", daemon=True)
        self._thread.start()

    def _feed(self) -> None:
        pipe = self.proc.stdin
        assert pipe is not None          # opened with stdin=PIPE
        while True:
            data = self._queue.get()
            if data is None:
                return
            try:
                pipe.write(data)
                pipe.flush()
                self.sent += 1
            except (OSError, ValueError) as exc:
                self._error = f"ffmpeg stopped taking frames ({exc})"
                return

    def write(self, index: int, img: np.ndarray) -> None:
        if self._error is not None or self.proc.poll() is not None:
            why = self._error or f"ffmpeg exited with status {self.proc.returncode}"
            raise OutputError(f"{self.label}: {why}{self._stderr_tail()}")
        data = np.ascontiguousarray(img).tobytes()
        try:
            self._queue.put_nowait(data)
        except queue.Full:
            try:
                self._queue.get_nowait()      # the older frame goes: live video, not a backlog
                self.dropped += 1
            except queue.Empty:
                pass
            self._queue.put_nowait(data)

    def _stderr_tail(self) -> str:
        if self.proc.poll() is None or self.proc.stderr is None:
            return ""
        try:
            text = self.proc.stderr.read().decode("utf-8", "replace").strip()
        except (OSError, ValueError):
            return ""
        return f": {text.splitlines()[-1]}" if text else ""

    def close(self, complete: bool = True) -> None:
        """Send what is queued, end the stream (ffmpeg flushes and exits). Safe to call twice."""
        if self._thread.is_alive():
            try:
                self._queue.put(None, timeout=5.0)
            except queue.Full:
                pass
            self._thread.join(timeout=10.0)
        try:
            if self.proc.stdin and not self.proc.stdin.closed:
                self.proc.stdin.close()
        except OSError:
            pass
        try:
            self.proc.wait(timeout=10.0)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


def open_sink(spec: OutputSpec, *, fps: float, size_px: tuple[int, int], fmt: str = "png",
              workers: int = 2, first_index: int = 0, attempt: int = 0) -> Any:
    """The sink for a folder, video or stream spec."""
    if spec.kind == "stream":
        return StreamSink(spec, fps=fps, size_px=size_px)
    if spec.kind in ("folder", "video"):
        return FileSink(spec, fps=fps, fmt=fmt, workers=workers, first_index=first_index, attempt=attempt)
    raise OutputError(f"{spec.text}: not a file or stream output")
