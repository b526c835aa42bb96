"""Every benchmark script still runs: each is started with tiny sizes and must exit 0.

The figures are not checked here (timings belong in docs/benchmarks.md, measured on a quiet
machine); this only keeps bench/ from rotting as the code under it changes.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

# script -> the tiny arguments it is smoke-run with, and a text its output must contain.
QUICK_RUNS = {
    "bench_render.py": (["--sizes", "64", "--frames", "2", "--no-perspective", "--workers", "1"], "64"),
    "bench_farm.py": (["--quick", "--workers", "1"], "(54000 frames) in 24 h needs ceil(54000 x "),
    "bench_devices.py": (["--n", "5", "--storm-s", "0.2"], "latency"),
    "bench_path.py": (["--reps", "1", "--extra", "100", "--pairs", "3", "--curves", "Comfort"], "Comfort"),
    "soak_exhibit.py": (["--hours", "0.05"], ""),
    "bench_scene.py": ([], "bench_scene"),
    "zoom_pan_timing.py": ([], ""),
    "bench_runner.py": (["--go-only", "--cues", "3"], "GO"),
    "scenarios.py": (["--only", "Earth -> Moon", "--curves", "Comfort"], "Earth -> Moon"),
    "flight_properties.py": (["--quick"], "checked 5 flights"),
    "bench_live.py": (["--quick"], "GL_RENDERER"),
    "bench_live_cpu.py": (["--quick", "--stages", "--profile", "5"], "final pass"),
}

pytestmark = pytest.mark.slow


def test_every_bench_script_has_a_smoke_run():
    scripts = {p.name for p in (ROOT / "bench").glob("*.py") if not p.name.startswith("_")}
    assert scripts <= set(QUICK_RUNS), f"add a tiny smoke run for: {sorted(scripts - set(QUICK_RUNS))}"


@pytest.mark.parametrize("script", sorted(QUICK_RUNS))
def test_bench_script_runs(script):
    path = ROOT / "bench" / script
    assert path.is_file(), f"{script} is listed here but not in bench/"
    args, expect = QUICK_RUNS[script]
    r = subprocess.run([sys.executable, str(path), *args], cwd=ROOT, capture_output=True, text=True, timeout=240)
    assert r.returncode == 0, f"{script} failed:\n{r.stdout[-2000:]}\n{r.stderr[-3000:]}"
    assert expect in r.stdout, r.stdout[-2000:]
