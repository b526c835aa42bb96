"""Live window output: frame time median / p99 and the share of late frames, per domemaster size.

    python bench/bench_live.py                       # 60 s of grand_tour at 512, 1024, 2048 px
    python bench/bench_live.py --sizes 1024 --seconds 120
    python bench/bench_live.py --sizes 4096 --fps 60 # a GPU machine with its own X display
    python bench/bench_live.py --quick               # 64 px, 2 s: a smoke run

Each size plays the first cues of ``grand_tour`` (flights between planets) live, paced in real
time as ``domepilot play`` does (console.playback.play_loop, console.output.LivePacer), with a
``virtual://`` button box pressing GO whenever the show waits, into a borderless fullscreen
window (``--output window``). Without $DISPLAY each size gets its own Xvfb screen of that size
(Mesa llvmpipe draws then); with $DISPLAY the window opens there (a GPU's driver draws, and
GL_RENDERER says which). Frame time = the interval between two frames on screen; late = shown
more than half a frame after its instant; dropped = frame slots skipped. Each size runs twice:
``fixed`` at full quality, and ``adaptive`` (console/output/quality.py: the cube faces drop to
0.85 or 0.7 of their resolution while frames run late); the quality column gives the share of
the run at each level. ``vsync`` says whether the swap waits for the display (never on
llvmpipe). ``--record`` adds an mp4 output (the frames read back to the CPU) to see what a
recording costs; with it quality stays fixed (the mp4 keeps the frames of ``render``).
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench._util import machine, reference_ms, start_xvfb  # noqa: E402


def run_size(size_px: int, seconds: float, fps: float, record: bool, adaptive: bool = False) -> dict:
    from domepilot.console.output import LivePacer, OutputLayer, RunnerOutput, parse_outputs
    from domepilot.console.playback import play_loop
    from domepilot.console.runner import EventLog, ShowRunner
    from domepilot.console.show import load_show, preflight
    from domepilot.devices import CommandStream
    from domepilot.engine.profile import load_profile
    from domepilot.engine.render import output_settings
    from domepilot.engine.scene import Scene

    show = load_show("grand_tour")
    profile = load_profile("dome-unidirectional")
    scene = Scene.default(at=show.time)
    plans = preflight(show, scene, profile)
    events = EventLog(None)
    outputs = ["window"] + ([str(Path(tempfile.mkdtemp()) / "live.mp4")] if record else [])
    clock = time.monotonic
    with CommandStream(["virtual://bench?auto=standby&after_s=0.5"], clock=clock) as stream, \
            OutputLayer(parse_outputs(outputs), output_settings(profile, size_px=size_px), fps=fps,
                        events=events, clock=clock, adaptive_quality=adaptive) as layer:
        runner = ShowRunner(show, scene, profile, clock=clock, events=events, plans=plans, plan_ahead=True)
        try:
            output = RunnerOutput(layer, scene)
            pacer = LivePacer(fps, clock=clock, events=events, vsync=output.vsync, quality=output.quality)
            play_loop(runner, stream, clock, fps=fps, virtual=False, events=events, output=output,
                      max_seconds=seconds, pacer=pacer)
        finally:
            runner.close()
        gl = layer.gl_renderer
        vsync = output.vsync
        governor = layer.quality
    stats = pacer.stats
    times = sorted(stats.frame_times_s)
    p99 = times[min(len(times) - 1, int(0.99 * (len(times) - 1)))] if times else float("nan")
    cues = sum(1 for r in events.records if r["event"] == "cue")
    return {"size": size_px, "gl": gl, "shown": stats.shown, "late": stats.late, "dropped": stats.dropped,
            "median_ms": 1000 * statistics.median(times) if times else float("nan"), "p99_ms": 1000 * p99,
            "late_pct": 100.0 * stats.late / max(stats.shown, 1),
            "dropped_pct": 100.0 * stats.dropped / max(stats.shown + stats.dropped, 1), "cues": cues,
            "fps": stats.fps, "vsync": vsync, "mode": "adaptive" if governor is not None else "fixed",
            "quality": _quality_text(governor)}


def _quality_text(governor) -> str:
    """``1`` (fixed), or the share of the run at each level and the number of changes."""
    if governor is None:
        return "1"
    summary = governor.summary()
    total = sum(summary["seconds_at"].values()) or 1.0
    shares = " ".join(f"{q}:{100.0 * t / total:.0f}%" for q, t in summary["seconds_at"].items() if t > 0)
    return f"{shares or '1:100%'} ({summary['changes']} changes)"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[512, 1024, 2048], help="domemaster sizes (px)")
    ap.add_argument("--seconds", type=float, default=60.0, help="show seconds per size")
    ap.add_argument("--fps", type=float, default=30.0, help="frame rate")
    ap.add_argument("--record", action="store_true", help="also record an mp4 (CPU read-back)")
    ap.add_argument("--quick", action="store_true", help="64 px for 2 s (smoke run)")
    ap.add_argument("--modes", nargs="+", choices=("fixed", "adaptive"), default=["fixed", "adaptive"],
                    help="fixed full quality and/or adaptive quality (console/output/quality.py)")
    args = ap.parse_args()
    if args.quick:
        args.sizes, args.seconds = [64], 2.0
    print(f"bench_live: {machine()}; grand_tour on dome-unidirectional, {args.seconds:g} s per size at "
          f"{args.fps:g} fps, --output window{' + mp4' if args.record else ''}")
    print("ref ms: the CPU of one fixed 1024 px cube-map pass on a headless context just before the "
          "row (bench/_util.py reference_ms): the machine's speed then, to compare sittings")
    print(f"{'size':>6} {'mode':>8} {'ref ms':>6} {'median ms':>10} {'p99 ms':>8} {'fps':>6} {'late %':>7} {'dropped %':>9} "
          f"{'frames':>7} {'cues':>5}  {'vsync':>5}  quality (share of the run; cube faces)  GL_RENDERER")
    own_display = not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    for size in args.sizes:
        for mode in args.modes:
            server = None
            if own_display:
                server, display = start_xvfb(size, "bench_live")
                os.environ["DISPLAY"] = display
            ref = reference_ms()
            try:
                r = run_size(size, args.seconds, args.fps, args.record, adaptive=mode == "adaptive")
            finally:
                if server is not None:
                    server.terminate()
                    server.wait(timeout=10)
                    os.environ.pop("DISPLAY", None)
            print(f"{r['size']:>6} {r['mode']:>8} {'-' if ref is None else f'{ref:.2f}':>6} {r['median_ms']:>10.1f} {r['p99_ms']:>8.1f} {r['fps']:>6.1f} "
                  f"{r['late_pct']:>7.2f} {r['dropped_pct']:>9.2f} {r['shown']:>7} {r['cues']:>5}  "
                  f"{'yes' if r['vsync'] else 'no':>5}  {r['quality']}  {r['gl']}", flush=True)


if __name__ == "__main__":
    main()
