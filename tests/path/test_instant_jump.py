"""`Duration = 0`: an instant jump to the end state, as OpenSpace's createPath reads it
(src/navigation/path.cpp: a zero duration is infinite speed; traversePath returns the end pose
on the first step)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from domepilot.engine.path import create_path
from domepilot.engine.path.build import share_duration

SPEC = {"Instructions": [{"TargetType": "Node", "Target": "Moon", "Duration": 10},
                         {"TargetType": "Node", "Target": "Mars", "Duration": 0,
                          "Stop": {"Duration": 2, "Behavior": "hold"}},
                         {"TargetType": "Node", "Target": "Earth", "Duration": 20}]}


@pytest.fixture(scope="module")
def jump_path(scene):
    return create_path(SPEC, scene)


def test_a_jump_takes_no_time_and_lands_on_the_default_view(jump_path, scene):
    moon, jump, earth = jump_path.segments
    assert jump.curve == "Jump" and jump.duration_s == 0.0 and jump.length_m == 0.0
    # The timeline: 10 s to the Moon, the jump at 10 s, its 2 s hold, 20 s to Earth.
    assert (jump.start_time_s, earth.start_time_s, jump_path.duration) == (10.0, 12.0, 32.0)
    # Where it lands is where a flight to Mars would end (the same end waypoint rule).
    flown = create_path({"Instructions": [{"TargetType": "Node", "Target": "Mars", "Duration": 10}]},
                        scene, start=moon.end.pose())
    assert np.array_equal(jump.end.offset_m, flown.segments[0].end.offset_m)
    # Every instant of the jump and its hold is the end state, exactly.
    s = jump_path.sample(np.array([10.0, 10.5, 11.999]))
    assert s.anchor == ["Mars"] * 3
    assert np.array_equal(s.offset_m, np.tile(jump.end.offset_m, (3, 1)))
    assert (s.rotations.inv() * jump.end.rotation).magnitude().max() == 0.0
    # The instant before it, the camera is still at the Moon.
    assert jump_path.pose(9.999).anchor == "Moon"


def test_a_lone_jump_is_done_on_the_first_step(scene):
    path = create_path({"Instructions": [{"TargetType": "Node", "Target": "Moon", "Duration": 0}]}, scene)
    assert path.duration == 0.0
    tr = path.traversal()
    tr.step(1 / 60)
    assert tr.done
    assert np.linalg.norm(tr.pose().position - path.end_pose.position) == 0.0
    assert np.linalg.norm(path.start_pose.position - path.end_pose.position) > 3e8


def test_the_report_has_no_motion_and_the_landing_clearance(jump_path):
    q = jump_path.quality()
    rep = q["segments"][1]
    assert rep["jump"] is True and rep["collisions"] == 0
    assert rep["max_angular_speed_deg_s"] == 0.0 and rep["max_spin_deg_s"] == 0.0
    mars = jump_path.scene.node("Mars")
    want = np.linalg.norm(jump_path.segments[1].end.offset_m) - mars.radius_m
    assert rep["min_clearance_body"] == "Mars"
    assert rep["min_clearance_m"] == pytest.approx(want, rel=1e-9)


def test_plan_lists_the_jump(tmp_path):
    spec = tmp_path / "jump.json"
    spec.write_text(json.dumps(SPEC))
    out = subprocess.run([sys.executable, "-m", "domepilot", "plan", str(spec), "--json"],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    doc = json.loads(out.stdout)
    assert [s["curve"] for s in doc["segments"]] == ["Comfort", "Jump", "Comfort"]
    assert doc["segments"][1]["jump"] is True and doc["segments"][1]["duration"] == 0.0
    at_jump = [s for s in doc["samples"] if s["t"] == 10.0]
    assert [s["segment"] for s in at_jump] == [0, 1]


def test_a_path_with_a_jump_draws_its_debug_geometry(jump_path):
    geo = jump_path.debug_geometry(50)
    # The jump's two states are its control points, both passed through.
    assert geo.control_points_m[1].shape == (2, 3) and geo.knot_masks[1].tolist() == [True, True]
    assert np.array_equal(geo.control_points_m[1][1], jump_path.segments[1].end.position_m)


def test_sharing_a_duration_keeps_the_jump_instant(scene):
    path = share_duration(create_path(SPEC, scene), 60.0)
    moon, jump, earth = path.segments
    assert jump.duration_s == 0.0
    assert moon.duration_s + earth.duration_s == pytest.approx(60.0)
    assert moon.duration_s / earth.duration_s == pytest.approx(10.0 / 20.0)
