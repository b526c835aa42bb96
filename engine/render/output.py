"""Frame output: PNG / JPEG / TGA sequences and mp4, encoded in parallel with rendering.

Image sequences are encoded by worker processes (plain subprocesses running
``engine.render._encoder``: no GL state is forked and nothing of ``__main__`` is re-imported)
while the renderer draws the next frames; at most two frames per worker are in flight, so memory
stays bounded. mp4 goes through the ffmpeg binary that imageio-ffmpeg ships: ffmpeg is its own
process, fed from a writer thread. File names carry the frame index (``frame_000123.png``), so a
range rendered on another machine (``frames="A:B"``) slots into the same sequence.
"""

from __future__ import annotations

import os
import queue
import subprocess
import sys
import threading
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

import numpy as np

from domepilot.engine.errors import RenderError, RenderSettingsError
from domepilot.engine.optional import import_optional

FORMATS = ("png", "jpg", "tga", "mp4")


def parse_frame_range(text: str | None, total: int) -> range:
    """Frames ``"A:B"`` (B exclusive, like Python slices; either side may be empty; negatives count
    from the end) out of ``total``. ``None`` = all. Raises RenderSettingsError naming the problem."""
    if text is None or text == "":
        return range(total)
    parts = str(text).split(":")
    if len(parts) != 2:
        raise RenderSettingsError(f"--frames {text!r}: expected A:B (e.g. 0:300, 300:, :-30)")
    try:
        a = int(parts[0]) if parts[0].strip() else 0
        b = int(parts[1]) if parts[1].strip() else total
    except ValueError:
        raise RenderSettingsError(f"--frames {text!r}: A and B must be integers") from None
    a = a + total if a < 0 else a
    b = b + total if b < 0 else b
    if not 0 <= a < b <= total:
        raise RenderSettingsError(f"--frames {text!r}: range {a}:{b} is empty or outside 0:{total}")
    return range(a, b)


def frame_name(index: int, fmt: str, prefix: str = "frame") -> str:
    """File name of frame ``index``: ``frame_000123.png``."""
    return f"{prefix}_{index:06d}.{fmt}"


class _Worker:
    """One encoder subprocess (``engine.render._encoder``) and its in-flight count."""

    def __init__(self) -> None:
        # Run by path, not with -m: importing the engine package would cost the worker a second.
        script = str(Path(__file__).resolve().parent / "_encoder.py")
        try:
            self.proc = subprocess.Popen([sys.executable, script],
                                         stdin=subprocess.PIPE, stdout=subprocess.PIPE)
        except OSError as exc:
            raise RenderError(f"cannot start a frame encoder process: {exc}") from exc
        stdin, stdout = self.proc.stdin, self.proc.stdout
        assert stdin is not None and stdout is not None      # opened with PIPE
        self._stdin: IO[bytes] = stdin
        self._stdout: IO[bytes] = stdout
        self.in_flight = 0

    def send(self, path: str, fmt: str, img: np.ndarray) -> None:
        h, w = img.shape[:2]
        data = np.ascontiguousarray(img).data.cast("B")
        try:
            self._stdin.write(f"{path}\t{fmt}\t{h}\t{w}\t{data.nbytes}\n".encode())
            self._stdin.write(data)
            self._stdin.flush()
        except OSError as exc:
            raise RenderError(f"frame encoder stopped while writing {path}: {exc}") from exc
        self.in_flight += 1

    def wait_one(self) -> None:
        line = self._stdout.readline().decode("utf-8", "replace").strip()
        self.in_flight -= 1
        if line != "ok":
            why = line[4:] if line.startswith("err ") else "the encoder process exited"
            raise RenderError(f"writing a frame failed: {why}")

    def close(self) -> None:
        try:
            while self.in_flight > 0:
                self.wait_one()
        finally:
            try:
                self._stdin.close()
            except OSError:
                pass
            self.proc.wait(timeout=60)


@dataclass(frozen=True)
class _Video:
    """An mp4 being written: imageio-ffmpeg's frame generator (started), the queue of frames
    (packed RGB bytes; None ends it) and the thread that feeds the generator from the queue."""

    encoder: Any
    frames: queue.Queue[bytes | None]
    thread: threading.Thread


class FrameWriter:
    """Writes frames to ``out_dir`` as ``fmt`` (png, jpg, tga, mp4) with ``workers`` encoders.

    ``write(index, img)`` takes an (H, W, 3) uint8 array (sent off before it returns, so the
    caller may reuse it). For mp4 the frames must come in order; the video is encoded to
    ``out_dir/NAME.partial.mp4`` and renamed to ``out_dir/NAME.mp4`` when it is complete, so an
    interrupted or failed render leaves no shorter video that looks whole (and an earlier
    ``NAME.mp4`` as it was); ``discarded_video`` then names the removed partial file. Use as a
    context manager; ``close()`` waits until every frame is on disk.
    """

    def __init__(self, out_dir: str | os.PathLike[str], fmt: str = "png", fps: float = 30.0,
                 workers: int = 2, first_index: int = 0, name: str = "frames",
                 prefix: str = "frame") -> None:
        fmt = fmt.lower().lstrip(".")
        fmt = "jpg" if fmt == "jpeg" else fmt
        if fmt not in FORMATS:
            raise RenderSettingsError(f"output format {fmt!r} is not one of {', '.join(FORMATS)}")
        if not fps > 0:
            raise RenderSettingsError(f"fps must be positive, got {fps!r}")
        self.out_dir = Path(out_dir)
        try:
            self.out_dir.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise RenderError(f"cannot create output folder {self.out_dir}: {exc}") from exc
        self.fmt, self.fps, self.workers = fmt, float(fps), max(1, int(workers))
        self.first_index, self.name, self.prefix = first_index, name, prefix
        self.written = 0
        self._workers: list[_Worker] = []
        self._turn = 0
        self._video: _Video | None = None
        self._video_error: BaseException | None = None
        self._next_video_index: int | None = None
        self._closed = False
        self.video_path = self.out_dir / f"{name}.mp4"
        self._partial_path = self.out_dir / f"{name}.partial.mp4"
        self.discarded_video: Path | None = None

    def write(self, index: int, img: np.ndarray) -> None:
        """Queue frame ``index`` for encoding (blocks while too many frames are in flight)."""
        if self._closed:
            raise RenderError("FrameWriter is closed")
        img = np.asarray(img)
        if img.ndim != 3 or img.shape[2] != 3 or img.dtype != np.uint8:
            raise RenderError(f"frame {index}: expected an (H, W, 3) uint8 image, got {img.shape} {img.dtype}")
        if self.fmt == "mp4":
            self._write_video(index, img)
        else:
            if not self._workers:
                self._workers = [_Worker() for _ in range(self.workers)]
            worker = self._workers[self._turn % len(self._workers)]
            self._turn += 1
            if worker.in_flight >= 2:
                worker.wait_one()
            worker.send(str(self.out_dir / frame_name(index, self.fmt, self.prefix)), self.fmt, img)
        self.written += 1

    # -- video ----------------------------------------------------------------------------------

    def _write_video(self, index: int, img: np.ndarray) -> None:
        if self._next_video_index is not None and index != self._next_video_index:
            raise RenderError(f"mp4 output needs frames in order: got {index}, expected {self._next_video_index}")
        self._next_video_index = index + 1
        if self._video_error is not None:
            raise RenderError(f"video encoding failed: {self._video_error}")
        if self._video is None:
            imageio_ffmpeg = import_optional("imageio_ffmpeg", "video", "mp4 output")
            h, w = img.shape[:2]
            if w % 2 or h % 2:
                raise RenderSettingsError(f"mp4 needs even frame sizes (yuv420p), got {w}x{h}; give an even --size")
            encoder = imageio_ffmpeg.write_frames(
                str(self._partial_path), (w, h), fps=self.fps, codec="libx264", pix_fmt_out="yuv420p", quality=8,
                macro_block_size=2, ffmpeg_log_level="error",
                output_params=["-preset", "veryfast"])
            encoder.send(None)
            frames: queue.Queue[bytes | None] = queue.Queue(maxsize=4)
            self._video = _Video(encoder, frames, threading.Thread(target=self._video_loop,
                                                                   args=(encoder, frames), daemon=True))
            self._video.thread.start()
        self._video.frames.put(img.tobytes())

    def _video_loop(self, encoder: Any, frames: queue.Queue[bytes | None]) -> None:
        while True:
            data = frames.get()
            if data is None:
                return
            try:
                encoder.send(data)
            except BaseException as exc:  # noqa: BLE001 - reported from the main thread
                self._video_error = exc
                return

    # -- life cycle -----------------------------------------------------------------------------

    def close(self, complete: bool = True) -> None:
        """Wait until every frame is written (safe to call twice). ``complete`` False (the
        render stopped early): the partial video is removed instead of taking the final name."""
        if self._closed:
            return
        self._closed = True
        errors = []
        for worker in self._workers:
            try:
                worker.close()
            except RenderError as exc:
                errors.append(str(exc))
        if self._video is not None:
            self._video.frames.put(None)
            self._video.thread.join()
            try:
                self._video.encoder.close()
            except Exception as exc:  # noqa: BLE001 - ffmpeg ending badly is an encoding failure
                self._video_error = self._video_error or exc
            if complete and not errors and self._video_error is None:
                os.replace(self._partial_path, self.video_path)
            elif self._partial_path.exists():
                self._partial_path.unlink()
                self.discarded_video = self._partial_path
        if errors:
            raise RenderError("; ".join(errors))
        if self._video_error is not None:
            raise RenderError(f"video encoding failed: {self._video_error}")

    def __enter__(self) -> FrameWriter:
        return self

    def __exit__(self, exc_type: Any, *exc: Any) -> None:
        self.close(complete=exc_type is None)


def render_sequence(renderer: Any, view_for_index: Callable[[int], Any], frames: Iterable[int],
                    writer: FrameWriter, progress: bool = True, label: str = "rendering") -> int:
    """Render ``view_for_index(i)`` for each frame index and write it; returns frames written.

    Shows a rich progress bar on stderr when ``progress``. Each frame depends only on its index.
    """
    return run_frames(frames, lambda i: writer.write(i, renderer.render(view_for_index(i))), progress, label)


def run_frames(frames: Iterable[int], step: Callable[[int], Any], progress: bool = True,
               label: str = "rendering") -> int:
    """Call ``step(i)`` for each frame index; a rich progress bar (frames, fps, time left) on
    stderr when ``progress``. Returns the number of frames. The one offline frame loop."""
    frames = list(frames)
    if not progress:
        for i in frames:
            step(i)
        return len(frames)
    import time

    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
               TextColumn("{task.fields[fps]:.1f} fps"), TimeRemainingColumn())
    with Progress(*columns, console=Console(stderr=True), transient=False) as bar:
        task = bar.add_task(label, total=len(frames), fps=0.0)
        t0 = time.perf_counter()
        for n, i in enumerate(frames, start=1):
            step(i)
            bar.update(task, advance=1, fps=n / max(time.perf_counter() - t0, 1e-9))
    return len(frames)
