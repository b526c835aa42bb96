"""The duration solver judges a flight by the figures the report prints (bench/flight_properties.py,
seed 99): a kink in the view's turn read 24.7 deg/s^2 on the solver's 2,049 samples and 26.5 on
the report's 60 Hz ones (25 allowed), so the flight was not lengthened at all. The peak was the
view following Callisto's bearing; since the perceived speed holds the target's bearing rate
(engine.path.perceived.BEARING_RATE) the flight has no such peak (15.9 deg/s^2 at its default
duration, both samplings), so the test flies it with that rule off, as it was found."""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))

from flight_properties import Case, fly, probe_scene, start_state  # noqa: E402

from domepilot.engine.path.build import SOLVE_SAMPLES, comfort_figures, comfort_violations  # noqa: E402
from domepilot.engine.profile import load_profile  # noqa: E402


def unit(v):
    v = np.asarray(v, float)
    return tuple(float(x) for x in v / np.linalg.norm(v))


def test_a_narrow_peak_the_dense_samples_miss_lengthens_the_flight(scene, monkeypatch):
    import domepilot.engine.path.perceived as perceived

    monkeypatch.setattr(perceived, "BEARING_RATE", np.inf)
    # A 2.2 m probe 0.018 radii above Callisto, the camera 65 m from it, to Callisto on hmd.
    case = Case("Callisto", 0.018331277842907223, unit([0.20453, -0.15870, -0.96591]), 2.2290330531067473,
                unit([-0.66743, -0.22003, -0.71142]), 65.32171157272164, "Callisto", "hmd")
    problems, path = fly(probe_scene(scene, case), start_state(case), case.target, case.profile)
    assert problems == []                     # every limit met at the report's 60 Hz samples
    seg = path.segments[0]
    prof = load_profile("hmd")
    assert seg.comfort and not seg.comfort["capped"]
    assert seg.duration_s > seg.thesis_duration_s      # lengthened (29.2 s -> measured 31.0 s)
    # At the default duration the two samplings disagree about the limit: the report's breaks it.
    seg.set_duration(seg.thesis_duration_s)
    report_n = int(np.ceil(seg.duration_s * 60.0)) + 1
    assert report_n < SOLVE_SAMPLES
    dense = comfort_violations(comfort_figures(seg, prof, SOLVE_SAMPLES), seg.duration_s, prof)
    report = comfort_violations(comfort_figures(seg, prof, report_n), seg.duration_s, prof)
    assert dense == [] and [v["limit"] for v in report] == ["max_angular_accel_deg_s2"]
