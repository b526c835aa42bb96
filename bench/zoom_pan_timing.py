"""ZoomPan against Comfort on far pairs: perceived distance, and ZoomPan with van Wijk's own timing.

Run: ``.venv/bin/python bench/zoom_pan_timing.py``. For each far start/target pair of the built-in
scene (2026-12-14T20:00Z, dome-unidirectional) prints, for Comfort, ZoomPan (the engine's
perceived speed) and ZoomPan timed uniformly in van Wijk's s ("ZP unif-s", the engine's C2 ease
on s, its duration solved for the same limits): the perceived distance P = integral ds / h,
van Wijk's S, the duration and its ratio to the thesis default, the view's peak angular speed
and acceleration, the size-change figure and the share of the time spent in the middle half of
s. docs/zoom_pan.md records the results.
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from domepilot.engine.path import create_path  # noqa: E402
from domepilot.engine.path.build import COMFORT_MARGIN, MAX_DURATION_FACTOR, comfort_figures, comfort_violations  # noqa: E402
from domepilot.engine.path.perceived import PerceivedSpeedProfile, effective_distance_m  # noqa: E402
from domepilot.engine.path.speed import TransferFunction  # noqa: E402
from domepilot.engine.profile import load_profile  # noqa: E402
from domepilot.engine.scene import Scene  # noqa: E402

scene = Scene.default(at="2026-12-14T20:00:00Z")
prof = load_profile("dome-unidirectional")
PAIRS = [(None, "Mars"), (None, "Jupiter"), (None, "Saturn"), ("Mars", "Saturn"), ("Jupiter", "Venus"),
         ("Sun", "Pluto"), (None, "Andromeda"), ("Andromeda", "Earth"), (None, "Voyager_1"), (None, "AlphaCentauri")]

def perceived_h(seg):
    L = seg.length_m
    half = 0.5 * L
    tot = 0.0
    for back in (False, True):
        x = np.unique(np.concatenate([[0.0], np.geomspace(1e-6 * max(np.linalg.norm((seg.end if back else seg.start).offset_m), 1.0), half, 4000), np.linspace(0, half, 2000)]))
        p = seg.position_at_distance_m(x, from_end=back)
        c, r, _ = seg.bodies
        h = effective_distance_m(p, c, r)
        tot += float(np.sum(np.diff(x) * 0.5 * (1 / h[:-1] + 1 / h[1:])))
    return tot

class UniformS(PerceivedSpeedProfile):
    # A stand-in for the engine's perceived-speed profile: the segment evaluates its distances_m.
    """Arc length with the van Wijk s advancing as S * F(tau) (the engine's C2 ease, 0.15)."""
    def __init__(self, seg, T, ease=0.15):
        o = seg.geometry.orientation
        self.seg, self.S, self.k = seg, o.model.length, len(o.knots_s) - 1
        self.h = self.S / self.k
        self.duration_s, self.length_m = T, seg.length_m
        self.transfer = TransferFunction(ease)
    def distances_m(self, t):
        tau = np.clip(np.atleast_1d(np.asarray(t, float)) / self.duration_s, 0, 1)
        x = self.S * self.transfer.fraction(tau); rs = self.S * self.transfer.remaining(tau)
        first = x <= 0.5 * self.S
        s = np.empty_like(x); r = np.empty_like(x)
        pc = np.clip(np.floor(x / self.h), 0, self.k - 1).astype(int)
        s[first] = self.seg.arclength.distance_at(pc[first], np.clip(x[first] / self.h - pc[first], 0, 1))
        r[first] = self.length_m - s[first]
        pb = np.clip(np.floor(rs / self.h), 0, self.k - 1).astype(int)
        r[~first] = self.seg.arclength_back.distance_at(pb[~first], np.clip(rs[~first] / self.h - pb[~first], 0, 1))
        s[~first] = self.length_m - r[~first]
        return s, r, first
    def fraction(self, t): return self.distances_m(t)[0] / self.length_m
    def speed_m_s(self, t):
        t = np.atleast_1d(np.asarray(t, float)); dt = 1e-4 * self.duration_s
        return np.abs(self.distances_m(np.clip(t + dt, 0, self.duration_s))[0] - self.distances_m(np.clip(t - dt, 0, self.duration_s))[0]) / (2 * dt)

def uniform_solved(seg):
    T0 = seg.thesis_duration_s
    seg.speed = UniformS(seg, T0); seg.duration_s = T0
    n = max(2049, int(T0 * 60) + 1)
    f = comfort_figures(seg, prof, n)
    need = [v["shortest_duration_s"] for v in comfort_violations(f, T0, prof) if v["shortest_duration_s"]]
    T = min(max(need) * COMFORT_MARGIN, MAX_DURATION_FACTOR * T0) if need else T0
    seg.speed = UniformS(seg, T); seg.duration_s = T
    f = comfort_figures(seg, prof, max(2049, int(T * 60) + 1))
    return T, f

print(f"{'pair':<26} {'curve':<9} {'P=int ds/h':>10} {'S vW':>6} {'dur s':>6} {'x th':>5} {'w':>5} {'a':>5} {'size':>5} {'top share':>9}")
for st, tg in PAIRS:
    name = f"{st or 'Earth'} -> {tg}"
    for curve in ("Comfort", "ZoomPan"):
        p = create_path({"Instructions": [{"Target": tg, "PathType": curve}]}, scene, start=st, profile=prof)
        seg = p.segments[0]
        P = perceived_h(seg)
        f = comfort_figures(seg, prof, max(2049, int(seg.duration_s * 60) + 1))
        S = seg.geometry.orientation.model.length if curve == "ZoomPan" else float("nan")
        top = float("nan")
        if curve == "ZoomPan":
            o = seg.geometry.orientation
            st_ = seg.evaluate(np.linspace(0, seg.duration_s, 2001))
            s = o.s_from_positions(st_.offset_m, st_.frame)
            top = float(np.mean(np.abs(s / S - 0.5) < 0.25))   # share of time in the middle half of s
        print(f"{name:<26} {curve:<9} {P:>10.2f} {S:>6.2f} {seg.duration_s:>6.1f} {seg.duration_s/seg.thesis_duration_s:>5.2f} "
              f"{f['max_angular_speed_deg_s']:>5.1f} {f['max_angular_accel_deg_s2']:>5.1f} {f['max_size_change_per_s']:>5.2f} {top:>9.2f}")
        if curve == "ZoomPan":
            T, f2 = uniform_solved(seg)
            st_ = seg.evaluate(np.linspace(0, T, 2001))
            s = o.s_from_positions(st_.offset_m, st_.frame)
            top = float(np.mean(np.abs(s / S - 0.5) < 0.25))
            print(f"{name:<26} {'ZP unif-s':<9} {P:>10.2f} {S:>6.2f} {T:>6.1f} {T/seg.thesis_duration_s:>5.2f} "
                  f"{f2['max_angular_speed_deg_s']:>5.1f} {f2['max_angular_accel_deg_s2']:>5.1f} {f2['max_size_change_per_s']:>5.2f} {top:>9.2f}")
