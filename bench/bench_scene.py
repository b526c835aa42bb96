"""Scene benchmarks: build, position evaluation, relevant-node queries (60 and 100,000 nodes), and
the renderer's view of the scene each frame (FrameView.from_scene: positions, rotations, orbit
trails) with the sky clock frozen and running at 1 x (1/30 s of sky time a frame).

Run: python bench/bench_scene.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from _util import fmt_s, machine, timeit  # noqa: E402

from domepilot.engine.camera import Pose  # noqa: E402
from domepilot.engine.motion import Fixed  # noqa: E402
from domepilot.engine.node import Node  # noqa: E402
from domepilot.engine.render.view import FrameView  # noqa: E402
from domepilot.engine.scene import Scene  # noqa: E402

AU = 1.495978707e11


def asteroid_nodes(n: int, seed: int = 1) -> list[Node]:
    """``n`` fixed asteroids in a main belt (2.1-3.3 au), radii 1-100 km."""
    rng = np.random.default_rng(seed)
    r = rng.uniform(2.1, 3.3, n) * AU
    phi = rng.uniform(0, 2 * np.pi, n)
    z = rng.normal(0, 0.05, n) * r
    pos = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)
    radii = 10 ** rng.uniform(3, 5, n)
    return [Node(f"A{i}", f"Asteroid {i}", "Sun", "asteroid", ("asteroid",), float(radii[i]), Fixed(tuple(pos[i])))
            for i in range(n)]


def main() -> None:
    t0 = time.perf_counter()
    scene = Scene.default(at="2026-12-14T20:00:00Z")
    first_build = time.perf_counter() - t0
    rows = [("scene build, first (imports + DE421 open)", first_build)]
    rows.append(("scene build, warm", timeit(lambda: Scene.default(at="2026-12-14T20:00:00Z"), 10)["median"]))
    rows.append(("all node positions, 1 time", timeit(lambda: scene.all_positions(None), 20)["median"]))
    times = scene.t_tdb_s + np.linspace(0, 86400 * 30, 1000)
    rows.append(("all node positions, 1,000 times (vectorised)", timeit(lambda: scene.all_positions(times), 5)["median"]))

    pose = Pose.look_at(scene.position("Earth") + np.array([3.0e7, 1.0e7, 0.0]), scene.position("Moon"),
                          np.array([0.0, 0.0, 1.0]))
    frames = iter(range(10**9))
    rows.append(("frame view, sky clock frozen", timeit(lambda: FrameView.from_scene(scene, pose), 60)["median"]))
    rows.append(("frame view, sky clock at 1 x (1/30 s a frame)", timeit(
        lambda: FrameView.from_scene(scene, pose, scene.t_tdb_s + next(frames) / 30.0), 300)["median"]))

    extra60 = scene.with_extra_nodes(asteroid_nodes(60 - len(scene.relevant)))
    big_nodes = asteroid_nodes(100_000)
    t0 = time.perf_counter()
    big = scene.with_extra_nodes(big_nodes)
    _ = big.relevant
    rows.append(("build scene + index with 100,000 extra nodes", time.perf_counter() - t0))

    rng = np.random.default_rng(3)
    segs = [(rng.normal(size=3) * 3 * AU, rng.normal(size=3) * 3 * AU) for _ in range(200)]
    for label, sc in ((f"{len(extra60.relevant)} relevant nodes", extra60), (f"{len(big.relevant):,} relevant nodes", big)):
        idx = sc.relevant
        state = iter(range(10**9))

        def q(idx=idx):
            a, b = segs[next(state) % len(segs)]
            idx.near_segment(a, b, 1e7)

        rows.append((f"near_segment query, {label}", timeit(q, 200)["median"]))
        pts = [s[0] for s in segs]
        state2 = iter(range(10**9))
        rows.append((f"nearest_surface query, {label}",
                     timeit(lambda idx=idx: idx.nearest_surface(pts[next(state2) % len(pts)]), 200)["median"]))

    print(f"# bench_scene  {machine()}  {time.strftime('%Y-%m-%d')}")
    print(f"{'measure':<58} {'median':>12}")
    for name, sec in rows:
        print(f"{name:<58} {fmt_s(sec):>12}")


if __name__ == "__main__":
    main()
