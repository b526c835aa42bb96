"""`domepilot check SHOW`: preflight. Validates the show, builds every cue's path and checks it.

Per cue: the path report's figures against the display profile's comfort limits, collisions,
warnings (collision repairs, durations solved longer than the default); the overall verdict is
printed last. Exit status 0: every cue passes; 1: some cue breaks a limit or collides; 2: the show
file is broken (the CLI prints the message naming file, cue and key).
"""

from __future__ import annotations

import argparse
from pathlib import Path as FilePath

from domepilot.console.commands._common import load_profile_option, print_json
from domepilot.engine.scene import Scene


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("check", help="preflight a show: build every path and check it against the profile",
                       description="Builds every cue's flight and checks collisions and the display "
                                   "profile's comfort limits; exit 0 pass, 1 fail, 2 broken show file.")
    p.add_argument("show", metavar="SHOW", help="show file (.toml) or the name of a shipped show")
    p.add_argument("--profile", metavar="NAME", default=None,
                   help="display profile (default: the show's own profile)")
    p.add_argument("--plots", metavar="DIR", default=None, help="write a PNG of each cue's path into DIR")
    p.add_argument("--json", action="store_true", help="machine-readable report on stdout")
    p.set_defaults(func=run)


def check_show(show, profile_name: str | None = None, plots_dir: str | None = None) -> dict:
    """The preflight report of ``show`` (a parsed Show) as a dict; ``passed`` is the verdict."""
    from domepilot.console.check_report import cue_report  # here: keeps domepilot --help light
    from domepilot.console.show.planning import plan_cue, start_pose  # here: keeps domepilot --help light
    from domepilot.console.show.preflight import check_targets  # here: keeps domepilot --help light

    prof = load_profile_option(profile_name, show.profile)
    scene = Scene.default(at=show.time)
    check_targets(show, scene)
    pose = start_pose(show, scene)
    cues = []
    for cue in show.cues:
        path = plan_cue(cue, scene, pose, prof, show.curve)
        rep = cue_report(cue, path, prof)
        if plots_dir is not None:
            from domepilot.engine.path.report_plot import plot_path_report  # here: keeps domepilot --help light

            out = FilePath(plots_dir) / f"cue{cue.index:02d}.png"
            rep["plot"] = str(plot_path_report(path, prof, out))
        cues.append(rep)
        pose = path.end_pose
    return {"show": str(show.file), "profile": prof.name, "passed": all(c["passed"] for c in cues),
            "cues": cues}


def run(args: argparse.Namespace) -> int:
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light
    from domepilot.console.show.parse import load_show  # here: keeps domepilot --help light

    if args.plots is not None and FilePath(args.plots).exists() and not FilePath(args.plots).is_dir():
        raise ConsoleError(f"--plots {args.plots}: is a file; give a folder for the pictures")
    show = load_show(args.show)
    report = check_show(show, args.profile, args.plots)
    if args.json:
        print_json(report)
        return 0 if report["passed"] else 1
    print(f"Check {report['show']} with profile {report['profile']}: {len(report['cues'])} cue(s)")
    for c in report["cues"]:
        f = c["figures"]
        # Cues are numbered from 1 on screen, as play, rehearse --cue and the runner's log do.
        print(f"  cue {c['cue'] + 1:>2} {c['name'][:28]:<28} {'pass' if c['passed'] else 'FAIL'}  "
              f"{f['duration_s']:6.1f} s  collisions {f['collisions']}  "
              f"{f['max_angular_speed_deg_s']:.1f} deg/s  {f['max_angular_accel_deg_s2']:.1f} deg/s^2  "
              f"size {f['max_size_change_per_s']:.2f}/s  roll {f['max_roll_rate_deg_s']:.2f} deg/s  "
              f"spin {f['max_spin_deg_s']:.2f} deg/s")
        for v in c["violations"]:
            if "message" in v:
                print(f"      {v['message']}")
                continue
            fix = (f"; shortest duration that meets it {v['shortest_duration_s']:.1f} s"
                   if v.get("shortest_duration_s") else "")
            print(f"      {v['limit']}: {v['value']:.3g} > {v['allowed']:g}{fix}")
        for w in c["warnings"]:
            print(f"      warning: {w}")
    print("PASS" if report["passed"] else "FAIL")
    return 0 if report["passed"] else 1
