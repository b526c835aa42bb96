"""`domepilot render SHOW --out DIR`: render a show offline to an image sequence or an mp4.

The show is played on a virtual clock (console.timeline): every stop that waits for GO is held
for ``--hold-s`` seconds, so a frame depends only on the show and its index, and ``--frames A:B``
ranges rendered on different machines join into one sequence.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from domepilot.console.commands._common import (
    check_fps,
    check_out_folder,
    check_range,
    check_seconds,
    load_profile_option,
)
from domepilot.engine.profile import PROJECTIONS
from domepilot.engine.scene import Scene
from domepilot.limits import MAX_RENDER_WORKERS

VIDEO_NAME = "frames"   # an mp4 render is DIR/frames.mp4


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("render", help="render a show offline to images or a video",
                       description="Render a show offline: domemaster (fisheye) or perspective frames "
                                   "as PNG/JPEG/TGA sequences or an mp4.")
    p.add_argument("show", metavar="SHOW", help="show file, or the name of a shipped show")
    p.add_argument("--out", metavar="DIR", required=True, help="output folder")
    p.add_argument("--profile", metavar="NAME", default=None, help="display profile (default: the show's)")
    p.add_argument("--size", metavar="PX", type=int, default=None,
                   help="image size: domemaster side, or perspective width (default: the profile's)")
    p.add_argument("--projection", choices=PROJECTIONS, default=None,
                   help="projection (default: the profile's)")
    p.add_argument("--fps", type=float, default=None, help="frame rate (default: the profile's)")
    p.add_argument("--frames", metavar="A:B", default=None,
                   help="render only frames A to B-1 (0-based; either end may be left out, a negative "
                        "one counts from the end: --frames=-30: for the last 30)")
    p.add_argument("--format", choices=("png", "jpg", "tga", "mp4"), default="png", help="output format")
    p.add_argument("--hold-s", type=float, default=3.0,
                   help="how long a stop that waits for GO is held before the render goes on (s)")
    p.add_argument("--workers", type=int, default=2, help="encoder processes (default 2)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument("--overwrite", action="store_true",
                   help="replace frames (or the video) an earlier render left in --out")
    p.add_argument("--cluster", metavar="local:N|tcp://HOST:PORT", default=None,
                   help="render on a Dask cluster: N worker processes here, or a running scheduler "
                        "(needs domepilot[farm]; DIR must be shared storage; see docs/farm.md)")
    p.add_argument("--chunk-frames", metavar="N", type=int, default=None,
                   help="with --cluster: frames per task (default: from the measured frame cost)")
    p.set_defaults(func=run)


def _refuse_earlier_output(out: Path, fmt: str, wanted: range) -> None:
    """ConsoleError when ``out`` holds frames of ``wanted`` (or the video) from an earlier render:
    they would be replaced without a word. ``--overwrite`` replaces them; ``--frames`` renders
    only the missing ones (a resume)."""
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light
    from domepilot.engine.render.output import frame_name  # here: keeps domepilot --help light

    if not out.is_dir():
        return
    if fmt == "mp4":
        video = out / f"{VIDEO_NAME}.mp4"
        if video.exists():
            raise ConsoleError(f"--out {out}: holds {video.name} from an earlier render; give --overwrite "
                               "to replace it, or another folder")
        return
    earlier = [i for i in wanted if (out / frame_name(i, fmt)).exists()]
    if earlier:
        raise ConsoleError(f"--out {out}: holds {len(earlier)} of these frames from an earlier render "
                           f"({frame_name(earlier[0], fmt)} ... {frame_name(earlier[-1], fmt)}); give "
                           "--overwrite to replace them, or --frames A:B to render only the missing ones")


def run(args: argparse.Namespace) -> int:
    from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light
    from domepilot.console.output import OutputLayer, OutputSpec  # here: keeps domepilot --help light
    from domepilot.console.show import load_show, preflight  # here: keeps domepilot --help light
    from domepilot.console.timeline import show_frames  # here: keeps domepilot --help light
    from domepilot.engine.render import (  # here: keeps domepilot --help light
        FrameView,
        output_settings,
        parse_frame_range,
    )

    # The options first: a typo is reported at once, not after every flight has been planned.
    if args.size is not None and args.size < 16:
        raise ConsoleError(f"--size must be at least 16 px, got {args.size}")
    check_seconds(args.hold_s, "--hold-s")
    check_fps(args.fps)
    check_range(args.workers, "--workers", 1, MAX_RENDER_WORKERS, " processes")
    check_out_folder(args.out, "--out")
    cluster = _cluster_option(args)
    show = load_show(args.show)
    profile = load_profile_option(args.profile, show.profile)
    scene = Scene.default(at=show.time)
    plans = preflight(show, scene, profile)
    fps = float(args.fps or profile.fps)
    settings = output_settings(profile, size_px=args.size, projection=args.projection)
    projection = settings.projection

    frames = show_frames(show, scene, profile, fps, args.hold_s, plans=plans)
    wanted = parse_frame_range(args.frames, len(frames))
    if not args.overwrite and cluster is None:   # a cluster render resumes (docs/farm.md)
        _refuse_earlier_output(Path(args.out), args.format, wanted)
    print(f"domepilot render: {show.title!r}: {len(frames)} frames at {fps:g} fps "
          f"({len(frames) / fps:.1f} s); rendering {len(wanted)} ({projection}) to {args.out}",
          file=sys.stderr)

    if cluster is not None:
        from domepilot.console.farm.cli import render_frames_on_cluster  # here: keeps domepilot --help light

        return render_frames_on_cluster(args, cluster, frames, wanted, settings, show.time, fps)

    def view(i: int):
        f = frames[i]
        return FrameView.from_scene(scene, f.pose, f.t_tdb_s, fade=f.fade)

    out = Path(args.out)
    spec = OutputSpec("video", args.out, path=out / f"{VIDEO_NAME}.mp4") if args.format == "mp4" \
        else OutputSpec("folder", args.out, path=out)
    layer = OutputLayer([spec], settings, fps=fps, folder_format=args.format, workers=args.workers,
                        first_index=wanted.start if len(wanted) else 0, strict=True)
    try:
        with layer:
            layer.show_sequence(view, wanted, progress=not args.no_progress)
    except BaseException:
        # An interrupted or failed mp4 never takes the final name (the writer encodes to a
        # partial file); each PNG, JPEG or TGA frame is complete on its own, and --frames
        # renders the rest later.
        for video in layer.discarded_videos:
            print(f"domepilot render: removed the incomplete video {video}", file=sys.stderr)
        raise
    print(f"domepilot render: wrote {len(wanted)} frames to {args.out}", file=sys.stderr)
    return 0


def _cluster_option(args: argparse.Namespace):
    """``--cluster`` parsed and Dask imported (exit 2 with the install hint), or None."""
    if args.cluster is None:
        if args.chunk_frames is not None:
            from domepilot.console.errors import ConsoleError  # here: keeps domepilot --help light

            raise ConsoleError("--chunk-frames needs --cluster")
        return None
    from domepilot.console.farm.cli import cluster_option  # here: keeps domepilot --help light

    return cluster_option(args.cluster, args.chunk_frames)
