"""Frozen dataclasses that hold numpy arrays or Rotations compare by identity (``eq=False``).

A generated ``__eq__`` would compare the arrays element-wise and raise ("truth value of an array
is ambiguous") the first time two such objects meet in ``==``, ``in`` or a dict; identity equality
(and the identity hash that comes with it) is what these value holders need.
"""

from __future__ import annotations

import ast
import dataclasses
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]


def _frozen_dataclasses(packages: tuple[str, ...]):
    """(path, class node, decorator keywords, the fields' annotations as one string) of every
    ``@dataclass(frozen=True, ...)`` in the given top-level folders."""
    for package in packages:
        for path in sorted((ROOT / package).rglob("*.py")):
            tree = ast.parse(path.read_text(encoding="utf-8"))
            for node in ast.walk(tree):
                if not isinstance(node, ast.ClassDef):
                    continue
                for deco in node.decorator_list:
                    if not (isinstance(deco, ast.Call) and getattr(deco.func, "id", None) == "dataclass"):
                        continue
                    kws = {k.arg: ast.unparse(k.value) for k in deco.keywords}
                    if kws.get("frozen") == "True":
                        yield path, node, kws, " ".join(ast.unparse(s.annotation) for s in node.body
                                                        if isinstance(s, ast.AnnAssign))


def _array_dataclasses_with_generated_eq() -> list[str]:
    return [f"{path.relative_to(ROOT)}:{node.lineno} {node.name}"
            for path, node, kws, fields in _frozen_dataclasses(("engine", "console", "devices"))
            if kws.get("eq") != "False" and ("ndarray" in fields or "Rotation" in fields)]


def test_array_holding_frozen_dataclasses_use_identity_equality():
    offenders = _array_dataclasses_with_generated_eq()
    assert not offenders, "declare eq=False on: " + ", ".join(offenders)


def test_a_pose_meets_another_in_equality_without_raising():
    from domepilot.engine.camera import Pose

    def pose() -> Pose:
        return Pose.look_at(np.array([1.0, 2.0, 3.0]), np.zeros(3), np.array([0.0, 0.0, 1.0]))

    a, b = pose(), pose()
    assert a == a and a != b and len({a, b}) == 2


# -- read-only arrays -----------------------------------------------------------------------------

def _array_field_dataclasses() -> list[tuple[str, str]]:
    """(module, class) of every frozen dataclass in engine/ with an array field (its own)."""
    return [("domepilot." + ".".join(path.relative_to(ROOT).with_suffix("").parts), node.name)
            for path, node, _kws, fields in _frozen_dataclasses(("engine",))
            if "ndarray" in fields or "NDArray" in fields]


def _arrays(value):
    if isinstance(value, np.ndarray):
        yield value
    elif isinstance(value, tuple):
        for v in value:
            yield from _arrays(v)


def _workload(scene) -> None:
    """Engine calls that between them build an instance of every frozen array-holding class."""
    from domepilot.engine.formats.openspace_recording import format_recording, parse_recording
    from domepilot.engine.formats.track import CameraTrack
    from domepilot.engine.navstate import NavigationState
    from domepilot.engine.path import CURVES, create_path
    from domepilot.engine.render.stars import apparent_stars, load_catalog, load_stars
    from domepilot.engine.render.view import FrameView, PathDebug
    from domepilot.engine.scene import Scene

    for name in sorted(CURVES):
        path = create_path({"Instructions": [{"TargetType": "Node", "Target": "Moon", "PathType": name}]}, scene)
        path.sample(np.linspace(0.0, path.duration, 5))
        path.pose(0.5 * path.duration)
        geo = path.debug_geometry(20)
    via = {"Instructions": [{"TargetType": "Node", "Target": "Mars", "Position": [0.0, 0.0, 2e7],
                             "Waypoints": [{"TargetType": "Node", "Target": "Moon"}]}]}
    path = create_path(via, scene, start="Earth")
    assert path.start_pose.anchor == "Earth"    # a plain Pose (path.pose gives PathPoses)
    NavigationState.from_dict({"Anchor": "Earth", "Position": [1e7, 0.0, 0.0]}, "test")
    track = CameraTrack.from_path(path, fps=2.0)
    parse_recording(format_recording(track, scene))
    view = FrameView.from_scene(scene, path.pose(1.0),
                                debug=PathDebug(geo.positions_m, None, geo.control_points_m[0]))
    # Built once per process elsewhere (a cached catalogue, a scene's collision index): built
    # afresh here, whatever ran before this test.
    load_catalog.cache_clear()
    load_stars()
    apparent_stars(view.camera_position_m, view.sun_position_m, 6.0)
    Scene.default(at=scene.t_tdb_s).relevant  # noqa: B018 - the index is built on first use


def test_frozen_dataclasses_hold_read_only_arrays(scene, monkeypatch):
    """``frozen`` holds for the arrays too: no field of a real instance can be written into."""
    import importlib

    built: dict[str, list] = {}
    for module, name in _array_field_dataclasses():
        cls = getattr(importlib.import_module(module), name)
        original = cls.__init__

        def record(self, *args, _original=original, _key=f"{module}.{name}", **kwargs):
            _original(self, *args, **kwargs)
            built.setdefault(_key, []).append(self)

        monkeypatch.setattr(cls, "__init__", record)
    _workload(scene)
    classes = {f"{m}.{n}" for m, n in _array_field_dataclasses()}
    assert classes - set(built) == set(), "the workload builds none of these: extend it"
    writable = sorted({f"{key}.{f.name}" for key, objs in built.items() for obj in objs
                       for f in dataclasses.fields(obj)
                       if any(a.flags.writeable for a in _arrays(getattr(obj, f.name)))})
    assert not writable, "writable arrays in frozen dataclasses (call engine.frozen.freeze_arrays): " + ", ".join(writable)


def test_a_frozen_value_keeps_the_callers_array_writable():
    from domepilot.engine.camera import Pose

    position = np.array([1.0, 2.0, 3.0])
    pose = Pose.look_at(position, np.zeros(3), np.array([0.0, 0.0, 1.0]))
    with pytest.raises(ValueError, match="read-only"):
        pose.position[0] = 9.0
    position[0] = 4.0          # the caller's own array is as it was: writable
    assert position.flags.writeable
