"""Properties of the default curve over generated scenes and the built-in scene (hypothesis).

Generated: a small probe beside a random planet or major moon, on a random side and height, the
camera a little way from it in a random direction, a random target and display profile. Every
flight is checked from the outside (``Path.sample`` at 60 Hz, each straight piece between samples
against every body sphere). The larger run with counts is ``bench/flight_properties.py``.
"""

import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))

from flight_properties import (  # noqa: E402
    BODIES,
    PROFILES,
    TARGETS,
    Case,
    camera_outside,
    fly,
    probe_scene,
    start_state,
)

pytestmark = pytest.mark.slow
QUICK = settings(max_examples=10, deadline=None, derandomize=True,
                 suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

unit = st.tuples(*[st.floats(-1.0, 1.0)] * 3).map(np.array).filter(lambda v: np.linalg.norm(v) > 0.1) \
    .map(lambda v: tuple(float(x) for x in v / np.linalg.norm(v)))


def log_between(lo: float, hi: float):
    """Floats between ``lo`` and ``hi``, uniform in their logarithm."""
    return st.floats(np.log(lo), np.log(hi)).map(lambda x: float(np.exp(x)))


@QUICK
@given(body=st.sampled_from(BODIES), height_frac=log_between(1e-5, 2.0), probe_dir=unit,
       probe_radius_m=log_between(1.0, 20.0), camera_dir=unit, camera_radii=st.floats(1.2, 5.0),
       target=st.sampled_from(TARGETS), profile=st.sampled_from(PROFILES))
def test_no_flight_beside_a_generated_probe_enters_a_body(scene, body, height_frac, probe_dir, probe_radius_m,
                                                          camera_dir, camera_radii, target, profile):
    case = Case(body, height_frac, probe_dir, probe_radius_m, camera_dir, camera_radii * probe_radius_m,
                target, profile)
    sc = probe_scene(scene, case)
    assume(camera_outside(sc, case))
    problems, _ = fly(sc, start_state(case), target, profile)
    entered = [p for p in problems if p.startswith(("enters", "refused"))]
    assert not entered, f"{case.describe()}: {entered}"


NODES = ("Sun", "Mercury", "Venus", "Earth", "Moon", "Mars", "Phobos", "Deimos", "Jupiter", "Io", "Europa",
         "Ganymede", "Callisto", "Saturn", "Titan", "Enceladus", "Uranus", "Neptune", "Triton", "Pluto",
         "Charon", "ISS", "JWST", "Curiosity", "Perseverance", "Apollo11")


@QUICK
@given(pair=st.lists(st.sampled_from(NODES), min_size=2, max_size=2, unique=True),
       profile=st.sampled_from(PROFILES))
def test_built_in_flights_never_enter_a_body_and_break_a_limit_only_where_the_solve_says_so(scene, pair, profile):
    """Every default duration here is solved: each limit of the profile, spin included, is met,
    unless the solve reached its cap (``MAX_DURATION_FACTOR`` x the profile's default), which the
    report says (``comfort.capped``, ``comfort.needed_duration_s``; ``check`` warns). The bench
    counts those as failures; none of its 100 built-in flights is one (docs/benchmarks.md)."""
    problems, _ = fly(scene, pair[0], pair[1], profile)
    entered = [p for p in problems if p.startswith(("enters", "refused"))]
    assert not entered, f"{pair[0]} -> {pair[1]} on {profile}: {entered}"
    if problems:
        assert any(p.startswith("duration capped at") for p in problems), f"{pair[0]} -> {pair[1]}: {problems}"
