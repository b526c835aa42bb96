"""Surface maps: equirectangular images of planets and moons, Earth's night lights and clouds,
Saturn's rings; found by body id in the user's maps folder, then in Stellarium's textures.

Search order for a body: the display profile's ``maps_dir`` (``RenderSettings.maps_dir``), then
``STELLARIUM_TEXTURES`` (Debian's ``stellarium-data``: ``./dev setup --maps`` installs it), else
the body keeps its procedural surface. A map is found by name (case-insensitive, ``.png``,
``.jpg`` or ``.jpeg``): ``ID`` for the day side (``earth.png``, ``mars.jpg``), ``ID_night`` and
``ID_clouds`` for Earth's night lights and clouds, ``ID_rings`` for a ring texture, plus the
names Stellarium uses (``MAP_NAMES``).

Convention (simple cylindrical, as NASA's and USGS's global maps and Stellarium's): the image
spans longitude -180..+180 deg from left to right with the prime meridian at the centre column
and east-positive longitude growing to the right, latitude +90 (north) at the top row to -90 at
the bottom; planetocentric, on the IAU body-fixed frame of ``scene.body_rotation``
(docs/frames.md). A ring texture is a radial strip: left = the inner edge, right = the outer
edge (``SATURN_RINGS_M``); its alpha (or its grey level where it has none) is the opacity.
Stellarium's ``saturn_rings_radial.png`` (by that name, wherever it lies) spans 74,510 to 140,390 km (its ssystem_major.ini);
any other ring texture is taken to span the rings drawn. Images are read with Pillow and reduced to at most ``MAX_WIDTH_PX`` columns.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

log = logging.getLogger(__name__)

STELLARIUM_TEXTURES = Path("/usr/share/stellarium/textures")
MAX_WIDTH_PX = 2048
_EXTENSIONS = (".png", ".jpg", ".jpeg")
KINDS = ("day", "night", "clouds", "rings")
# Extra file names per (body, kind) as Stellarium's ssystem_major.ini / ssystem_minor.ini use them.
MAP_NAMES: dict[tuple[str, str], tuple[str, ...]] = {
    ("Earth", "day"): ("earth-clouds", "earthmap"),   # Stellarium's Earth map has its clouds in it
    ("Earth", "night"): ("earth_night",),
    ("Saturn", "rings"): ("saturn_rings_radial", "saturn_rings", "saturn-rings"),
}


@dataclass(frozen=True)
class SurfaceMaps:
    """Paths of the maps found for one body (None where there is none)."""

    day: Path | None = None
    night: Path | None = None
    clouds: Path | None = None
    rings: Path | None = None

    def any(self) -> bool:
        return any((self.day, self.night, self.clouds, self.rings))


def _names(body_id: str, kind: str) -> tuple[str, ...]:
    base = body_id.lower()
    own = base if kind == "day" else f"{base}_{kind}"
    return (own, *MAP_NAMES.get((body_id, kind), ()))


@lru_cache(maxsize=64)
def _listing(folder: str) -> dict[str, Path]:
    """Lower-case stem+suffix -> path for the image files of a folder (empty if unreadable)."""
    try:
        return {p.name.lower(): p for p in Path(folder).iterdir()
                if p.suffix.lower() in _EXTENSIONS and p.is_file()}
    except OSError:
        return {}


def search_dirs(maps_dir: str | None) -> tuple[str, ...]:
    """The folders searched, the user's first."""
    dirs = [maps_dir] if maps_dir else []
    dirs.append(str(STELLARIUM_TEXTURES))
    return tuple(dirs)


def find_maps(body_id: str, dirs: tuple[str, ...]) -> SurfaceMaps:
    """The maps of ``body_id`` in the first folder that has each kind."""
    found: dict[str, Path] = {}
    for kind in KINDS:
        for folder in dirs:
            files = _listing(folder)
            hit = next((files[n + e] for n in _names(body_id, kind) for e in _EXTENSIONS if n + e in files), None)
            if hit is not None:
                found[kind] = hit
                break
    return SurfaceMaps(**found)


@lru_cache(maxsize=32)
def load_image(path: Path, mode: str) -> np.ndarray | None:
    """An image as a uint8 array (rows top first), ``mode`` ``"RGB"``, ``"L"`` or ``"RGBA"``,
    reduced to at most MAX_WIDTH_PX wide; None (logged) if it cannot be read."""
    from PIL import Image

    try:
        with Image.open(path) as opened:
            im: Image.Image = opened        # the conversions below make plain images
            if mode == "L" and im.mode in ("RGBA", "LA"):
                im = im.getchannel("A")
            elif mode == "RGBA" and im.mode not in ("RGBA", "LA") and "transparency" not in im.info:
                grey = im.convert("L")
                im = Image.merge("RGBA", (*im.convert("RGB").split(), grey))
            im = im.convert(mode)
            if im.width > MAX_WIDTH_PX:
                im = im.resize((MAX_WIDTH_PX, max(1, round(im.height * MAX_WIDTH_PX / im.width))),
                               Image.Resampling.BOX)
            return np.asarray(im, dtype=np.uint8).copy()
    except (OSError, ValueError) as exc:          # a bad file leaves the procedural surface
        log.warning("surface map %s not used: %s", path, exc)
        return None


STELLARIUM_RING_SPAN_M = {"saturn_rings_radial.png": (74_510e3, 140_390e3)}


def ring_texture_span(path: Path, inner_m: float, outer_m: float) -> tuple[float, float]:
    """Where the texture's left and right edges lie, in units of the drawn ring's width (0..1)."""
    span = STELLARIUM_RING_SPAN_M.get(path.name.lower())
    if span is None:
        return 0.0, 1.0
    width = outer_m - inner_m
    return (span[0] - inner_m) / width, (span[1] - inner_m) / width


def map_uv(lat_deg: float, lon_deg: float) -> tuple[float, float]:
    """Texture coordinates (u right, v down from the top row) of a latitude and east longitude."""
    u = 0.5 + ((lon_deg + 180.0) % 360.0 - 180.0) / 360.0
    return u, 0.5 - lat_deg / 180.0


class MapTextures:
    """GL textures of the maps, made on first use and kept per path."""

    def __init__(self, ctx: Any, maps_dir: str | None) -> None:
        self.ctx = ctx                                          # a moderngl context
        self.dirs = search_dirs(maps_dir)
        self._maps: dict[str, SurfaceMaps] = {}
        self._tex: dict[tuple[Path, str], Any] = {}             # moderngl textures, None: unreadable

    def maps(self, body_id: str) -> SurfaceMaps:
        if body_id not in self._maps:
            self._maps[body_id] = find_maps(body_id, self.dirs)
        return self._maps[body_id]

    def texture(self, path: Path | None, mode: str) -> Any:
        """The moderngl texture of ``path`` (None when there is no map or it cannot be read)."""
        import moderngl

        if path is None:
            return None
        key = (path, mode)
        if key not in self._tex:
            img = load_image(path, mode)
            tex = None
            if img is not None:
                comps = {"RGB": 3, "L": 1, "RGBA": 4}[mode]
                h, w = img.shape[:2]
                tex = self.ctx.texture((w, h), comps, np.ascontiguousarray(img).tobytes(), alignment=1)
                tex.build_mipmaps()
                tex.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
                tex.repeat_x, tex.repeat_y = True, False
            self._tex[key] = tex
        return self._tex[key]

    def release(self) -> None:
        for tex in self._tex.values():
            if tex is not None:
                tex.release()
        self._tex.clear()
