"""The final video of a cluster render: one mp4 encoded from the PNG frames in the output folder.

The frames stay (they are the master; the manifest lists them). The video is encoded to
``NAME.partial.mp4`` and renamed to ``NAME.mp4`` when ffmpeg has finished, so a failed or
interrupted encode never leaves a shorter video that looks whole.
"""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

from domepilot.console.errors import FarmRunError
from domepilot.console.farm.manifest import frame_file
from domepilot.engine.optional import import_optional

CRF = 18    # x264 constant quality: visually lossless for a master that is kept as PNG anyway


def mux_mp4(out_dir: Path, frames: range, fps: float, name: str = "frames") -> Path:
    """Encode ``out_dir/frame_A.png .. frame_B-1.png`` (H.264, yuv420p) to ``out_dir/NAME.mp4``."""
    imageio_ffmpeg = import_optional("imageio_ffmpeg", "video", "mp4 output")
    partial, final = out_dir / f"{name}.partial.mp4", out_dir / f"{name}.mp4"
    pattern = str(out_dir / frame_file(0, "png")).replace("000000", "%06d")
    cmd = [imageio_ffmpeg.get_ffmpeg_exe(), "-y", "-loglevel", "error", "-framerate", f"{fps:g}",
           "-start_number", str(frames.start), "-i", pattern, "-frames:v", str(len(frames)),
           "-c:v", "libx264", "-preset", "veryfast", "-crf", str(CRF), "-pix_fmt", "yuv420p", str(partial)]
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True)
    except OSError as exc:
        raise FarmRunError(f"cannot run ffmpeg for {final}: {exc}") from exc
    if proc.returncode != 0:
        partial.unlink(missing_ok=True)
        raise FarmRunError(f"ffmpeg could not encode {final}: {proc.stderr.strip()[-400:]}")
    os.replace(partial, final)
    return final
