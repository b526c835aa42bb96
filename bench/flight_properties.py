"""Generated flights of the default curve, checked from the outside: no body entered, limits met.

Run: ``.venv/bin/python bench/flight_properties.py [--count N] [--seed S] [--quick]``. Each
generated case adds a small node (a probe, 1-20 m) beside a random planet or major moon, 10 m to
2 radii above its surface on a random side, starts the camera 1.2-5 probe radii (or up to 1 km)
from it in a random direction (outside every body), and flies with ``Comfort`` to a random target
(a body, a spacecraft, a surface site or the probe of another case) on a random display profile.
Built-in cases fly between random nodes of the built-in scene. Every flight is sampled at 60 Hz
(``Path.sample``) and every straight piece between samples is checked against every body sphere;
a flight whose duration was solved must meet every limit of its profile, spin included, without
reaching the solve's cap. Prints how many flights were checked and how many failed, and each
failure.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from domepilot.engine.galactic import to_galactic  # noqa: E402
from domepilot.engine.motion import Fixed  # noqa: E402
from domepilot.engine.navstate import NavigationState  # noqa: E402
from domepilot.engine.node import Node  # noqa: E402
from domepilot.engine.path import create_path  # noqa: E402
from domepilot.engine.path.build import MAX_DURATION_FACTOR, comfort_violations  # noqa: E402
from domepilot.engine.profile import load_profile  # noqa: E402
from domepilot.engine.scene import Scene  # noqa: E402

AT = "2026-12-14T20:00:00Z"
BODIES = ("Mercury", "Venus", "Earth", "Moon", "Mars", "Phobos", "Deimos", "Jupiter", "Io", "Europa",
          "Ganymede", "Callisto", "Saturn", "Enceladus", "Rhea", "Titan", "Uranus", "Neptune", "Triton",
          "Pluto", "Charon")
TARGETS = BODIES + ("Sun", "ISS", "JWST", "Curiosity", "Perseverance", "Apollo11")
PROFILES = ("monitor", "dome-unidirectional", "dome-omnidirectional", "hmd")
FIGURES = ("max_angular_speed_deg_s", "max_angular_accel_deg_s2", "max_size_change_per_s",
           "max_roll_rate_deg_s", "max_spin_deg_s")
PROBE = "Probe"


@dataclass(frozen=True)
class Case:
    """One generated flight: a probe beside ``body`` and a camera start beside the probe."""

    body: str
    height_frac: float          # probe height above the body's surface, in body radii
    probe_dir: tuple            # unit vector from the body's centre to the probe (ICRF)
    probe_radius_m: float
    camera_dir: tuple           # unit vector from the probe to the camera
    camera_m: float             # camera distance from the probe's centre
    target: str
    profile: str

    def describe(self) -> str:
        return (f"probe {self.probe_radius_m:.3g} m, {self.height_frac:.3g} radii above {self.body} "
                f"(dir {np.round(self.probe_dir, 3).tolist()}), camera {self.camera_m:.4g} m from it "
                f"(dir {np.round(self.camera_dir, 3).tolist()}) -> {self.target}, {self.profile}")


def probe_scene(scene, case: Case):
    """``scene`` with the case's probe (a spacecraft, not a collision body) added."""
    r = scene.node(case.body).radius_m
    offset = (r * (1.0 + case.height_frac)) * np.asarray(case.probe_dir, float)
    node = Node(PROBE, PROBE, case.body, "spacecraft", (), case.probe_radius_m,
                Fixed(tuple(float(x) for x in offset)))
    return scene.with_extra_nodes([node])


def camera_outside(scene, case: Case) -> bool:
    """Whether the case's camera start lies outside every body (else the case is not flown)."""
    p = scene.position(PROBE) + case.camera_m * np.asarray(case.camera_dir, float)
    _, surface_m = scene.relevant.nearest_surface(p)
    return surface_m > 0.0


def start_state(case: Case) -> NavigationState:
    """The camera beside the probe (``camera_dir`` in ICRF; Root's axes are Galactic)."""
    offset = to_galactic(case.camera_m * np.asarray(case.camera_dir, float))
    return NavigationState.from_dict({"Anchor": PROBE, "ReferenceFrame": "Root",
                                      "Position": [float(x) for x in offset]})


def min_surface_distance_m(points: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> tuple[float, int]:
    """Smallest distance (m) from the polyline ``points`` to any sphere's surface, and which
    sphere: each straight piece between neighbours against each centre."""
    a, b = points[:-1], points[1:]
    ab = b - a
    denom = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
    best, body = np.inf, -1
    for k, (c, r) in enumerate(zip(centres, radii)):
        u = np.clip(np.einsum("ij,ij->i", c - a, ab) / denom, 0.0, 1.0)
        d = float(np.min(np.linalg.norm(a + u[:, None] * ab - c, axis=1))) - r
        if d < best:
            best, body = d, k
    return best, body


def check_flight(path, profile, solved: bool) -> list[str]:
    """What is wrong with ``path`` (empty if nothing): bodies entered between 60 Hz samples, and
    for a solved duration any limit broken or the solve capped."""
    problems = []
    t = np.linspace(0.0, path.duration, int(np.ceil(path.duration * 60.0)) + 1)
    pos = path.sample(t).position
    idx = path.scene.relevant
    clearance, k = min_surface_distance_m(pos, idx.positions_m, idx.radii_m)
    if clearance <= 0.0:
        problems.append(f"enters {idx.nodes[k].id} by {-clearance:.4g} m")
    if solved:
        q = path.quality()
        for seg, r in zip(path.segments, q["segments"]):
            figures = {f: r[f] for f in FIGURES}
            for v in comfort_violations(figures, seg.duration_s, profile):
                problems.append(f"{v['limit']} {v['value']:.4g} > {v['allowed']:g}")
            if seg.comfort and seg.comfort.get("capped"):
                problems.append(f"duration capped at {MAX_DURATION_FACTOR:g} x the default "
                                f"(the limits need {seg.comfort.get('needed_duration_s', 0.0) / seg.thesis_duration_s:.3g} x)")
    return problems


def fly(scene, start, target: str, profile_name: str) -> tuple[list[str], object]:
    """Plan and check one flight; (problems, path or None). A refusal is a problem too."""
    from domepilot.engine.errors import CollisionError

    profile = load_profile(profile_name)
    try:
        path = create_path({"Instructions": [{"Target": target}]}, scene, start=start, profile=profile)
    except CollisionError as exc:
        return [f"refused: {exc}"], None
    return check_flight(path, profile, profile.solve_duration), path


def duration_factors(path) -> list[float]:
    """Solved duration / the profile's default duration of each segment of ``path`` (none if
    refused)."""
    return [] if path is None else [seg.duration_s / seg.thesis_duration_s for seg in path.segments]


def random_case(rng: np.random.Generator) -> Case:
    def unit():
        v = rng.normal(size=3)
        return tuple(float(x) for x in v / np.linalg.norm(v))

    probe_r = float(np.exp(rng.uniform(np.log(1.0), np.log(20.0))))
    near = rng.random() < 0.7
    cam = probe_r * rng.uniform(1.2, 5.0) if near else float(np.exp(rng.uniform(np.log(20.0), np.log(1000.0))))
    return Case(body=str(rng.choice(BODIES)), height_frac=float(np.exp(rng.uniform(np.log(1e-5), np.log(2.0)))),
                probe_dir=unit(), probe_radius_m=probe_r, camera_dir=unit(), camera_m=cam,
                target=str(rng.choice(TARGETS)), profile=str(rng.choice(PROFILES)))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=200, help="generated probe flights (default 200)")
    ap.add_argument("--builtin", type=int, default=100, help="flights between built-in nodes (default 100)")
    ap.add_argument("--seed", type=int, default=14)
    ap.add_argument("--quick", action="store_true", help="3 + 2 flights (a smoke run)")
    args = ap.parse_args(argv)
    if args.quick:
        args.count, args.builtin = 3, 2
    rng = np.random.default_rng(args.seed)
    scene = Scene.default(at=AT)
    checked = failed = skipped = 0
    factors: list[float] = []            # solved duration / profile default, per flight
    t0 = time.perf_counter()
    for _ in range(args.count):
        case = random_case(rng)
        sc = probe_scene(scene, case)
        if not camera_outside(sc, case):
            skipped += 1
            continue
        problems, path = fly(sc, start_state(case), case.target, case.profile)
        factors += duration_factors(path)
        checked += 1
        if problems:
            failed += 1
            print(f"FAIL {case.describe()}: {'; '.join(problems)}")
    nodes = [n.id for n in scene.relevant.nodes] + ["ISS", "JWST", "Curiosity", "Perseverance", "Apollo11"]
    for _ in range(args.builtin):
        a, b = rng.choice(nodes, size=2, replace=False)
        prof = str(rng.choice(PROFILES))
        problems, path = fly(scene, str(a), str(b), prof)
        factors += duration_factors(path)
        checked += 1
        if problems:
            failed += 1
            print(f"FAIL {a} -> {b}, {prof}: {'; '.join(problems)}")
    print(f"checked {checked} flights ({args.count - skipped} generated beside probes, {args.builtin} between "
          f"built-in nodes; {skipped} generated starts inside a body not flown), failed {failed}, "
          f"seed {args.seed}, {time.perf_counter() - t0:.0f} s")
    f = np.array(factors or [1.0])
    print(f"solved durations: {int(np.sum(f > 1.5))} over 1.5 x the profile's default, {int(np.sum(f > 4.0))} over "
          f"4 x, longest {f.max():.2f} x (cap {MAX_DURATION_FACTOR:g} x)")
    return 0          # a measurement: the counts are the result


if __name__ == "__main__":
    sys.exit(main())
