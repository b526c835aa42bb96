"""Display profiles: speed and comfort limits per display, and the projection the renderer uses.

A profile is data (TOML, ``shows/profiles/NAME.toml``), never code. Angular rates are degrees per
second, accelerations degrees per second squared, the size-change rate is
``|d ln(distance to surface) / dt|`` per second. See docs/comfort.md for the sources of defaults.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

from domepilot import limits as _limits
from domepilot.engine.easing import EASINGS
from domepilot.engine.errors import ProfileError
from domepilot.values import is_real

# The one list of projection names (the renderer, the CLI and profile files use it).
PROJECTIONS = ("fisheye", "perspective", "equirectangular")


@dataclass(frozen=True)
class Profile:
    """Per-display speed and comfort settings (units in the field names)."""

    name: str
    description: str = ""
    speed_scale: float = 1.0
    duration_scale_s: float = 1.2
    max_angular_speed_deg_s: float = 45.0
    max_angular_accel_deg_s2: float = 90.0
    max_roll_rate_deg_s: float = 0.0
    max_size_change_per_s: float = 1.0
    max_spin_deg_s: float = 9.0                 # image spin: |angular velocity . view direction|
    size_change_min_diameter_deg: float = 2.0   # bodies smaller than this in view do not count
    clearance_radius_factor: float = 0.1        # paths keep this many radii above every surface
    solve_duration: bool = True                 # lengthen default durations to meet the limits
    roll_removal: bool = True
    easing: str = "domepilot"                   # "thesis": the thesis curves ease as the thesis does
    omnidirectional: bool = False
    projection: str = "perspective"
    fov_deg: float = 60.0
    tilt_deg: float = 0.0
    size_px: int = 1024
    width_px: int = 1280
    height_px: int = 720
    fps: float = 30.0
    # The projector frame of a fisheye profile (docs/projector.md); None: the plain domemaster.
    frame_width_px: int | None = None     # the frame sent to the projector; None: size_px square
    frame_height_px: int | None = None
    circle_x_px: float | None = None      # the circle's centre, px from the frame's left and top
    circle_y_px: float | None = None      # edges; None: the frame's centre
    rotation_deg: float = 0.0             # the front turned about the zenith, ccw on a monitor
    flip_x: bool = False                  # mirrored left-right about the circle's centre
    flip_y: bool = False                  # mirrored top-bottom
    maps_dir: str = ""                    # folder of surface maps (engine/render/surfaces.py)

    @property
    def max_angular_speed_rad_s(self) -> float:
        """Angular speed limit in rad/s."""
        return math.radians(self.max_angular_speed_deg_s)

    @property
    def max_angular_accel_rad_s2(self) -> float:
        """Angular acceleration limit in rad/s^2."""
        return math.radians(self.max_angular_accel_deg_s2)

    def to_json(self) -> dict[str, Any]:
        """All fields, for reports."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


_FIELD_TYPES: dict[str, str] = {f.name: str(f.type) for f in fields(Profile)}   # annotations are strings here


def profiles_dir() -> Path:
    """Where the shipped profiles live (checkout or installed package)."""
    from domepilot import shows  # here: start time, not on the import path of domepilot --help

    return shows.data_dir() / "profiles"


def available_profiles() -> list[str]:
    """Names of the shipped profiles."""
    return sorted(p.stem for p in profiles_dir().glob("*.toml"))


def load_profile(name_or_path: str | Path | Profile) -> Profile:
    """A shipped profile by name, or a profile TOML file by path."""
    if isinstance(name_or_path, Profile):
        return name_or_path
    text = str(name_or_path)
    path = Path(text)
    # A path that exists is read as a file (the reader refuses a folder, FIFO or device by name).
    if not ((path.suffix == ".toml" or "/" in text) and path.exists()):
        path = profiles_dir() / f"{text}.toml"
        if not path.exists():
            raise ProfileError(
                f"unknown display profile {text!r}; shipped profiles: {', '.join(available_profiles())} "
                f"(or give the path of a profile .toml file)")
    return _parse(path)


def _parse(path: Path) -> Profile:
    from domepilot.engine.formats.text import read_utf8  # here: cycle, formats -> path -> profile
    text = read_utf8(path, "a display profile file", error=lambda f, m: ProfileError(f"{f}: {m}"))
    from domepilot.userfile import load_toml  # here: start time, not on the import path of domepilot --help
    data = load_toml(text, path, lambda f, m: ProfileError(f"{f}: {m}"))
    values: dict[str, Any] = {"name": data.pop("name", path.stem)}
    for key, value in data.items():
        kind = _FIELD_TYPES.get(key)
        if kind is None:
            raise ProfileError(f"{path}: unknown key {key!r}; known keys: {', '.join(sorted(_FIELD_TYPES))}")
        if key in PROJECTOR_KEYS:
            values[key] = _check_projector_key(path, key, value)
            continue
        values[key] = _check(path, key, value, kind)
    if values.get("maps_dir"):
        folder = Path(values["maps_dir"]).expanduser()
        folder = folder if folder.is_absolute() else path.parent / folder
        if not folder.is_dir():
            raise ProfileError(f"{path}: key 'maps_dir': {values['maps_dir']!r} is not a folder ({folder})")
        values["maps_dir"] = str(folder)
    if values.get("easing", "domepilot") not in EASINGS:
        raise ProfileError(f"{path}: key 'easing': must be one of {', '.join(EASINGS)}, got {values['easing']!r}")
    if values.get("projection", "perspective") not in PROJECTIONS:
        raise ProfileError(f"{path}: key 'projection': must be one of {', '.join(PROJECTIONS)}")
    _check_projector(path, values)
    return Profile(**values)


def _check(path: Path, key: str, value: Any, kind: str) -> Any:
    if kind == "bool":
        if not isinstance(value, bool):
            raise ProfileError(f"{path}: key {key!r}: expected true or false, got {value!r}")
        return value
    if kind == "str":
        if not isinstance(value, str):
            raise ProfileError(f"{path}: key {key!r}: expected a string, got {value!r}")
        return value
    if not is_real(value):
        raise ProfileError(f"{path}: key {key!r}: expected a number, got {value!r}")
    if value < 0 or (value == 0 and key not in ("tilt_deg", "max_roll_rate_deg_s", "clearance_radius_factor",
                                                "size_change_min_diameter_deg")):
        raise ProfileError(f"{path}: key {key!r}: must be positive, got {value!r}")
    low, high = _BOUNDS.get(key, (None, None))
    if (low is not None and value < low) or (high is not None and value > high):
        raise ProfileError(f"{path}: key {key!r}: must lie in {low:g}..{high:g}, got {value!r}")
    return int(value) if kind == "int" else float(value)


# Keys whose value paces everything after it: the same bounds as the command-line options'.
_BOUNDS = {"fps": (_limits.MIN_FPS, _limits.MAX_FPS)}


# -- the projector frame of a fisheye profile (docs/projector.md) --------------------------------

PROJECTOR_KEYS = ("frame_width_px", "frame_height_px", "circle_x_px", "circle_y_px", "rotation_deg",
                  "flip_x", "flip_y")
MAX_IMAGE_PX = _limits.MAX_IMAGE_PX
MAX_FISHEYE_FOV_DEG = 250.0


def _check_projector_key(path: Path, key: str, value: Any) -> bool | int | float:
    """One projector-frame key on its own: its type and range."""
    if key in ("flip_x", "flip_y"):
        if not isinstance(value, bool):
            raise ProfileError(f"{path}: key {key!r}: expected true or false, got {value!r}")
        return value
    if not is_real(value):
        raise ProfileError(f"{path}: key {key!r}: expected a number, got {value!r}")
    if key in ("frame_width_px", "frame_height_px"):
        if not isinstance(value, int) or not 8 <= value <= MAX_IMAGE_PX:
            raise ProfileError(f"{path}: key {key!r}: expected a whole number of pixels "
                               f"8..{MAX_IMAGE_PX}, got {value!r}")
        return value
    if key == "rotation_deg":
        if not -360.0 <= value <= 360.0:
            raise ProfileError(f"{path}: key {key!r}: must be within -360..360 degrees, got {value!r}")
        return float(value)
    return float(value)      # circle_x_px, circle_y_px: checked against the frame below


def _check_projector(path: Path, values: dict[str, Any]) -> None:
    """The keys that only make sense together: a fisheye, both sides of the frame, the circle's
    centre inside it, the circle's size and field of view."""
    given = [k for k in PROJECTOR_KEYS if k in values]
    fisheye = values.get("projection", "perspective") == "fisheye"
    if given and not fisheye:
        raise ProfileError(f"{path}: key {given[0]!r}: only for a fisheye profile "
                           "(projection = \"fisheye\")")
    if not fisheye:
        return
    for pair in (("frame_width_px", "frame_height_px"), ("circle_x_px", "circle_y_px")):
        have = [k for k in pair if k in values]
        if len(have) == 1:
            missing = pair[1] if have[0] == pair[0] else pair[0]
            raise ProfileError(f"{path}: key {have[0]!r} needs {missing!r} too")
    size = values.get("size_px", Profile.size_px)
    if not 8 <= size <= MAX_IMAGE_PX:
        raise ProfileError(f"{path}: key 'size_px': the fisheye circle's diameter must be "
                           f"8..{MAX_IMAGE_PX} px, got {size!r}")
    fov = values.get("fov_deg", Profile.fov_deg)
    if not fov <= MAX_FISHEYE_FOV_DEG:
        raise ProfileError(f"{path}: key 'fov_deg': a fisheye's field of view must be at most "
                           f"{MAX_FISHEYE_FOV_DEG:g} degrees, got {fov!r}")
    tilt = values.get("tilt_deg", Profile.tilt_deg)
    if not tilt <= 90.0:
        raise ProfileError(f"{path}: key 'tilt_deg': must be at most 90 degrees, got {tilt!r}")
    width = values.get("frame_width_px", size)
    height = values.get("frame_height_px", size)
    for key, limit in (("circle_x_px", width), ("circle_y_px", height)):
        if key in values and not 0.0 <= values[key] <= limit:
            raise ProfileError(f"{path}: key {key!r}: the circle's centre must lie inside the "
                               f"{width} x {height} px frame (0..{limit}), got {values[key]:g}")
