"""The last fallback of a curve that proves its clearance: knots on an arc around the body in the
way ("waypoints around the body"), tried after the repairs, the rise and ZoomPan."""

import numpy as np

from domepilot.engine.path import build, create_path
from domepilot.engine.path.curves import comfort

R_EARTH = 6.371e6


def opposite_sides_spec(distance_m: float) -> tuple[dict, dict]:
    """A start and an end on opposite sides of the Earth, ``distance_m`` from its centre (Root
    axes): the straight way runs through the Earth's centre."""
    p = [0.6 * distance_m, 0.0, 0.8 * distance_m]
    start = {"Anchor": "Earth", "ReferenceFrame": "Root", "Position": p}
    end = {"Anchor": "Earth", "ReferenceFrame": "Root", "Position": [-x for x in p]}
    return start, end


def test_around_the_body_clears_what_the_other_constructions_could_not(scene, monkeypatch):
    start, end = opposite_sides_spec(3.0 * R_EARTH)
    spec = {"StartState": start, "Instructions": [{"TargetType": "NavigationState", "NavigationState": end}]}
    # No repair knots and no other fallback: the plain curve goes through the Earth.
    monkeypatch.setattr(comfort, "MAX_REPAIRS", 0)
    monkeypatch.setattr(build, "FALLBACKS", (build.FALLBACKS[-1],))
    assert build.FALLBACKS[0][0] == "waypoints around the body"
    path = create_path(spec, scene, profile="dome-unidirectional")
    seg = path.segments[0]
    assert seg.geometry.repairs[-1].startswith("fallback: waypoints around the body")
    clearance = seg.geometry.clearance
    assert clearance["proved_min_clearance_m"] > 0.0 and not clearance["unrepaired"]
    # Checked from the outside: 60 Hz samples, each straight piece between them, never below
    # the required clearance (0.1 radii) above the Earth, and the arc runs at most 0.5 radii up
    # plus twice that clearance.
    t = np.linspace(0.0, seg.duration_s, int(seg.duration_s * 60) + 1)
    pos = path.sample(t).position - scene.position("Earth")
    a, b = pos[:-1], pos[1:]
    ab = b - a
    u = np.clip(-np.einsum("ij,ij->i", a, ab) / np.einsum("ij,ij->i", ab, ab), 0.0, 1.0)
    closest = np.linalg.norm(a + u[:, None] * ab, axis=1)
    assert closest.min() > 1.1 * R_EARTH
    assert closest.min() < (1.5 + 0.2 + 0.05) * R_EARTH
    # The same flight with the repairs (the default) never needs the fallback.
    monkeypatch.undo()
    plain = create_path(spec, scene, profile="dome-unidirectional")
    assert not any(r.startswith("fallback") for r in plain.segments[0].geometry.repairs)


def test_no_body_in_the_way_means_no_arc(scene):
    from domepilot.engine.path.certify import required_clearance_m
    from domepilot.engine.path.curves.base import CurveContext
    from domepilot.engine.path.waypoints import default_waypoint, home_waypoint

    home = home_waypoint(scene)
    moon = default_waypoint(scene, scene.node("Moon"), home)
    ctx = CurveContext(home, moon, scene.relevant)
    req = required_clearance_m(scene.relevant, 0.1, home.position_m, moon.position_m)
    assert comfort._around_knots(ctx, req) == []
