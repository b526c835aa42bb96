"""``create_path``: a path specification + a scene + a start state -> a :class:`Path`.

Each instruction becomes one segment from the previous segment's end state (or the start) to the
instruction's target state. The scene is static over the plan: every node is where it is at the
scene time (or at the ``StartState``'s timestamp when it carries one), as in the thesis.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from domepilot.engine.camera import Pose
from domepilot.engine.errors import CollisionError, NavigationStateError, NodeNotFoundError, SpecError
from domepilot.engine.navstate import NavigationState
from domepilot.engine.path.curves import DEFAULT_CURVE, Curve, CurveContext, CurveGeometry, get_curve
from domepilot.engine.path.jump import JumpSegment
from domepilot.engine.path.path import Path
from domepilot.engine.path.perceived import nearby_bodies
from domepilot.engine.path.segment import Segment
from domepilot.engine.path.spec import Instruction, PathSpec, load_spec
from domepilot.engine.path.waypoints import (
    Waypoint,
    default_waypoint,
    home_waypoint,
    navstate_waypoint,
    position_waypoint,
    waypoint_from_pose,
)
from domepilot.engine.profile import Profile, load_profile
from domepilot.engine.scene import Scene

MIN_DEFAULT_DURATION_S = 1.0   # the ln(length) rule gives ~0 s for paths of a metre or two


def default_duration_s(length_m: float, duration_scale_s: float, speed_scale: float = 1.0) -> float:
    """Thesis sec. 6.1: ``ln(length / m) * duration_scale_s``, divided by the profile's speed scale."""
    raw = duration_scale_s * math.log(max(length_m, 1.0))
    return max(raw, MIN_DEFAULT_DURATION_S) / speed_scale


def _start_waypoint(scene: Scene, start: Any) -> Waypoint:
    if start is None:
        return home_waypoint(scene)
    if isinstance(start, Waypoint):
        return start
    if isinstance(start, Pose):
        return waypoint_from_pose(start, scene)
    if isinstance(start, NavigationState):
        try:
            return navstate_waypoint(scene, start, "start state")
        except NavigationStateError as exc:
            raise SpecError(exc.location, exc.detail) from exc
        except NodeNotFoundError as exc:
            raise SpecError(exc.where, exc.detail) from exc
    if isinstance(start, str):
        node = scene.node(start, "start node")
        return default_waypoint(scene, node, home_waypoint(scene))
    raise SpecError("start", f"must be a Pose, a NavigationState, a node id or None, got {type(start).__name__}")


def _target_waypoint(scene: Scene, ins: Instruction, start: Waypoint,
                     approach_side: bool = False) -> tuple[Waypoint, str]:
    if ins.target_type == "NavigationState":
        # The navigation state's errors name its key under the instruction's (the key path is
        # handed down as ``where``, the spec's source kept here).
        key = f"{ins.where}.NavigationState"
        try:
            wp = navstate_waypoint(scene, ins.navigation_state, key)
        except NavigationStateError as exc:
            raise SpecError(ins.source, exc.detail, key=exc.location) from exc
        except NodeNotFoundError as exc:
            raise SpecError(ins.source, exc.detail, key=exc.where) from exc
        return wp, wp.node_id
    if ins.target is None:      # load_spec asks for a Target wherever the type is not a navigation state
        raise SpecError(ins.source, "missing", key=f"{ins.where}.Target")
    try:
        node = scene.node(ins.target)
    except NodeNotFoundError as exc:
        raise SpecError(ins.source, exc.detail, key=f"{ins.where}.Target") from exc
    if ins.position_m is not None:
        return position_waypoint(scene, node, ins.position_m, start, ins.use_target_up), node.id
    return default_waypoint(scene, node, start, ins.height_m, ins.use_target_up, approach_side), node.id


# Constructions tried, in order, when a curve that proves its clearance cannot repair a flight:
# (what the report calls it, curve type, CurveContext changes).
FALLBACKS: tuple[tuple[str, str, dict[str, Any]], ...] = (("rise above the body first", "Comfort", {"rise": True}),
                                                          ("ZoomPan", "ZoomPan", {}),
                                                          ("waypoints around the body", "Comfort", {"around": True}))


def _proved_m(geometry: CurveGeometry) -> float:
    c = geometry.clearance or {}
    return float(c.get("proved_min_clearance_m", math.inf))


def _is_clear(geometry: CurveGeometry) -> bool:
    c = geometry.clearance
    return c is None or (not c.get("unrepaired") and _proved_m(geometry) > 0.0)


def build_clear(curve_type: Curve, name: str, ctx: CurveContext) -> CurveGeometry:
    """The geometry of ``curve_type`` for ``ctx``; for a curve that proves its clearance and
    could not repair the flight, the first of :data:`FALLBACKS` that clears every body, or else
    the construction with the largest proved bound. The report's repairs say which was flown."""
    geometry = curve_type.build(ctx)
    if not curve_type.proves_clearance or _is_clear(geometry):
        return geometry
    first = ((geometry.clearance or {}).get("unrepaired") or ["no positive bound"])[0]
    tried = [geometry]
    for label, other, changes in FALLBACKS:
        fallback = get_curve(other)
        if ctx.waypoints and not fallback.accepts_waypoints:
            continue
        g = fallback.build(dataclasses.replace(ctx, **changes))
        note = f"fallback: {label} (the {name} repairs left {first})"
        g = dataclasses.replace(g, repairs=tuple(g.repairs) + (note,))
        if _is_clear(g):
            return g
        tried.append(g)
    return max(tried, key=_proved_m)


def unsafe_clearance(seg: Segment | JumpSegment) -> dict[str, Any] | None:
    """For a segment of a curve that proves its clearance whose proved bound is not positive
    (it may enter a body): the body, the bound (m) and a message naming both; else None."""
    if isinstance(seg, JumpSegment) or not get_curve(seg.curve).proves_clearance:
        return None         # the thesis curves are kept as published; their report says so
    c = seg.geometry.clearance
    if c is None or not c.get("unrepaired") or _proved_m(seg.geometry) > 0.0:
        return None
    body = c.get("proved_min_clearance_body")
    message = (f"segment {seg.index} ({seg.curve} to {seg.target}): no construction keeps the flight "
               f"clear of {body}: the best one's proved clearance is {_proved_m(seg.geometry):.4g} m "
               f"({'; '.join(c['unrepaired'])}; fallbacks tried: {', '.join(f[0] for f in FALLBACKS)})")
    return {"body": body, "proved_min_clearance_m": _proved_m(seg.geometry), "message": message}


def _refusals(segments: list[Segment | JumpSegment]) -> list[str]:
    """Messages for segments whose proved clearance bound is not positive (may enter a body)."""
    return [u["message"] for u in map(unsafe_clearance, segments) if u is not None]


def create_path(spec: Any, scene: Scene, start: Any = None, profile: Any = "monitor",
                curve: str | None = None, allow_collision: bool = False) -> Path:
    """Build the path for ``spec`` in ``scene``: a :class:`PathSpec` or one
    :class:`~engine.path.spec.Instruction` (typed and checked already, as a show's cues hold
    them), or a dict or a JSON/TOML/Lua file path (checked by :func:`load_spec`).

    ``start``: where the camera is now — a :class:`~engine.camera.Pose`, a
    :class:`~engine.navstate.NavigationState`, a node id (its default view) or None (Earth from
    10 radii on its day side). A ``StartState`` in the spec takes precedence (the camera jumps
    there first). ``profile``: a profile name, path or :class:`~engine.profile.Profile` (duration
    scale, speed scale, roll removal). ``curve``: the curve type for instructions without a
    ``PathType`` (default ``Comfort``). A flight of a curve that proves its clearance which no
    construction keeps clear of every body raises :class:`~engine.errors.CollisionError`
    (the path attached), unless ``allow_collision``.
    """
    parsed: PathSpec = load_spec(spec)
    prof = load_profile(profile)
    default_curve = curve if curve is not None else DEFAULT_CURVE
    get_curve(default_curve, "--curve")
    start_jump = parsed.start_state is not None
    if start_jump:
        stamp = parsed.start_state.timestamp
        if stamp is not None:
            scene = scene.at(stamp)
        try:
            current = navstate_waypoint(scene, parsed.start_state, "StartState")
        except NavigationStateError as exc:
            raise SpecError(parsed.source, exc.detail, key=exc.location) from exc
        except NodeNotFoundError as exc:
            raise SpecError(parsed.source, exc.detail, key=exc.where) from exc
    else:
        # A start navigation state that carries a Timestamp (a --start .navstate file) sets the
        # scene time, as a StartState's does: the camera is where it was at that time.
        stamp = getattr(start, "timestamp", None) if isinstance(start, NavigationState) else None
        if stamp is not None:
            scene = scene.at(stamp)
        current = _start_waypoint(scene, start)

    easing = parsed.easing if parsed.easing is not None else prof.easing

    def duration_rule(length_m: float) -> float:
        return default_duration_s(length_m, prof.duration_scale_s, prof.speed_scale)

    segments: list[Segment | JumpSegment] = []
    for ins in parsed.instructions:
        name = ins.path_type or default_curve
        curve_type = get_curve(name, ins.source, key=f"{ins.where}.PathType")
        # Only the comfort curve ends on the approach side; the thesis curves keep fig. 6.2.
        side = bool(getattr(curve_type, "end_on_approach_side", False))
        end, label = _target_waypoint(scene, ins, current, side)
        via = []
        previous = current
        for wp_ins in ins.waypoints:
            wp, _ = _target_waypoint(scene, wp_ins, previous, side)
            via.append(wp)
            previous = wp
        if ins.duration_s == 0.0:
            # Duration 0: an instant jump (OpenSpace's createPath); no curve is built or flown.
            segments.append(JumpSegment(ins.index, label, current, end, ins.stop))
            current = end
            continue
        if via and not curve_type.accepts_waypoints:
            raise SpecError(ins.source, f"the {name} curve flies to one target only; use PathType "
                            "'Comfort' (the default) for several waypoints in one motion", key=f"{ins.where}.Waypoints")
        ctx = CurveContext(current, end, scene.relevant, prof.roll_removal,
                           prof.clearance_radius_factor, tuple(via), easing=easing)
        solve = curve_type.solve_duration and ins.duration_s is None and prof.solve_duration

        plan = (curve_type, name, ins, label, scene, prof, duration_rule, solve)
        seg = _planned_segment(ctx, *plan)
        has_variant = getattr(curve_type, "has_variant", None)
        if has_variant is not None and has_variant(ctx):
            # Two constructions next to a tiny end node (curves/comfort.py): each is flown at its
            # solved duration (or the given one), and the one that meets the limits sooner is kept.
            other = _planned_segment(dataclasses.replace(ctx, graded_small_ends=True), *plan)
            seg = min((seg, other), key=lambda sg: _variant_rank(sg, prof, solve))
        segments.append(seg)
        current = end
    path = Path(segments, scene, prof.name, start_jump)
    refused = _refusals(segments)
    if refused and not allow_collision:
        raise CollisionError("; ".join(refused), path)
    return path


COMFORT_MARGIN = 1.03          # solved durations keep 3 % below each limit
MAX_DURATION_FACTOR = 6.0      # a solved duration never exceeds this x the profile's default duration
                               # (4 until 2026-12-22: flights from probes a few metres across next to a
                               # planet need more, a probe over Mercury -> JWST 5.2 x;
                               # bench/flight_properties.py)
SOLVE_SAMPLES = 2049
REPORT_FPS = 60.0


def comfort_figures(seg: Segment, prof: Profile, n: int = SOLVE_SAMPLES) -> dict[str, float]:
    """Largest rates of ``seg`` at its current duration (sampled at ``n`` instants)."""
    from domepilot.engine.path.quality import motion_series  # here: cycle, quality imports this module

    m = motion_series(seg, n, prof.size_change_min_diameter_deg)
    return {"max_angular_speed_deg_s": float(m["angular_speed_deg_s"].max()),
            "max_angular_accel_deg_s2": float(m["angular_accel_deg_s2"].max()),
            "max_size_change_per_s": float(m["size_change_per_s"].max()),
            "max_roll_rate_deg_s": float(m["roll_rate_deg_s"].max()),
            "max_spin_deg_s": float(m["spin_deg_s"].max())}


# Figure -> (profile limit field, power of 1/T by which the figure scales with the duration).
LIMITS = {"max_angular_speed_deg_s": ("max_angular_speed_deg_s", 1),
          "max_angular_accel_deg_s2": ("max_angular_accel_deg_s2", 2),
          "max_size_change_per_s": ("max_size_change_per_s", 1),
          "max_roll_rate_deg_s": ("max_roll_rate_deg_s", 1),
          "max_spin_deg_s": ("max_spin_deg_s", 1)}
ROLL_NOISE_DEG_S = 0.05        # roll rate below this counts as none (finite differences of look-ats)


def comfort_violations(figures: dict[str, float], duration_s: float, prof: Profile) -> list[dict[str, Any]]:
    """Which of the profile's limits ``figures`` break, by how much, and the shortest duration (s)
    that meets each (every figure scales as a power of 1/T: the motion is a function of t/T)."""
    out: list[dict[str, Any]] = []
    for key, (field, power) in LIMITS.items():
        value = figures[key]
        limit = float(getattr(prof, field))
        if key == "max_roll_rate_deg_s" and limit == 0.0:
            if value > ROLL_NOISE_DEG_S:
                out.append({"limit": field, "value": value, "allowed": 0.0, "over_by": None,
                            "shortest_duration_s": None,
                            "note": "the profile allows no roll; a longer duration does not remove it"})
            continue
        if limit > 0 and value > limit:
            out.append({"limit": field, "value": value, "allowed": limit, "over_by": value / limit - 1.0,
                        "shortest_duration_s": duration_s * (value / limit) ** (1.0 / power)})
    return out


def _planned_segment(ctx: CurveContext, curve_type: Any, name: str, ins: Instruction, label: str, scene: Any,
                     prof: Profile, duration_rule: Callable[[float], float], solve: bool) -> Segment:
    """The segment of ``ins`` along ``curve_type``'s geometry for ``ctx`` (with its fallbacks),
    its duration solved for the profile's limits when ``solve``."""
    geometry = build_clear(curve_type, name, ctx)
    start, end = ctx.start, ctx.end
    controls = geometry.points.in_frame(0) + start.node_position_m
    bodies = nearby_bodies(scene, controls, start, end)
    seg = Segment(ins.index, name, label, start, end, geometry, ins.duration_s, ins.stop,
                  duration_rule, bodies[:2], tuple(w.time_s for w in ins.waypoints), ctx.easing)
    seg.bodies = bodies
    seg.size_min_diameter_deg = prof.size_change_min_diameter_deg
    if solve:
        solve_comfort_duration(seg, prof)
    return seg


def _variant_rank(seg: Segment, prof: Profile, solved: bool) -> tuple[bool, float]:
    """Order of two constructions of one segment: a proved clearance first, then (solved
    durations) the duration the limits need, or (given durations) the largest figure over its
    limit, as a ratio."""
    unclear = not _is_clear(seg.geometry)
    if solved:
        return unclear, float(seg.comfort.get("needed_duration_s", seg.duration_s))
    figures = judged_figures(seg, prof)
    ratios = [figures[key] / float(getattr(prof, field)) for key, (field, _) in LIMITS.items()
              if float(getattr(prof, field)) > 0.0]
    return unclear, max(ratios, default=0.0)


SOLVE_PASSES = 6               # lengthenings at most; each new duration is judged again


def judged_figures(seg: Segment, prof: Profile) -> dict[str, float]:
    """The figures the solver judges ``seg`` by at its current duration: the largest of its dense
    sampling (at least :data:`SOLVE_SAMPLES` instants, 60 fps on long flights) and of the
    sampling the report and ``plan``/``check`` print (``REPORT_FPS``, at least
    ``quality.MIN_SAMPLES`` instants). A peak narrower than the samples (a kink in the view's
    turn) reads differently on the two: the report's figure must meet the limits too."""
    from domepilot.engine.path.quality import MIN_SAMPLES  # here: cycle, quality imports this module

    dense_n = max(SOLVE_SAMPLES, int(np.ceil(seg.duration_s * REPORT_FPS)) + 1)
    report_n = max(int(np.ceil(seg.duration_s * REPORT_FPS)) + 1, MIN_SAMPLES)
    figures = comfort_figures(seg, prof, dense_n)
    if report_n != dense_n:
        report = comfort_figures(seg, prof, report_n)
        figures = {key: max(value, report[key]) for key, value in figures.items()}
    return figures


def solve_comfort_duration(seg: Segment, prof: Profile) -> None:
    """Lengthen ``seg``'s default duration to the shortest one that meets the profile's limits."""
    default_t = seg.duration_s
    cap = MAX_DURATION_FACTOR * seg.thesis_duration_s
    # Sampled as densely as the report samples and more (judged_figures): narrow peaks near
    # surface sites only show densely, and the report's own samples must meet the limits. A
    # sampled figure scales with the duration only roughly (the samples fall elsewhere on a
    # narrow peak), so every lengthening is judged again; the last one too, so that a duration
    # is called capped only when the limits are still broken there.
    needed, met = default_t, False
    for k in range(SOLVE_PASSES + 1):
        T = seg.duration_s
        need = [v["shortest_duration_s"] for v in comfort_violations(judged_figures(seg, prof), T, prof)
                if v["shortest_duration_s"] is not None]
        if not need:
            needed, met = T, True
            break
        needed = max(need) * COMFORT_MARGIN
        if T >= cap or k == SOLVE_PASSES:
            break
        seg.set_duration(min(needed, cap))
    if seg.duration_s != default_t:
        capped = seg.duration_s >= cap and not met
        seg.comfort = {"solved_duration_s": seg.duration_s, "default_duration_s": default_t, "capped": capped}
        if capped:
            # What the limits would need (each figure scales as a power of 1/T): the report says it.
            seg.comfort["needed_duration_s"] = max(needed, seg.duration_s)


def share_duration(path: Path, total_s: float) -> Path:
    """``path`` with its segments' motions retimed to last ``total_s`` seconds together, each in
    proportion to its planned duration; the geometry stays as it is.

    The segments are those of ``path`` (retimed in place; use the returned path). Each becomes
    what ``create_path`` builds for an instruction with that ``Duration``: an explicit duration,
    no comfort solve, so the path is the same, bit for bit, as planning the spec again with the
    shares written into it.
    """
    planned_s = [seg.duration_s for seg in path.segments]
    whole_s = sum(planned_s)
    return retime(path, [total_s * d / whole_s for d in planned_s])


def retime(path: Path, durations_s: Sequence[float]) -> Path:
    """``path`` with segment ``i``'s motion retimed to ``durations_s[i]`` seconds (explicit
    durations, as if the spec gave them; the segments are retimed in place)."""
    if len(durations_s) != len(path.segments):
        raise ValueError(f"{len(durations_s)} durations for {len(path.segments)} segments")
    for seg, duration_s in zip(path.segments, durations_s):
        if isinstance(seg, JumpSegment):
            continue            # a jump takes no time, whatever its share
        if not isinstance(seg, Segment):
            raise ValueError(f"segment {seg.index} replays a recording: its times are the recording's")
        seg.set_duration(duration_s)
        seg.explicit_duration = True
        seg.comfort = {}        # a given duration is not solved for comfort
    return Path(path.segments, path.scene, path.profile, path.start_jump)
