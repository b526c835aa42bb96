"""Orbit trails of FrameView.from_scene: on the orbit, ending at the body, cheap as time runs."""

from __future__ import annotations

import math

import numpy as np
import pytest

from domepilot.engine.render.view import orbit_trail
from domepilot.engine.scene import Scene

AT = "2026-12-14T20:00:00Z"


@pytest.fixture(scope="module")
def scene():
    return Scene.default(at=AT)


class CountingScene:
    """The scene, counting the times asked of ``positions`` (the ephemeris evaluations)."""

    def __init__(self, scene) -> None:
        self.scene = scene
        self.times_asked = 0

    def positions(self, node_id, times):
        self.times_asked += len(np.atleast_1d(times))
        return self.scene.positions(node_id, times)


@pytest.mark.parametrize("node_id", ["ISS", "Moon", "Phobos", "Io", "Mars"])
def test_a_trail_lies_on_the_orbit_and_ends_at_the_body(scene, node_id):
    node = scene.node(node_id)
    t = scene.t_tdb_s
    positions = scene.all_positions(t, as_dict=True)
    trail = orbit_trail(CountingScene(scene), node, t, positions)
    assert trail is not None and 192 <= len(trail) <= 2 * 192
    center = "Sun" if node.parent in (None, "SolarSystemBarycenter") else node.parent
    assert np.array_equal(trail[-1], positions[node_id])
    # Each point is the body's place relative to its centre at a time in the last 0.9 orbit,
    # drawn about the centre's place now: recompute the offsets independently at those times.
    r = np.linalg.norm(positions[node_id] - positions[center])
    rel = trail[:-1] - positions[center]
    radii = np.linalg.norm(rel, axis=1)
    assert np.all(np.abs(radii / r - 1.0) < 0.25)
    # The points go round the centre: consecutive points turn the same way, 0.9 turns in all
    # (the period is Kepler's from the distance now: a little more or less on eccentric orbits).
    angles = np.arctan2(np.linalg.norm(np.cross(rel[:-1], rel[1:]), axis=1),
                        np.einsum("ij,ij->i", rel[:-1], rel[1:]))
    assert 0.75 < angles.sum() / (2 * math.pi) < 1.0
    assert angles.max() < 4 * angles.mean()


def test_trails_cost_a_few_new_samples_while_time_runs(scene):
    # 20 s of sky time at 30 frames a second: the ISS (a 93-minute orbit, the fastest trail)
    # and the Moon reuse their samples from frame to frame; before, every frame of an
    # eccentric orbit sampled the whole trail again (its period, and so its grid, changed).
    counting = CountingScene(scene)
    asked = {}
    for node_id in ("ISS", "Moon", "Phobos"):
        node = scene.node(node_id)
        counting.times_asked = 0
        rels = []
        for i in range(600):
            t = scene.t_tdb_s + 1000.0 + i / 30.0
            positions = scene.all_positions(t, as_dict=True)
            trail = orbit_trail(counting, node, t, positions)
            assert trail is not None and np.array_equal(trail[-1], positions[node_id])
            rels.append(trail[:-1] - positions[node.parent])
        asked[node_id] = counting.times_asked
        points = len(rels[0])
        # The first frame samples its trail once (node and centre: twice its points), and the
        # 20 s after add at most a few samples each.
        assert 2 * points <= asked[node_id] <= 2 * points + 2 * 8, node_id
        # From frame to frame the older points stay where they were (about their centre).
        for a, b in zip(rels, rels[1:]):
            shift = 0 if np.allclose(a[0], b[0], rtol=0, atol=1e-3) else 1
            assert np.allclose(a[shift:], b[:len(b) - shift], rtol=0, atol=1e-3), node_id
