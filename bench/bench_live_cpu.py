"""Live window output: CPU time per frame (robust to other load, unlike wall-clock fps).

    python bench/bench_live_cpu.py                    # 1024 px, 300 frames of grand_tour
    python bench/bench_live_cpu.py --sizes 512 1024 --frames 600
    python bench/bench_live_cpu.py --stages           # where a frame's CPU goes (glFinish per stage)
    python bench/bench_live_cpu.py --profile 25       # cProfile of the Python side (main thread)
    python bench/bench_live_cpu.py --quick            # 64 px, 20 frames: a smoke run

The frames are those of ``bench/bench_live.py`` (``grand_tour`` on ``dome-unidirectional`` into
a borderless fullscreen window on an Xvfb screen of the frame's size, a ``virtual://`` box
pressing GO whenever the show waits), but on a virtual show clock that moves 1/fps s a frame,
drawn as fast as the machine allows: every run draws the same show instants, however loaded
the machine. After ``--warmup`` frames (shaders, buffers), CPU seconds (user + sys) are
counted over ``--frames`` frames, for this process's threads (the main thread: Python, the
GL driver's command side; llvmpipe's rasteriser threads ``llvmpipe-N``; others, e.g. the
runner's planning) and for the X server (the swap's copy of the frame ends there). The
columns are milliseconds of CPU per frame (``median`` and ``p99``: of the process's CPU from
one frame's draw to the next); ``+X x30 %`` is the share of a 2-core machine that 30 such
frames a second would take, the X server's part included (100 % = both cores busy);
``wall ms`` is real time per frame (it includes the waits for GO in standby: not a frame rate).

``--stages`` calls glFinish after each GL step of a frame so that the rasteriser's work falls
into the step that caused it, and prints the CPU per frame of each step (the runner's tick,
the scene upload, each cube face, the final pass, the swap), and the same total without the
finishes for comparison.
"""

from __future__ import annotations

import argparse
import cProfile
import io
import os
import pstats
import statistics
import sys
import time
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench._util import machine, reference_ms, start_xvfb  # noqa: E402

_TICK_S = os.sysconf("SC_CLK_TCK")




def _cpu_s(stat_path: str) -> float:
    """user + sys CPU seconds from a /proc .../stat file (0 where it is gone)."""
    try:
        text = Path(stat_path).read_text()
    except OSError:
        return 0.0
    fields = text[text.rindex(")") + 2:].split()
    return (int(fields[11]) + int(fields[12])) / _TICK_S


def _threads_cpu_s() -> dict[str, float]:
    """CPU seconds of this process's threads by group: main, llvmpipe (all), other."""
    out: dict[str, float] = defaultdict(float)
    main_tid = os.getpid()
    for task in Path("/proc/self/task").iterdir():
        try:
            name = (task / "comm").read_text().strip()
        except OSError:
            continue
        group = "main" if int(task.name) == main_tid else "llvmpipe" if name.startswith("llvmpipe") else "other"
        out[group] += _cpu_s(str(task / "stat"))
    return out


class _Stages:
    """Process CPU seconds per named step of a frame, each GL step ended by glFinish."""

    def __init__(self) -> None:
        self.cpu_s: dict[str, float] = defaultdict(float)
        self.main_s: dict[str, float] = defaultdict(float)
        self.on = False
        self.finish: Callable[[], None] = lambda: None

    def wrap(self, owner: Any, name: str, label: str | Callable[..., str], gl: bool) -> None:
        original = getattr(owner, name)
        stages = self

        def timed(*args: Any, **kwargs: Any) -> Any:
            if not stages.on:
                return original(*args, **kwargs)
            t0, m0 = time.process_time(), time.thread_time()
            result = original(*args, **kwargs)
            if gl:
                stages.finish()
            key = label(*args, **kwargs) if callable(label) else label
            stages.cpu_s[key] += time.process_time() - t0
            stages.main_s[key] += time.thread_time() - m0
            return result

        setattr(owner, name, timed)


def _face_label(renderer: Any, fbo: Any, *args: Any, **kwargs: Any) -> str:
    cube = getattr(renderer, "_cube", None)
    if cube is not None:
        for i, face in enumerate(cube.faces):
            if face is fbo:
                return f"  scene, face {i}"
    return "  scene"


def run_size(size_px: int, frames: int, warmup: int, fps: float, stages: _Stages | None,
             profile: cProfile.Profile | None) -> dict[str, Any]:
    from domepilot.console.output import OutputLayer, RunnerOutput, parse_outputs
    from domepilot.console.output import layer as layer_module
    from domepilot.console.playback import play_loop
    from domepilot.console.runner import EventLog, ShowRunner, VirtualClock
    from domepilot.console.show import load_show, preflight
    from domepilot.devices import CommandStream
    from domepilot.engine.profile import load_profile
    from domepilot.engine.render import Renderer, output_settings
    from domepilot.engine.scene import Scene

    if stages is not None:
        stages.wrap(ShowRunner, "tick", "runner tick", gl=False)
        stages.wrap(layer_module, "frame_view", "frame view", gl=False)
        stages.wrap(Renderer, "_upload", "  upload", gl=True)
        stages.wrap(Renderer, "_draw_scene", _face_label, gl=True)
        stages.wrap(Renderer, "_resample", "  final pass", gl=True)
        stages.wrap(layer_module.OutputLayer, "draw", "draw (all)", gl=True)
        stages.wrap(layer_module.OutputLayer, "present", "present (swap)", gl=True)
    show = load_show("grand_tour")
    profile_ = load_profile("dome-unidirectional")
    scene = Scene.default(at=show.time)
    plans = preflight(show, scene, profile_)
    events = EventLog(None)
    clock = VirtualClock(0.0)
    settings = output_settings(profile_, size_px=size_px)
    marks: dict[str, Any] = {}
    xserver_stat = os.environ["DOMEPILOT_BENCH_XSTAT"]

    layer_kwargs: dict[str, Any] = {"events": events, "clock": clock}
    if "adaptive_quality" in OutputLayer.__init__.__code__.co_varnames:
        layer_kwargs["adaptive_quality"] = False
    with CommandStream(["virtual://bench?auto=standby&after_s=0.5"], clock=clock) as stream, \
            OutputLayer(parse_outputs(["window"]), settings, fps=fps, **layer_kwargs) as layer:
        runner = ShowRunner(show, scene, profile_, clock=clock, events=events, plans=plans, plan_ahead=True)
        window = layer.window
        if stages is not None:
            stages.finish = lambda: window.ctx.finish()

        per_frame: list[float] = []

        def on_frame(index: int, frame: Any) -> None:
            # Called after the draw of frame ``index``: the counts run from the draw of frame
            # ``warmup`` to the draw of frame ``warmup + frames`` (``frames`` whole frames).
            if warmup <= index <= warmup + frames:
                per_frame.append(time.process_time())
            if index == warmup:
                if window is not None:
                    with window.ctx:
                        window.ctx.finish()
                marks["t0"] = (time.process_time(), _threads_cpu_s(), _cpu_s(xserver_stat), time.monotonic())
                if stages is not None:
                    stages.cpu_s.clear()
                    stages.main_s.clear()
                    stages.on = True
                if profile is not None:
                    profile.enable()
            elif index == warmup + frames:
                if profile is not None:
                    profile.disable()
                if stages is not None:
                    stages.on = False
                if window is not None:
                    with window.ctx:
                        window.ctx.finish()
                marks["t1"] = (time.process_time(), _threads_cpu_s(), _cpu_s(xserver_stat), time.monotonic())
                raise _Done

        try:
            output = RunnerOutput(layer, scene)
            play_loop(runner, stream, clock, fps=fps, virtual=True, events=events, output=output,
                      on_frame=on_frame)
        except _Done:
            pass
        finally:
            runner.close()
        renderer = layer._renderer
        faces = len(renderer.faces) if renderer is not None else 0
        face_px = getattr(renderer, "face_px", None) or (renderer.settings.face_px if renderer is not None else 0)
        gl = layer.gl_renderer
    if "t1" not in marks:
        raise SystemExit(f"bench_live_cpu: the show ended before {warmup + frames} frames")
    (p0, th0, x0, w0), (p1, th1, x1, w1) = marks["t0"], marks["t1"]
    per = 1000.0 / frames
    each_ms = sorted(1000.0 * (b - a) for a, b in zip(per_frame, per_frame[1:]))
    groups = {g: per * (th1.get(g, 0.0) - th0.get(g, 0.0)) for g in ("main", "llvmpipe", "other")}
    return {"size": size_px, "gl": gl, "frames": frames, "faces": faces, "face_px": face_px,
            "process_ms": per * (p1 - p0), "median_ms": statistics.median(each_ms),
            "p99_ms": each_ms[min(len(each_ms) - 1, int(0.99 * (len(each_ms) - 1)))],
            "xserver_ms": per * (x1 - x0), "wall_ms": per * (w1 - w0),
            **{f"{g}_ms": v for g, v in groups.items()},
            "stages": {k: (per * v, per * stages.main_s[k]) for k, v in stages.cpu_s.items()}
            if stages is not None else {}}


class _Done(Exception):
    """Ends the frame loop after the counted frames."""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", type=int, nargs="+", default=[1024], help="domemaster sizes (px)")
    ap.add_argument("--frames", type=int, default=300, help="frames counted per size")
    ap.add_argument("--warmup", type=int, default=10, help="frames drawn before counting")
    ap.add_argument("--fps", type=float, default=30.0, help="show frame rate (the virtual clock's step)")
    ap.add_argument("--stages", action="store_true", help="CPU per step of a frame (glFinish after each)")
    ap.add_argument("--profile", type=int, default=0, metavar="N",
                    help="print the N costliest functions of the main thread (cProfile, own time)")
    ap.add_argument("--quick", action="store_true", help="64 px, 20 frames (smoke run)")
    args = ap.parse_args()
    if args.quick:
        args.sizes, args.frames, args.warmup = [64], 20, 3
    print(f"bench_live_cpu: {machine()}; LP_NUM_THREADS={os.environ.get('LP_NUM_THREADS', 'unset')}; "
          f"grand_tour on dome-unidirectional, {args.frames} frames after {args.warmup}, "
          f"virtual clock at {args.fps:g} fps, --output window on Xvfb")
    ref = reference_ms()
    print(f"reference (bench/_util.py reference_ms: a fixed 1024 px cube-map pass, the machine's "
          f"speed now): {'-' if ref is None else f'{ref:.2f}'} ms of CPU")
    print(f"{'size':>6} {'faces':>9} {'CPU ms/frame':>12} {'median':>6} {'p99':>6} {'main':>7} {'llvmpipe':>8} {'other':>6} "
          f"{'X server':>8} {'+X x30 %':>8} {'wall ms':>8}  GL_RENDERER")
    for size in args.sizes:
        stages = _Stages() if args.stages else None
        profile = cProfile.Profile() if args.profile else None
        server, display = start_xvfb(size, "bench_live_cpu")
        os.environ["DISPLAY"] = display
        os.environ["DOMEPILOT_BENCH_XSTAT"] = f"/proc/{server.pid}/stat"
        try:
            r = run_size(size, args.frames, args.warmup, args.fps, stages, profile)
        finally:
            server.terminate()
            server.wait(timeout=10)
            os.environ.pop("DISPLAY", None)
        total = r["process_ms"] + r["xserver_ms"]
        print(f"{r['size']:>6} {r['faces']:>2} x {r['face_px']:<4} {r['process_ms']:>12.1f} "
              f"{r['median_ms']:>6.1f} {r['p99_ms']:>6.1f} {r['main_ms']:>7.1f} "
              f"{r['llvmpipe_ms']:>8.1f} {r['other_ms']:>6.1f} {r['xserver_ms']:>8.1f} "
              f"{100.0 * total * 30.0 / 2000.0:>8.0f} {r['wall_ms']:>8.1f}  {r['gl']}", flush=True)
        if stages is not None:
            print("    CPU ms per frame by step (glFinish after each GL step; nested steps indented):")
            print(f"    {'step':<22} {'process':>7} {'main':>7}")
            for key in sorted(r["stages"], key=_stage_order):
                cpu, main_ = r["stages"][key]
                print(f"    {key:<22} {cpu:>7.2f} {main_:>7.2f}")
        if profile is not None:
            text = io.StringIO()
            pstats.Stats(profile, stream=text).sort_stats("tottime").print_stats(args.profile)
            print("\n".join(line for line in text.getvalue().splitlines() if line.strip())[:20000])


def _stage_order(key: str) -> tuple[int, str]:
    order = ["runner tick", "frame view", "draw (all)", "  upload", "  scene", "  final pass", "present (swap)"]
    for i, prefix in enumerate(order):
        if key.startswith(prefix):
            return i, key
    return len(order), key


if __name__ == "__main__":
    main()
