"""The projector alignment picture for a fisheye display profile (``domepilot testpattern``).

Drawn in the dome's own frame (azimuth from the front towards the audience's right, elevation
from the springline, engine/dome.py) and placed in the projector frame by the same
:class:`~domepilot.engine.render.projections.ProjectorFrame` as the show (circle, turn, mirrors):
the dome circle (the rim at ``90 - fov_deg / 2`` elevation), altitude rings every 10 degrees (the
springline and every 30 degrees brighter), azimuth spokes every 30 degrees with the front in red,
the zenith, the camera's view direction (``tilt_deg`` up the front spoke), colour and grey bars and
the profile's name and resolution as text. Text and bars are drawn upright in the domemaster and
turned and mirrored with it, so on the dome they read the right way round only when the profile's
turn and mirrors are right.

Lines are drawn analytically per output pixel (anti-aliased over one pixel), so their width is in
output pixels whatever the turn. Pure numpy and Pillow: no GL context is needed.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from domepilot.engine.errors import RenderError
from domepilot.engine.render.projections import ProjectorFrame

RING_STEP_DEG = 10.0
SPOKE_STEP_DEG = 30.0
ROWS_PER_CHUNK = 256           # bounds the working arrays: a 4096 px frame is drawn 256 rows at a time

RIM_RGB = (255, 255, 255)
RING_RGB = (150, 150, 150)
MAJOR_RING_RGB = (235, 235, 235)    # the springline and every 30 degrees
SPOKE_RGB = (120, 160, 235)
FRONT_RGB = (255, 40, 40)
ZENITH_RGB = (255, 255, 255)
VIEW_RGB = (255, 150, 0)            # the camera's view direction (tilt_deg up the front spoke)
BACKGROUND_RGB = (0, 0, 0)
# 75 % colour bars (white, yellow, cyan, green, magenta, red, blue) and an 11-step grey scale.
COLOUR_BARS = ((191, 191, 191), (191, 191, 0), (0, 191, 191), (0, 191, 0), (191, 0, 191),
               (191, 0, 0), (0, 0, 191))
GREY_STEPS = 11

# Where the bars and the text sit in the domemaster disc (unit radius, x right, y down: the back
# half of the dome, above the zenith on the image), as (x0, y0, x1, y1).
COLOUR_BOX = (-0.46, -0.64, 0.46, -0.50)
GREY_BOX = (-0.46, -0.48, 0.46, -0.38)
TEXT_BOX = (-0.48, -0.34, 0.48, -0.08)


def line_width_px(diameter_px: float) -> float:
    """Line width for a circle of ``diameter_px``: 2 px at 1024 px, never under 1.5 px (a thinner
    anti-aliased line fades to grey where it runs between pixel centres)."""
    return max(1.5, 2.0 * diameter_px / 1024.0)


def ring_elevations_deg(fov_deg: float) -> list[float]:
    """The altitude rings inside a fisheye of ``fov_deg``: every 10 degrees above the rim."""
    rim = 90.0 - fov_deg / 2.0
    first = math.floor(rim / RING_STEP_DEG + 1.0) * RING_STEP_DEG
    return [e for e in np.arange(first, 90.0, RING_STEP_DEG).tolist() if e > rim + 1e-9]


def alignment_picture(frame: ProjectorFrame, fov_deg: float, tilt_deg: float = 0.0,
                      title: str = "") -> np.ndarray:
    """The alignment picture as an ``(H, W, 3)`` uint8 array (row 0 = top) for a projector frame.

    ``fov_deg``: the angle across the fisheye circle; ``tilt_deg``: elevation of the camera's view
    direction on the dome; ``title``: the first line of the text (the profile's name).
    """
    if not (math.isfinite(fov_deg) and 1.0 <= fov_deg <= 250.0):
        raise RenderError(f"test pattern: fov_deg must be within 1..250, got {fov_deg!r}")
    width, height = frame.frame_px
    overlay = _overlay(frame, fov_deg, tilt_deg, title)
    out = np.empty((height, width, 3), np.uint8)
    for row0 in range(0, height, ROWS_PER_CHUNK):
        rows = np.arange(row0, min(height, row0 + ROWS_PER_CHUNK))
        out[rows[0]:rows[-1] + 1] = _draw_rows(frame, fov_deg, tilt_deg, rows, width, overlay)
    return out


def _draw_rows(frame: ProjectorFrame, fov_deg: float, tilt_deg: float, rows: np.ndarray, width: int,
               overlay: np.ndarray) -> np.ndarray:
    xs, ys = np.meshgrid(np.arange(width) + 0.5, rows + 0.5)
    q = frame.frame_to_disc(np.stack([xs.ravel(), ys.ravel()], axis=1))
    rho = np.hypot(q[:, 0], q[:, 1])
    radius_px = 0.5 * frame.diameter_px
    px_per_deg = radius_px / (fov_deg / 2.0)
    elevation = 90.0 - rho * (fov_deg / 2.0)
    azimuth = np.degrees(np.arctan2(q[:, 0], q[:, 1]))         # from the front towards the right
    w = line_width_px(frame.diameter_px)
    rgb = np.zeros((len(q), 3), np.float32)
    inside = rho <= 1.0

    def paint(cover: np.ndarray, colour: tuple[int, int, int]) -> None:
        cover = np.where(inside, cover, 0.0)[:, None]
        rgb[:] = rgb * (1.0 - cover) + np.asarray(colour, np.float32) * cover

    # Altitude rings: the nearest ring's distance in output pixels is the elevation difference
    # times px / deg (rings are 10 degrees apart, far more than a line's width).
    rings = np.asarray(ring_elevations_deg(fov_deg))
    if len(rings):
        nearest = np.clip(np.round(elevation / RING_STEP_DEG) * RING_STEP_DEG, rings[0], rings[-1])
        major = (np.abs(nearest % 30.0) < 1e-9)
        cover = _cover(np.abs(elevation - nearest) * px_per_deg, np.where(major, 1.6 * w, w))
        paint(cover * ~major, RING_RGB)
        paint(cover * major, MAJOR_RING_RGB)
    # Spokes: the distance from the nearest spoke at azimuth a is r |sin(az - a)|.
    r_px = rho * radius_px
    spoke = np.round(azimuth / SPOKE_STEP_DEG) * SPOKE_STEP_DEG
    front = np.abs(spoke % 360.0) < 1e-9
    cover = _cover(r_px * np.abs(np.sin(np.radians(azimuth - spoke))), np.where(front, 3.0 * w, w))
    paint(cover * ~front, SPOKE_RGB)
    paint(cover * front, FRONT_RGB)
    # The rim: the dome circle, drawn inside the circle's edge.
    paint(_cover(np.abs(r_px - (radius_px - w)), 2.0 * w), RIM_RGB)
    # The zenith: a dot 1.5 degrees across; the view direction: a ring 4 degrees across.
    paint(_cover(r_px, 1.5 * px_per_deg), ZENITH_RGB)
    view = np.array([0.0, (90.0 - tilt_deg) / (fov_deg / 2.0)])
    view_dist = np.hypot(q[:, 0] - view[0], q[:, 1] - view[1]) * radius_px
    paint(_cover(np.abs(view_dist - 2.0 * px_per_deg), 1.5 * w), VIEW_RGB)
    # Bars and text: sampled from the upright domemaster layer (nearest texel).
    n = overlay.shape[0]
    ix = np.clip(((q[:, 0] + 1.0) * 0.5 * n).astype(np.int64), 0, n - 1)
    iy = np.clip(((q[:, 1] + 1.0) * 0.5 * n).astype(np.int64), 0, n - 1)
    layer = overlay[iy, ix].astype(np.float32)
    paint(layer[:, 3] / 255.0, (0, 0, 0))          # clear under the layer, then add it
    rgb += np.where(inside, 1.0, 0.0)[:, None] * layer[:, :3]
    pixels: np.ndarray = np.clip(rgb + 0.5, 0, 255).astype(np.uint8).reshape(len(rows), -1, 3)
    return pixels


def _cover(dist_px: np.ndarray, width_px: float | np.ndarray) -> np.ndarray:
    """Coverage of a line ``width_px`` wide at a distance ``dist_px`` from its middle (box filter)."""
    cover: np.ndarray = np.clip(0.5 * width_px + 0.5 - dist_px, 0.0, 1.0)
    return cover


def _overlay(frame: ProjectorFrame, fov_deg: float, tilt_deg: float, title: str) -> np.ndarray:
    """The bars and the text as an upright RGBA domemaster (premultiplied: RGB already scaled)."""
    from PIL import Image, ImageDraw, ImageFont

    n = max(64, int(round(frame.diameter_px)))
    img = Image.new("RGBA", (n, n), (0, 0, 0, 0))
    draw = ImageDraw.Draw(img)

    def box(b: tuple[float, float, float, float]) -> tuple[int, int, int, int]:
        x0, y0, x1, y1 = (int(round((v + 1.0) * 0.5 * n)) for v in b)
        return x0, y0, x1, y1

    x0, y0, x1, y1 = box(COLOUR_BOX)
    for i, colour in enumerate(COLOUR_BARS):
        a = x0 + (x1 - x0) * i // len(COLOUR_BARS)
        b = x0 + (x1 - x0) * (i + 1) // len(COLOUR_BARS)
        draw.rectangle((a, y0, b - 1, y1 - 1), fill=(*colour, 255))
    x0, y0, x1, y1 = box(GREY_BOX)
    for i in range(GREY_STEPS):
        a = x0 + (x1 - x0) * i // GREY_STEPS
        b = x0 + (x1 - x0) * (i + 1) // GREY_STEPS
        g = round(255 * i / (GREY_STEPS - 1))
        draw.rectangle((a, y0, b - 1, y1 - 1), fill=(g, g, g, 255))
    width, height = frame.frame_px
    cx, cy = frame.center_px
    lines = [title or "test pattern",
             f"frame {width} x {height} px, circle {frame.diameter_px:g} px at ({cx:g}, {cy:g})",
             f"fov {fov_deg:g} deg, tilt {tilt_deg:g} deg, turn {frame.rotation_deg:g} deg"
             + (", mirrored" if frame.flip_x or frame.flip_y else "")]
    x0, y0, x1, y1 = box(TEXT_BOX)
    size = max(8, (y1 - y0) // 5)
    font = ImageFont.load_default(size)
    for i, text in enumerate(lines):
        draw.text(((x0 + x1) / 2, y0 + i * 1.5 * size), text, fill=(255, 255, 255, 255), font=font,
                  anchor="mt")
    # The quarters named just inside the rim, upright in the domemaster (dome: front at the bottom).
    small = ImageFont.load_default(max(8, n // 40))
    for label, (u, v) in (("FRONT", (0.0, 0.80)), ("BACK", (0.0, -0.80)),
                          ("RIGHT", (0.80, 0.0)), ("LEFT", (-0.80, 0.0))):
        fill: tuple[int, ...] = (*FRONT_RGB, 255) if label == "FRONT" else (255, 255, 255, 255)
        x, y = (u + 1.0) * 0.5 * n, (v + 1.0) * 0.5 * n
        if u == 0.0:   # on the front-back spoke: beside it
            draw.text((x + n * 0.03, y), label, fill=fill, font=small, anchor="lm")
        else:          # on the left-right spoke: centred just above it, so RIGHT stays inside the rim
            draw.text((x, y - n * 0.01), label, fill=fill, font=small, anchor="mb")
    layer = np.asarray(img, dtype=np.uint16)
    layer[..., :3] = layer[..., :3] * layer[..., 3:4] // 255
    return layer.astype(np.uint8)


def alignment_picture_for(settings: Any, title: str = "") -> np.ndarray:
    """The alignment picture for fisheye :class:`RenderSettings` (their projector frame)."""
    if settings.projection != "fisheye":
        raise RenderError(f"the test pattern is for a fisheye (dome) projection, not {settings.projection!r}")
    return alignment_picture(settings.projector_frame, settings.fov_deg, settings.tilt_deg, title)
