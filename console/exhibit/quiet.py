"""The still picture of quiet hours: ``[[quiet]] image = "closed.png"`` in the schedule.

The file (relative to the schedule) is read by the one reader of a user's files
(domepilot.userfile: a regular file, at most :data:`~domepilot.limits.MAX_STILL_FILE_BYTES`) and
decoded with Pillow when the schedule is loaded: PNG or JPEG only, at most
:data:`~domepilot.limits.MAX_IMAGE_PX` a side and :data:`~domepilot.limits.MAX_STILL_PIXELS` in
all; anything else is a ShowFileError naming the schedule, the key and the image (exit 2, also
for ``exhibit --dry-run``). :func:`fit_still` places it in the output frame: on a fisheye
(domemaster) output the whole picture inside the dome circle (its corners on the circle,
centred on the circle's centre), elsewhere as large as fits in the frame, centred; aspect kept,
black around, upright in the frame as the projector shows it.
"""

from __future__ import annotations

import io
import math
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from domepilot.console.errors import ShowFileError
from domepilot.limits import MAX_IMAGE_PX, MAX_STILL_FILE_BYTES, MAX_STILL_PIXELS
from domepilot.userfile import read_bytes

FORMATS = ("PNG", "JPEG")


def load_still(path: Path, file: str, key: str) -> np.ndarray:
    """The image at ``path`` as an (H, W, 3) uint8 array (row 0 = top); ShowFileError naming
    the schedule ``file`` and ``key`` when it is missing, not a regular file, too large, not a
    PNG or JPEG, or does not decode."""
    def bad(message: str) -> ShowFileError:
        return ShowFileError(file, f"image {path}: {message}", key=key)

    raw = read_bytes(path, "an image file", missing="no such file", error=lambda _p, m: bad(m),
                     max_bytes=MAX_STILL_FILE_BYTES)
    from PIL import Image, UnidentifiedImageError

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            with Image.open(io.BytesIO(raw), formats=FORMATS) as im:
                w, h = im.size
                if max(w, h) > MAX_IMAGE_PX or w * h > MAX_STILL_PIXELS:
                    raise bad(f"is {w} x {h} px; at most {MAX_IMAGE_PX} px a side and "
                              f"{MAX_STILL_PIXELS // (1024 * 1024)} Mpx in all")
                im.load()                       # a truncated or corrupt file fails here
                return np.asarray(im.convert("RGB"), dtype=np.uint8).copy()
    except ShowFileError:
        raise
    except UnidentifiedImageError:
        raise bad("is not a PNG or JPEG image") from None
    except (OSError, ValueError, SyntaxError, Image.DecompressionBombError,
            Image.DecompressionBombWarning) as exc:
        raise bad(f"cannot be decoded as {' or '.join(FORMATS)} ({exc})") from None


def still_box(settings: Any) -> tuple[float, float, float, float]:
    """The box (centre x, centre y, width, height; px, y down) the still is fitted into: the
    square inscribed in the dome circle for a fisheye output, else the whole frame."""
    if settings.projection == "fisheye":
        frame = settings.projector_frame
        side = frame.diameter_px / math.sqrt(2.0)
        return float(frame.center_px[0]), float(frame.center_px[1]), side, side
    w, h = settings.output_size
    return w / 2.0, h / 2.0, float(w), float(h)


def fit_still(image: np.ndarray, settings: Any) -> np.ndarray:
    """``image`` placed in an output frame of ``settings`` (engine.render.RenderSettings): an
    (H, W, 3) uint8 array of the frame's size, black where the picture is not. On a fisheye
    output the picture fits inside the circle: its diagonal is the circle's diameter at most."""
    from PIL import Image

    width, height = settings.output_size
    out = np.zeros((height, width, 3), np.uint8)
    ih, iw = image.shape[:2]
    cx, cy, bw, bh = still_box(settings)
    if settings.projection == "fisheye":
        # The largest picture of this aspect whose corners lie on the circle.
        diameter = settings.projector_frame.diameter_px
        scale = diameter / math.hypot(iw, ih)
    else:
        scale = min(bw / iw, bh / ih)
    w, h = max(1, int(iw * scale)), max(1, int(ih * scale))
    picture = np.asarray(Image.fromarray(image).resize((w, h), Image.Resampling.LANCZOS))
    x0, y0 = int(round(cx - w / 2.0)), int(round(cy - h / 2.0))
    # Clipped to the frame (a truncated fisheye's circle may reach past it).
    fx0, fy0 = max(0, x0), max(0, y0)
    fx1, fy1 = min(width, x0 + w), min(height, y0 + h)
    if fx1 > fx0 and fy1 > fy0:
        out[fy0:fy1, fx0:fx1] = picture[fy0 - y0:fy1 - y0, fx0 - x0:fx1 - x0]
    return out
