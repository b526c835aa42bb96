"""The renderer-facing description of one frame: camera, bodies, markers, sprites, trails, overlay.

Everything is in world coordinates (ICRF axes, metres, float64). The renderer subtracts the camera
position in float64 before anything goes to the GPU in float32, so a frame can hold a body 10 m
away and a galaxy 1e22 m away. A :class:`FrameView` is plain data: rendering it is deterministic.
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from domepilot.engine.frozen import freeze_arrays
from domepilot.engine.render.deepsky import GalaxyView, galaxy_for_node, milky_way

# Surface styles the body shader knows (bodies.py maps them to shader codes).
SURFACES = ("sun", "star", "earth", "gas", "ice", "rocky")

# Gravitational parameters (m^3/s^2, IAU/JPL values) for orbit-trail periods.
_GM_M3_S2 = {
    "Sun": 1.32712440018e20, "Earth": 3.986004418e14, "Mars": 4.282837e13,
    "Jupiter": 1.26686534e17, "Saturn": 3.7931187e16, "Uranus": 5.793939e15,
    "Neptune": 6.836529e15, "Pluto": 8.71e11,
}
# Saturn's main rings, C ring inner edge to A ring outer edge (NASA Saturn fact sheet), m.
SATURN_RINGS_M = (74_658e3, 136_775e3)


@dataclass(frozen=True, eq=False)
class BodyView:
    """A sphere: ``position_m`` (world), ``radius_m``, ``surface`` style, ``rotation`` body->world."""

    id: str
    position_m: np.ndarray
    radius_m: float
    color_rgb: tuple[float, float, float] = (0.7, 0.7, 0.7)
    surface: str = "rocky"
    rotation: np.ndarray | None = None          # 3x3 body-fixed -> world; None = identity
    rings_m: tuple[float, float] | None = None  # inner, outer ring radius in the equator plane

    def __post_init__(self) -> None:
        freeze_arrays(self)


@dataclass(frozen=True, eq=False)
class MarkerView:
    """A small screen-space marker (spacecraft, surface site) at ``position_m`` (world)."""

    id: str
    position_m: np.ndarray
    color_rgb: tuple[float, float, float] = (1.0, 1.0, 1.0)
    size_px: float | None = None                # None: settings.marker_px

    def __post_init__(self) -> None:
        freeze_arrays(self)


@dataclass(frozen=True, eq=False)
class SpriteView:
    """A soft sprite for far objects: ``shape`` ``"galaxy"`` or ``"glow"``; radius as an angle."""

    id: str
    position_m: np.ndarray
    angular_radius_deg: float
    color_rgb: tuple[float, float, float] = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    shape: str = "glow"

    def __post_init__(self) -> None:
        freeze_arrays(self)


@dataclass(frozen=True, eq=False)
class TrailView:
    """A polyline (world positions ``(n, 3)``, oldest first) that fades towards its old end."""

    positions_m: np.ndarray
    color_rgb: tuple[float, float, float] = (0.5, 0.6, 0.8)
    alpha: float = 0.6
    fade: bool = True

    def __post_init__(self) -> None:
        freeze_arrays(self)


@dataclass(frozen=True, eq=False)
class PathDebug:
    """The path engine's debug overlay (thesis 6.4): sampled path, view directions, control points.

    ``samples_m`` ``(n, 3)`` world positions along the path; ``forwards`` ``(n, 3)`` unit view
    directions at those samples (drawn as lines ``direction_length_m`` long, default: 5 % of the
    path's extent); ``control_points_m`` ``(k, 3)``.
    """

    samples_m: np.ndarray
    forwards: np.ndarray | None = None
    control_points_m: np.ndarray | None = None
    direction_length_m: float | None = None
    direction_every: int = 8

    def __post_init__(self) -> None:
        freeze_arrays(self)


@dataclass(frozen=True, eq=False)
class FrameView:
    """One frame: camera pose, sun position, drawables, fade (0 = none, 1 = black), overlay."""

    camera_position_m: np.ndarray
    camera_rotation: np.ndarray                 # 3x3 camera-local -> world (looks along -Z)
    sun_position_m: np.ndarray = field(default_factory=lambda: np.zeros(3))
    bodies: Sequence[BodyView] = ()
    markers: Sequence[MarkerView] = ()
    sprites: Sequence[SpriteView] = ()
    trails: Sequence[TrailView] = ()
    fade: float = 0.0
    debug: PathDebug | None = None
    stars: bool = True
    galaxies: Sequence[GalaxyView] = ()

    def __post_init__(self) -> None:
        freeze_arrays(self)

    @classmethod
    def from_pose(cls, pose: Any, **kwargs: Any) -> FrameView:
        """A view from an ``engine.camera.Pose`` (``position``, ``rotation``) plus drawables."""
        return cls(np.asarray(pose.position, dtype=float), pose.rotation.as_matrix(), **kwargs)

    @classmethod
    def from_scene(cls, scene: Any, pose: Any, t_tdb_s: float | None = None, fade: float = 0.0,
                   trails: bool = True, debug: PathDebug | None = None,
                   stars: bool = True) -> FrameView:
        """Everything in ``scene`` at ``t_tdb_s`` (default: the scene's time) seen from ``pose``.

        Planets, moons, dwarf planets, asteroids and stars become lit (or emissive) spheres;
        spacecraft and surface sites markers; galaxies discs at their true size and orientation
        (engine/render/deepsky.py; the Galactic Centre also brings the Milky Way, drawn once the
        camera is past the stars' reach), regions glow sprites of their angular size; with ``trails`` every
        planet, dwarf planet, moon and Earth satellite (tag ``earth_satellite``) gets the last ~90 % of
        its orbit as a trail,
        drawn around its parent's current position.
        """
        t = scene.t_tdb_s if t_tdb_s is None else float(t_tdb_s)
        nodes = [n for n in scene.nodes if n.valid_from_tdb_s is None or n.valid_from_tdb_s <= t]
        positions = scene.all_positions(t, as_dict=True)
        sun = positions.get("Sun", np.zeros(3))
        bodies: list[BodyView] = []
        markers: list[MarkerView] = []
        sprites: list[SpriteView] = []
        trail_views: list[TrailView] = []
        galaxies: list[GalaxyView] = []
        for node in nodes:
            p = np.asarray(positions[node.id], dtype=float)
            color = _rgb(node.color_rgb)
            if node.kind in ("planet", "dwarf_planet", "moon", "asteroid", "star"):
                rot = scene.body_rotation(node.id, t) if scene.has_rotation(node.id) else None
                bodies.append(BodyView(
                    node.id, p, float(node.radius_m), color, surface_for(node),
                    None if rot is None else rot.as_matrix(),
                    SATURN_RINGS_M if node.id == "Saturn" else None))
            elif node.kind in ("spacecraft", "surface_site", "point"):
                markers.append(MarkerView(node.id, p, color))
            elif node.kind == "galaxy":
                galaxies.append(galaxy_for_node(node, p))
            elif node.kind == "region":
                if "galaxy_center" in node.tags:
                    galaxies.append(milky_way(p))
                d = float(np.linalg.norm(p - pose.position))
                ang = math.degrees(math.asin(min(1.0, node.radius_m / d))) if d > 0 else 60.0
                sprites.append(SpriteView(node.id, p, min(ang, 60.0), color,
                                          0.8 if node.kind == "galaxy" else 0.5,
                                          "galaxy" if node.kind == "galaxy" else "glow"))
            if trails and (node.kind in ("planet", "dwarf_planet", "moon")
                           or "earth_satellite" in node.tags):
                trail = orbit_trail(scene, node, t, positions)
                if trail is not None:
                    trail_views.append(TrailView(trail, _trail_color(color)))
        return cls.from_pose(pose, sun_position_m=sun, bodies=tuple(bodies), markers=tuple(markers),
                             sprites=tuple(sprites), trails=tuple(trail_views), fade=fade,
                             debug=debug, stars=stars, galaxies=tuple(galaxies))


def surface_for(node: Any) -> str:
    """The procedural surface style for a scene node."""
    if node.kind == "star":
        return "sun" if (node.id == "Sun" or "sun" in node.tags) else "star"
    if node.id == "Earth":
        return "earth"
    if node.id in ("Jupiter", "Saturn"):
        return "gas"
    if node.id in ("Uranus", "Neptune"):
        return "ice"
    return "rocky"


def _rgb(color: Sequence[float]) -> tuple[float, float, float]:
    """An (r, g, b) colour (0..1) as three floats."""
    r, g, b = color
    return float(r), float(g), float(b)


def _trail_color(color: tuple[float, float, float]) -> tuple[float, float, float]:
    c = np.asarray(color) * 0.6 + 0.25
    return _rgb(np.clip(c, 0.0, 1.0).tolist())


def orbit_trail(scene: Any, node: Any, t_tdb_s: float, positions: dict[str, np.ndarray],
                samples: int = 192) -> np.ndarray | None:
    """World positions of the node's last ~90 % orbit, relative to its parent's current position.

    The period comes from Kepler's third law with the parent's GM (planets: the Sun's); nodes
    without a known parent GM or with periods beyond 1000 years get no trail. The trail has
    ``samples`` to twice that many points on a fixed grid of times, then the body itself.
    """
    center = "Sun" if node.parent in (None, "SolarSystemBarycenter") else node.parent
    gm = _GM_M3_S2.get(center)
    if gm is None or center not in positions:
        return None
    r = float(np.linalg.norm(positions[node.id] - positions[center]))
    if r <= 0:
        return None
    period_s = 2.0 * math.pi * math.sqrt(r ** 3 / gm)
    if period_s > 1000 * 365.25 * 86400.0:
        return None
    # The samples sit on a grid of times whose spacing is a power of two seconds: it stays put
    # while r (and so the period) varies along an eccentric orbit, so that from one frame to the
    # next the trail's samples are the same and only a new one is computed now and then.
    spacing_s = 2.0 ** math.floor(math.log2(0.9 * period_s / (samples - 1)))
    count = max(2, math.ceil(0.9 * period_s / spacing_s))
    last = math.floor(t_tdb_s / spacing_s)
    rel = _relative_orbit(scene, node.id, center, spacing_s, last, count)
    if rel is None:
        return None
    out: np.ndarray = np.empty((count + 1, 3))
    out[:count] = rel + positions[center]
    out[count] = positions[node.id]
    return out


@dataclass
class _OrbitSamples:
    """Positions of a node relative to its centre at the times ``(first + i) * spacing_s``."""

    first: int
    rel_m: np.ndarray


# Per scene: (node id, centre id, spacing s) -> the samples computed so far, or the first grid
# index of a trail that was out of an ephemeris' range.
_OrbitKey = tuple[str, str, float]
_ORBIT_CACHE: weakref.WeakKeyDictionary[Any, dict[_OrbitKey, _OrbitSamples | int]] = weakref.WeakKeyDictionary()


def _relative_orbit(scene: Any, node_id: str, center: str, spacing_s: float, last: int,
                    count: int) -> np.ndarray | None:
    """Positions of ``node_id`` relative to ``center`` (count, 3) m at the grid times
    ``(last - count + 1 .. last) * spacing_s``, a read-only view of the cache: samples already
    computed are reused, only the new ones are evaluated (a few a minute of sky time for the
    fastest trails)."""
    per_scene = _ORBIT_CACHE.setdefault(scene, {})
    key: _OrbitKey = (node_id, center, spacing_s)
    first = last - count + 1
    held = per_scene.get(key)
    if held == first:
        return None                                       # out of range at this very sample
    try:
        if isinstance(held, _OrbitSamples) and held.first <= first <= held.first + len(held.rel_m):
            have_to = held.first + len(held.rel_m)            # one past the last sample held
            if last >= have_to:
                held = _OrbitSamples(held.first, np.concatenate(
                    [held.rel_m, _evaluate(scene, node_id, center, spacing_s, have_to, last)]))
        else:
            if len(per_scene) > 512:
                per_scene.clear()
            held = _OrbitSamples(first, _evaluate(scene, node_id, center, spacing_s, first, last))
    except Exception:  # noqa: BLE001 - outside an ephemeris' range: no trail, still a frame
        per_scene[key] = first                            # tried again once the grid moves on
        return None
    if held.first < first - count:                          # keep at most two trails' worth
        held = _OrbitSamples(first, held.rel_m[first - held.first:])
    held.rel_m.flags.writeable = False                      # callers get views of it
    per_scene[key] = held
    start = first - held.first
    return held.rel_m[start:start + count]


def _evaluate(scene: Any, node_id: str, center: str, spacing_s: float, first: int, last: int) -> np.ndarray:
    """Relative positions (last - first + 1, 3) m at the grid times ``first .. last``."""
    times = np.arange(first, last + 1, dtype=float) * spacing_s
    rel: np.ndarray = scene.positions(node_id, times) - scene.positions(center, times)
    return rel
