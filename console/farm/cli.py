"""The `render --cluster` branch of console.commands.render: option checks and the run's report."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from domepilot.console.commands.render import VIDEO_NAME
from domepilot.console.errors import FarmError
from domepilot.console.farm.client import render_on_cluster, require_dask
from domepilot.console.farm.plan import ClusterSpec, parse_cluster


def cluster_option(text: str, chunk_frames: int | None) -> ClusterSpec:
    """``--cluster`` and ``--chunk-frames`` checked, before any flight is planned (exit 2)."""
    spec = parse_cluster(text)
    if chunk_frames is not None and chunk_frames < 1:
        raise FarmError(f"--chunk-frames must be at least 1, got {chunk_frames}")
    require_dask()
    return spec


def render_frames_on_cluster(args: argparse.Namespace, spec: ClusterSpec, frames: list, wanted: range,
                             settings: Any, scene_at: Any, fps: float) -> int:
    """Render ``wanted`` on the cluster; prints what was done to stderr; returns the exit status."""
    def log(msg: str) -> None:
        print(f"domepilot render: {msg}", file=sys.stderr)

    log(f"on {spec}: {len(wanted)} frames to {args.out}")
    s = render_on_cluster(spec, frames, wanted, settings, scene_at, args.out, fmt=args.format, fps=fps,
                          chunk=args.chunk_frames, progress=not args.no_progress, video_name=VIDEO_NAME,
                          log=log, overwrite=bool(getattr(args, "overwrite", False)))
    if not s.rendered and not s.reused:
        log(f"nothing to render: all {len(wanted)} frames are done and valid ({args.out}/manifest.json)")
    else:
        rate = s.rendered / s.render_wall_s if s.render_wall_s > 0 else 0.0
        log(f"rendered {s.rendered} frames on {s.workers} workers in {s.render_wall_s:.1f} s "
            f"({rate:.2f} frames/s; {s.tasks} tasks of up to {s.chunk} frames; {s.setups} GL context "
            f"and scene set-ups); {s.reused} taken from interrupted attempts, {s.skipped} done by an "
            f"earlier run; peak memory per worker {s.peak_rss_bytes / 2**20:.0f} MiB")
    if s.video is not None:
        log(f"wrote {s.video}")
    return 0
