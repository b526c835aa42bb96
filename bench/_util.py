"""Small timing helpers shared by the benchmark scripts."""

from __future__ import annotations

import os
import platform
import shutil
import statistics
import subprocess
import sys
import time
from collections.abc import Callable


def machine() -> str:
    """One line naming the machine the numbers come from."""
    import os

    # The 1-minute load average says whether other work shared the machine during the run.
    load = f", load {os.getloadavg()[0]:.1f}" if hasattr(os, "getloadavg") else ""
    return (f"{platform.machine()} {os.cpu_count()} cores, Python {platform.python_version()}, "
            f"{platform.system()}{load}")


def timeit(fn: Callable[[], object], repeat: int = 20, warmup: int = 2) -> dict[str, float]:
    """Median, p90 and min wall time of ``fn`` in seconds."""
    for _ in range(warmup):
        fn()
    samples = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - t0)
    samples.sort()
    return {"median": statistics.median(samples), "p90": samples[int(0.9 * (len(samples) - 1))], "min": samples[0]}


def fmt_s(seconds: float) -> str:
    """Seconds in a readable unit."""
    if seconds < 1e-3:
        return f"{seconds * 1e6:8.1f} us"
    if seconds < 1:
        return f"{seconds * 1e3:8.2f} ms"
    return f"{seconds:8.2f} s "


def start_xvfb(size_px: int, program: str) -> tuple[subprocess.Popen[bytes], str]:
    """An Xvfb server with one square screen of ``size_px`` on the first free display; returns
    the process and its display name (":N"). Exits naming ``program`` where Xvfb is missing."""
    binary = shutil.which("Xvfb")
    if binary is None:
        sys.exit(f"{program}: no Xvfb (apt-get install xvfb)")
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen([binary, "-displayfd", str(write_fd), "-screen", "0",
                             f"{size_px}x{size_px}x24", "-nolisten", "tcp"], pass_fds=(write_fd,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_fd)
    with os.fdopen(read_fd) as pipe:
        return proc, f":{pipe.readline().strip()}"


_REFERENCE_VS = """#version 330
in vec2 in_corner;
void main() { gl_Position = vec4(in_corner, 0.0, 1.0); }
"""
_REFERENCE_FS = """#version 330
uniform samplerCube u_cube;
out vec4 f_color;
void main() {
    vec2 q = gl_FragCoord.xy / 512.0 - 1.0;
    float rho = min(length(q), 1.0);
    vec2 az = rho > 0.0 ? q / rho : vec2(0.0);
    f_color = vec4(texture(u_cube, vec3(sin(rho * 1.5708) * az, cos(rho * 1.5708))).rgb, 1.0);
}
"""


def reference_ms(passes: int = 40) -> float | None:
    """The machine's speed at the renderer's kind of work, now: CPU ms (user + sys, all threads)
    of one fixed 1024 x 1024 pass that samples a 528 px cube map (a domemaster's final pass) on
    a headless context, the median of ``passes`` after 5. Comparable between runs and sittings
    of the same machine (a virtual machine's speed varies with its host); None without GL."""
    import numpy as np

    try:
        import moderngl

        from domepilot.engine.render.context import open_context

        ctx = open_context()
    except Exception:  # noqa: BLE001 - no GL here: no reference figure
        return None
    try:
        face = np.random.default_rng(1).integers(0, 255, (6, 528, 528, 4), dtype=np.uint8)
        cube = ctx.texture_cube((528, 528), 4, face.tobytes())
        cube.filter = (moderngl.LINEAR, moderngl.LINEAR)
        fbo = ctx.framebuffer(color_attachments=[ctx.renderbuffer((1024, 1024), 4)])
        prog = ctx.program(vertex_shader=_REFERENCE_VS, fragment_shader=_REFERENCE_FS)
        quad = ctx.buffer(np.array([-1, -1, 1, -1, -1, 1, 1, 1], dtype="f4").tobytes())
        vao = ctx.vertex_array(prog, [(quad, "2f", "in_corner")])
        fbo.use()
        cube.use(0)
        samples = []
        for i in range(passes + 5):
            t0 = time.process_time()          # every thread of the process: llvmpipe's too
            vao.render(moderngl.TRIANGLE_STRIP)
            ctx.finish()
            if i >= 5:
                samples.append(time.process_time() - t0)
        return 1000.0 * statistics.median(samples)
    finally:
        ctx.release()
