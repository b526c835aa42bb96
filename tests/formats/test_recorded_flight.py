"""Recorded camera tracks flown as paths: replay, anchor runs, the joining flight, the report."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from domepilot.engine.formats import CameraTrack, write_recording, write_track
from domepilot.engine.formats.recorded_flight import (
    first_pose,
    joined_path,
    read_any_track,
    recorded_path,
    recording_report,
)

DATA = Path(__file__).parent / "data"


@pytest.mark.parametrize("name", ["flight.osrectxt", "flight.csv", "flight.json"])
def test_replay_lands_on_the_recorded_samples(flight, track, scene, tmp_path, name):
    out = tmp_path / name
    (write_recording if name.endswith("osrectxt") else write_track)(track, out, scene)
    rec = read_any_track(out, scene)
    path = recorded_path(rec, scene)
    assert path.duration == pytest.approx(track.t_s[-1] - track.t_s[0], abs=1e-12)
    s = path.sample(track.t_s)
    err = np.linalg.norm(s.position - track.position_m, axis=1) / np.linalg.norm(track.anchor_offsets(scene), axis=1)
    assert err.max() < 1e-9
    assert (s.rotations.inv() * track.rotations).magnitude().max() < 1e-9
    # Between samples: splines through the samples, nearer the flight that was recorded than the
    # chords (OpenSpace's linear replay) are, with the velocity continuous at the samples.
    mids = 0.5 * (track.t_s[1:] + track.t_s[:-1])
    got = path.sample(mids).position
    off = track.anchor_offsets(scene)
    chord = 0.5 * (off[1:] + off[:-1]) + scene.position(track.anchor[0])
    truth = flight.sample(mids).position
    spline_err = np.linalg.norm(got - truth, axis=1)
    chord_err = np.linalg.norm(chord - truth, axis=1)
    assert spline_err.max() < 0.2 * chord_err.max()
    h = 1e-4
    for t in track.t_s[2:-2:3]:
        before = (path.pose(t).position - path.pose(t - h).position) / h
        after = (path.pose(t + h).position - path.pose(t).position) / h
        assert np.linalg.norm(after - before) < 1e-3 * np.linalg.norm(before)


def test_a_sparse_recording_reports_the_motion_it_recorded(flight, scene):
    """A 10 fps recording of a planned flight: `check`'s figures (the path report at 60 fps over
    the replay) are those of the flight itself, not peaks from kinks between samples."""
    planned = flight.quality()
    for fps in (60, 10):
        replay = recorded_path(CameraTrack.from_path(flight, fps=fps), scene).quality()
        for key in ("max_angular_speed_deg_s", "max_angular_accel_deg_s2"):
            assert replay[key] == pytest.approx(planned[key], rel=0.05), (fps, key)


def test_anchor_runs_meet_without_a_gap(track, scene):
    path = recorded_path(track, scene)
    assert [s.target for s in path.segments] == ["Earth", "Moon"]
    a, b = path.segments
    assert a.end_time_s == pytest.approx(b.start_time_s, abs=0) and path.duration == pytest.approx(track.t_s[-1])
    end_a = path.pose(b.start_time_s, segment=0)
    start_b = path.pose(b.start_time_s, segment=1)
    assert np.linalg.norm(end_a.position - start_b.position) < 1e-6 * np.linalg.norm(start_b.offset_m)


def test_joining_flight_when_the_camera_is_elsewhere(track, scene):
    from domepilot.engine.path.waypoints import default_waypoint, home_waypoint

    at_start = joined_path(track, scene, first_pose(track, scene))
    assert all(s.curve == "Recording" for s in at_start.segments)
    mars = default_waypoint(scene, scene.node("Mars"), home_waypoint(scene)).pose()
    joined = joined_path(track, scene, mars)
    first = joined.segments[0]
    assert first.curve != "Recording" and [s.curve for s in joined.segments[1:]] == ["Recording", "Recording"]
    arrive = joined.pose(first.end_time_s, segment=0)
    fp = first_pose(track, scene)
    assert np.linalg.norm(arrive.position - fp.position) < 1e-3
    assert (arrive.rotation.inv() * fp.rotation).magnitude() < 1e-9
    # The runner's traversal walks the join and the recording as one flight.
    tr = joined.traversal()
    while not tr.done:
        tr.step(1 / 30)
    assert np.linalg.norm(tr.pose().position - track.position_m[-1]) < 1e-3


def test_report_names_collisions_and_the_figures_as_recorded(scene, track):
    from domepilot.engine.profile import load_profile

    rep = recording_report(recorded_path(track, scene), load_profile("monitor"))
    assert rep["collision_bodies"] == [] and rep["min_clearance_m"] > 1e6
    assert rep["duration_s"] == pytest.approx(10.0)
    assert rep["max_angular_speed_deg_s"] > 0
    # Straight through the Earth: a collision.
    e = scene.position("Earth")
    pos = np.array([e + [2e7, 0, 0], e - [2e7, 0, 0]])
    through = CameraTrack([0.0, 5.0], scene.t_tdb_s, pos, [[1.0, 0, 0, 0]] * 2, ("Earth", "Earth"))
    rep = recording_report(recorded_path(through, scene), load_profile("monitor"))
    assert rep["collision_bodies"] == ["Earth"]
    # And the path report of plan/check works on it.
    q = recorded_path(through, scene).quality()
    assert q["collisions"] == 1


def test_openspace_test_file_flies(scene):
    """OpenSpace's own 03.00 test recording (MIT; see test_openspace_recording.py) as a flight."""
    from domepilot.engine.scene import Scene

    f = DATA / "openspace" / "0300_ascii_windows.osrectxt"
    s = Scene.default(at=0.0)
    path = recorded_path(read_any_track(f, s), s)
    assert path.duration == pytest.approx(4.0) and path.segments[0].target == "Earth"


def test_debug_geometry_of_a_recording_draws_its_samples_as_knots(track, scene):
    path = recorded_path(track, scene)
    geo = path.debug_geometry(20)
    assert len(geo.control_points_m) == len(path.segments) == 2
    # The anchor runs meet on one sample, which both runs hold: every sample once, that one twice.
    points = np.vstack(geo.control_points_m)
    assert len(points) == len(track) + 1
    assert all(mask.dtype == bool and mask.all() and len(mask) == len(pts)
               for mask, pts in zip(geo.knot_masks, geo.control_points_m))
    nearest = np.min(np.linalg.norm(points[:, None, :] - track.position_m[None, :, :], axis=2), axis=1)
    assert nearest.max() < 1e-6 * np.linalg.norm(track.anchor_offsets(scene), axis=1).min()


def test_a_recording_is_not_retimed(track, scene):
    from domepilot.engine.path.build import share_duration

    with pytest.raises(ValueError, match="segment 0 replays a recording"):
        share_duration(recorded_path(track, scene), 20.0)
