"""`domepilot demo`: the main job on the built-in default, on a machine with no display or hardware.

Plays the built-in demo show (the thesis's example: Moon, Jupiter, Mars). Where a display exists
the show plays live, in real time, in a desktop window (``--output window:SxS`` of the output
layer); without one (or with ``--headless``) it plays on a virtual clock, as fast as the
machine allows. A scripted virtual button box (``virtual://demo?auto=standby``) presses GO
whenever the show waits for the operator. Every frame is also recorded to a domemaster video; a
still of each arrival, the event log, each flight's path report (JSON) and its picture land in
the output folder, which the command names at the end. Size and frame rate are chosen so this
takes about a minute on a 2-core machine with software OpenGL; `domepilot render` makes the
full-quality frames.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

from domepilot.console.commands._common import _clean, check_fps, check_out_folder, check_seconds, load_profile_option
from domepilot.engine.scene import Scene

DEFAULT_SHOW = "thesis_example"
DEFAULT_PROFILE = "dome-unidirectional"


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("demo", help="play the built-in demo show headless and write its outputs",
                       description="Play the built-in demo show headless: a virtual button box presses GO, "
                                   "frames go to a domemaster video, with the event log and path reports.")
    p.add_argument("--show", default=DEFAULT_SHOW, help=f"show to play (default: {DEFAULT_SHOW})")
    p.add_argument("--out", metavar="DIR", default="demo-output", help="output folder (default: ./demo-output)")
    p.add_argument("--profile", metavar="NAME", default=DEFAULT_PROFILE,
                   help=f"display profile (default: {DEFAULT_PROFILE}, a tilted dome)")
    p.add_argument("--size", metavar="PX", type=int, default=512, help="domemaster size (default 512)")
    p.add_argument("--fps", type=float, default=15.0, help="frame rate (default 15)")
    p.add_argument("--format", choices=("mp4", "png"), default="mp4", help="frames as a video or PNG files")
    p.add_argument("--hold-s", type=float, default=2.0,
                   help="seconds the virtual button box waits before it presses GO (default 2)")
    p.add_argument("--headless", action="store_true",
                   help="no window even where a display exists (virtual clock, as fast as possible)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light
    from domepilot.console.output import (  # here: keeps domepilot --help light
        OutputLayer,
        OutputSpec,
        RunnerOutput,
        display_available,
    )
    from domepilot.console.playback import play_loop  # here: keeps domepilot --help light
    from domepilot.console.runner import EventLog, ShowRunner, VirtualClock  # here: keeps domepilot --help light
    from domepilot.console.show import load_show, preflight  # here: keeps domepilot --help light
    from domepilot.devices import CommandStream  # here: keeps domepilot --help light
    from domepilot.engine.render import output_settings  # here: keeps domepilot --help light

    if args.size < 64:
        raise ConsoleError(f"--size: must be at least 64 px, got {args.size}")
    check_fps(args.fps)
    check_seconds(args.hold_s, "--hold-s")
    check_out_folder(args.out, "--out")
    show = load_show(args.show)
    profile = load_profile_option(args.profile)
    scene = Scene.default(at=show.time)
    plans = preflight(show, scene, profile)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    stills = out / "stills"
    stills.mkdir(exist_ok=True)
    estimate_s = sum(p.duration_s for p in plans) + sum(
        c.stop.duration_s or args.hold_s for c in show.cues) + args.hold_s

    settings = output_settings(profile, size_px=args.size)
    live = not args.headless and display_available()
    clock = time.monotonic if live else VirtualClock(time.monotonic())
    events = EventLog(out / "events.jsonl")
    flights: list[tuple[int, str, Any]] = []
    runner = None
    t0 = time.perf_counter()
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    console = Console(stderr=True)
    console.print(f"[bold]domepilot demo[/]: {show.title!r} on the {profile.name} profile, "
                  f"{args.size} px domemaster at {args.fps:g} fps, "
                  + ("live in a window" if live else "headless (no display), on a virtual clock"))
    width, height = settings.output_size
    recording = (OutputSpec("video", str(out / "show.mp4"), path=out / "show.mp4") if args.format == "mp4"
                 else OutputSpec("folder", str(out), path=out))
    specs = ([OutputSpec("window", f"window:{width}x{height}", window_px=(width, height))] if live else []) \
        + [recording]
    try:
        with CommandStream([f"virtual://demo?auto=standby&after_s={args.hold_s:g}"], clock=clock) as stream, \
                OutputLayer(specs, settings, fps=args.fps, events=events, clock=clock,
                            title=f"domepilot demo: {show.title}") as layer, \
                Progress(TextColumn("{task.description}"), BarColumn(), TextColumn("{task.fields[where]}"),
                         TimeElapsedColumn(), console=console) as bar:
            runner = ShowRunner(show, scene, profile, clock=clock, events=events, plans=plans,
                                plan_ahead=True)
            task = bar.add_task("playing", total=estimate_s, where="")
            start_mono = clock()
            last_state: list[tuple[str, int] | None] = [None]

            def on_frame(index: int, frame) -> None:
                flight = runner.flight
                if flight is not None and (not flights or flights[-1][2] is not flight):
                    flights.append((frame.cue_index, frame.cue_name, flight))
                key = (frame.state.value, frame.cue_index)
                if key != last_state[0]:
                    last_state[0] = key
                    img = layer.last_image
                    if frame.state.value == "holding" and img is not None:
                        from domepilot.engine.render._encoder import encode  # here: keeps domepilot --help light

                        h, w = img.shape[:2]
                        encode(str(stills / f"cue{frame.cue_index + 1}_{frame.cue_name}.png"), "png", h, w,
                               img.tobytes())
                bar.update(task, completed=min(frame.t_mono_s - start_mono, estimate_s),
                           where=f"{frame.state.value} - cue {frame.cue_index + 1} {frame.cue_name}")

            result = play_loop(runner, stream, clock, fps=args.fps, virtual=not live, events=events,
                               output=RunnerOutput(layer, scene), on_frame=on_frame)
            bar.update(task, completed=estimate_s)
    finally:
        if runner is not None:
            runner.close()
        events.close()

    reports = []
    from domepilot.console.check_report import cue_report  # here: keeps domepilot --help light
    from domepilot.engine.path.report_plot import plot_path_report  # here: keeps domepilot --help light

    for n, (cue, name, path) in enumerate(flights, start=1):
        picture = out / f"path{n}_cue{cue + 1}_{name}.png"
        plot_path_report(path, profile, picture)
        figures = cue_report(show.cues[cue], path, profile)
        reports.append({"flight": n, "cue": cue + 1, "cue_name": name, "picture": picture.name,
                        "segments": [s.to_json() for s in path.segments], "quality": path.quality(),
                        "comfort_violations": figures["violations"], "warnings": figures["warnings"]})
        for v in figures["violations"]:
            shortest = v.get("shortest_duration_s")
            console.print(f"[yellow]cue {cue + 1} {name}[/]: {v['limit']} {v['value']:.3g} over the "
                          f"{profile.name} limit {v['allowed']:.3g}"
                          + (f"; shortest duration that meets it {shortest:.1f} s" if shortest else ""))
    (out / "path_report.json").write_text(json.dumps(_clean(reports), indent=2) + "\n")
    elapsed = time.perf_counter() - t0
    video = f"{out / 'show.mp4'}" if args.format == "mp4" else f"{out}/frame_*.png"
    console.print(f"played {result.show_time_s:.1f} s of show in {result.frames} frames ({elapsed:.0f} s wall time)")
    console.print(f"frames:      {video}")
    console.print(f"stills:      {stills}/")
    console.print(f"event log:   {out / 'events.jsonl'}")
    console.print(f"path report: {out / 'path_report.json'} and {len(flights)} pictures")
    print(str(out.resolve()))
    return result.status
