"""Render settings: projection, size, field of view, dome tilt, projector frame and quality knobs."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

from domepilot.engine.errors import RenderSettingsError
from domepilot.engine.profile import PROJECTIONS
from domepilot.engine.render.projections import ProjectorFrame, default_face_px
from domepilot.values import is_real

_DEFAULT_FOV_DEG = {"fisheye": 180.0, "perspective": 60.0, "equirectangular": 360.0}


@dataclass(frozen=True)
class RenderSettings:
    """How frames are drawn.

    ``projection``: ``"fisheye"`` (domemaster, ``size_px`` square), ``"perspective"`` (monitor,
    ``width_px`` x ``height_px``, ``fov_deg`` horizontal) or ``"equirectangular"`` (360 video,
    ``width_px`` x ``height_px``, usually 2:1). ``fov_deg`` for the fisheye is the full angle
    across the inscribed circle (180 = hemisphere, up to 250). ``tilt_deg``: dome tilt, see
    docs/rendering.md. ``cube_px``: cube face size (None: ``cube_quality`` times the size that
    matches the output's angular resolution at the face centres; the faces are twice as fine at
    their edges, where the four-face layout puts the zenith). Star, marker and glow sizes are in output pixels at 1024 px and scale with
    the output size (for the fisheye: the circle's diameter).

    The fisheye's projector frame (docs/projector.md): ``size_px`` is the circle's diameter;
    ``frame_width_px`` x ``frame_height_px`` the output frame (None: ``size_px`` square);
    ``circle_x_px``, ``circle_y_px`` the circle's centre in the frame, px from its left and top
    edges (None: the frame's centre); ``rotation_deg`` turns the picture about the zenith,
    counter-clockwise as seen on a monitor; ``flip_x`` / ``flip_y`` mirror it about the circle's
    centre (for the equirectangular projection: the whole image).
    ``maps_dir``: a folder of surface maps searched before Stellarium's
    (engine/render/surfaces.py).
    """

    projection: str = "fisheye"
    size_px: int = 1024
    width_px: int = 1920
    height_px: int = 1080
    fov_deg: float | None = None
    tilt_deg: float = 0.0
    flip_x: bool = False
    flip_y: bool = False
    cube_px: int | None = None
    cube_quality: float = 0.8
    star_mag_limit: float = 6.5
    star_brightness: float = 1.0
    marker_px: float = 7.0
    min_body_px: float = 1.5
    line_alpha: float = 0.8
    backend: str = "auto"
    frame_width_px: int | None = None
    frame_height_px: int | None = None
    circle_x_px: float | None = None
    circle_y_px: float | None = None
    rotation_deg: float = 0.0
    maps_dir: str | None = None

    def __post_init__(self) -> None:
        where = "render settings"
        if self.projection not in PROJECTIONS:
            raise RenderSettingsError(f"{where}: projection {self.projection!r} is not one of "
                                      f"{', '.join(PROJECTIONS)}")
        for key in ("size_px", "width_px", "height_px"):
            value = getattr(self, key)
            if not isinstance(value, int) or isinstance(value, bool) or not 8 <= value <= 16384:
                raise RenderSettingsError(f"{where}: {key} must be an integer 8..16384, got {value!r}")
        if self.fov_deg is None:
            object.__setattr__(self, "fov_deg", _DEFAULT_FOV_DEG[self.projection])
        fov = float(self.resolved_fov_deg)
        limits = {"fisheye": (1.0, 250.0), "perspective": (1.0, 170.0),
                  "equirectangular": (360.0, 360.0)}[self.projection]
        if not (math.isfinite(fov) and limits[0] <= fov <= limits[1]):
            raise RenderSettingsError(f"{where}: fov_deg for {self.projection} must be within "
                                      f"{limits[0]:g}..{limits[1]:g}, got {self.fov_deg!r}")
        object.__setattr__(self, "fov_deg", fov)
        if not (math.isfinite(self.tilt_deg) and -90.0 <= self.tilt_deg <= 90.0):
            raise RenderSettingsError(f"{where}: tilt_deg must be within -90..90, got {self.tilt_deg!r}")
        if self.cube_px is not None and not (isinstance(self.cube_px, int) and 16 <= self.cube_px <= 16384):
            raise RenderSettingsError(f"{where}: cube_px must be an integer 16..16384, got {self.cube_px!r}")
        if not 0.1 <= self.cube_quality <= 4.0:
            raise RenderSettingsError(f"{where}: cube_quality must be within 0.1..4, got {self.cube_quality!r}")
        self._check_projector_frame(where)

    def _check_projector_frame(self, where: str) -> None:
        for key in ("frame_width_px", "frame_height_px"):
            value = getattr(self, key)
            if value is not None and (not isinstance(value, int) or isinstance(value, bool)
                                      or not 8 <= value <= 16384):
                raise RenderSettingsError(f"{where}: {key} must be an integer 8..16384, got {value!r}")
        width, height = self.frame_px
        for key, limit in (("circle_x_px", width), ("circle_y_px", height)):
            value = getattr(self, key)
            if value is not None and not (is_real(value) and 0.0 <= value <= limit):
                raise RenderSettingsError(f"{where}: {key} must be a number 0..{limit} (inside the "
                                          f"frame), got {value!r}")
        if not (isinstance(self.rotation_deg, (int, float)) and math.isfinite(self.rotation_deg)
                and -360.0 <= self.rotation_deg <= 360.0):
            raise RenderSettingsError(f"{where}: rotation_deg must be within -360..360, "
                                      f"got {self.rotation_deg!r}")

    @property
    def resolved_fov_deg(self) -> float:
        """``fov_deg`` typed as a number: a None given is the projection's default from
        ``__post_init__`` on."""
        assert self.fov_deg is not None     # set in __post_init__
        return self.fov_deg

    @property
    def output_size(self) -> tuple[int, int]:
        """(width, height) of the output image in pixels."""
        if self.projection == "fisheye":
            return self.frame_px
        return self.width_px, self.height_px

    @property
    def frame_px(self) -> tuple[int, int]:
        """The fisheye's projector frame (width, height) in pixels."""
        return (self.size_px if self.frame_width_px is None else self.frame_width_px,
                self.size_px if self.frame_height_px is None else self.frame_height_px)

    @property
    def projector_frame(self) -> ProjectorFrame:
        """Where the fisheye circle sits in the output frame (turn and flips included)."""
        width, height = self.frame_px
        cx = width / 2.0 if self.circle_x_px is None else float(self.circle_x_px)
        cy = height / 2.0 if self.circle_y_px is None else float(self.circle_y_px)
        return ProjectorFrame((width, height), (cx, cy), float(self.size_px), float(self.rotation_deg),
                              bool(self.flip_x), bool(self.flip_y))

    @property
    def face_px(self) -> int:
        """Cube face resolution used by the fisheye and equirectangular projections."""
        if self.cube_px is not None:
            return self.cube_px
        return default_face_px(self.projection, self.size_px, self.width_px, self.resolved_fov_deg,
                               self.cube_quality)

    @property
    def pixel_scale(self) -> float:
        """Factor for sizes given in pixels at 1024 px output (star/marker sizes)."""
        return self.size_px / 1024.0 if self.projection == "fisheye" else self.width_px / 1920.0

    def with_(self, **changes: Any) -> RenderSettings:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)

    @classmethod
    def from_profile(cls, profile: Any, **overrides: Any) -> RenderSettings:
        """Settings from an ``engine.profile.Profile`` (projection, fov_deg, tilt_deg, size_px).

        Perspective and equirectangular profiles use ``width_px`` x ``height_px`` where the
        profile has them, else ``size_px`` as the width (16:9, or 2:1 for equirectangular).
        Fisheye profiles bring their projector frame; an override of ``size_px`` (a smaller
        render) scales the frame and the circle's centre with the circle.
        """
        projection = getattr(profile, "projection", "fisheye")
        size = int(getattr(profile, "size_px", 1024))
        kwargs: dict[str, Any] = {"projection": projection,
                                  "maps_dir": getattr(profile, "maps_dir", "") or None,
                                  "fov_deg": getattr(profile, "fov_deg", None),
                                  "tilt_deg": float(getattr(profile, "tilt_deg", 0.0) or 0.0)}
        if projection == "fisheye":
            kwargs["size_px"] = size
            kwargs.update(_profile_projector_frame(profile, overrides.get("size_px", size) / size))
        else:
            ratio = 9 / 16 if projection == "perspective" else 0.5
            width = int(getattr(profile, "width_px", size) or size)
            kwargs["width_px"] = width
            kwargs["height_px"] = int(getattr(profile, "height_px", 0) or max(8, round(width * ratio)))
        kwargs.update(overrides)
        return cls(**kwargs)


_PROJECTOR_KEYS = ("frame_width_px", "frame_height_px", "circle_x_px", "circle_y_px", "rotation_deg",
                   "flip_x", "flip_y")


def _profile_projector_frame(profile: Any, scale: float) -> dict[str, Any]:
    """The profile's projector-frame keys that are set, the sizes scaled by ``scale``."""
    out: dict[str, Any] = {}
    for key in _PROJECTOR_KEYS:
        value = getattr(profile, key, None)
        if value is None:
            continue
        if key in ("frame_width_px", "frame_height_px"):
            value = max(8, round(value * scale))
        elif key in ("circle_x_px", "circle_y_px"):
            value = float(value) * scale
        out[key] = value
    return out


def output_settings(profile: Any, *, size_px: int | None = None, projection: str | None = None,
                    **overrides: Any) -> RenderSettings:
    """The output's render settings from a display profile: the one size rule for ``play``,
    ``render``, ``demo``, ``rehearse`` and ``exhibit``.

    ``size_px`` (None: the profile's size) is the domemaster's side for the fisheye, the width
    for perspective and equirectangular frames; the height keeps the profile's aspect ratio where
    the projection is the profile's own, else 16:9 (perspective) or 2:1 (equirectangular).
    ``projection`` other than the profile's drops the profile's field of view (that
    projection's default is used). ``overrides`` are further RenderSettings fields.
    """
    base = RenderSettings.from_profile(profile)
    kwargs: dict[str, Any] = {}
    if projection is not None and projection != base.projection:
        # Another projection than the profile's: its own defaults, no projector frame.
        kwargs.update(projection=projection, fov_deg=None, frame_width_px=None, frame_height_px=None,
                      circle_x_px=None, circle_y_px=None, rotation_deg=0.0, flip_x=False, flip_y=False)
        if projection == "fisheye":
            kwargs["size_px"] = int(getattr(profile, "size_px", base.size_px) or base.size_px)
        else:
            ratio = 9 / 16 if projection == "perspective" else 0.5
            kwargs.update(width_px=base.width_px, height_px=max(8, round(base.width_px * ratio)))
    target = kwargs.get("projection", base.projection)
    if size_px is not None:
        if target == "fisheye":
            kwargs["size_px"] = int(size_px)
        else:
            width = kwargs.get("width_px", base.width_px)
            height = kwargs.get("height_px", base.height_px)
            kwargs.update(width_px=int(size_px), height_px=max(8, round(int(size_px) * height / width)))
    kwargs.update(overrides)
    if "projection" in kwargs:
        return base.with_(**kwargs)
    # The profile's projection: from_profile scales the projector frame with the circle.
    return RenderSettings.from_profile(profile, **kwargs)
