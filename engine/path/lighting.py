"""How the end view of a segment is lit: does the audience arrive at the day side or the night side?

The default end states look at a node from its Sun-lit side (:mod:`engine.path.waypoints`), but
a target beside a big body (a rover on Mars, Phobos, the ISS) is viewed from behind as seen from
that body, and a surface site is where it is: at the scene time it may be night there, or the
target may stand in the big body's shadow. The preflight warns about such an arrival, so the
operator can pick another time or an explicit position before the show.

Figures (angles in degrees, at the scene time):
- ``phase_angle_deg``: angle at the target's centre between the camera and the Sun (0: the lit
  face fills the view, 90: half lit, 180: the night side);
- ``sun_elevation_deg``: for a target on or just above a larger body's surface (within
  ``SITE_FACTOR`` of its radius from its centre), the Sun's elevation above that body's local
  horizon at the target (negative: night there); None otherwise;
- ``in_shadow``: the larger body beside the target blocks the Sun's centre from it;
- ``dark``: any of night at the site, the shadow, or a phase angle over ``DARK_PHASE_DEG``.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from domepilot.engine.camera import angle_between

if TYPE_CHECKING:  # the segment module's report reads this one
    from domepilot.engine.formats.recorded_flight import RecordedSegment
    from domepilot.engine.path.jump import JumpSegment
    from domepilot.engine.path.segment import Segment
    from domepilot.engine.scene import Scene

SITE_FACTOR = 1.01        # a target within this many radii of a bigger body's centre is on its surface
NEAR_FACTOR = 3.0         # the bigger body whose shadow counts: within this many of its radii
DARK_PHASE_DEG = 120.0    # beyond this the camera sees mostly the night side


def end_lighting(scene: Scene, seg: Segment | JumpSegment | RecordedSegment) -> dict[str, Any] | None:
    """Lighting figures of ``seg``'s end view (see the module docstring); None without a Sun."""
    if "Sun" not in scene or seg.end.node_id == "Sun":
        return None
    centre = seg.end.node_position_m
    to_sun = scene.position("Sun") - centre
    # The camera's offset from its node is exact (world axes); no large world coordinates here.
    phase = float(np.degrees(angle_between(seg.end.offset_m, to_sun)))
    out: dict[str, Any] = {"phase_angle_deg": phase, "sun_elevation_deg": None, "in_shadow": False}
    idx = scene.relevant
    big = idx.largest_near(centre, NEAR_FACTOR, float(seg.end.node_radius_m))
    if big is not None:
        c, r = idx.positions_m[big], float(idx.radii_m[big])
        normal = centre - c
        if np.linalg.norm(normal) < SITE_FACTOR * r:
            out["sun_elevation_deg"] = 90.0 - float(np.degrees(angle_between(normal, to_sun)))
        # Shadow: the ray from the target towards the Sun passes within the body's radius, on
        # the Sun's side of the target (the body is between them).
        u = to_sun / np.linalg.norm(to_sun)
        along = float(np.dot(c - centre, u))
        miss = float(np.linalg.norm((c - centre) - along * u))
        out["in_shadow"] = bool(along > 0.0 and miss < r)
    night = out["sun_elevation_deg"] is not None and out["sun_elevation_deg"] < 0.0
    out["dark"] = bool(night or out["in_shadow"] or phase > DARK_PHASE_DEG)
    return out
