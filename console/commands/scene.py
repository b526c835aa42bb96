"""`domepilot scene`: the scene graph at a time, as a table or as JSON."""

from __future__ import annotations

import argparse

import numpy as np

from domepilot.console.commands._common import add_scene_option, add_time_option, check_time_option, print_json
from domepilot.engine.scene import Scene


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("scene", help="list the scene graph at a time",
                       description="Every node with id, parent, tags, radius (m) and world position (ICRF, m).")
    add_time_option(p)
    add_scene_option(p)
    p.add_argument("--json", action="store_true", help="machine-readable output on stdout")
    p.set_defaults(func=run)


def _human_distance(m: float) -> str:
    au = 1.495978707e11
    ly = 9.4607304725808e15
    if m >= 0.1 * ly:
        return f"{m / ly:,.3g} ly"
    if m >= 0.01 * au:
        return f"{m / au:,.4g} au"
    if m >= 1e3:
        return f"{m / 1e3:,.0f} km" if m >= 1e6 else f"{m / 1e3:,.4g} km"
    return f"{m:,.4g} m"


def run(args: argparse.Namespace) -> int:
    check_time_option(args.at)
    scene = Scene.default(at=args.at, scene_file=args.scene)
    doc = scene.to_json()
    if args.json:
        print_json(doc)
        return 0
    print(f"Scene at {doc['time']} (ICRF axes, origin solar-system barycentre)")
    print(f"{'id':<22} {'parent':<22} {'kind':<13} {'radius':>14} {'from parent':>14}  tags")
    positions = {n["id"]: np.array(n["position"]) for n in doc["nodes"]}
    for n in doc["nodes"]:
        rel = positions[n["id"]] - positions[n["parent"]] if n["parent"] else positions[n["id"]]
        print(f"{n['id']:<22} {n['parent'] or '-':<22} {n['kind']:<13} {_human_distance(n['radius']):>14} "
              f"{_human_distance(float(np.linalg.norm(rel))):>14}  {', '.join(n['tags'])}")
    return 0
